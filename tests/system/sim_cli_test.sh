#!/usr/bin/env bash
# System tier: the real tritonz-sim process, driven through DDS by `tritonz topic pub`, read
# back by `tritonz topic echo` and `topic list`; config and profile errors end it cleanly.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=systest$$
source "$(dirname "$0")/lib.sh"

# 1. A broken config gives one clear line and a non-zero exit, no crash.
sed -e "s|^frame_file: .*|frame_file: $DEPLOY/config/frame.yaml|" \
    -e "s|^scenario_file: .*|scenario_file: $DEPLOY/config/scenarios/still.yaml|" \
    -e "s|mass_kg: 11.0|mass_kg: -3|" "$DEPLOY/config/sim.yaml" > "$TMP/bad.yaml"
"$SIM" --config "$TMP/bad.yaml" --duration 1 2> "$TMP/bad.err"; rc=$?
check "broken config exits 1" test "$rc" -eq 1
check "broken config error names key" grep -q "mass_kg" "$TMP/bad.err"
check "broken config error is one line" test "$(wc -l < "$TMP/bad.err")" -eq 1
echo '<dds><profiles>' > "$TMP/bad.xml"
"$SIM" --profiles "$TMP/bad.xml" --duration 1 2> "$TMP/badxml.err"; rc=$?
check "broken profile exits 1" test "$rc" -eq 1
check "broken profile error is one line naming the file" \
    bash -c "test \$(grep -c . '$TMP/badxml.err') -eq 1 && grep -q 'bad.xml' '$TMP/badxml.err'"
check "malformed XML says so, with the parser's reason" grep -q "bad.xml' is not valid XML: Error=XML_ERROR" "$TMP/badxml.err"
mkdir -p "$TMP/profiles.d"
"$SIM" --profiles "$TMP/profiles.d" --duration 1 2> "$TMP/dir.err"; rc=$?
check "a directory is named as one" bash -c "test $rc -eq 1 && grep -q \"profiles.d' is a directory, not a file\" '$TMP/dir.err'"
"$SIM" --log-level loud --duration 1 2> "$TMP/level.err"; rc=$?
check "an unknown log level is a usage error, not silence" \
    bash -c "test $rc -eq 2 && grep -q \"unknown log level 'loud'\" '$TMP/level.err'"
TRITONZ_DOMAIN=x "$SIM" --duration 1 2> "$TMP/env.err"; rc=$?
check "a bad TRITONZ_DOMAIN is a sentence and exit 2" bash -c "test $rc -eq 2 && grep -q 'TRITONZ_DOMAIN must be' '$TMP/env.err'"
"$SIM" --log-level WARN --config "$TMP/bad.yaml" 2> "$TMP/warn.err"; rc=$?
check "--log-level WARN still shows a fatal config error" bash -c "test $rc -eq 1 && grep -q mass_kg '$TMP/warn.err'"
cat > "$TMP/other.xml" <<'XML'
<?xml version="1.0"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
<participant profile_name="someone_else"><rtps/></participant></profiles></dds>
XML
"$SIM" --profiles "$TMP/other.xml" --duration 1 2> "$TMP/other.err"; rc=$?
check "profile file without ours is refused" \
    bash -c "test $rc -eq 1 && grep -q \"no participant profile 'tritonz_participant'\" '$TMP/other.err'"

# 2. The simulator in the data space.
"$SIM" --duration 60 > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$CLI" topic list --wait 2 > "$TMP/list.txt"
check "topic list shows ground truth with type" grep -q "sim/ground_truth  tritonz::msg::VehicleState  writers: 1" "$TMP/list.txt"
check "topic list shows the thruster reader" grep -q "propulsion/thrusters  tritonz::msg::ThrusterOutputs  writers: 0  readers: 1" "$TMP/list.txt"
check "topic list shows QoS" grep -q "writer x1: RELIABLE TRANSIENT_LOCAL deadline=1200ms lease=1000ms \[tritonz/$TRITONZ_VEHICLE\]" "$TMP/list.txt"
check "topic list --vehicle-only keeps this vehicle's endpoints" \
    bash -c "'$CLI' topic list --wait 3 --vehicle-only | grep -q 'sim/ground_truth  tritonz::msg::VehicleState  writers: 1'"
