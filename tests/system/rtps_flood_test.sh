#!/usr/bin/env bash
# System tier: tritonz-sim and tritonz-propulsion, armed, see Cyclone DDS's ddsperf on the domain
# (nothing dropped), then take 20,000 mutated RTPS
# datagrams (tritonz-rtps-flood, at 10,000 a second, the Fast DDS-aborting statistics shape
# first) on every discovery and user port of the domain. Both must still be alive, still answer
# `tritonz arm` and status, count what they dropped, and still fail safe on time when the
# pilot goes silent. Runs with a private /dev/shm (lib.sh): if the guard regresses, services abort.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
CORPUS=$(cd "$2" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
FLOOD=$BUILD/tests/tritonz-rtps-flood
export TRITONZ_VEHICLE=flood$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

# all_neutral JSON_LINES: some outputs, every one at 1500 us
all_neutral() { grep -q '"pwm_us"' <<< "$1" && ! grep -oE '"pwm_us":[0-9]+' <<< "$1" | grep -qv '"pwm_us":1500'; }

"$SIM" > "$TMP/sim.log" 2>&1 &
sim_pid=$!
"$PROP" > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($sim_pid $prop_pid)
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pilot_pid=$!
pids+=($pilot_pid)
sleep 2
check "armed before the flood" arm_when_ready
# Sticks centred to arm, then the pilot pushes surge through the flood.
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
"$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pilot_pid=$!
pids+=($pilot_pid)

# Another vendor's well-formed traffic passes untouched: Cyclone DDS's ddsperf on the same domain
# (its discovery reaches every participant) costs no drop.
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"$TRITONZ_DOMAIN\"/></CycloneDDS>"
ddsperf -D 3 pub 20Hz > "$TMP/ddsperf-pub.log" 2>&1 &
ddsperf_pid=$!
ddsperf -D 3 sub > "$TMP/ddsperf-sub.log" 2>&1
wait "$ddsperf_pid"
dropped_now() { "$CLI" status --once --json | grep -oE "\"service\":\"$1\",[^]]*" | grep -oE '"rtps_dropped":[0-9]+' | head -1 | cut -d: -f2; }
check "Cyclone DDS's discovery and data: nothing dropped by propulsion's guard" test "$(dropped_now propulsion)" = 0
check "Cyclone DDS's discovery and data: nothing dropped by the simulator's guard" test "$(dropped_now simulator)" = 0

"$FLOOD" --corpus "$CORPUS" --domain "$TRITONZ_DOMAIN" --count 20000 --rate 10000 --seed 7 > "$TMP/flood.txt"
cat "$TMP/flood.txt"
sleep 1
check "propulsion survived the flood" kill -0 "$prop_pid" || tail -5 "$TMP/prop.log"
check "the simulator survived the flood" kill -0 "$sim_pid" || tail -5 "$TMP/sim.log"
# Every tool after the flood runs with a deadline: one run in ten beside two CPU hogs hung on the
# second status --once below (it never returned); a hang now prints its threads' stacks.
bounded 20 "$CLI" status --once --json > "$TMP/armed.json"
check "propulsion still armed and answering" grep -q '"armed":true' "$TMP/armed.json"
bounded 20 "$CLI" status --once --json > "$TMP/status.json"
dropped() { grep -oE "\"service\":\"$1\",[^]]*" "$TMP/status.json" | grep -oE '"rtps_dropped":[0-9]+' | head -1 | cut -d: -f2; }
echo "dropped: propulsion $(dropped propulsion), simulator $(dropped simulator)"
check "propulsion counted malformed datagrams in its health" awk -v n="$(dropped propulsion)" 'BEGIN { exit !(n >= 100) }'
check "the simulator counted malformed datagrams in its health" awk -v n="$(dropped simulator)" 'BEGIN { exit !(n >= 100) }'
check "the drop is logged at a bounded rate (at most one line per 5 s)" \
    bash -c "n=\$(grep -c 'malformed RTPS datagram' '$TMP/prop.log'); test \$n -ge 1 -a \$n -le 2"
bounded 20 "$CLI" status --once > "$TMP/status.txt"
check "status shows the count" grep -q 'MALFORMED DATAGRAMS DROPPED' "$TMP/status.txt"

# Fail safe on time: silence the pilot, neutral within the 0.5 s timeout (plus a margin). Read by
# one subscriber started before the pilot goes silent, so that what is timed is the failsafe and
# not how long a new participant takes to be discovered by services that just took a flood.
"$CLI" topic echo propulsion/thrusters --json > "$TMP/thrusters.jsonl" 2> "$TMP/echo.log" &
pids+=($!)
for _ in $(seq 100); do [ -s "$TMP/thrusters.jsonl" ] && break; sleep 0.1; done
check "thrusters reach a new subscriber after the flood" test -s "$TMP/thrusters.jsonl"
driven() { ! all_neutral "$(tail -1 "$TMP/thrusters.jsonl")"; }
check "thrusters driven while the pilot pushes surge" driven
kill -9 "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
sleep 0.8
seen=$(wc -l < "$TMP/thrusters.jsonl")
sleep 0.3
after=$(tail -n +"$((seen + 1))" "$TMP/thrusters.jsonl")
check "neutral 0.8 s after the pilot went silent" all_neutral "$after"
bounded 20 "$CLI" topic echo propulsion/status --json --once --timeout 3 > "$TMP/failsafe.json"
check "failsafe PILOT_LOSS reported" grep -q FAILSAFE_PILOT_LOSS "$TMP/failsafe.json"
check "disarm still answered" bounded 20 "$CLI" disarm
kill -INT "$prop_pid"; wait "$prop_pid"; rc=$?
check "propulsion exits cleanly on SIGINT after the flood" test "$rc" -eq 0
finish
