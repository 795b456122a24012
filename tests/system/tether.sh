#!/usr/bin/env bash
# One run over a simulated tether, for system_tether (a short run at 20 % loss) and
# tools/bench/tether_sweep.sh (the full table). Needs root: two network namespaces, `rov` and
# `topside`, joined by a veth pair; on each end `tc tbf` caps 10 Mbit/s and nftables drops a
# random share of outgoing UDP, and all multicast, so discovery must work by unicast
# (TRITONZ_PEERS). Every process gets its own /dev/shm, so nothing crosses by shared memory.
#
# On rov: tritonz-sim, tritonz-propulsion, tritonz-sensing (and tritonz-video with --video), and an
# observer of propulsion/thrusters on the vehicle itself (no loss between them). On topside:
# `tritonz-bench tether-pilot` (a pilot that stays up: 20 Hz stream, timed arm/disarm) and fresh
# `tritonz arm` / `tritonz disarm` processes one after another.
#
# usage: tether.sh BUILD --loss PCT --seconds S [--profile tether|lan] [--video] [--no-fresh] [--two-addresses] [--keys]
# --two-addresses: each side has a second address on the link and announces both for discovery
# (TRITONZ_ADDRESSES, as a deployment sets it); Fast DDS sends to every unicast locator of a peer,
# and the default unicast locators cover both addresses, so every datagram crosses twice and is
# lost only when both copies are (twice the packets on the link).
# TETHER_TRACE=1: the fresh processes log at debug level (where their bring-up time went).
# --keys: DDS Security on both sides, keys from `tritonz keys` (node vehicle on rov, topside on
# topside); then also a late-joining `tritonz status --once` half-way through (its time to a status).
# --no-fresh: no fresh `tritonz arm` processes (each must discover the vehicle over the lossy link:
# the slow part, and the part a bounded CI run need not repeat).
# TETHER_KEEP_LOGS=DIR: the run's logs and tables are copied to DIR.
# Prints "tether: key=value ..." lines; the last is the summary row. Exit 0 when it ran.
set -uo pipefail
BUILD=$(cd "$1" && pwd); shift
loss=20 seconds=60 profile=tether video=0 fresh=1 two=0 keys=0
while [ $# -gt 0 ]; do
    case $1 in
        --loss) loss=$2; shift 2 ;;
        --seconds) seconds=$2; shift 2 ;;
        --profile) profile=$2; shift 2 ;;
        --video) video=1; shift ;;
        --no-fresh) fresh=0; shift ;;
        --two-addresses) two=1; shift ;;
        --keys) keys=1; shift ;;
        *) echo "tether.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
VIDEO=$BUILD/services/video/tritonz-video
CLI=$BUILD/tools/tritonz
BENCH=$BUILD/tools/tritonz-bench
source "$(dirname "$0")/lib.sh"

id=$$
rov=tzrov$id top=tztop$id
vr=tzr$id vt=tzt$id  # interface names stay under 16 characters
rov_ip=10.77.0.1 top_ip=10.77.0.2
rov_ip2=10.77.0.11 top_ip2=10.77.0.12
# `ip netns exec` runs its command as a child, so the pids this script holds are not the
# services': stop everything inside each namespace before deleting it.
cleanup_ns() {
    local ns p
    for ns in "$rov" "$top"; do
        for p in $(ip netns pids "$ns" 2>/dev/null); do kill "$p" 2>/dev/null; done
    done
    sleep 1
    for ns in "$rov" "$top"; do
        for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null; done
        ip netns del "$ns" 2>/dev/null
    done
}
trap 'cleanup_ns; cleanup' EXIT
ip netns add "$rov" && ip netns add "$top" || { echo "tether.sh: cannot create network namespaces (root?)" >&2; exit 1; }
ip link add "$vr" netns "$rov" type veth peer name "$vt" netns "$top"
for side in "$rov $vr $rov_ip $rov_ip2 $top_ip2" "$top $vt $top_ip $top_ip2 $rov_ip2"; do
    set -- $side
    ip -n "$1" link set lo up
    ip -n "$1" addr add "$3/24" dev "$2"
    [ "$two" = 1 ] && ip -n "$1" addr add "$4/24" dev "$2"
    ip -n "$1" link set "$2" up
    ip -n "$1" route add 224.0.0.0/4 dev "$2"  # so multicast is sent (and then dropped below)
    ip netns exec "$1" tc qdisc add dev "$2" root tbf rate 10mbit burst 32kbit latency 100ms
    ip netns exec "$1" nft -f - <<EOF
