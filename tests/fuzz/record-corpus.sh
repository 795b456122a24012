#!/usr/bin/env bash
# Records the fuzz corpus (tests/fuzz/corpus): real RTPS datagrams from the running stack on one
# domain, the simulator, propulsion and the CLI over UDP only (shared memory off, so unicast user
# data, heartbeats and acknacks are on the wire too), plus Cyclone DDS's ddsperf as another vendor.
# A developer's tool, not run by CI: it needs tcpdump (apt-get install tcpdump) and root.
#   tests/fuzz/record-corpus.sh BUILD_DIR [OUT_DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "$1" && pwd)
OUT=${2:-$ROOT/tests/fuzz/corpus}
DOMAIN=${TRITONZ_DOMAIN:-44}
export TRITONZ_DOMAIN=$DOMAIN TRITONZ_VEHICLE=corpus
TMP=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null; rm -rf "$TMP"' EXIT

# The LAN profiles with UDPv4 as the only transport.
sed 's|<profiles>|<profiles>\n    <transport_descriptors><transport_descriptor><transport_id>udp</transport_id><type>UDPv4</type></transport_descriptor></transport_descriptors>|; s|<rtps>|<rtps><userTransports><transport_id>udp</transport_id></userTransports><useBuiltinTransports>false</useBuiltinTransports>|' \
    "$ROOT/deploy/profiles/lan.xml" > "$TMP/udp.xml"
export FASTDDS_DEFAULT_PROFILES_FILE=$TMP/udp.xml
base=$((7400 + 250 * DOMAIN))
tcpdump -i any -U -w "$TMP/cap.pcap" "udp and portrange $base-$((base + 249))" 2> "$TMP/tcpdump.log" &
pids+=($!)
sleep 1
"$BUILD/services/simulator/tritonz-sim" > "$TMP/sim.log" 2>&1 & pids+=($!)
"$BUILD/services/propulsion/tritonz-propulsion" > "$TMP/prop.log" 2>&1 & pids+=($!)
sleep 1
"$BUILD/tools/tritonz" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet & pids+=($!)
sleep 1.5
"$BUILD/tools/tritonz" arm || true
"$BUILD/tools/tritonz" status --once > /dev/null || true
"$BUILD/tools/tritonz" disarm || true
export CYCLONEDDS_URI="<CycloneDDS><Domain id=\"$DOMAIN\"/></CycloneDDS>"
ddsperf -D 3 pub 10Hz > /dev/null 2>&1 & pids+=($!)
ddsperf -D 3 sub > /dev/null 2>&1 & pids+=($!)
sleep 4
kill "${pids[0]}"; sleep 0.5  # tcpdump first, so the capture is complete

# Each packet's UDP payload into its own file, a few of each shape.
mkdir -p "$OUT"
tcpdump -r "$TMP/cap.pcap" -nn -x 2>/dev/null | awk -v out="$OUT" '
    function hexval(h,    i, v) { v = 0; for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1; return v }
    function flush() {
        if (hex == "") return
        ihl = hexval(substr(hex, 2, 1)) * 4
        payload = substr(hex, (ihl + 8) * 2 + 1)
        if (substr(payload, 1, 8) != "52545053" || (payload in seen)) { hex = ""; return }
        # Signature: vendor and the submessage ids in order; at most 3 datagrams of each shape.
        sig = substr(payload, 13, 4); pos = 20; len_total = length(payload) / 2
        while (pos + 4 <= len_total) {
            id = substr(payload, pos * 2 + 1, 2); fl = hexval(substr(payload, pos * 2 + 3, 2))
            b0 = hexval(substr(payload, pos * 2 + 5, 2)); b1 = hexval(substr(payload, pos * 2 + 7, 2))
            l = (fl % 2 == 1) ? b0 + 256 * b1 : 256 * b0 + b1
            sig = sig "-" id
            if (l == 0) break
            pos += 4 + l
        }
        if (shapes[sig]++ < 3 && n < 80) {
            seen[payload] = 1
            file = sprintf("%s/datagram-%03d.hex", out, n++)
            print payload > file
            close(file)
        }
        hex = ""
    }
    /^[0-9]/ { flush(); next }
    /^\t0x/ { line = $0; sub(/^\t0x[0-9a-f]+:  /, "", line); gsub(/ /, "", line); hex = hex line }
    END { flush() }'
for f in "$OUT"/datagram-*.hex; do xxd -r -p "$f" "${f%.hex}.bin"; rm "$f"; done
ls "$OUT" | wc -l
