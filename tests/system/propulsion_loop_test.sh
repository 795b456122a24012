#!/usr/bin/env bash
# System tier: real tritonz-sim + tritonz-propulsion + the tritonz CLI. Arm, drive, stop sending
# and see neutral then disarm on the wire; kill -9 of the pilot writer triggers the failsafe;
# who is in control comes from the writer DDS ownership follows (its process and strength), and a
# trial beside a stronger idle pilot refuses; a short closed-loop trial; bad input and bad config
# end in a safe, clear state.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=proptest$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

outputs() { "$CLI" topic echo propulsion/thrusters --json --once --timeout 3; }
status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
all_neutral() { ! grep -oE '"pwm_us":[0-9]+' <<< "$1" | grep -qv '"pwm_us":1500'; }
pilot() {  # pilot VALUES: a pilot writer at 20 Hz in the background; its pid in $pilot_pid
    "$CLI" topic pub pilot/command "$1" --rate 20 --strength 40 --quiet &
    pilot_pid=$!
    pids+=($pilot_pid)
}

# Bad config and missing device: one line, exit 1.
sed -e "s|^frame_file: .*|frame_file: $DEPLOY/config/frame.yaml|" -e "s|pilot_timeout_s: 0.5|pilot_timeout_s: 9|" \
    "$DEPLOY/config/propulsion.yaml" > "$TMP/bad.yaml"
"$PROP" --config "$TMP/bad.yaml" 2> "$TMP/bad.err"; rc=$?
check "bad config: exit 1, one line naming the key" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/bad.err') -eq 1 && grep -q 'control.pilot_timeout_s: must be between 0.1 and 3' '$TMP/bad.err'"
"$PROP" --backend pca9685 2> "$TMP/dev.err"; rc=$?
check "missing I2C device: exit 1 with the reason" bash -c "test $rc -eq 1 && grep -q 'cannot open I2C bus /dev/i2c-1' '$TMP/dev.err'"

"$SIM" > "$TMP/sim.log" 2>&1 &
sim_pid=$!
pids+=($sim_pid)
"$PROP" > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($prop_pid)
sleep 1

o=$(outputs)
check "disarmed at start: every output neutral" all_neutral "$o"
"$CLI" arm 2> "$TMP/arm1.err"; rc=$?
check "arm without pilot input is refused with the reason" \
    bash -c "test $rc -eq 1 && grep -q 'refused: no live pilot input' '$TMP/arm1.err'"
s=$(status)
check "status names the unachievable DOF" grep -q '"unachievable_dofs":\["DOF_SWAY"\]' <<< "$s"

pilot '{surge: 1, gain: 1, source: TOPSIDE}'
sleep 1.5
"$CLI" arm 2> "$TMP/arm2.err"; rc=$?
check "arm with the stick forward is refused" bash -c "test $rc -eq 1 && grep -q 'not centred' '$TMP/arm2.err'"
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null

pilot '{gain: 1, source: TOPSIDE}'
sleep 1.5
check "arm with a centred live pilot" arm_when_ready
# One request id is applied once (a fresh `tritonz arm` may send its request through two
# participants): a disarm under id 4242, an arm, then id 4242 again leaves it armed.
dup() { "$CLI" topic pub propulsion/arm '{action: ARM_ACTION_DISARM, request_id: 4242, requester: dup-test}' --quiet; }
says_armed() { grep -q "\"armed\":$1" <<< "$(status)"; }
dup
check "a disarm request under id 4242 disarms" eventually 3 says_armed false
check "  armed again (a new id)" arm_when_ready
dup
sleep 0.5
check "  the same id again is answered, not applied twice: still armed" says_armed true
check "  and propulsion logs it" grep -q "request 4242 from 'dup-test' again: answered already, not applied twice" "$TMP/prop.log"
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
pilot '{surge: 1, gain: 1, source: TOPSIDE}'
sleep 2
o=$(outputs)
s=$(status)
check "armed outputs drive both horizontals" \
    bash -c "grep -q '\"armed\":true' <<< '$o' && grep -q '\"name\":\"h_port\",\"effort\":1,\"pwm_us\":1900' <<< '$o'"
check "reversed starboard motor gets the mirrored pulse" grep -q '"name":"h_stbd","effort":1,"pwm_us":1100' <<< "$o"
check "status names the pilot in control" grep -q '"active_source":"PILOT_SOURCE_TOPSIDE"' <<< "$s"
gt=$("$CLI" topic echo sim/ground_truth --json --once --timeout 3)
check "the simulated vehicle moves" awk -v u="$(json_field surge_mps <<< "$gt")" 'BEGIN { exit !(u > 0.05) }'

