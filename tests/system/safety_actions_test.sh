#!/usr/bin/env bash
# System tier, in sim: tritonz-sim, -propulsion, -sensing and -manipulation. Inject a leak and
# see propulsion surface within its debounce; drain the battery and see the low, then the
# critical action; close the gripper on an object and see it stall and hold after the commands
# stop. Missing devices and broken config: one line naming them, exit 1. Sensing's depth and
# heading against the simulator's truth, and their rates.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
MANI=$BUILD/services/manipulation/tritonz-manipulation
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=safety$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
sim() { "$CLI" topic pub sim/control "$1" --quiet; }
# wait_for SECONDS COMMAND...: polls every 0.1 s; prints how long it took; fails on timeout.
wait_for() {
    local limit=$1 start; shift
    start=$(date +%s.%N)
    while ! "$@" > /dev/null 2>&1; do
        if awk -v s="$start" -v l="$limit" -v n="$(date +%s.%N)" 'BEGIN { exit !(n - s > l) }'; then return 1; fi
        sleep 0.1
    done
    awk -v s="$start" -v n="$(date +%s.%N)" 'BEGIN { printf "%.1f s\n", n - s }'
}
reason_is() { status | grep -q "\"failsafe_reason\":\"$1\""; }
# Mean effort of the four vertical thrusters from one propulsion/thrusters sample (+ pushes down).
vertical_effort() {
    "$CLI" topic echo propulsion/thrusters --json --once --timeout 3 |
        grep -oE '"name":"v_[a-z_]+","effort":-?[0-9.e+-]+' | sed 's/.*"effort"://' | awk '{ s += $1 } END { print s / NR }'
}

# Missing devices and broken config: one line naming them, exit 1, nothing left running.
"$SENS" --backend linux 2> "$TMP/gpio.err"; rc=$?
check "sensing without its GPIO chip: exit 1, one line naming it" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/gpio.err') -eq 1 && grep -q 'GPIO chip gpiochip0 not found' '$TMP/gpio.err'"
"$MANI" --backend pca9685 2> "$TMP/i2c.err"; rc=$?
check "manipulation without its I2C bus: exit 1 naming it" bash -c "test $rc -eq 1 && grep -q 'cannot open I2C bus /dev/i2c-1' '$TMP/i2c.err'"
sed 's/low_pct: 25 /low_pct: 5 /' "$DEPLOY/config/sensing.yaml" > "$TMP/bad-sensing.yaml"
"$SENS" --config "$TMP/bad-sensing.yaml" 2> "$TMP/cfg.err"; rc=$?
check "sensing with critical above low: exit 1 naming the key" bash -c "test $rc -eq 1 && grep -q 'battery.critical_pct' '$TMP/cfg.err'"

# The battery debounce is 10 s in the shipped config; 2 s here keeps the test short (the 10 s
# is timed against a fake clock in unit_sensing).
sed 's/^  debounce_s: 10/  debounce_s: 2/' "$DEPLOY/config/sensing.yaml" > "$TMP/sensing.yaml"
grep -q "debounce_s: 2" "$TMP/sensing.yaml" || { echo "FAIL: could not shorten the battery debounce"; exit 1; }

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
"$SENS" --config "$TMP/sensing.yaml" > "$TMP/sensing.log" 2>&1 &
sens_pid=$!
pids+=($sens_pid)
"$MANI" > "$TMP/manipulation.log" 2>&1 &
mani_pid=$!
pids+=($mani_pid)
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pids+=($!)
sleep 2
check "armed" arm_when_ready
"$CLI" status --once --json > "$TMP/status.json"
check "status carries battery, leak, environment and gripper" \
    bash -c "grep -q '\"battery\":{' '$TMP/status.json' && grep -q '\"leak\":{' '$TMP/status.json' && grep -q '\"environment\":{' '$TMP/status.json' && grep -q '\"gripper\":{' '$TMP/status.json'"
check "the battery reads full and valid" bash -c "grep -qE '\"remaining_pct\":(9[5-9]|100)' '$TMP/status.json' && grep -q '\"valid\":true' '$TMP/status.json'"

