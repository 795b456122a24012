# tritonz-manipulation: the paper's servo gripper. Units are in the key names.
backend: sim             # sim | pca9685 | sysfs-pwm | mcu (the I/O board on a serial port)
rate_hz: 50              # the ramp; manipulation/state is published at 20 Hz

servo:
  closed_us: 1100        # jaws together (position 0); the end stops are these two pulses
  open_us: 1900          # fully open (position 1)
  force_limit_us: 100    # the servo is never sent further than this past where the jaws are

control:
  max_speed_per_s: 0.5   # position per second: full travel in 2 s at most
  command_timeout_s: 0.5 # commands stop: hold where it is (press-and-hold, like pilot/command)
  stall_time_s: 0.3      # pressing on something this long, short of closed: stalled, holding
  end_tolerance: 0.02
  start_position: 1.0    # where the servo is sent at start when the device has no pulse to resume

pca9685:                 # the thrusters' board; propulsion uses channels 0-5
  device: /dev/i2c-1
  address: 0x40
  channel: 6
sysfs_pwm:
  chip: /sys/class/pwm/pwmchip0
  channel: 1
mcu:                     # the I/O board (gateway/PROTOCOL.md), shared with propulsion's mcu backend
  device: /dev/ttyACM0
  baud: 115200
  channel: 6