table inet tether {
    chain out {
        type filter hook output priority 0; policy accept;
        oifname "$2" ip daddr 224.0.0.0/4 counter drop comment "multicast"
        oifname "$2" meta l4proto udp numgen random mod 100 < $loss counter drop comment "random loss"
        oifname "$2" ip daddr $5 meta l4proto udp counter comment "to the second address"
        oifname "$2" meta l4proto udp counter comment "sent"
    }
}
EOF
done

# on SIDE VAR=VALUE... -- CMD...: runs CMD in SIDE's namespace with a /dev/shm of its own.
on() {
    local ns=$1; shift
    local envs=()
    while [ "$1" != -- ]; do envs+=("$1"); shift; done; shift
    ip netns exec "$ns" env "${envs[@]}" unshare --mount --propagation private \
        bash -c 'mount -t tmpfs tmpfs /dev/shm && exec "$@"' _ "$@"
}
common=(TRITONZ_DOMAIN=7 TRITONZ_VEHICLE=tether)
if [ "$keys" = 1 ]; then
    "$CLI" keys --out "$TMP/keys" > "$TMP/keys.log" 2>&1 || { cat "$TMP/keys.log" >&2; exit 1; }
    common+=(TRITONZ_KEYS=$TMP/keys)
fi
if [ "$two" = 1 ]; then
    rov_env=("${common[@]}" TRITONZ_PROFILE=$profile TRITONZ_ADDRESSES=$rov_ip,$rov_ip2 TRITONZ_PEERS=$top_ip,$top_ip2 --)
    top_env=("${common[@]}" TRITONZ_PROFILE=$profile TRITONZ_ADDRESSES=$top_ip,$top_ip2 TRITONZ_PEERS=$rov_ip,$rov_ip2 --)
else
    rov_env=("${common[@]}" TRITONZ_PROFILE=$profile TRITONZ_PEERS=$top_ip --)
    top_env=("${common[@]}" TRITONZ_PROFILE=$profile TRITONZ_PEERS=$rov_ip --)
fi

on "$rov" "${rov_env[@]}" "$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
on "$rov" "${rov_env[@]}" "$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
on "$rov" "${rov_env[@]}" "$SENS" > "$TMP/sensing.log" 2>&1 &
pids+=($!)
if [ "$video" = 1 ]; then
    on "$rov" "${rov_env[@]}" "$VIDEO" > "$TMP/video.log" 2>&1 &
    pids+=($!)
    on "$top" "${top_env[@]}" "$CLI" video save --snapshots "$TMP/frames" --every-frame --timeout 30 > "$TMP/viewer.log" 2>&1 &
    pids+=($!)
fi
on "$rov" "${rov_env[@]}" "$CLI" topic echo propulsion/thrusters --json > "$TMP/applied.json" 2> "$TMP/observer.log" &
pids+=($!)
sleep 2
on "$top" "${top_env[@]}" "$BENCH" tether-pilot --seconds "$seconds" --request-every 3 > "$TMP/pilot.out" 2> "$TMP/pilot.log" &
pilot=$!
pids+=($pilot)

