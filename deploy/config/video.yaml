# tritonz-video. Units are in the key names.
backend: sim             # sim (drawn scene) | v4l2 (device) | gstreamer (pipeline) | file (played in a loop)
device: /dev/video0      # v4l2
# gstreamer: the Pi camera through libcamera
pipeline: "libcamerasrc ! video/x-raw,width=640,height=480,framerate=30/1 ! videoconvert ! appsink drop=true max-buffers=1"
file: ""                 # file: relative to this config's folder
width: 640
height: 480
fps: 30
jpeg_quality: 80
sim_seed: 1
# What all video may send, per second, through one Fast DDS flow controller: commands never
# queue behind a frame. The LAN default; a thin tether wants far less (issue 13's profile).
budget_bytes_per_s: 3000000
cpu_policy: idle         # normal, or idle: any other thread preempts capture, encode and send at once
nice: 10                 # under cpu_policy normal (propulsion runs at -5); -20..19

adaptation:              # from receivers' video/feedback
  step_down_pct: 10      # a receiver lost or got late this share of frames: one level down
  step_up_pct: 2         # every receiver under this ...
  recover_s: 5           # ... this long: one level up
  hold_s: 2              # at least this between two steps down
  low_quality: 50        # the first step: JPEG quality down to this

detection:               # off the capture path, on the newest frame
  rate_hz: 10
  aruco: true            # dictionary 4X4_50
  blobs:                 # OpenCV HSV: hue 0-179
    - label: orange
      hsv_low: [5, 150, 150]
      hsv_high: [20, 255, 255]
      min_area_px: 80
    - label: yellow
      hsv_low: [22, 150, 150]
      hsv_high: [35, 255, 255]
      min_area_px: 80
