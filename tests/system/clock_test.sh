#!/usr/bin/env bash
# System tier (issue 13): safety does not depend on two hosts agreeing on the time.
# 1. Pilot tools with their clock an hour ahead, then an hour behind the vehicle's (libfaketime,
#    monotonic time left alone): arming works and propulsion follows their commands; `tritonz
#    status` shows the offset as a warning.
# 2. The vehicle's clock stepped forward and back by 30 days while armed (one libfaketime
#    timestamp file shared by the simulator and propulsion): nothing dies, nothing trips, the
#    vehicle keeps following the pilot.
# The tether profile (UDP only, as lan is now too): shared memory between processes whose clocks
# disagree is what Fast DDS cannot survive (boost interprocess mutexes time out on the wall clock).
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=clock$$ TRITONZ_PROFILE=tether
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"
LIBFT=$(ls /usr/lib/*/faketime/libfaketimeMT.so.1 2>/dev/null | head -1)
[ -n "$LIBFT" ] || { echo "libfaketime not installed (apt install faketime)"; exit 1; }
export FAKETIME_DONT_FAKE_MONOTONIC=1

# The vehicle host's clock: an offset in a file that both vehicle processes read at every call.
echo "+0" > "$TMP/vehicle_clock"
# Command prefixes, not functions: started with &, $! must be the program itself for kill to reach it.
vehicle_clock=(env LD_PRELOAD="$LIBFT" FAKETIME_TIMESTAMP_FILE="$TMP/vehicle_clock" FAKETIME_NO_CACHE=1)
"${vehicle_clock[@]}" "$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"${vehicle_clock[@]}" "$PROP" > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($prop_pid)
sim_pid=${pids[0]}
effort() { "$CLI" topic echo propulsion/thrusters --json --once --timeout 3 | grep -oE '"name":"h_port","effort":[-0-9.e]+' | sed 's/.*://'; }
follows() { [ "$(effort)" = "$1" ]; }

for offset in +1h -1h; do
    topside=(env LD_PRELOAD="$LIBFT" FAKETIME="$offset")
    "${topside[@]}" "$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --quiet &
    pilot=$!
    pids+=($pilot)
    armed=no
    for _ in $(seq 20); do "${topside[@]}" "$CLI" arm --timeout 1 > "$TMP/arm.out" 2>&1 && { armed=yes; break; }; sleep 0.4; done
    check "pilot clock $offset: arming accepted ($(tail -1 "$TMP/arm.out"))" test "$armed" = yes
    kill "$pilot"; wait "$pilot" 2>/dev/null
    "${topside[@]}" "$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --quiet &
    pilot=$!
    pids+=($pilot)
    check "pilot clock $offset: propulsion follows its surge (h_port effort 0.5)" eventually 5 follows 0.5
    line=$("${topside[@]}" "$CLI" status --once | grep '^tether')
    echo "$line"
    [ "$offset" = +1h ] && expect='vehicle -3(599|600)\.' || expect='vehicle \+3(599|600)\.'
    check "pilot clock $offset: status shows the vehicle's clock an hour off, as a warning" \
        bash -c "grep -qE '$expect' <<< '$line' && grep -q 'WARNING: clocks disagree' <<< '$line'"
    kill "$pilot"; wait "$pilot" 2>/dev/null
    "$CLI" disarm --timeout 3 > /dev/null 2>&1
done

# The vehicle's clock steps while armed, with a pilot on the true time.
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --quiet &
pilot=$!
pids+=($pilot)
check "armed for the clock steps" arm_when_ready
kill "$pilot"; wait "$pilot" 2>/dev/null
"$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --quiet &
pids+=($!)
check "following the pilot before the steps" eventually 5 follows 0.5
"$CLI" topic echo propulsion/status --json > "$TMP/status.json" 2>&1 &
pids+=($!)
for step in +30d -30d +0; do
    echo "$step" > "$TMP/vehicle_clock"
    sleep 3
    check "vehicle clock $step: simulator and propulsion alive" kill -0 "$sim_pid" "$prop_pid"
    check "vehicle clock $step: still following the pilot" eventually 3 follows 0.5
done
check "no failsafe and no disarm through the steps" \
    bash -c "! grep -qE '\"armed\":false|\"failsafe_active\":true' '$TMP/status.json' && grep -q '\"armed\":true' '$TMP/status.json'"
check "propulsion logged no failsafe or error" bash -c "! grep -qiE 'pilot input lost|error|terminate' '$TMP/prop.log'"
finish