# Fresh processes, one after another, from 3 s in (the long-running pilot's stream is live by then).
sleep 3
: > "$TMP/fresh.txt"
fresh_until=$(( $(date +%s) + seconds - 6 ))
verb=arm
[ "$fresh" = 1 ] || fresh_until=0
late_viewer() {  # a fresh `tritonz status --once`; its time to a status, or "failed"
    local t0 r
    t0=$(date +%s%N)
    if on "$top" "${top_env[@]}" "$CLI" status --once > "$TMP/viewer_status.txt" 2>&1; then r=ok; else r=failed; fi
    echo "$r $(( ($(date +%s%N) - t0) / 1000000 ))" > "$TMP/late_viewer.txt"
}
viewer=0
if [ "$keys" = 1 ]; then
    (sleep $(( seconds / 2 )); late_viewer) &
    viewer=$!
fi
while [ "$(date +%s)" -lt "$fresh_until" ]; do
    t0=$(date +%s%N)
    if fresh_out=$(on "$top" "${top_env[@]:0:${#top_env[@]}-1}" ${TETHER_TRACE:+TRITONZ_LOG_LEVEL=debug} -- "$CLI" "$verb" --timeout 5 2>&1); then
        r=ok
    else
        r=failed
        # What the failed one said, for the test's output (a failure must explain itself).
        echo "tether: a fresh tritonz $verb failed after $(( ($(date +%s%N) - t0) / 1000000 )) ms: $(tail -1 <<< "$fresh_out")" >> "$TMP/fresh_failed.txt"
    fi
    echo "$fresh_out" >> "$TMP/fresh.log"
    echo "$verb $r $(( ($(date +%s%N) - t0) / 1000000 ))" >> "$TMP/fresh.txt"
    [ "$verb" = arm ] && verb=disarm || verb=arm
    sleep 1
done
wait "$pilot"
[ "$viewer" != 0 ] && wait "$viewer"

# Applied commands: each new command_seq of the pilot's stream that propulsion put on its outputs,
# with the vehicle's stamp of the first output carrying it.
awk -F'"command_seq":' 'NF > 1 { split($2, a, /[,}]/); s = a[1] + 0
        match($0, /"stamp_ns":[0-9]+/); t = substr($0, RSTART + 11, RLENGTH - 11) / 1e6
        if (s > last) { printf "%d %.3f\n", s, t; last = s } }' "$TMP/applied.json" > "$TMP/applied.txt"