# Depth hold (issue 24) on sensing's depth: granted, then holding within 5 cm; later sensing stopped, its depth goes stale and propulsion drops to
# MANUAL with a safety event, still armed.
"$CLI" mode depth-hold --timeout 3 > "$TMP/mode.txt" 2>&1; rc=$?
check "depth hold granted ($(cat "$TMP/mode.txt"))" test $rc -eq 0
# Held: about 3 s of status samples all within 5 cm of the target, and the simulator's depth
# there too at the end (right after the start the error is small while the vehicle only begins
# to drift; the simulator settles it).
held() {
    "$CLI" topic echo propulsion/status --json --count 40 --timeout 5 > "$TMP/held.jsonl" || return 1
    ! grep -qv '"mode":"VEHICLE_MODE_DEPTH_HOLD"' "$TMP/held.jsonl" &&
        grep -oE '"depth_error_m":[-0-9.e]+' "$TMP/held.jsonl" | cut -d: -f2 |
        awk '{ if ($1 > 0.05 || $1 < -0.05) bad = 1 } END { exit bad }' || return 1
    target=$(grep -oE '"depth_target_m":[-0-9.e]+' "$TMP/held.jsonl" | tail -1 | cut -d: -f2)
    truth=$("$CLI" topic echo sim/ground_truth --json --once --timeout 3 | json_field depth_m)
    awk -v a="${truth:-0}" -v b="${target:-9}" 'BEGIN { e = a - b; exit !(e < 0.05 && e > -0.05) }'
}
t=$(wait_for 45 held)
target=$(grep -oE '"depth_target_m":[-0-9.e]+' "$TMP/held.jsonl" | tail -1 | cut -d: -f2)
check "  holding its target (${target:-?} m) within 5 cm for 40 samples, the simulator's depth too (${t:-not within 45 s} after it started)" \
    test -n "$t"
# Depth and attitude (issue 24), while the depth is held (the vehicle nearly still, so a
# reading's stamp, taken when sensing publishes it, late beside load, matters little): sensing's
# readings of the simulated MS5837 and BNO055 against the simulator's truth at the same source
# time (noise 2 mm and 0.1 degrees, lags 20 and 10 ms).
"$CLI" topic echo sensing/depth --json --count 25 --timeout 5 > "$TMP/depth.jsonl" &
depth_echo=$!
"$CLI" topic echo sensing/attitude --json --count 50 --timeout 5 > "$TMP/attitude.jsonl" &
attitude_echo=$!
"$CLI" topic echo sim/ground_truth --json --count 60 --timeout 5 > "$TMP/truth.jsonl"
wait "$depth_echo" "$attitude_echo"
# stamp_ns and FIELD of each sample, one pair a line.
stamped() { sed -nE "s/.*\"stamp_ns\":([0-9]+).*\"$2\":([-0-9.e]+).*/\1 \2/p" "$1"; }
# The largest |reading - truth| over the readings, each against the truth sample nearest in
# time; WRAP 1 takes angle differences the short way round; AIR 1 takes a truth above the
# surface as 0 (a pressure sensor out of the water reads the air).
worst_error() {
    awk -v wrap="$3" -v air="$4" 'NR == FNR { ts[NR] = $1; tv[NR] = (air && $2 < 0) ? 0 : $2; n = NR; next }
        { best = -1; for (i = 1; i <= n; i++) { d = ts[i] - $1; if (d < 0) d = -d; if (best < 0 || d < best) { best = d; v = tv[i] } }
          e = $2 - v; if (wrap) { pi = atan2(0, -1); while (e > pi) e -= 2 * pi; while (e < -pi) e += 2 * pi }
          if (e < 0) e = -e; if (e > worst) worst = e; m++ }
        END { if (m < 10) exit 1; printf "%.4f", worst }' <(stamped "$TMP/truth.jsonl" "$2") <(stamped "$1" "$2")
}
depth_err=$(worst_error "$TMP/depth.jsonl" depth_m 0 1)
heading_err=$(worst_error "$TMP/attitude.jsonl" heading_rad 1 0)
check "sensing/depth reads the simulator's depth within 3 cm (worst ${depth_err:-none} m of $(wc -l < "$TMP/depth.jsonl") samples)" \
    awk -v e="${depth_err:-1}" 'BEGIN { exit !(e < 0.03) }'
check "sensing/attitude reads its heading within 0.5 degrees (worst ${heading_err:-none} rad)" \
    awk -v e="${heading_err:-1}" 'BEGIN { exit !(e < 0.0087) }'
check "both valid in every sample" bash -c "! grep -q '\"valid\":false' '$TMP/depth.jsonl' '$TMP/attitude.jsonl'"
rate_hz() { timeout 4 "$CLI" topic hz "$1" 2>/dev/null | tail -1 | grep -oE 'rate: [0-9.]+' | cut -d' ' -f2; }
depth_hz=$(rate_hz sensing/depth); attitude_hz=$(rate_hz sensing/attitude)
check "sensing/depth at ${depth_hz:-?} Hz (25 Hz, at least 20), sensing/attitude at ${attitude_hz:-?} Hz (50, at least 45)" \
    awk -v d="${depth_hz:-0}" -v a="${attitude_hz:-0}" 'BEGIN { exit !(d >= 20 && a >= 45) }'

kill -STOP "$sens_pid"
mode_manual() { status | grep -q '"mode":"VEHICLE_MODE_MANUAL"'; }
t=$(wait_for 3 mode_manual)
kill -CONT "$sens_pid"
check "depth hold, sensing stopped: MANUAL (${t:-not within 3 s}), armed, the event says why" \
    bash -c "test -n '$t' && '$CLI' topic echo propulsion/status --json --once --timeout 3 |
             grep -q '\"armed\":true.*\"reason\":\"FAILSAFE_SENSING_LOST\",\"disarmed\":false,\"detail\":\"sensing/depth 0.[5-9] s old: DEPTH_HOLD to MANUAL'"