# A NaN command is rejected and counted; the outputs do not change.
# Three samples, not one: best-effort samples sent as the writer matches are lost until
# propulsion's reader has matched it too (one run in three lost both of two); three 50 ms apart
# keep the pilot (strength 40) shut out well under the 0.5 s timeout.
"$CLI" topic pub pilot/command '{surge: .nan, gain: 1, source: TOPSIDE}' --unchecked --strength 50 --quiet --wait 1 --rate 20 --count 3
s=$(status)
check "NaN command counted as rejected" awk -v n="$(json_field rejected_commands <<< "$s")" 'BEGIN { exit !(n >= 1) }'
o=$(outputs)
check "outputs unchanged after the NaN command" grep -q '"name":"h_port","effort":1,"pwm_us":1900' <<< "$o"

# kill -9 of the pilot writer: neutral after the 0.5 s timeout, disarm after 3 s. What reached
# the wire is recorded and its source stamps compared with the moment of the kill.
"$CLI" topic echo propulsion/status --json > "$TMP/status.jsonl" &
rec1=$!
"$CLI" topic echo propulsion/thrusters --json > "$TMP/outputs.jsonl" &
rec2=$!
pids+=($rec1 $rec2)
sleep 1.5
killed_ns=$(date +%s%N)
kill -9 "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
sleep 4
kill "$rec1" "$rec2"; wait "$rec1" "$rec2" 2>/dev/null
stamp() { sed -E 's/.*"hdr":\{"stamp_ns":([0-9]+).*/\1/'; }
since_kill() { awk -v s="$1" -v k="$killed_ns" 'BEGIN { printf "%.3f", (s - k) / 1e9 }'; }
first_neutral=$(grep -v '"pwm_us":1[0-46-9]' "$TMP/outputs.jsonl" | grep -v '"pwm_us":15[0-9][1-9]' | \
    while read -r line; do s=$(stamp <<< "$line"); [ "$s" -gt "$killed_ns" ] && { echo "$s"; break; }; done)
last_driving=$(grep '"pwm_us":1900' "$TMP/outputs.jsonl" | tail -1 | stamp)
first_failsafe=$(grep '"armed":true' "$TMP/status.jsonl" | grep '"failsafe_reason":"FAILSAFE_PILOT_LOSS"' | head -1 | stamp)
first_disarmed=$(grep '"armed":false' "$TMP/status.jsonl" | head -1 | stamp)
echo "after kill -9: last drive $(since_kill "${last_driving:-0}") s, neutral $(since_kill "${first_neutral:-0}") s, failsafe $(since_kill "${first_failsafe:-0}") s, disarmed $(since_kill "${first_disarmed:-0}") s"
check "driving until the kill" awk -v t="$(since_kill "${last_driving:-0}")" 'BEGIN { exit !(t > -0.2 && t < 0.6) }'
check "neutral on the wire 0.4-0.7 s after the kill" awk -v t="$(since_kill "${first_neutral:-0}")" 'BEGIN { exit !(t >= 0.4 && t <= 0.7) }'
check "failsafe PILOT_LOSS while still armed" awk -v t="$(since_kill "${first_failsafe:-0}")" 'BEGIN { exit !(t >= 0.4 && t <= 0.7) }'
check "disarmed 2.9-3.3 s after the kill" awk -v t="$(since_kill "${first_disarmed:-0}")" 'BEGIN { exit !(t >= 2.9 && t <= 3.3) }'
"$CLI" status --once --json > "$TMP/after_loss.json"
check "status --once --json is one document with propulsion, thrusters and health" \
    bash -c "test \$(wc -l < '$TMP/after_loss.json') -eq 1 && grep -q '^{\"vehicle\":\"$TRITONZ_VEHICLE\".*\"propulsion\":{.*\"thrusters\":{.*\"health\":\[' '$TMP/after_loss.json'"
check "the pilot-loss disarm stays visible as the last safety event" \
    grep -q '"last_event":{"stamp_ns":[1-9][0-9]*,"reason":"FAILSAFE_PILOT_LOSS","disarmed":true,"detail":"pilot input lost for 3.0 s: disarmed"}' "$TMP/after_loss.json"
pilot '{surge: 1, gain: 1, source: TOPSIDE}'
sleep 1
o=$(outputs)
check "link back: stays disarmed and neutral" bash -c "grep -q '\"armed\":false' <<< '$o'" 
check "link back: outputs neutral" all_neutral "$o"
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null

