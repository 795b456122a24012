#!/usr/bin/env bash
# System tier, in sim: tritonz record of the demo stack (sim, propulsion, sensing, video) for 20 s
# while it is armed, driven and disarmed. bag info's counts match what the writers published
# (their sequence numbers); the MCAP project's own readers (tools/mcap-check, not ours) read the
# same file the same; play into another vehicle shows the same status sequence; play refuses the
# live vehicle, and --commands a propulsion that is not sim; a cut file reads back to its last
# complete chunk and repairs; tritonz-recorder splits, keeps its free-space floor and survives a
# kill -9 readable; bad files and names get one line.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$(dirname "$0")/../.." && pwd)
DEPLOY=$SRC/deploy
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
VIDEO=$BUILD/services/video/tritonz-video
REC=$BUILD/services/recorder/tritonz-recorder
CLI=$BUILD/tools/tritonz
MCAP_CHECK=$SRC/tools/mcap-check
export TRITONZ_VEHICLE=rec$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

msgs() { awk -v t="$2" '$1 == t { print $2 }' "$1"; }  # msgs INFO TOPIC: its count in bag info's table
seqs() { grep -oE '"seq":[0-9]+' | cut -d: -f2; }
# The recorder's latest health (every service reports at 1 Hz: 15 samples span about 2.5 s).
recorder_health() { "$CLI" topic echo system/health --json --count 15 --timeout 3 2>/dev/null | grep '"service":"recorder"' | tail -1; }
export CLI
export -f recorder_health
span() { sort -n | awk 'NR == 1 { lo = $1 } { hi = $1 } END { print hi - lo + 1 }'; }
# The status fields a surface shows, one line per sample, without the header (stamps differ).
status_seq() { sed -E 's/"hdr":\{[^}]*\},//; s/"last_event":\{[^}]*\},//' | grep -oE '"armed":[a-z]+,"mode":"[A-Z_]+","failsafe_active":[a-z]+,"failsafe_reason":"[A-Z_]+","active_source":"[A-Z_]+","gain":[0-9.e-]+'; }

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
"$SENS" > "$TMP/sensing.log" 2>&1 &
pids+=($!)
# The video and the recorders at cpu_policy normal (shipped: idle, behind the control path): an
# idle-class process beside two CPU hogs gets no time at all, by design (video_web_test.sh).
sed 's|^cpu_policy: .*|cpu_policy: normal|' "$DEPLOY/config/video.yaml" > "$TMP/video.yaml"
sed 's|^cpu_policy: .*|cpu_policy: normal|' "$DEPLOY/config/recorder.yaml" > "$TMP/recorder-normal.yaml"
"$VIDEO" --config "$TMP/video.yaml" > "$TMP/video.log" 2>&1 &
pids+=($!)
"$CLI" topic pub pilot/command '{gain: 0.5, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pilot_pid=$!
pids+=($pilot_pid)
check "armed with a centred pilot" arm_when_ready 15
check "video frames flow" eventually 15 bash -c "'$CLI' topic echo video/frame --once --timeout 1 > /dev/null"

# Bad names: one line naming what there is.
"$CLI" record nosuch/topic -o "$TMP/x.mcap" 2> "$TMP/bad-topic.err"; rc=$?
check "record of an unknown topic: exit 1, naming the topics" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/bad-topic.err') -eq 1 && grep -q 'the TritonZ topics are: pilot/command' '$TMP/bad-topic.err'"

"$CLI" record -o "$TMP/dive.mcap" --duration 20 > "$TMP/record.log" 2>&1 &
rec_pid=$!
pids+=($rec_pid)
sleep 4
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
"$CLI" topic pub pilot/command '{surge: 0.6, gain: 0.5, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pilot_pid=$!
pids+=($pilot_pid)
sleep 6
"$CLI" disarm > /dev/null
await_exit "$rec_pid" 30
check "record ran its 20 s and wrote the file" bash -c "test '$rc' = 0 && grep -q '^wrote $TMP/dive.mcap: [0-9]* messages' '$TMP/record.log'"

