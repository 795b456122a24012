# tritonz-gateway: the handheld's ESP8266 radio, through the vehicle's ESP8266 on USB serial.
# Units are in the key names. gateway/PROTOCOL.md has the bytes on the wire.
radio:
  device: /dev/ttyUSB0
  baud: 115200
  silence_timeout_s: 0.3   # gateway/link shows disconnected after this without a button frame
  quality_window_s: 5      # link quality (loss %) over this window
ownership_strength: 10     # below teleop's 40: the topside overrides, the handheld takes back

gain:                      # the handheld has no stick: a button is full demand, times the gain
  start: 0.5
  step: 0.1
  min: 0.1

buttons:                   # action: button bit 0-15 in the handheld's frame, -1 for none
  forward: 0
  back: 1
  port: 2
  starboard: 3
  up: 4
  down: 5
  yaw_left: 6
  yaw_right: 7
  arm: 8
  disarm: 9
  gripper_open: 10
  gripper_close: 11
  gain_up: 12
  gain_down: 13
  depth_hold: 14           # depth hold on / off (with heading hold on: stabilize)
  heading_hold: 15         # heading hold on / off
