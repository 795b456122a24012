#!/usr/bin/env bash
# System tier: deploy/firewall/tritonz.nft in a network namespace with two links, the tether
# (192.168.2.0/24) and another (10.66.0.0/24). RTPS datagrams from the tether are accepted, the
# same datagrams from the other link are dropped, and a UDP port outside the RTPS range is left
# alone; the web page's TCP port likewise; read off the rules' own counters. Needs root (network namespaces).
set -uo pipefail
RULES=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
source "$(dirname "$0")/lib.sh"
ns=tzfw$$
cleanup_ns() { for n in a b c; do ip netns del "$ns$n" 2>/dev/null; done; }
trap 'cleanup_ns; cleanup' EXIT
for n in a b c; do ip netns add "$ns$n"; ip -n "$ns$n" link set lo up; done
ip link add "${ns}ab" netns "${ns}a" type veth peer name "${ns}ba" netns "${ns}b"
ip link add "${ns}ac" netns "${ns}a" type veth peer name "${ns}ca" netns "${ns}c"
ip -n "${ns}a" addr add 192.168.2.1/24 dev "${ns}ab"; ip -n "${ns}b" addr add 192.168.2.2/24 dev "${ns}ba"
ip -n "${ns}a" addr add 10.66.0.1/24 dev "${ns}ac"; ip -n "${ns}c" addr add 10.66.0.2/24 dev "${ns}ca"
for l in "a ${ns}ab" "a ${ns}ac" "b ${ns}ba" "c ${ns}ca"; do set -- $l; ip -n "$ns$1" link set "$2" up; done
check "the rules load" ip netns exec "${ns}a" nft -f "$RULES"
send() {  # send NS DEST PORT: five datagrams
    ip netns exec "$ns$1" bash -c "for i in 1 2 3 4 5; do echo RTPS > /dev/udp/$2/$3; done" 2>/dev/null
}
send b 192.168.2.1 7410
send c 10.66.0.1 7410
send c 10.66.0.1 9999
# The web page's port: a connection attempt from each link (nothing listens; only the counters matter).
ip netns exec "${ns}b" bash -c "timeout 1 bash -c 'echo > /dev/tcp/192.168.2.1/8080'" 2>/dev/null
ip netns exec "${ns}c" bash -c "timeout 1 bash -c 'echo > /dev/tcp/10.66.0.1/8080'" 2>/dev/null
sleep 0.2
counters=$(ip netns exec "${ns}a" nft list table inet tritonz)
accepted=$(grep 'RTPS from the tether' <<< "$counters" | grep -oE 'packets [0-9]+' | cut -d' ' -f2)
dropped=$(grep 'RTPS from outside' <<< "$counters" | grep -oE 'packets [0-9]+' | cut -d' ' -f2)
echo "accepted $accepted, dropped $dropped"
check "RTPS from the tether accepted (5 of 5)" test "$accepted" = 5
check "RTPS from another link dropped (5 of 5), other UDP ports untouched" test "$dropped" = 5
web_in=$(grep 'web page from the tether' <<< "$counters" | grep -oE 'packets [0-9]+' | cut -d' ' -f2)
web_out=$(grep 'web page from outside' <<< "$counters" | grep -oE 'packets [0-9]+' | cut -d' ' -f2)
check "the web page's port: from the tether let through ($web_in), from another link dropped ($web_out)" \
    bash -c "[ '$web_in' -ge 1 ] && [ '$web_out' -ge 1 ]"
check "reloading replaces the table, it does not stack a second one" \
    bash -c "ip netns exec ${ns}a nft -f '$RULES' && test \$(ip netns exec ${ns}a nft list tables | grep -c tritonz) = 1"
finish
