# TritonZ thruster layout (paper, section III-A): a 640 x 705 x 166 mm PVC frame, quadcopter-like.
# Body frame: x forward, y starboard, z down, origin at the centre of mass. Positions in metres;
# direction is where positive thrust pushes the vehicle.
name: tritonz-6
thrusters:
  # two horizontal thrusters, port and starboard, pushing forward: surge, and yaw by difference
  - {name: h_port,      position_m: [0.00, -0.30, 0.00], direction: [1, 0, 0]}
  - {name: h_stbd,      position_m: [0.00,  0.30, 0.00], direction: [1, 0, 0]}
  # four vertical thrusters at the corners, pushing down: heave, and they keep roll/pitch level
  - {name: v_fwd_port,        position_m: [ 0.25, -0.30, 0.00], direction: [0, 0, 1]}
  - {name: v_fwd_stbd,        position_m: [ 0.25,  0.30, 0.00], direction: [0, 0, 1]}
  - {name: v_aft_port,        position_m: [-0.25, -0.30, 0.00], direction: [0, 0, 1]}
  - {name: v_aft_stbd,        position_m: [-0.25,  0.30, 0.00], direction: [0, 0, 1]}
