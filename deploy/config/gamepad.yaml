# The gamepad of `tritonz teleop --gamepad` and of the web page (`tritonz web`), when no
# ~/.config/tritonz/gamepad.yaml is there. These are the built-in values: ArduSub's layout as
# QGroundControl sets it up. `tritonz teleop --show-mapping` prints the mapping in use.
# Pads in SDL's controller layout. Axes: leftx lefty rightx righty (up and left are -1),
# lefttrigger righttrigger (0 at rest). Buttons: a b x y back guide start leftstick rightstick
# leftshoulder rightshoulder dpup dpdown dpleft dpright, or none.
axes:
  # deadband: no thrust up to it, and from 0 beyond it; expo: (1 - e) x + e x^3, 0 is linear.
  surge: {axis: righty, invert: true, deadband: 0.08, expo: 0.3}
  sway: {axis: rightx, invert: false, deadband: 0.08, expo: 0.3}
  heave: {axis: lefty, invert: false, deadband: 0.08, expo: 0.3}   # heave + is down, as the stick
  yaw: {axis: leftx, invert: false, deadband: 0.08, expo: 0.3}
buttons:
  arm: start
  disarm: back
  gripper_open: b        # held
  gripper_close: a       # held
  gain_up: rightshoulder
  gain_down: leftshoulder
  centre: x              # neutral until the sticks have been seen centred
  manual: dpdown
  depth_hold: dpup
  heading_hold: dpleft
  stabilize: dpright
gain_step: 0.1
initial_gain: 0.5
