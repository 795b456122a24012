# tritonz-propulsion. Units are in the key names.
frame_file: frame.yaml
backend: sim             # sim | pca9685 | sysfs-pwm | mcu (the I/O board on a serial port)
rate_hz: 50              # control loop; pilot commands are also handled the moment they arrive
nice: -5                 # the control path first on the Pi's cores (video runs at 10); needs root or CAP_SYS_NICE

control:
  pilot_timeout_s: 0.5   # thrusters neutral after this long without pilot input (0.1-3)
  disarm_timeout_s: 3.0  # disarmed after this long; stays disarmed when the link returns
  slew_per_s: 4.0        # max effort change per second per thruster (0: off)
  centred_threshold: 0.05  # arming needs every axis (times gain) within this

hold:                    # depth and heading hold (tritonz mode depth-hold | heading-hold | stabilize)
  sensor_timeout_s: 0.5  # a sensing/depth or sensing/attitude older than this is lost: MANUAL at once
  hold_depth_on_pilot_loss: false  # true: with the pilot's input lost, hold depth until the disarm
  # Gains tuned on the simulator (tests/unit/hold_trial_test.cpp, `tritonz trial depth|heading`):
  # its thrusters saturate on any step, so high gains cost little overshoot and the settling time
  # is what the vehicle's fastest descent and turn allow.
  depth:                 # PID on depth (m) to heave effort; the stick moves the target
    kp: 20.0
    ki: 3.0              # the 0.6 effort of net buoyancy within a few seconds of a hold
    kd: 16.0             # on the measured rate, so a target step gives no kick
    integral_limit: 0.5
    stick_rate_mps: 0.5  # the target's speed at full heave stick
    surface_margin_m: 0.1  # the target never shallower ...
    max_depth_m: 10.0      # ... nor deeper
    feed_forward_learning_s: 20  # the integral drains into a learnt buoyancy effort this fast
  heading:               # PID on heading (rad) to yaw effort, the error the short way round
    kp: 14.0
    ki: 0.3
    kd: 12.0             # on the gyro's yaw rate
    integral_limit: 0.3
    stick_rate_dps: 57   # the target's turn rate at full yaw stick

pwm:                     # ESC pulse range
  min_us: 1100
  neutral_us: 1500
  max_us: 1900
  dead_band: 0.02        # |effort| below this is sent as neutral

thrusters:               # wiring: frame thruster -> output channel, and reversed motors
  - {name: h_port,     channel: 0, reverse: false}
  - {name: h_stbd,     channel: 1, reverse: true}
  - {name: v_fwd_port, channel: 2, reverse: false}
  - {name: v_fwd_stbd, channel: 3, reverse: false}
  - {name: v_aft_port, channel: 4, reverse: false}
  - {name: v_aft_stbd, channel: 5, reverse: false}

pca9685:
  device: /dev/i2c-1
  address: 0x40
sysfs_pwm:
  chip: /sys/class/pwm/pwmchip0
mcu:                     # the I/O board (gateway/PROTOCOL.md); thruster channels are its outputs 0-7
  device: /dev/ttyACM0
  baud: 115200
  relays: false          # true: one-way ESCs and a polarity relay per motor (the paper's build)
  one_way_min_us: 1000   # with relays: stopped ...
  one_way_max_us: 2000   # ... and full

safety:                  # what propulsion does about what sensing reports
  # action: warn | limit-gain | surface | disarm; debounce_s: how long the condition must hold
  leak:             {action: surface,    debounce_s: 1}
  low_battery:      {action: limit-gain, debounce_s: 2}
  critical_battery: {action: surface,    debounce_s: 2}
  over_temperature: {action: limit-gain, debounce_s: 5}
  sensing_silent:   {action: warn,       debounce_s: 0}   # after sensing was heard once
  limit_gain: 0.5        # the most gain the pilot gets under limit-gain
  surface_heave: 0.6     # up-thrust while surfacing; the pilot overrides by centring, then flying
  over_temperature_c: 55 # hull air
  sensing_timeout_s: 5
