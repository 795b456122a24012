#!/usr/bin/env bash
# System tier (issue 10, item 4): DDS Security with keys from `tritonz keys`. The vehicle
# (simulator, propulsion) and the topside run with their identities and fly; then a participant
# with no identity, one with an identity from another CA, a valid identity without command
# permission and one without vehicle permission each try to read or steer, and certificates not
# yet valid (a clock behind) or expired fail at start with a clear message.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=secure$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

K=$TMP/keys
check "tritonz keys makes the CA, four nodes, signed governance and permissions" "$CLI" keys --out "$K"
check "  the permissions verify against the CA (openssl smime)" bash -c \
    "for n in vehicle topside gateway web; do openssl smime -verify -in '$K/'\$n/permissions.p7s -CAfile '$K/ca.pem' -text > /dev/null 2>&1 || exit 1; done"
check "  the private keys are readable by their owner only" bash -c "[ \$(stat -c %a '$K/vehicle/key.pem') = 600 ] && [ \$(stat -c %a '$K/ca.key.pem') = 600 ]"
"$CLI" keys --out "$TMP/other" --node topside > /dev/null  # a second CA: a valid-looking identity nobody trusts

export TRITONZ_KEYS=$K
"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
# Its stderr apart: Fast DDS logs an error every 70 ms for seconds after a secure peer leaves
# (one per unacknowledged builtin writer), and those lines had pushed every sample out of the
# last five that `flying` reads.
"$CLI" topic echo propulsion/thrusters --json > "$TMP/thrusters.json" 2> "$TMP/thrusters_echo.log" &
pids+=($!)
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
centred=$!
pids+=($centred)
check "secure: the topside arms propulsion (node topside)" arm_when_ready 20
# The centred stick stays until the surge one has taken over (stronger): a new secure participant
# can take seconds to authenticate on a loaded machine, and propulsion disarms after 3 s of silence.
"$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --strength 41 --quiet &
pids+=($!)
flying() { grep '^{' "$TMP/thrusters.json" | tail -n 5 | grep -q '"name":"h_port","effort":0.5,'; }
check "  and flies it: surge 0.5 on the thrusters" eventually 20 flying
kill $centred
# A new secure participant authenticates before its first sample: seconds on a loaded machine
# (the fresh-machine run of issue 31 missed a 5 s limit once), so the echo gets 15.
check "  the simulator (node vehicle) follows" bash -c \
    "'$CLI' topic echo sim/ground_truth --json --once --timeout 15 | grep -qE '\"surge_mps\":([1-9]|0\.[0-9]*[1-9])'"

# With keys the guards take only protected traffic and the handshake (check_protected_only):
# everything the secure stack sends itself must still pass.
dropped_now() { "$CLI" status --once --json | grep -oE "\"service\":\"$1\",[^]]*" | grep -oE '"rtps_dropped":[0-9]+' | head -1 | cut -d: -f2; }
# A fresh secure status may not hear a service's health before it ends (load): asked again then.
heard_drops() {
    local n _
    for _ in 1 2 3 4 5; do n=$(dropped_now "$1"); [ -n "$n" ] && { echo "$n"; return; }; done
    echo "no status heard from $1"
}
drops=$(heard_drops propulsion)
check "secure traffic of our own: nothing dropped by propulsion's guard ($drops)" test "$drops" = 0
drops=$(heard_drops simulator)
check "  nor by the simulator's ($drops)" test "$drops" = 0

# Outsiders. Each echo below would print a sample within 5 s if it got one.
nothing_read() { ! "$@" topic echo propulsion/thrusters --json --once --timeout 5 > "$TMP/outsider.txt" 2>&1; }
check "propulsion's log says DDS Security is on, with its node and keys" grep -qF "DDS Security on: node 'vehicle', keys $K" "$TMP/prop.log"
check "tritonz status says so too" bash -c "'$CLI' status --once | head -1 | grep -qF \"DDS Security on (node 'topside', keys $K)\""
env -u TRITONZ_KEYS "$CLI" status --once > "$TMP/keyless_status.txt" 2>&1
check "status without keys: security off, and propulsion may be running but need keys" bash -c \
    "head -1 '$TMP/keyless_status.txt' | grep -q 'DDS Security off' && grep -q 'or the vehicle requires DDS Security keys' '$TMP/keyless_status.txt'" ||
    cat "$TMP/keyless_status.txt"
check "no identity: receives nothing" nothing_read env -u TRITONZ_KEYS "$CLI"
check "an identity from another CA: receives nothing" nothing_read env TRITONZ_KEYS="$TMP/other" "$CLI"
start=$(wc -l < "$TMP/thrusters.json")
env -u TRITONZ_KEYS "$CLI" topic pub pilot/command '{surge: -1, gain: 1, source: TOPSIDE}' --rate 50 --strength 90 --quiet > /dev/null 2>&1 &
p1=$!
env TRITONZ_KEYS="$TMP/other" "$CLI" topic pub pilot/command '{surge: -1, gain: 1, source: TOPSIDE}' --rate 50 --strength 90 --quiet > /dev/null 2>&1 &
p2=$!
sleep 4
kill $p1 $p2 2>/dev/null
wait $p1 $p2 2>/dev/null
stolen=$(tail -n +"$start" "$TMP/thrusters.json" | grep -c '"name":"h_port","effort":-')
check "  their stronger pilot commands never reach propulsion: $stolen reversed samples in 4 s" test "$stolen" -eq 0
check "  propulsion still flies the topside's surge 0.5" flying