# Leak: sensing's probe debounce 0.5 s, then propulsion's 1 s; sensing polls at 10 Hz.
sim '{leak: SIM_LEAK_FLOODING}'
t=$(wait_for 5 reason_is FAILSAFE_LEAK)
check "leak: propulsion surfaces (${t:-not within 5 s})" test -n "$t"
# The time from water in the hull to surfacing, from the two services' log stamps (one clock, ms):
# at least the two debounces (0.5 s in sensing, 1 s in propulsion), and not much more.
log_s() { grep -m1 "$2" "$TMP/$1" | cut -c1-12 | awk -F: '{ print $1 * 3600 + $2 * 60 + $3 }'; }
latency=$(awk -v a="$(log_s sim.log 'hull flooding')" -v b="$(log_s prop.log 'safety: leak detected')" 'BEGIN { printf "%.3f", b - a }')
check "  after its debounce: 1.5 s <= ${latency} s <= 2.5 s from the water" \
    awk -v l="$latency" 'BEGIN { exit !(l >= 1.45 && l <= 2.5) }'
v=$(vertical_effort)
check "surfacing drives the vertical thrusters up (mean effort $v)" awk -v v="$v" 'BEGIN { exit !(v < -0.3) }'
event_says() { status | grep -qE "\"detail\":\"$1"; }
check "the last safety event says why" event_says 'leak detected \(hull\): surfacing'

"$CLI" status --once > "$TMP/status.txt"
check "status shows the leak" grep -q "LEAK DETECTED (hull)" "$TMP/status.txt"
sim '{leak: SIM_LEAK_DRY}'
t=$(wait_for 10 reason_is FAILSAFE_NONE)
check "dry again: the event clears (probe dry 5 s, then 1 s) (${t:-not within 10 s})" test -n "$t"

# Battery: low at 22 %, critical at 8 %.
sim '{battery_pct: 22}'
t=$(wait_for 8 reason_is FAILSAFE_LOW_BATTERY)
check "low battery: gain limited (${t:-not within 8 s})" test -n "$t"
check "  and the last event says so" event_says 'battery low \(2[0-9] %\): gain limited'
g=$(status | json_field gain)
check "  the status gives the gain applied, 0.5, not the pilot's 1 (got $g)" test "$g" = 0.5
sim '{battery_pct: 8}'
t=$(wait_for 8 reason_is FAILSAFE_CRITICAL_BATTERY)
check "critical battery: surfacing (${t:-not within 8 s})" test -n "$t"
v=$(vertical_effort)
check "  up-thrust (mean effort $v)" awk -v v="$v" 'BEGIN { exit !(v < -0.3) }'

# Closed with nothing in the jaws: the answer is at the end stop, as the next state says (issue
# 23, item 12: close once answered "position 0.0225, at_end_stop false", stop then "0.00, at an end stop").
"$CLI" gripper close --json --timeout 8 > "$TMP/closed.json"; rc=$?
"$CLI" gripper stop --json --timeout 3 > "$TMP/stopped.json"
closed=$(json_field position < "$TMP/closed.json") stopped=$(json_field position < "$TMP/stopped.json")
# (The measured jaws may still settle inside the end stop's tolerance, 0.0125 -> 0 beside load.)
check "gripper close --json answers at the end stop (position $closed), as stop says next ($stopped)" \
    bash -c "test $rc -eq 0 && grep -q '\"at_end_stop\":true' '$TMP/closed.json' && grep -q '\"at_end_stop\":true' '$TMP/stopped.json'" ||
    cat "$TMP/closed.json" "$TMP/stopped.json"
check "  and opens again" "$CLI" gripper open --timeout 8

# Gripper on an object: it stalls short of closed, and holds after the commands stop.
sim '{gripper_object: 0.4}'
"$CLI" gripper close --timeout 8 > "$TMP/grip.txt"; rc=$?
cat "$TMP/grip.txt"
check "gripper close stops on the object and says so" bash -c "test $rc -eq 0 && grep -q 'stalled: holding an object' '$TMP/grip.txt'"
sleep 2
g=$("$CLI" topic echo manipulation/state --json --once --timeout 3)
echo "$g"
check "2 s after the last command: still stalled, still squeezing" \
    bash -c "grep -q '\"stalled\":true' <<< '$g' && grep -q '\"source\":\"PILOT_SOURCE_NONE\"' <<< '$g'"
p1=$(grep -oE '"pwm_us":[0-9]+' <<< "$g")
check "  at 100 us past the jaws' position (0.40 -> 1320 us)" test "$p1" = '"pwm_us":1320'
kill -TERM "$mani_pid"; wait "$mani_pid" 2>/dev/null
check "manipulation stopping says the servo keeps its pulse" grep -q "keeps its last pulse (1320 us)" "$TMP/manipulation.log"
check "disarm" "$CLI" disarm
finish
