#!/usr/bin/env bash
# System tier, in sim: tritonz-sim, -propulsion and -sensing. The depth and heading trials in
# the waves scenario meet their targets (tritonz trial prints the table and writes CSV and PNG);
# in a hold, a pilot's stick moves the target, not the thrust, and centring it holds the depth
# reached; status shows the hold; a target outside the limits is refused with the reason.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=holds$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
"$SENS" > "$TMP/sensing.log" 2>&1 &
pids+=($!)
valid_depth() { "$CLI" topic echo sensing/depth --json --once --timeout 2 | grep -q '"valid":true'; }
check "sensing's depth, valid" eventually 20 valid_depth

# trial_ok NAME FILE RC UNIT: exit 0 and "every target met", three phases in the table, a CSV
# of one row per reading (25 Hz depth, 50 Hz attitude) and a PNG.
trial_ok() {
    local name=$1 out=$2 rc=$3 unit=$4 csv
    csv=$(sed -n 's/^samples: //p' "$out")
    check "$name: exit 0, every target met" bash -c "test $rc -eq 0 && grep -q '^every target met' '$out'" || tail -5 "$out"
    check "  the table: the hold and both steps, each settled and held" \
        bash -c "test \$(grep -cE '^(hold |[0-9.]+ -> [0-9.]+ )' '$out') -eq 3 && ! grep -qE '^(hold |[0-9.]+ -> ).* never ' '$out'"
    check "  CSV of target and measured ($(wc -l < "${csv:-/dev/null}") rows) and a PNG" \
        bash -c "test -n '$csv' && head -1 '$csv' | grep -qx 'time_s,target_$unit,measured_$unit,error_$unit' &&
                 test \$(wc -l < '$csv') -gt 1000 && test -s '${csv%.csv}.png'"
}
"$CLI" trial depth --waves --out "$TMP/trials" > "$TMP/depth.txt" 2>&1; rc=$?
sed -n '/^phase/,/^targets/p; /^settling limited/p' "$TMP/depth.txt"
trial_ok "trial depth --waves" "$TMP/depth.txt" $rc m
"$CLI" trial heading --waves --out "$TMP/trials" > "$TMP/heading.txt" 2>&1; rc=$?
sed -n '/^phase/,/^targets/p; /^settling limited/p' "$TMP/heading.txt"
trial_ok "trial heading --waves" "$TMP/heading.txt" $rc deg
disarmed() { status | grep -q '"armed":false'; }
check "the trials disarm" eventually 3 disarmed
still_water() { "$CLI" topic echo sim/ground_truth --json --once --timeout 3 | grep -q '"scenario":"still"'; }
check "  and leave the simulator in still water" eventually 3 still_water

# The pilot's stick in a hold: centred input at strength 40 throughout, a heave stick at 45 for
# 2 s over it (ownership: the stronger writer's samples are followed while it writes).
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pids+=($!)
check "armed" arm_when_ready
"$CLI" mode depth-hold --depth 1.0 > "$TMP/mode.txt" 2>&1; rc=$?
check "depth hold at 1.0 m granted" bash -c "test $rc -eq 0" || cat "$TMP/mode.txt"
at_target() {
    local s; s=$(status)
    awk -v t="$(json_field depth_target_m <<< "$s")" -v e="$(json_field depth_error_m <<< "$s")" \
        'BEGIN { exit !(t == 1.0 && e < 0.05 && e > -0.05) }'
}
check "  reached within 5 cm" eventually 40 at_target
target() { status | json_field depth_target_m; }
before=$(target)
"$CLI" topic echo propulsion/status --json --max-rate 10 > "$TMP/stick.jsonl" 2>&1 &
echo_pid=$!
pids+=($echo_pid)
sleep 0.5
"$CLI" topic pub pilot/command '{gain: 1, heave: 0.5, source: TOPSIDE}' --rate 20 --strength 45 --duration 2 --quiet
sleep 1.5
kill $echo_pid
deepest=$(grep -oE '"depth_target_m":[-0-9.e]+' "$TMP/stick.jsonl" | cut -d: -f2 | sort -g | tail -1)
s=$(status)
after=$(json_field depth_target_m <<< "$s")
depth=$("$CLI" topic echo sensing/depth --json --once --timeout 3 | json_field depth_m)
sleep 1
later=$(target)
# ArduSub's ALT_HOLD: the stick is a rate for the target; released, the hold takes the depth
# the vehicle has reached (here it lags, at its 5-7 cm/s), not the target the stick ran to.
check "half heave stick for 2 s runs the target down at 0.25 m/s: $before -> ${deepest:-?} m" \
    awk -v a="${before:-0}" -v b="${deepest:-0}" 'BEGIN { d = b - a; exit !(d > 0.3 && d < 0.6) }'
check "  released: the target is the depth reached (${after:-?} m, depth ${depth:-?} m) and stays (${later:-?} m), still in depth hold, no failsafe" \
    bash -c "awk -v t='${after:-0}' -v d='${depth:-9}' -v l='${later:-9}' 'BEGIN { e = t - d; f = l - t; exit !(e < 0.05 && e > -0.05 && f < 0.02 && f > -0.02 && t > $before) }' &&
             grep -q '\"mode\":\"VEHICLE_MODE_DEPTH_HOLD\"' <<< '$s' && grep -q '\"failsafe_active\":false' <<< '$s'"
"$CLI" status --once > "$TMP/status.txt"
check "status shows the hold, depth and attitude" \
    bash -c "grep -qE '^            hold: depth target [0-9.]+ m, error [-+][0-9.]+ m   heave feed-forward [-+][0-9.]+' '$TMP/status.txt' &&
             grep -qE '^depth       [0-9.]+ m  [0-9]+ hPa  water [0-9.]+ C' '$TMP/status.txt' &&
             grep -qE '^attitude    heading [0-9]{3} deg' '$TMP/status.txt'" || grep -E '^( +hold|depth|attitude)' "$TMP/status.txt"
"$CLI" mode depth-hold --depth 20 > "$TMP/deep.txt" 2>&1; rc=$?
check "a target below the maximum depth: refused with the limits" \
    bash -c "test $rc -eq 1 && grep -q 'refused: depth target 20 m outside \[0.1, 10\] m' '$TMP/deep.txt'" || cat "$TMP/deep.txt"
"$CLI" mode heading-hold --depth 1.2 > "$TMP/axis.txt" 2>&1; rc=$?
check "a depth target in heading hold: refused" \
    bash -c "test $rc -eq 1 && grep -q 'a depth target needs depth-hold or stabilize' '$TMP/axis.txt'" || cat "$TMP/axis.txt"
finish