"$CLI" bag info "$TMP/dive.mcap" > "$TMP/info.txt" 2>&1
check "bag info: a summary, 19.5-21 s" bash -c "grep -q '^summary:   yes' '$TMP/info.txt' &&
    awk '/^duration:/ { exit !(\$2 >= 19.5 && \$2 <= 21) }' '$TMP/info.txt'"
for t in propulsion/status propulsion/thrusters sensing/battery sensing/depth sensing/attitude video/frame system/health sim/ground_truth; do
    grep -qE "^  $t " "$TMP/info.txt" || echo "    (bag info has no $t)"
done
sed -n 's/^  //p' "$TMP/info.txt" | awk '{ print $1, $2 }' > "$TMP/counts.txt"
"$CLI" bag export "$TMP/dive.mcap" --topic propulsion/status > "$TMP/status.jsonl"
n=$(msgs "$TMP/counts.txt" propulsion/status)
s=$(seqs < "$TMP/status.jsonl" | span)
check "every propulsion/status published while recording is in the file ($n, sequence span $s)" \
    bash -c "test '$n' -gt 20 && test '$n' -eq '$s' && test \$(wc -l < '$TMP/status.jsonl') -eq '$n'"
for t in propulsion/thrusters sensing/battery sensing/attitude; do
    "$CLI" bag export "$TMP/dive.mcap" --topic "$t" > "$TMP/t.jsonl"
    n=$(msgs "$TMP/counts.txt" "$t")
    s=$(seqs < "$TMP/t.jsonl" | span)
    check "  $t: $n of the $s its writer published" awk -v n="$n" -v s="$s" 'BEGIN { exit !(n > 10 && n >= 0.98 * s) }'
done
frames=$(msgs "$TMP/counts.txt" video/frame)
check "  video frames recorded like any topic ($frames)" test "${frames:-0}" -gt 150
check "  the state at the start is in the file (the status before any change: armed)" \
    bash -c "head -1 '$TMP/status.jsonl' | grep -q '\"armed\":true'"
"$CLI" bag export "$TMP/dive.mcap" --topic propulsion/thrusters --csv > "$TMP/thrusters.csv"
check "bag export --csv: a header of flattened fields, one row per sample" \
    bash -c "head -1 '$TMP/thrusters.csv' | grep -q '^time_s,log_time_ns,publish_time_ns,hdr.stamp_ns,hdr.seq,.*thrusters\[0\]\.effort' &&
             test \$(( \$(wc -l < '$TMP/thrusters.csv') - 1 )) -eq $(msgs "$TMP/counts.txt" propulsion/thrusters)"
"$CLI" bag plot "$TMP/dive.mcap" propulsion/thrusters.thrusters[0].effort sensing/battery.voltage_v -o "$TMP/plot.png" > "$TMP/plot.log" 2>&1
check "bag plot: a PNG of two fields" bash -c "grep -q 'wrote $TMP/plot.png' '$TMP/plot.log' && file '$TMP/plot.png' | grep -q 'PNG image data, 900 x 660'"

