description: induced waves against the direction of travel, as the paper's trial 4
current: {north_mps: 0.0, east_mps: 0.0}
waves:
  enabled: true
  onset_s: 0.0
  direction_deg: 180     # travelling south, against a northbound run
  mean_force_n: 0.28     # drift force of the wave train
  amplitude_n: 0.35
  period_s: 2.5
  heave_amplitude_n: 0.35  # the orbit's vertical push at the surface (deep water: as the horizontal)
  yaw_amplitude_nm: 0.035  # the horizontal swing 10 cm off the centre of the frame
