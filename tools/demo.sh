#!/usr/bin/env bash
# The main job: set-up, build, then the simulated TritonZ in the data space with its ground truth
# shown live. Ends on Ctrl-C or after --duration seconds (default 20); leaves nothing running.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DURATION=20
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) DURATION=$2; shift 2 ;;
    *) echo "usage: tools/demo.sh [--duration SECONDS]" >&2; exit 2 ;;
  esac
done
bash "$ROOT/tools/build.sh"
BIN=$ROOT/build
pids=()
stop() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap stop EXIT
trap 'exit 130' INT TERM

"$BIN/services/simulator/tritonz-sim" --duration "$DURATION" &
pids+=($!)
echo "== tritonz topic list"
"$BIN/tools/tritonz" topic list --wait 1.5
echo "== driving full surge on both horizontal thrusters (as propulsion will) and echoing sim/ground_truth at 2 Hz"
"$BIN/tools/tritonz" topic pub propulsion/thrusters \
  '{armed: true, thrusters: [{name: h_port, effort: 1.0, pwm_us: 1900}, {name: h_stbd, effort: 1.0, pwm_us: 1900}]}' \
  --rate 20 --duration "$DURATION" --quiet &
pids+=($!)
"$BIN/tools/tritonz" topic echo sim/ground_truth --json --max-rate 2 &
pids+=($!)
wait "${pids[0]}" || true