"$CLI" topic list --wait 1 --vehicle-only --vehicle "nobody$$" > /dev/null 2> "$TMP/novehicle.err"; rc=$?
check "topic list --vehicle-only for another vehicle: nothing, exit 1 naming it" \
    bash -c "test $rc -eq 1 && grep -q \"for vehicle 'nobody$$'\" '$TMP/novehicle.err'"
"$CLI" topic info /sim/ground_truth --wait 2 > "$TMP/info.txt"
check "topic info: type, QoS class, who writes, the writer with its partition" \
    bash -c "grep -q '  type: tritonz::msg::VehicleState' '$TMP/info.txt' && grep -q '  QoS class: telemetry' '$TMP/info.txt' && grep -q '  written by: vehicle services' '$TMP/info.txt' && grep -q 'writer x1: .*\[tritonz/$TRITONZ_VEHICLE\] tritonz::msg::VehicleState' '$TMP/info.txt'"
check "topic type names the IDL type" bash -c "test \"\$('$CLI' topic type pilot/command)\" = tritonz::msg::PilotCommand"
check "topic type --sample lists the fields pub takes" bash -c "'$CLI' topic type pilot/command --sample | grep -q surge"
"$CLI" topic type no/such 2> "$TMP/notype.err"; rc=$?
check "topic type of an unknown topic: exit 1 with the names there are" \
    bash -c "test $rc -eq 1 && grep -q 'unknown topic .no/such.; the TritonZ topics are: ' '$TMP/notype.err'"

"$CLI" topic echo sim/ground_truth --json --once --timeout 5 > "$TMP/gt0.json"
check "echo gives ground truth" grep -q '"north_m":0' "$TMP/gt0.json"

# 3. Drive it: full surge on both horizontal thrusters for 4 s, as propulsion would. A vehicle-
# only topic is refused from the CLI unless asked for explicitly.
"$CLI" topic pub propulsion/thrusters '{armed: true}' --rate 20 --duration 1 2> "$TMP/vehicle_only.err"; rc=$?
check "vehicle-only topic refused without --as-vehicle" \
    bash -c "test $rc -eq 1 && grep -q \"'propulsion/thrusters' is written only by vehicle services\" '$TMP/vehicle_only.err'"
"$CLI" topic pub propulsion/thrusters \
    '{armed: true, thrusters: [{name: h_port, effort: 1.0, pwm_us: 1900}, {name: h_stbd, effort: 1.0, pwm_us: 1900}]}' \
    --rate 20 --duration 4 --quiet --as-vehicle
"$CLI" topic echo sim/ground_truth --json --once --timeout 5 > "$TMP/gt1.json"
north=$(json_field north_m < "$TMP/gt1.json")
surge=$(json_field surge_mps < "$TMP/gt1.json")
echo "after 4 s of full surge: north_m=$north surge_mps=$surge"
check "vehicle moved forward" awk -v n="$north" 'BEGIN { exit !(n > 0.2 && n < 0.6) }'
check "vehicle is at speed" awk -v u="$surge" 'BEGIN { exit !(u > 0.10 && u < 0.15) }'

# 4. Outputs stop: the simulated ESCs time out and the vehicle coasts down.
sleep 3
"$CLI" topic echo sim/ground_truth --json --once --timeout 5 > "$TMP/gt2.json"
surge2=$(json_field surge_mps < "$TMP/gt2.json")
check "vehicle slows once outputs stop" awk -v a="$surge" -v b="$surge2" 'BEGIN { exit !(b < a * 0.6) }'