# Valid identities, wrong permissions: Fast DDS's access control refuses the writer.
TRITONZ_NODE=vehicle "$CLI" topic pub pilot/command '{surge: -1, gain: 1, source: TOPSIDE}' --rate 50 --strength 90 --quiet > "$TMP/vehicle_pub.txt" 2>&1 &
pv=$!
TRITONZ_NODE=topside "$CLI" topic pub propulsion/status '{armed: false}' --as-vehicle --rate 50 --quiet > "$TMP/topside_pub.txt" 2>&1 &
pt=$!
TRITONZ_NODE=web "$CLI" topic pub propulsion/thrusters '{armed: false}' --as-vehicle --rate 50 --quiet > "$TMP/web_pub.txt" 2>&1 &
pw=$!
await_exit $pv 10
check "node vehicle may not write pilot commands: refused at once" bash -c "[ '$rc' = 1 ] && grep -q \"node 'vehicle' may not publish it\" '$TMP/vehicle_pub.txt'" ||
    cat "$TMP/vehicle_pub.txt"
await_exit $pt 10
check "node topside may not write propulsion/status: refused" bash -c "[ '$rc' = 1 ] && grep -q \"node 'topside' may not publish it\" '$TMP/topside_pub.txt'" ||
    cat "$TMP/topside_pub.txt"
await_exit $pw 10
check "node web may not write thruster outputs: refused" bash -c "[ '$rc' = 1 ] && grep -q \"node 'web' may not publish it\" '$TMP/web_pub.txt'" ||
    cat "$TMP/web_pub.txt"
says_armed() { grep -q '"armed":true' <<< "$("$CLI" topic echo propulsion/status --json --once --timeout 5)"; }
check "  propulsion, untouched, still flies surge 0.5" flying
check "  and says it is armed" says_armed
check "the gateway node may write pilot commands (the handheld's path)" bash -c \
    "TRITONZ_NODE=gateway timeout 2 '$CLI' topic pub pilot/command '{gain: 1, source: HANDHELD}' --rate 5 --strength 1 --quiet; [ \$? -eq 124 ]"

# Certificates out of their dates fail at start, naming the reason.
"$CLI" keys --out "$TMP/future" --not-before 2030-01-01 > /dev/null
"$CLI" keys --out "$TMP/expired" --not-before 2020-01-01 --days 1 > /dev/null
TRITONZ_KEYS="$TMP/future" "$PROP" > "$TMP/future.txt" 2>&1
rc=$?
check "a certificate not yet valid: propulsion exits 1 saying until when" bash -c \
    "[ $rc = 1 ] && grep -q 'is not valid until 2030-01-01 00:00:00 UTC and this host' '$TMP/future.txt'" || cat "$TMP/future.txt"
FAKETIME_DONT_FAKE_MONOTONIC=1 faketime -f -2d "$PROP" > "$TMP/behind.txt" 2>&1
rc=$?
check "valid keys on a host whose clock is two days behind: exit 1, the clock named" bash -c \
    "[ $rc = 1 ] && grep -q 'set the clock' '$TMP/behind.txt'" || cat "$TMP/behind.txt"
TRITONZ_KEYS="$TMP/expired" "$CLI" status --once > "$TMP/expired.txt" 2>&1
rc=$?
check "an expired certificate: the CLI exits 1 saying since when" bash -c \
    "[ $rc = 1 ] && grep -q 'expired on 2020-01-02 00:00:00 UTC' '$TMP/expired.txt'" || cat "$TMP/expired.txt"
# Files from two `tritonz keys` runs mixed: Fast DDS would only never authenticate.
cp -r "$K" "$TMP/mixed"
cp "$TMP/other/topside/key.pem" "$TMP/mixed/topside/key.pem"
TRITONZ_KEYS="$TMP/mixed" "$CLI" status --once > "$TMP/mixed.txt" 2>&1
rc=$?
check "a private key that is not the certificate's: exit 1 naming both" bash -c \
    "[ $rc = 1 ] && grep -q 'mixed/topside/key.pem is not the key of .*mixed/topside/cert.pem' '$TMP/mixed.txt'" || cat "$TMP/mixed.txt"
cp "$TMP/other/topside/key.pem" "$TMP/other/topside/cert.pem" "$TMP/mixed/topside/"
TRITONZ_KEYS="$TMP/mixed" "$CLI" status --once > "$TMP/mixed-ca.txt" 2>&1
rc=$?
check "an identity another CA signed beside this ca.pem: exit 1 saying so" bash -c \
    "[ $rc = 1 ] && grep -q 'mixed/topside/cert.pem is not signed by .*mixed/ca.pem' '$TMP/mixed-ca.txt'" || cat "$TMP/mixed-ca.txt"
TRITONZ_KEYS="$TMP/nowhere" "$PROP" > "$TMP/missing.txt" 2>&1
rc=$?
check "no keys where TRITONZ_KEYS points: exit 1 naming the file" bash -c \
    "[ $rc = 1 ] && grep -q 'nowhere/ca.pem is missing' '$TMP/missing.txt'" || cat "$TMP/missing.txt"
TRITONZ_KEYS="$TMP/nowhere" "$CLI" arm > "$TMP/missing_cli.txt" 2>&1
rc=$?
check "  the same for tritonz arm (its participants open on their own threads)" bash -c \
    "[ $rc = 1 ] && grep -q 'nowhere/ca.pem is missing' '$TMP/missing_cli.txt'" || cat "$TMP/missing_cli.txt"
finish