# Who drives is the writer DDS ownership follows, named by discovery, whatever its samples
# claim: a centred topside stream (strength 40), then a stronger writer whose samples name no
# source. A trial (strength 20) beside an idle stronger pilot refuses at once.
pilot '{gain: 1, source: TOPSIDE}'
topside=$pilot_pid
check "the topside stream is in control: its process and strength" \
    eventually 5 bash -c "'$CLI' topic echo propulsion/status --json --once --timeout 3 | grep -q '\"active_source\":\"PILOT_SOURCE_TOPSIDE\".*\"in_control_by\":\"tritonz-topic-pub\",\"in_control_strength\":40'"
"$CLI" trial surge --distance 0.3 --timeout 30 --out "$TMP/outranked" > "$TMP/outranked.txt" 2>&1; rc=$?
check "a trial beside a stronger idle pilot refuses at once, naming it" \
    bash -c "test $rc -eq 1 && grep -qF \"trial cannot start: TOPSIDE 'tritonz-topic-pub' (strength 40) is in control; the trial drives at strength 20\" '$TMP/outranked.txt' && ! ls '$TMP/outranked' > /dev/null 2>&1" ||
    cat "$TMP/outranked.txt"
"$CLI" topic pub pilot/command '{gain: 1}' --rate 20 --strength 100 --quiet &
strong=$!
pids+=($strong)
check "a stronger writer naming no source: status shows it by process and strength, not NONE" \
    eventually 5 bash -c "'$CLI' status --once | grep -qF \"in control: a writer 'tritonz-topic-pub' (strength 100)\""
kill "$strong" "$topside"; wait "$strong" "$topside" 2>/dev/null
check "  and nobody once both stopped" eventually 5 bash -c "'$CLI' topic echo propulsion/status --json --once --timeout 3 | grep -q '\"in_control_by\":\"\",\"in_control_strength\":0'"

# A short closed-loop trial through DDS.
"$CLI" trial surge --distance 0.3 --timeout 30 --out "$TMP/trial" > "$TMP/trial.txt" 2>&1; rc=$?
cat "$TMP/trial.txt"
check "short trial completes" test "$rc" -eq 0
check "trial prints the paper's table" grep -q "Average Velocity (cm/s)" "$TMP/trial.txt"
check "trial writes CSV and PNG, named by number and time" \
    bash -c "ls '$TMP'/trial/trial-1-still-2*.csv > /dev/null && test -s \$(ls '$TMP'/trial/trial-1-still-2*.png | head -1)"
s=$(status)
check "trial disarms at the end" grep -q '"armed":false' <<< "$s"
scenario_now() { "$CLI" topic echo sim/ground_truth --json --once --timeout 3 | grep -oE '"scenario":"[a-z]*"'; }
check "the simulator starts in its config's scenario" test "$(scenario_now)" = '"scenario":"still"'
"$CLI" trial surge --waves --distance 0.1 --timeout 30 --out "$TMP/trial" > "$TMP/waves.txt" 2>&1; rc=$?
check "a wave trial leaves the simulator in the scenario it found" \
    bash -c "test $rc -eq 0 && grep -q \"simulator back to scenario 'still'\" '$TMP/waves.txt'"
check "  as ground truth says" test "$(scenario_now)" = '"scenario":"still"'

"$CLI" status --once --json > "$TMP/status.json"
"$CLI" status --once > "$TMP/status.txt"
check "status shows the simulator's ground truth, and no sensor reading where sensing does not run, as JSON and on screen" \
    bash -c "grep -qE '\"depth\":null,\"depth_age_s\":null,\"depth_stale\":false,\"attitude\":null,.*\"navigation\":\{\"hdr\":.*\"depth_m\":[-0-9.e]+,\"heading_rad\":[-0-9.e]+.*\"navigation_stale\":false,\"heading_deg\":null[,}]' '$TMP/status.json' &&
             grep -qE '^simulator   depth -?[0-9]+\.[0-9]{2} m  heading [0-9]{3} deg  yaw rate [-+][0-9.]+ deg/s  \(ground truth\)' '$TMP/status.txt' &&
             grep -q '^depth       no reading (no depth sensor configured, or tritonz-sensing not running)' '$TMP/status.txt'" ||
    grep -E '^(simulator|depth|attitude)' "$TMP/status.txt"