# A reader that is not ours: the MCAP project's TypeScript readers, by index and front to back.
if [ -d "$MCAP_CHECK/node_modules/@mcap/core" ]; then
    node "$MCAP_CHECK/check.mjs" "$TMP/dive.mcap" > "$TMP/check.json" 2> "$TMP/check.err"
    total=$(awk '{ s += $2 } END { print s }' "$TMP/counts.txt")
    check "the MCAP project's readers open it: $total messages by index and by stream, CRCs checked" \
        bash -c "grep -q '\"indexedMessages\":$total,\"streamMessages\":$total,\"streamDone\":true,\"footer\":true' '$TMP/check.json' &&
                 grep -q '\"statisticsMessages\":$total' '$TMP/check.json'"
    check "  with the same count per topic as bag info" bash -c "
        while read -r t n; do grep -q \"\\\"\$t\\\":\$n[,}]\" '$TMP/check.json' || { echo \"\$t \$n\"; exit 1; }; done < '$TMP/counts.txt'"
    check "  omgidl schemas named by type, cdr channels with the partition" \
        bash -c "grep -q '\"tritonz::msg::PropulsionStatus\":{\"encoding\":\"omgidl\"' '$TMP/check.json' &&
                 grep -q '\"topic\":\"propulsion/status\",\"messageEncoding\":\"cdr\",\"schema\":\"tritonz::msg::PropulsionStatus\",\"metadata\":{\"partition\":\"tritonz/rec$$\",\"qos_class\":\"state\"' '$TMP/check.json'"
    # What Foxglove does with the file: each channel's omgidl schema parsed and every message
    # decoded from its CDR by Foxglove's own libraries.
    topics_obj=$(grep -oE '"topics":\{[^}]*\}' "$TMP/check.json" | sed 's/^"topics"//')
    decoded_obj=$(grep -oE '"decoded":\{[^}]*\}' "$TMP/check.json" | sed 's/^"decoded"//')
    last_status=$(tail -1 "$TMP/status.jsonl" | grep -oE '"seq":[0-9]+' | head -1 | cut -d: -f2)
    check "  Foxglove's omgidl parser and CDR deserializer decode every message, none refused" \
        bash -c "grep -q '\"decodeErrors\":\[\]' '$TMP/check.json' && test -n '$topics_obj' && test '$topics_obj' = '$decoded_obj'"
    check "  and read the same values: the last status decoded is seq $last_status, as bag export says" \
        bash -c "grep -oE '\"lastSeq\":\{[^}]*\}' '$TMP/check.json' | grep -q '\"propulsion/status\":$last_status[,}]'"
else
    check "tools/mcap-check is installed (tools/install-deps.sh installs it)" false
fi

# Play: never into the live vehicle; into another one it shows the same status sequence.
"$CLI" play "$TMP/dive.mcap" 2> "$TMP/live.err"; rc=$?
check "play into the live vehicle: refused, naming it" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/live.err') -eq 1 && grep -q \"vehicle 'rec$$' is live (.*propulsion.*)\" '$TMP/live.err'"
env -u TRITONZ_VEHICLE "$CLI" play "$TMP/dive.mcap" 2> "$TMP/live2.err"; rc=$?
check "  also when it is the recording's own vehicle by default" bash -c "test $rc -eq 1 && grep -q 'is live' '$TMP/live2.err'"
"$CLI" play "$TMP/dive.mcap" --topics pilot/command 2> "$TMP/cmd.err"; rc=$?
check "a pilot topic needs --commands" bash -c "test $rc -eq 1 && grep -q 'pilot/command is a pilot.s topic: it is played only with --commands' '$TMP/cmd.err'"
TRITONZ_VEHICLE=replay$$ "$CLI" topic echo propulsion/status --json > "$TMP/replayed.json" 2>&1 &
echo_pid=$!
pids+=($echo_pid)
sleep 1
"$CLI" play "$TMP/dive.mcap" --vehicle replay$$ > "$TMP/play.log" 2>&1; rc=$?
sleep 0.5
kill "$echo_pid"
status_seq < "$TMP/status.jsonl" > "$TMP/recorded.seq"
status_seq < "$TMP/replayed.json" > "$TMP/replayed.seq"
check "play into vehicle replay$$: the same $(wc -l < "$TMP/recorded.seq") status samples in the same order" \
    bash -c "test $rc -eq 0 && test -s '$TMP/recorded.seq' && diff '$TMP/recorded.seq' '$TMP/replayed.seq' > /dev/null"
check "  played as if live: stamped when played" bash -c "
    now=\$(date +%s%N); tail -1 '$TMP/replayed.json' | grep -oE '\"stamp_ns\":[0-9]+' | head -1 | cut -d: -f2 |
        awk -v now=\$now '{ exit !(now - \$1 < 5e9) }'"

