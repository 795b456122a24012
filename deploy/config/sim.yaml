# tritonz-sim: the paper's vehicle model. Units are in the key names.
# Calibrated so a full-surge 400 cm run matches the paper's still-water trials (30-33 s, top
# speed 13-14.5 cm/s within 6 s); see tests/unit/sim_calibration_test.cpp.
frame_file: frame.yaml
scenario_file: scenarios/still.yaml
step_s: 0.005            # physics step
publish_rate_hz: 50      # sim/ground_truth
output_timeout_s: 0.5    # thrusters stop when propulsion/thrusters is silent this long
start_depth_m: 0.5

physics:
  mass_kg: 11.0          # paper, Table I
  yaw_inertia_kgm2: 0.9  # 11 kg spread over a 0.64 x 0.705 m frame
  added_mass:            # water carried along, after Fossen, for a flat bluff frame
    surge_kg: 4.4
    sway_kg: 8.0
    yaw_kgm2: 0.6
    heave_kg: 12.0
  mass_coupling: {m12_kg: 0.0, m16_kgm: 0.0, m26_kgm: 0.0}
  quadratic_drag:
    # 0.5 * rho * Cd * A: surge 0.117 m^2 frontal (705 x 166 mm) with Cd about 0.75
    surge_ns2pm2: 43.0
    sway_ns2pm2: 55.0
    yaw_nms2: 2.0
    heave_ns2pm2: 220.0  # 0.45 m^2 top area
  linear_drag:
    surge_nspm: 0.3
    sway_nspm: 0.5
    yaw_nms: 0.2
    heave_nspm: 1.0
  yaw_bias_nm: 0.0
  weight_n: 107.9        # 11 kg
  buoyancy_n: 108.9      # trimmed 1 N positive: a dead vehicle floats up

thrusters:               # per thruster, the paper's 3D-printed two-blade props
  max_forward_n: 0.42
  max_reverse_n: 0.30
  dead_band: 0.05
  time_constant_s: 0.15

battery:                 # the paper's 2 x 12.5 V 2200 mAh LiPo in parallel, about 45 min of diving
  cells: 3
  capacity_mah: 4400
  internal_resistance_ohm: 0.04
  start_pct: 100
  idle_current_a: 1.2    # Pi, camera, ESCs idling
  thruster_full_current_a: 2.0  # per thruster at full effort (draw goes as |effort|^1.5)

hull:
  water_temperature_c: 18
  rise_c_per_a: 2.5      # the hull settles this far above the water per amp drawn
  time_constant_s: 300
  humidity_pct: 45       # sealed dry at the surface
  flooding_humidity_per_s: 1.5  # with sim/control {leak: SIM_LEAK_FLOODING}

gripper_servo:           # the simulated servo: what its pulse means, how fast it moves
  closed_us: 1100
  open_us: 1900
  travel_s: 0.6

navigation_sensors:      # sim/navigation: what sensing's sim backend reads as the MS5837 and BNO055
  air_pressure_pa: 101325
  water_density_kgpm3: 997
  pressure_pa: {rate_hz: 50, lag_s: 0.02, noise: 20, bias: 0}   # 20 Pa of noise: 2 mm of water
  heading_deg: {rate_hz: 100, lag_s: 0.01, noise: 0.1, bias: 0}
  roll_pitch_deg: {rate_hz: 100, lag_s: 0.01, noise: 0.1, bias: 0}
  yaw_rate_dps: {rate_hz: 100, lag_s: 0.01, noise: 0.1, bias: 0}
  seed: 1
