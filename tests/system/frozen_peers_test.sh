#!/usr/bin/env bash
# System tier (issue 12, item 4): peers on the same host frozen (SIGSTOP) and killed (SIGKILL) in
# the middle of traffic, repeatedly: a reader of propulsion's outputs, a weaker pilot writer, a
# sensing process, and at last the simulator. Propulsion must keep following its pilot the whole
# time, with no gap in its outputs as long as the pilot timeout, and must never die.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=frozen$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

"$SIM" > "$TMP/sim.log" 2>&1 &
sim_pid=$!
pids+=($sim_pid)
"$PROP" > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($prop_pid)
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
centred=$!
pids+=($centred)
check "armed" arm_when_ready
kill $centred
"$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pids+=($!)
"$CLI" topic echo propulsion/thrusters --json --max-rate 20 > "$TMP/thrusters.json" 2>&1 &
pids+=($!)
# A second, independent recorder: when the first shows a gap, the second tells whether propulsion
# stopped publishing (both see it) or one reader stalled (issue 22: one CI run saw 10.1 s).
"$CLI" topic echo propulsion/thrusters --json --max-rate 20 > "$TMP/thrusters2.json" 2>&1 &
pids+=($!)
# The rounds start once propulsion follows the surge: on a loaded machine the new pilot writer
# and the echo take a varying time to match, and those first samples say nothing about peers.
for _ in $(seq 100); do grep -q '"name":"h_port","effort":0.5,' "$TMP/thrusters.json" && break; sleep 0.1; done
skip=$(( $(wc -l < "$TMP/thrusters.json") - 1 ))
sleep 1
rounds=5
for i in $(seq $rounds); do
    "$CLI" topic echo propulsion/thrusters > /dev/null 2>&1 &
    reader=$!
    "$CLI" topic pub pilot/command '{surge: 0.1, gain: 1, source: TEST}' --rate 50 --strength 1 --quiet > /dev/null 2>&1 &
    writer=$!
    "$SENS" > "$TMP/sensing$i.log" 2>&1 &
    sensing=$!
    sleep 1.2
    kill -STOP $reader $writer $sensing
    sleep 2
    kill -9 $reader $writer $sensing
    wait $reader $writer $sensing 2>/dev/null
    sleep 0.5
done
# discovery_delay: how long a participant started now takes to receive propulsion's status (a
# State topic: reliable, transient local), in $late. One participant with one deadline: five
# fresh ones of 2 s each would read a 2.5 s discovery as "not within 10 s".
discovery_delay() {
    local since=$(date +%s%N)
    if "$CLI" topic echo propulsion/status --json --once --timeout 10 > /dev/null 2> "$TMP/late.err"; then
        late="$(( ($(date +%s%N) - since) / 1000000 )) ms"
    else
        late="not within 10 s ($(head -1 "$TMP/late.err"))"
    fi
}

# Then the simulator, a peer matched with propulsion both ways: frozen, then killed.
kill -STOP $sim_pid
sleep 2
kill -9 $sim_pid
wait $sim_pid 2>/dev/null
sleep 1
check "propulsion survived $rounds rounds of frozen and killed peers, and the simulator's" kill -0 $prop_pid
tail -n +$((skip + 1)) "$TMP/thrusters.json" > "$TMP/rounds.json"
# longest_gap FILE: "MS FROM_NS SEQS" of the longest gap between consecutive samples' source
# stamps, and how far propulsion's sample counter (hdr.seq, 50 a second) went on across it: a
# reader that missed what propulsion published shows a jump of about 50 per second of gap (the
# recorders print at most 20 a second, so about 3 in normal flow); a propulsion that stopped
# publishing shows a small one.
longest_gap() {
    sed -nE 's/.*"stamp_ns":([0-9]+),"seq":([0-9]+).*/\1 \2/p' "$1" |
        awk 'p { d = ($1 - p) / 1e6; if (d > m) { m = d; at = p; jump = $2 - q } } { p = $1; q = $2 }
             END { printf "%.0f %s %s", m, at, jump }'
}
read -r gap gap_at gap_seqs <<< "$(longest_gap "$TMP/rounds.json")"
started=$(grep -oE '"stamp_ns":[0-9]+' "$TMP/rounds.json" | head -1 | cut -d: -f2)
read -r gap2 gap2_at gap2_seqs <<< "$(awk -v t="${started:-0}" 'match($0, /"stamp_ns":[0-9]+/) && substr($0, RSTART + 11, RLENGTH - 11) + 0 >= t + 0' \
    "$TMP/thrusters2.json" > "$TMP/rounds2.json"; longest_gap "$TMP/rounds2.json")"
echo "longest gap: first recorder ${gap} ms from ${gap_at:-?} ns (seq +${gap_seqs:-?}), second recorder ${gap2:-?} ms from ${gap2_at:-?} ns (seq +${gap2_seqs:-?})"
n=$(grep -c '"h_port"' "$TMP/rounds.json")
driving=$(grep -c '"name":"h_port","effort":0.5,' "$TMP/rounds.json")
check "  its outputs flowed throughout: longest gap ${gap} ms (< 500 ms, the pilot timeout)" test "${gap:-9999}" -lt 500
others=$(grep -oE '"name":"h_port","effort":[-0-9.e]+' "$TMP/rounds.json" | grep -v '"effort":0.5$' |
    sed 's/.*effort"://' | sort | uniq -c | awk '{ printf "%s x%s ", $2, $1 }')
check "  and drove at the pilot's surge: $driving of $n samples (others: ${others:-none})" awk -v d="$driving" -v n="$n" 'BEGIN { exit !(n > 200 && d >= 0.97 * n) }'
check "  nothing in propulsion's log about a lock or a dead owner" bash -c "! grep -qiE 'mutex|deadlock|owner died' '$TMP/prop.log'"
# Measured and printed, not asserted (issue 12, item 4): how long a participant started after the
# frozen peers' kills takes to get propulsion's status. 23 s and "over 10 s" were once printed here
# by five fresh 2 s tries; with one 10 s deadline, 0.25-0.72 s in 5 runs beside two CPU hogs.
discovery_delay
echo "after the frozen peers' kills, a new reader got propulsion's status: $late"
finish