# --commands into a propulsion that is not the simulator's: refused.
mkfifo "$TMP/board.in"
TRITONZ_VEHICLE=hw$$ "$CLI" mcu-emulator --device "$TMP/board" < "$TMP/board.in" > "$TMP/board.log" 2>&1 &
pids+=($!)
exec 8> "$TMP/board.in"
eventually 5 test -e "$TMP/board"
sed "s|  device: /dev/ttyACM0|  device: $TMP/board|; s|^frame_file: frame.yaml|frame_file: $DEPLOY/config/frame.yaml|" \
    "$DEPLOY/config/propulsion.yaml" > "$TMP/propulsion-mcu.yaml"
TRITONZ_VEHICLE=hw$$ "$PROP" --config "$TMP/propulsion-mcu.yaml" --backend mcu > "$TMP/prop-hw.log" 2>&1 &
pids+=($!)
eventually 10 bash -c "TRITONZ_VEHICLE=hw$$ '$CLI' topic echo propulsion/status --once --timeout 1 | grep -q 'backend: mcu'"
"$CLI" play "$TMP/dive.mcap" --vehicle hw$$ --commands 2> "$TMP/hw.err"; rc=$?
check "play --commands into a propulsion on the I/O board: refused, naming its backend" \
    bash -c "test $rc -eq 1 && grep -q \"a propulsion on vehicle 'hw$$' runs the 'mcu' backend\" '$TMP/hw.err'"
"$CLI" play "$TMP/dive.mcap" --vehicle nobody$$ --commands 2> "$TMP/none.err"; rc=$?
check "  and into a vehicle with no propulsion" bash -c "test $rc -eq 1 && grep -q 'none answers' '$TMP/none.err'"
# Into the simulated vehicle: the recorded pilot's commands drive its propulsion again.
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
"$CLI" topic echo pilot/command --json > "$TMP/played-commands.json" 2>&1 &
pids+=($!)
"$CLI" play "$TMP/dive.mcap" --commands --end 12 > "$TMP/commands.log" 2>&1; rc=$?
check "play --commands into the sim propulsion: played" bash -c "test $rc -eq 0 && grep -q '^played [1-9][0-9]* messages' '$TMP/commands.log'"
check "  the recorded surge reached the wire again" grep -q '"surge":0.6' "$TMP/played-commands.json"

# A file cut short (a power loss): read back to its last complete chunk, and repaired.
size=$(stat -c %s "$TMP/dive.mcap")
head -c $((size * 6 / 10)) "$TMP/dive.mcap" > "$TMP/cut.mcap"
"$CLI" bag info "$TMP/cut.mcap" > "$TMP/cut.txt" 2>&1; rc=$?
cut_n=$(awk '/^messages:/ { print $2 }' "$TMP/cut.txt")
full_n=$(awk '/^messages:/ { print $2 }' "$TMP/info.txt")
check "bag info on a cut file: says it was cut, $cut_n of $full_n messages read back" \
    bash -c "test $rc -eq 0 && grep -q '^summary:   none: the file was cut' '$TMP/cut.txt' && test '$cut_n' -gt 0 && test '$cut_n' -lt '$full_n'"
"$CLI" bag repair "$TMP/cut.mcap" -o "$TMP/fixed.mcap" > "$TMP/repair.log" 2>&1
"$CLI" bag info "$TMP/fixed.mcap" > "$TMP/fixed.txt" 2>&1
check "  bag repair writes it with a summary and the same $cut_n messages" \
    bash -c "grep -q '^summary:   yes' '$TMP/fixed.txt' && grep -q '^messages:  $cut_n in' '$TMP/fixed.txt'"
"$CLI" bag info /etc/hostname 2> "$TMP/notmcap.err"; rc=$?
check "bag info on a file that is not MCAP: exit 1, one line" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/notmcap.err') -eq 1 && grep -q 'not an MCAP file' '$TMP/notmcap.err'"
"$CLI" bag export "$TMP/dive.mcap" --topic no/such 2> "$TMP/notopic.err"; rc=$?
check "bag export of a topic not in the file: exit 1, naming those that are" \
    bash -c "test $rc -eq 1 && grep -q \"no topic 'no/such' in .*; it holds: .*propulsion/status\" '$TMP/notopic.err'"

