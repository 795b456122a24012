# tritonz-recorder: every topic of this vehicle, video included, into MCAP dive files
# (tritonz bag info / play / export read them; Foxglove opens them).
directory: /var/lib/tritonz/dives
# A new file when the current one reaches this size or this age, whichever comes first.
split_size_mb: 256
split_minutes: 30
# The SD card is never filled: below this much free space the oldest dives are removed
# (when_full: delete-oldest), or recording stops with health DEGRADED (when_full: stop).
free_space_floor_mb: 500
when_full: delete-oldest
# Behind the control path on the Pi's few cores, as the video is: any other thread preempts the
# recorder's (tritonz-bench recorder: command p99 with it running against without).
cpu_policy: idle         # normal, or idle
nice: 10                 # under cpu_policy normal
