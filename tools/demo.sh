#!/usr/bin/env bash
# The main job. Set-up and build (--no-build: start only, for a tree already built), then the
# whole stack against the simulator: tritonz-sim, -propulsion, -manipulation, -sensing, -gateway and -video in the data space, the web page on localhost, the paper's surge trial flown through them (table, CSV,
# plot), then the live status screen while you fly it with `tritonz teleop` from another terminal.
# Ctrl-C (or --duration) ends it; every process it started is stopped before it exits.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DURATION=0
WAVES=""
BUILD=1
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) DURATION=$2; shift 2 ;;
    --waves) WAVES="--waves"; shift ;;
    --no-build) BUILD=0; shift ;;
    *) echo "usage: tools/demo.sh [--duration SECONDS] [--waves] [--no-build]" >&2; exit 2 ;;
  esac
done
BIN=$ROOT/build
CLI=$BIN/tools/tritonz
if [ "$BUILD" = 1 ]; then
  bash "$ROOT/tools/build.sh"
elif [ ! -x "$CLI" ]; then
  echo "demo: --no-build, but there is no build in $BIN (run tools/demo.sh once without it)" >&2
  exit 1
fi
OUT=$ROOT/trial-results
LOGS=$(mktemp -d)

pids=()
stop_all() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
trap stop_all EXIT
trap 'exit 130' INT TERM

# Each service under tools/supervise.sh: one that dies (kill -9 it) is restarted, as systemd's
# units do on the Pi; propulsion comes back disarmed.
SUP=$ROOT/tools/supervise.sh
echo "== starting tritonz-sim, -propulsion, -manipulation, -sensing, -gateway, -video and the web page (logs in $LOGS)"
"$SUP" sim "$BIN/services/simulator/tritonz-sim" > "$LOGS/sim.log" 2>&1 &
pids+=($!)
"$SUP" propulsion "$BIN/services/propulsion/tritonz-propulsion" > "$LOGS/propulsion.log" 2>&1 &
pids+=($!)
"$SUP" manipulation "$BIN/services/manipulation/tritonz-manipulation" > "$LOGS/manipulation.log" 2>&1 &
pids+=($!)
"$SUP" sensing "$BIN/services/sensing/tritonz-sensing" > "$LOGS/sensing.log" 2>&1 &
pids+=($!)
# The radio gateway waits for its serial device; `tritonz handheld` below creates it (a pty).
"$SUP" gateway "$BIN/gateway/tritonz-gateway" --device "$LOGS/radio" > "$LOGS/gateway.log" 2>&1 &
pids+=($!)
"$SUP" video "$BIN/services/video/tritonz-video" > "$LOGS/video.log" 2>&1 &
pids+=($!)
"$CLI" web --port 8080 > "$LOGS/web.log" 2>&1 &
pids+=($!)
"$CLI" status --once

echo
echo "== the paper's pool trial (Table II), flown through DDS: arm, full surge for 400 cm, disarm"
"$CLI" trial surge $WAVES --out "$OUT"

cat <<MSG

== your turn: the simulated TritonZ is waiting, disarmed.
   In another terminal, take the controls:
       $CLI teleop
   Or in a browser on this machine: http://127.0.0.1:8080/  (live video with detections, telemetry,
   Arm / Disarm, hold-to-move buttons and the same keys; the page that closes stops driving)
   (w/s surge, a/d yaw, r/f up/down, o/c gripper, +/- gain, x arm, space disarm, Esc quit)
   Rerun the trial with waves:  $CLI trial surge --waves --out $OUT
   The gripper:                 $CLI gripper close   (open | stop | set 0.5)
   Or fly it with the paper's handheld radio controller, emulated (its LCD prints below the keys):
       $CLI handheld --device $LOGS/radio
   (teleop, when running, outranks the handheld; stop teleop and the handheld drives again)
   Flood the hull and watch propulsion surface:
       $CLI topic pub sim/control '{leak: SIM_LEAK_FLOODING}'   (then SIM_LEAK_DRY)
MSG

# On a terminal the screen refreshes 4 times a second; into a log or a pipe, a snapshot every 5 s.
STATUS_EVERY=5
[ -t 1 ] && STATUS_EVERY=0.25
if [ "$DURATION" != 0 ]; then
  timeout -s INT "$DURATION" "$CLI" status --interval "$STATUS_EVERY" || true
elif [ -t 0 ] && [ -t 1 ]; then
  echo "   Live status below; Ctrl-C stops everything."
  sleep 3
  "$CLI" status || true
fi