# tritonz-recorder: split by size, the floor kept, a kill -9 leaves a readable file.
sed "s|^split_size_mb: .*|split_size_mb: 1|; s|^free_space_floor_mb: .*|free_space_floor_mb: 1|" \
    "$TMP/recorder-normal.yaml" > "$TMP/recorder.yaml"
"$REC" --config "$TMP/recorder.yaml" --directory "$TMP/dives" > "$TMP/recorder.log" 2>&1 &
rec_pid=$!
pids+=($rec_pid)
check "tritonz-recorder splits by size: a second dive file within 15 s" \
    eventually 15 bash -c "test \$(ls '$TMP/dives' | grep -c '^dive-.*\.mcap$') -ge 2"
check "  its health says what it records" \
    eventually 8 bash -c "recorder_health | grep -q 'recording dive-'"
kill -9 "$rec_pid"; wait "$rec_pid" 2>/dev/null
last=$(ls "$TMP/dives"/dive-*.mcap | sort | tail -1)
first=$(ls "$TMP/dives"/dive-*.mcap | sort | head -1)
"$CLI" bag info "$first" > "$TMP/first.txt" 2>&1
"$CLI" bag info "$last" > "$TMP/last.txt" 2>&1; rc=$?
check "  a full file has its summary; the one cut by kill -9 reads back to its last chunk" \
    bash -c "grep -q '^summary:   yes' '$TMP/first.txt' && test $rc -eq 0 && grep -q '^summary:   none' '$TMP/last.txt'"
touch "$TMP/dives/dive-20200101-000000.mcap" "$TMP/dives/dive-20200102-000000.mcap"
sed "s|^free_space_floor_mb: .*|free_space_floor_mb: 5000000|" "$TMP/recorder-normal.yaml" > "$TMP/floor.yaml"
"$REC" --config "$TMP/floor.yaml" --directory "$TMP/dives" > "$TMP/floor.log" 2>&1 &
rec_pid=$!
pids+=($rec_pid)
check "below the free-space floor: the oldest dives removed, then recording stops with health DEGRADED" \
    eventually 10 bash -c "grep -q 'removed the oldest dive $TMP/dives/dive-20200101-000000.mcap' '$TMP/floor.log' &&
        recorder_health | grep -q 'HEALTH_DEGRADED.*not recording: free space'"
check "  and keeps running" kill -0 "$rec_pid"
kill "$rec_pid"; wait "$rec_pid" 2>/dev/null  # one recorder per vehicle: the next would yield to it

# A full disk: recording stops with health DEGRADED saying why, and the file still closes with its
# summary (the chunk that did not fit is dropped, which makes room for it).
mkdir -p "$TMP/full"
if mount -t tmpfs -o size=3m tmpfs "$TMP/full" 2>/dev/null; then
    cleanup_hooks+=("umount '$TMP/full'")
    sed "s|^free_space_floor_mb: .*|free_space_floor_mb: 0|" "$TMP/recorder-normal.yaml" > "$TMP/full.yaml"
    "$REC" --config "$TMP/full.yaml" --directory "$TMP/full" > "$TMP/full.log" 2>&1 &
    rec_pid=$!
    pids+=($rec_pid)
    check "a full disk (3 MB): recording stops with health DEGRADED naming it" \
        eventually 20 bash -c "recorder_health | grep -q 'HEALTH_DEGRADED.*not recording: cannot write .*No space left on device'"
    full=$(ls "$TMP/full"/dive-*.mcap 2>/dev/null | head -1)
    "$CLI" bag info "$full" > "$TMP/full-info.txt" 2>&1
    check "  the file it was writing closed with its summary ($(awk '/^messages:/ { print $2 }' "$TMP/full-info.txt") messages)" \
        bash -c "grep -q '^summary:   yes' '$TMP/full-info.txt' && awk '/^messages:/ { exit !(\$2 > 100) }' '$TMP/full-info.txt'"
    check "  and the recorder keeps running" kill -0 "$rec_pid"
else
    check "a tmpfs for the full-disk case (mount needs root)" false
fi
finish