# Gaps between applied commands on the vehicle's clock; a gap over the 0.5 s pilot timeout is a
# failsafe trip.
sort -n -k2 "$TMP/applied.txt" | awk 'p { print $2 - p } { p = $2 }' | sort -n > "$TMP/gaps.txt"
pct() { awk -v q="$2" '{ v[NR] = $1 } END { if (NR) printf "%.0f", v[int(q * (NR - 1)) + 1]; else printf "0" }' "$1"; }
applied=$(wc -l < "$TMP/applied.txt")
first_seq=$(head -1 "$TMP/applied.txt" | cut -d' ' -f1); last_seq=$(sort -n "$TMP/applied.txt" | tail -1 | cut -d' ' -f1)
gap_p99=$(pct "$TMP/gaps.txt" 0.99); gap_max=$(pct "$TMP/gaps.txt" 1)
trips=$(awk '$1 > 500' "$TMP/gaps.txt" | wc -l)
offered=$(( ${last_seq:-0} - ${first_seq:-0} + 1 ))
counters() {  # counters NS: "dropped sent second" UDP packets on its veth (second: sent to the peer's second address)
    ip netns exec "$1" nft list table inet tether | awk '
        function packets() { for (i = 1; i <= NF; i++) if ($i == "packets") return $(i+1) }
        /random loss/ { d = packets() } /comment "sent"/ { s = packets() } /second address/ { t = packets() }
        END { print d + 0, s + 0, t + 0 }'
}
read -r rov_dropped rov_sent rov_second < <(counters "$rov")
read -r top_dropped top_sent top_second < <(counters "$top")
# Packets the 10 Mbit/s queue itself dropped (over its 100 ms): bursts, not the random loss.
queue_dropped() { ip netns exec "$1" tc -s qdisc show dev "$2" | grep -oE 'dropped [0-9]+' | head -1 | cut -d' ' -f2; }
rov_queue=$(queue_dropped "$rov" "$vr"); top_queue=$(queue_dropped "$top" "$vt")
fresh_stats() {  # fresh_stats VERB: "ok asked p50 p99"
    grep "^$1 ok " "$TMP/fresh.txt" | cut -d' ' -f3 | sort -n > "$TMP/fresh_$1.txt"
    echo "$(wc -l < "$TMP/fresh_$1.txt") $(grep -c "^$1 " "$TMP/fresh.txt") $(pct "$TMP/fresh_$1.txt" 0.5) $(pct "$TMP/fresh_$1.txt" 0.99)"
}
read -r fa_ok fa_n fa_p50 fa_p99 < <(fresh_stats arm)
read -r fd_ok fd_n fd_p50 fd_p99 < <(fresh_stats disarm)
pilot_field() { grep "tether-pilot: $1 .* answered" "$TMP/pilot.out" | head -1; }
arm_line=$(pilot_field arm); disarm_line=$(pilot_field disarm); tele_line=$(grep "tether-pilot: telemetry" "$TMP/pilot.out")
num() { grep -oE "$1 [0-9.]+" <<< "$2" | head -1 | awk '{ print $NF }'; }
ta_ok=$(awk '{ print $3 }' <<< "$arm_line"); ta_n=$(awk '{ print $5 }' <<< "$arm_line")
td_ok=$(awk '{ print $3 }' <<< "$disarm_line"); td_n=$(awk '{ print $5 }' <<< "$disarm_line")
fps=""
if [ "$video" = 1 ]; then
    frames=$(ls "$TMP/frames" 2>/dev/null | wc -l)
    fps=$(awk -v f="$frames" -v s="$seconds" 'BEGIN { printf "%.1f", f / (s + 3) }')
fi
grep "not done" "$TMP/pilot.out" | head -5 | sed 's/^/tether: /'
[ -f "$TMP/fresh_failed.txt" ] && cat "$TMP/fresh_failed.txt"
echo "tether: packets rov dropped=$rov_dropped sent=$rov_sent second=$rov_second topside dropped=$top_dropped sent=$top_sent second=$top_second queue_dropped rov=$rov_queue topside=$top_queue"
late=""
[ -s "$TMP/late_viewer.txt" ] && late=" late_viewer=$(cut -d' ' -f1 "$TMP/late_viewer.txt") late_viewer_ms=$(cut -d' ' -f2 "$TMP/late_viewer.txt")"
echo "tether: profile=$profile keys=$keys two_addresses=$two loss=$loss seconds=$seconds applied=$applied offered=$offered gap_p99_ms=$gap_p99 gap_max_ms=$gap_max trips=$trips" \
     "tool_arm=${ta_ok:-0}/${ta_n:-0} tool_arm_p50_ms=$(num p50 "$arm_line") tool_arm_p99_ms=$(num p99 "$arm_line") tool_arm_max_ms=$(num max "$arm_line")" \
     "tool_disarm=${td_ok:-0}/${td_n:-0} tool_disarm_p99_ms=$(num p99 "$disarm_line")" \
     "fresh_arm=$fa_ok/$fa_n fresh_arm_p50_ms=$fa_p50 fresh_arm_p99_ms=$fa_p99 fresh_disarm=$fd_ok/$fd_n fresh_disarm_p99_ms=$fd_p99" \
     "telemetry_age_p50_ms=$(num p50 "$tele_line") telemetry_age_p99_ms=$(num p99 "$tele_line")${fps:+ video_fps=$fps}$late"
if [ -n "${TETHER_KEEP_LOGS:-}" ]; then mkdir -p "$TETHER_KEEP_LOGS" && cp "$TMP"/*.log "$TMP"/*.txt "$TMP"/pilot.out "$TETHER_KEEP_LOGS"/; fi