check "status shows both services alive and OK" bash -c "grep -q '{\"service\":\"propulsion\",\"lost\":false,\"processes\":1,\"sample\":{[^}]*}[^}]*\"state\":\"HEALTH_OK\"' '$TMP/status.json' && grep -q '{\"service\":\"simulator\",\"lost\":false,\"processes\":1,\"sample\":{[^}]*}[^}]*\"state\":\"HEALTH_OK\"' '$TMP/status.json'"
check "the trial's arm cleared the last safety event" grep -q '"last_event":{"stamp_ns":0,' "$TMP/status.json"
"$CLI" mode depth-hold 2> "$TMP/mode.err"; rc=$?
check "depth hold without tritonz-sensing is refused with the reason" bash -c "test $rc -eq 1 && grep -q 'tritonz: mode: refused: depth hold needs a fresh, valid depth: no sensing/depth yet' '$TMP/mode.err'"
check "manual mode is granted" "$CLI" mode manual
# A process killed outright shows as LOST on the status screen within about a second.
"$CLI" status > "$TMP/screen.txt" &
screen_pid=$!
pids+=($screen_pid)
last_screen() { tail -c 3000 "$TMP/screen.txt" | awk '/TritonZ vehicle/ { buf = "" } { buf = buf $0 "\n" } END { printf "%s", buf }'; }
for _ in $(seq 100); do last_screen | grep -q "simulator    OK" && break; sleep 0.1; done
kill -9 "$sim_pid"
killed=$(date +%s%N)
lost_after=""
for _ in $(seq 50); do
    if last_screen | grep -q "simulator    LOST"; then lost_after=$(( ($(date +%s%N) - killed) / 1000000 )); break; fi
    sleep 0.1
done
kill -INT "$screen_pid"; wait "$screen_pid" 2>/dev/null
echo "status screen showed the simulator LOST ${lost_after:-never} ms after kill -9"
check "killed simulator shows LOST on the status screen within 2.5 s" test -n "$lost_after" -a "${lost_after:-9999}" -lt 2500

# A frozen propulsion (SIGSTOP while armed) is shown as stale, never as live (issue 12, item 3).
pilot '{gain: 1, source: TOPSIDE}'
sleep 1
check "armed before the freeze" arm_when_ready
"$CLI" status > "$TMP/frozen-screen.txt" &
screen_pid=$!
pids+=($screen_pid)
# Teleop too (issue 23, item 1: it read "ARMED" 12 s after propulsion was gone). Started as an
# argument vector: tmux runs a string with the login shell, which may be nologin.
sock=loop$$
cleanup_hooks+=("tmux -L $sock kill-server 2>/dev/null")
tmux -f /dev/null -L "$sock" new-session -d -s teleop -x 200 -y 20 \
    env TRITONZ_DOMAIN="$TRITONZ_DOMAIN" TRITONZ_VEHICLE="$TRITONZ_VEHICLE" "$CLI" teleop
teleop_screen() { tmux -L "$sock" capture-pane -p -t teleop 2>&1 | grep -v '^$' | tail -1; }
check "teleop shows the vehicle armed" eventually 10 bash -c "tmux -L '$sock' capture-pane -p -t teleop | grep -q '^ARMED '" ||
    teleop_screen
sleep 1.5
kill -STOP "$prop_pid"
sleep 2.5
teleop_screen > "$TMP/frozen-teleop.txt"
last_screen() { tail -c 4000 "$TMP/frozen-screen.txt" | awk '/TritonZ vehicle/ { buf = "" } { buf = buf $0 "\n" } END { printf "%s", buf }'; }
last_screen > "$TMP/frozen.txt"
"$CLI" status --once > "$TMP/frozen-once.txt" 2>&1; once_rc=$?
kill -CONT "$prop_pid"
kill -INT "$screen_pid"; wait "$screen_pid" 2>/dev/null
cat "$TMP/frozen.txt"
check "the status screen says STALE beside the last ARMED it heard" grep -q "propulsion  STALE: last status .* s ago, not the present state" "$TMP/frozen.txt"
check "  and beside the outputs" grep -q "thrusters   STALE" "$TMP/frozen.txt"
check "teleop says propulsion is lost, not ARMED: $(cut -c1-60 "$TMP/frozen-teleop.txt")" \
    bash -c "grep -qE '^PROPULSION LOST: no status for [0-9.]+ s' '$TMP/frozen-teleop.txt' && ! grep -q ARMED '$TMP/frozen-teleop.txt'"
tmux -L "$sock" kill-server 2>/dev/null
check "a new status --once shows no propulsion rather than an old ARMED, and exits 1" \
    bash -c "test $once_rc -eq 1 && grep -q 'no status (tritonz-propulsion not running' '$TMP/frozen-once.txt'"
check "thawed, it answers again" bash -c "'$CLI' disarm"
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null

# Ctrl-C: propulsion leaves every output neutral and exits 0.
kill -INT "$prop_pid"; wait "$prop_pid"; rc=$?
check "propulsion exits 0 on SIGINT" test "$rc" -eq 0
check "propulsion went neutral before exiting" grep -q "all thrusters neutral" "$TMP/prop.log"
finish