# 5. Disarmed outputs move nothing, whatever their efforts.
north_before=$(json_field north_m < "$TMP/gt2.json")
"$CLI" topic pub propulsion/thrusters '{armed: false, thrusters: [{name: h_port, effort: 1.0}, {name: h_stbd, effort: 1.0}]}' \
    --rate 20 --duration 2 --quiet --as-vehicle
"$CLI" topic echo sim/ground_truth --json --once --timeout 5 > "$TMP/gt3.json"
surge3=$(json_field surge_mps < "$TMP/gt3.json")
check "disarmed outputs do not drive" awk -v a="$surge2" -v b="$surge3" 'BEGIN { exit !(b <= a) }'

# 6. CLI errors are plain sentences.
"$CLI" topic echo no/such/topic --once 2> "$TMP/e1"; rc=$?
check "unknown topic exits 1 with a sentence" bash -c "test $rc -eq 1 && grep -q \"unknown topic 'no/such/topic'\" '$TMP/e1'"
"$CLI" topic pub pilot/command '{surge: 2}' 2> "$TMP/e2"; rc=$?
check "out-of-range value is refused" bash -c "test $rc -eq 1 && grep -q 'surge: 2 is out of range' '$TMP/e2'"
"$CLI" topic echo gateway/link --once --timeout 1 2> "$TMP/e3"; rc=$?
check "no writer within timeout" bash -c "test $rc -eq 1 && grep -q \"no writer of 'gateway/link' seen within 1 s\" '$TMP/e3'"

"$CLI" topic pub pilot/command '{surge: 0.5}' --count 5 2> "$TMP/e4"; rc=$?
check "--count without --rate is a usage error" bash -c "test $rc -eq 2 && grep -q -- '--count and --duration go with --rate' '$TMP/e4'"
"$CLI" topic pub pilot/command '{}' --rate nan 2> /dev/null; rc=$?
check "--rate nan is refused as usage, exit 2" test "$rc" -eq 2
"$CLI" topic pub pilot/command '{surge: 0.1, surge: 0.9}' 2> "$TMP/e5"; rc=$?
check "a field given twice is refused" bash -c "test $rc -eq 1 && grep -q 'surge: given twice' '$TMP/e5'"
"$CLI" topic pub pilot/command '{surge: 0.5, source: TOPSIDE}' --wait 0 --quiet 2> /dev/null
"$CLI" topic pub pilot/command '{surge: 0.5, source: TOPSIDE}' --wait 0 2> "$TMP/e6" > /dev/null
check "a pilot command with gain 0 warns" grep -q "gain 0, so it asks for no thrust" "$TMP/e6"
"$CLI" frobnicate 2> "$TMP/e7"; rc=$?
check "unknown verb: exit 2, named, with the verbs there are" \
    bash -c "test $rc -eq 2 && grep -q 'frobnicate' '$TMP/e7' && grep -q 'the verbs here are: topic, arm, disarm' '$TMP/e7'"
check "global options work after the verb, and a leading / on the topic" \
    "$CLI" topic echo /sim/ground_truth --once --timeout 5 --vehicle "$TRITONZ_VEHICLE"
check "--version" bash -c "'$CLI' --version | grep -q '^tritonz [0-9]'"
# Not a terminal: plain text. The status screen without a tty prints its lines, no clear-screen
# codes, and a service's log written to a file carries no colour codes (issue 12, item 11).
timeout -s INT 3 "$CLI" status > "$TMP/status-notty.txt" 2>&1
check "status without a terminal: lines, no escape codes" \
    bash -c "grep -q '^TritonZ vehicle' '$TMP/status-notty.txt' && ! grep -q \$'\\e' '$TMP/status-notty.txt'"
check "a service's log in a file: no colour codes" \
    bash -c "grep -q 'tritonz-sim' '$TMP/sim.log' && ! grep -q \$'\\e' '$TMP/sim.log'"

# 7. Ctrl-C ends the simulator cleanly.
kill -INT "${pids[0]}"
wait "${pids[0]}"; rc=$?
pids=()
check "simulator exits 0 on SIGINT" test "$rc" -eq 0

finish
