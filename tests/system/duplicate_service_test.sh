#!/usr/bin/env bash
# System tier: a second propulsion (or simulator) on the same vehicle is never silently accepted.
# The newer one stops with a sentence naming the older; the older disarms and says why; a request
# tool never reports success while two propulsions answer.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=duptest$$
source "$(dirname "$0")/lib.sh"

"$SIM" > "$TMP/sim1.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop1.log" 2>&1 &
prop1=$!
pids+=($prop1)
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pids+=($!)
sleep 1.5
check "the first propulsion arms" arm_when_ready

# A second propulsion on the same vehicle: it stops, naming the first; the first disarms.
"$PROP" > "$TMP/prop2.log" 2>&1 &
prop2=$!
await_exit "$prop2" 5
cat "$TMP/prop2.log"
check "the second propulsion exits 1 within 5 s" test "$rc" = 1
check "it names the one already running" grep -q "another propulsion (pid $prop1 on .*) serves this vehicle; this one started later" "$TMP/prop2.log"
check "the first one is still running" kill -0 "$prop1"
check "the first one said so, loudly" grep -q "error another propulsion (pid $prop2 on [^)]*) serves this vehicle: disarmed" "$TMP/prop1.log"
s=$("$CLI" topic echo propulsion/status --json --once --timeout 3)
check "the first one disarmed" grep -q '^{"hdr":{[^}]*},"armed":false' <<< "$s"
check "and shows why in the last safety event" grep -q '"reason":"FAILSAFE_DUPLICATE_SERVICE","disarmed":true' <<< "$s"
sleep 1  # the departed one's last status ages out of every pilot tool's view
check "with one propulsion left, arming works again" arm_when_ready

# A second simulator: it stops too; ground truth stays one world.
"$SIM" > "$TMP/sim2.log" 2>&1 &
sim2=$!
await_exit "$sim2" 5
check "the second simulator exits 1 naming the first" \
    bash -c "test '$rc' = 1 && grep -q 'another simulator (pid .*) serves this vehicle; this one started later' '$TMP/sim2.log'"

# Manipulation and sensing yield the same way (HealthReporter::yield_to_older).
for svc in manipulation sensing; do
    bin=$BUILD/services/$svc/tritonz-$svc
    "$bin" > "$TMP/${svc}1.log" 2>&1 &
    first=$!
    pids+=($first)
    sleep 1.5
    "$bin" > "$TMP/${svc}2.log" 2>&1 &
    second=$!
    await_exit "$second" 8
    check "a second $svc exits 1 naming the first" \
        bash -c "test '$rc' = 1 && grep -q 'another $svc (pid $first on .*) serves this vehicle; this one started later' '$TMP/${svc}2.log'"
    check "  and the first $svc keeps running" kill -0 "$first"
done
"$CLI" disarm > /dev/null
finish
