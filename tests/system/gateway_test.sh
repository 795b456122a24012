#!/usr/bin/env bash
# System tier, in sim, with the handheld emulator on a pseudo-terminal: tritonz-sim, -propulsion,
# -sensing and -gateway. The handheld arms and drives forward and the simulated vehicle moves;
# an arm refused is told on the LCD; a reboot of the handheld (a new boot id, its count from 1)
# is a fresh start at once, with no button held through it taken as a press and the gain back at
# 0.5; it falls silent and propulsion fails safe (the gateway sends nothing meanwhile); the topside's
# teleop (in tmux) takes over by ownership and the handheld gets control back when the topside stops; the LCD
# shows what sensing publishes; unplugging the radio and plugging it back resumes control;
# corrupt frames are counted, never acted on.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
GATE=$BUILD/gateway/tritonz-gateway
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=gateway$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
field() { status | json_field "$1"; }
# Effort of the port horizontal thruster (+ forward for surge).
h_port() { "$CLI" topic echo propulsion/thrusters --json --once --timeout 3 | grep -oE '"name":"h_port","effort":-?[0-9.e+-]+' | sed 's/.*"effort"://'; }
north() { "$CLI" topic echo sim/ground_truth --json --once --timeout 3 | json_field north_m; }
link() { "$CLI" topic echo gateway/link --json --once --timeout 3; }
say() { ( echo "$1" >&7 ) 2>/dev/null || echo "    (the handheld emulator is gone: '$1' not sent)"; }  # a command to the handheld (a dead one must not end this script by SIGPIPE)
positive() { awk -v v="$("$@")" 'BEGIN { exit !(v > 0.2) }'; }
negative() { awk -v v="$("$@")" 'BEGIN { exit !(v < -0.2) }'; }
neutral() { awk -v v="$("$@")" 'BEGIN { exit !(v == 0) }'; }
source_is() { field active_source | grep -q "$1"; }
# `bash -c` checks use them too.
export CLI
export -f status field h_port north link json_field

# A broken button map: one line naming the key, exit 1.
sed 's/^  back: 1$/  back: 0/' "$(dirname "$0")/../../deploy/config/gateway.yaml" > "$TMP/bad-gateway.yaml"
"$GATE" --config "$TMP/bad-gateway.yaml" 2> "$TMP/bad.err"; rc=$?
check "gateway with two actions on one button: exit 1 naming the key" \
    bash -c "test $rc -eq 1 && grep -q 'buttons.back: button 0 is already forward' '$TMP/bad.err'"

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
"$SENS" > "$TMP/sensing.log" 2>&1 &
pids+=($!)
# The gateway first, with no radio yet: it says so once and keeps running.
"$GATE" --device "$TMP/radio" > "$TMP/gateway.log" 2>&1 &
gate_pid=$!
pids+=($gate_pid)
sleep 2
check "gateway without its radio keeps running and says so once" \
    bash -c "kill -0 $gate_pid && test \$(grep -c 'radio bridge unavailable' '$TMP/gateway.log') -eq 1"
check "tritonz status: a handheld never heard is NEVER HEARD, with no RSSI" \
    eventually 6 bash -c "'$CLI' status --once | grep -E '^handheld ' | grep 'NEVER HEARD' | grep -qv rssi"

"$CLI" topic echo pilot/command --json > "$TMP/commands.json" 2>&1 &
pids+=($!)
"$CLI" topic echo gateway/link --json > "$TMP/links.json" 2>&1 &
pids+=($!)
"$CLI" topic echo propulsion/thrusters --json --max-rate 20 > "$TMP/thrusters.json" 2>&1 &
pids+=($!)
"$CLI" topic echo propulsion/status --json > "$TMP/status.json" 2>&1 &
pids+=($!)
mkfifo "$TMP/hh.in"
"$CLI" handheld --device "$TMP/radio" --script - < "$TMP/hh.in" > "$TMP/handheld.log" 2>&1 &
pids+=($!)
exec 7> "$TMP/hh.in"
check "the gateway opens the radio when it appears" eventually 5 grep -q "radio bridge on $TMP/radio" "$TMP/gateway.log"

# A button already down when the gateway first hears the handheld is not a press (it may have
# been held across an outage), so the handheld is heard first.
check "the gateway hears the handheld (gateway/link connected)" eventually 5 bash -c "link | grep -q '\"connected\":true'"
# And propulsion hears the gateway: its commands are what propulsion follows (disarmed or not).
check "propulsion hears the handheld's commands" eventually 10 source_is PILOT_SOURCE_HANDHELD
# An arm with forward held is refused (not centred): the LCD says why, with its notice flag.
say "press forward"
say "tap arm"
check "a refused handheld arm: the LCD shows the reason" \
    eventually 5 bash -c "grep -F 'lcd |pilot input is  |not centred     |' '$TMP/handheld.log' | grep -q 'notice=1'"
# The LCD's newest line, whichever page: a live line again once the notice is gone (seconds after
# the tap, whose 0.3 s press is then long over; with the newest environment-page line instead,
# one from before the notice passed at once, and the next tap merged into this one's press).
check "  and then the live lines again" \
    eventually 6 bash -c "grep '^lcd ' '$TMP/handheld.log' | tail -1 | grep -qE '^lcd \|(T.. H.. B.. G0.5|D *-?[0-9]+\.[0-9]{2}m  HDG [0-9]{3})\|DISARM  HND L'"
say "release all"
# A tap in the frame after a silence of the radio (0.3 s without a frame: beside two CPU hogs the
# emulator or the gateway can stall that long) is not a press, by design, and the gateway logs
# "first frame after a silence". Only then is the tap made again, at most twice.
armed_by_tap() {
    local silences taps
    for taps in 1 2 3; do
        silences=$(grep -c 'first frame after a silence' "$TMP/gateway.log")
        say "tap arm"
        eventually 5 bash -c "status | grep -q '\"armed\":true'" && return 0
        [ "$(grep -c 'first frame after a silence' "$TMP/gateway.log")" -gt "$silences" ] || return 1
        echo "    (the radio fell silent during the tap: the gateway logged it; tapping again)"
    done
    return 1
}
check "handheld arm: armed by the gateway" armed_by_tap || {
    grep -E "arm|failsafe|pilot" "$TMP/prop.log" | tail -8
    grep -E "^lcd " "$TMP/handheld.log" | uniq | tail -6
    give_up "the rest drives an armed vehicle"
}
check "  propulsion/status names who armed it: the gateway's participant" bash -c "status | grep -q '\"armed_state_by\":\"tritonz-gateway\"'"
n0=$(north)
say "press forward"
check "handheld forward: thrusters driven forward" eventually 3 positive h_port
sleep 3
n1=$(north)
check "  and the simulated vehicle moves north (${n0} -> ${n1} m)" awk -v a="$n0" -v b="$n1" 'BEGIN { exit !(b - a > 0.05) }'

# LCD: the gateway lays out what sensing publishes (hull air and humidity of the simulator).
env_json=$("$CLI" topic echo sensing/environment --json --once --timeout 3)
temp=$(echo "$env_json" | json_field temperature_c)
hum=$(echo "$env_json" | json_field humidity_pct)
# Line 1 takes turns with depth and heading (sensing has both here): the environment's page.
lcd=$(grep '^lcd |T' "$TMP/handheld.log" | tail -1)
# The hull warms slowly in the simulator: the LCD may be one 2 Hz update behind the sample.
lcd_t=$(echo "$lcd" | sed -E 's/^lcd \|T *(-?[0-9]+) H *([0-9]+) B.*/\1/')
lcd_h=$(echo "$lcd" | sed -E 's/^lcd \|T *(-?[0-9]+) H *([0-9]+) B.*/\2/')
check "LCD line 1 shows sensing's hull air ${temp} C and ${hum} % in whole units, and the gain (${lcd})" \
    awk -v t="$temp" -v h="$hum" -v lt="$lcd_t" -v lh="$lcd_h" -v l="$lcd" \
        'BEGIN { exit !(lt - t <= 0.7 && t - lt <= 0.7 && lh - h <= 1 && h - lh <= 1 && index(l, " G0.5|") > 0) }'
check "LCD line 2: armed, the handheld in control, link quality" bash -c "echo '$lcd' | grep -qE '\|ARMED   HND L *[0-9]+\| armed=1 handheld_in_control=1'"
nav_page() { grep -E '^lcd \|D +-?[0-9]+\.[0-9]{2}m  HDG [0-9]{3}\|' "$TMP/handheld.log" | tail -1; }
check "LCD line 1's other page: depth and heading ($(nav_page | cut -c5-21))" eventually 5 bash -c "grep -qE '^lcd \|D +-?[0-9]+\.[0-9]{2}m  HDG [0-9]{3}\|' '$TMP/handheld.log'"
# The handheld's hold buttons (gateway.yaml: depth_hold 14, heading_hold 15) toggle their axis.
say "tap depth_hold"
check "the handheld's depth hold button: DEPTH_HOLD" eventually 5 bash -c "status | grep -q '\"mode\":\"VEHICLE_MODE_DEPTH_HOLD\"'"
check "  the LCD names it" eventually 5 bash -c "grep '^lcd ' '$TMP/handheld.log' | tail -1 | grep -qE '\|ARM DH  HND L'"
say "tap heading_hold"
check "  heading hold as well: STABILIZE" eventually 5 bash -c "status | grep -q '\"mode\":\"VEHICLE_MODE_STABILIZE\"'"
say "tap depth_hold"
check "  depth hold off: HEADING_HOLD" eventually 5 bash -c "status | grep -q '\"mode\":\"VEHICLE_MODE_HEADING_HOLD\"'"
say "tap heading_hold"
check "  both off again: MANUAL" eventually 5 bash -c "status | grep -q '\"mode\":\"VEHICLE_MODE_MANUAL\"'"
check "tritonz status shows the handheld link" eventually 6 bash -c "'$CLI' status --once | grep -qE '^handheld +connected  loss [0-9]+ %  rssi -55 dBm'"

# outage_gap SINCE_NS: sets gap_from, gap_to (ns) and gap (s) to the longest gap between the
# handheld's commands on the wire after SINCE_NS.
outage_gap() {
    read -r gap_from gap_to < <(grep -F '"source":"PILOT_SOURCE_HANDHELD"' "$TMP/commands.json" |
        grep -oE '"stamp_ns":[0-9]+' | cut -d: -f2 |
        awk -v since="$1" '{ if (p && $1 > since && $1 - p > g) { g = $1 - p; a = p; b = $1 } p = $1 } END { if (a == "") print 0, 0; else print a, b }')
    gap=$(awk -v a="$gap_from" -v b="$gap_to" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')
}
in_gap() {  # in_gap FILE: the lines whose stamp is from 0.7 s into the gap to its end
    awk -v a="$gap_from" -v b="$gap_to" '{ if (match($0, /"stamp_ns":[0-9]+/)) { t = substr($0, RSTART + 11, RLENGTH - 11) + 0;
        if (t > a + 0.7e9 && t < b) print } }' "$1"
}
neutral_in_gap() {
    n=$(in_gap "$TMP/thrusters.json" | wc -l)
    driven=$(in_gap "$TMP/thrusters.json" | grep -cE '"effort":-?0?\.[0-9]*[1-9]|"effort":-?[1-9]')
    test "$n" -ge 5 -a "$driven" -eq 0
}
# Reboots (PROTOCOL.md's boot id). The second comes 2 s (40 frames) after the first: counting
# from 1 again, its frames are about 40 behind the newest, which the sequence alone calls old
# (ignored for 2 s more). It is off for 1 s and comes back with disarm held (a baseline, not a
# press: still armed) and forward held (driving at once), its gain back at 0.5 after a step up.
say "tap gain_up"
check "gain up: the LCD shows G0.6" eventually 3 bash -c "grep '^lcd |T' '$TMP/handheld.log' | tail -1 | grep -q ' G0.6|'"
say "reboot 0.2"
check "a handheld reboot is recognised by its boot id" eventually 3 grep -q 'the handheld rebooted (new boot id)' "$TMP/gateway.log"
reboot_from=$(date +%s%N)
say "wait 2"
say "reboot 1"
say "press disarm"
check "  the second reboot, 40 frames later, too" eventually 6 bash -c "test \$(link | json_field handheld_reboots) -eq 2"
check "  and the handheld drives again (forward held through it)" eventually 2 positive h_port
outage_gap "$reboot_from"
check "  its commands stop for the reboot only: longest gap ${gap} s (off for 1 s)" awk -v g="$gap" 'BEGIN { exit !(g >= 0.9 && g < 1.5) }'
check "  none of its frames ignored as old" test "$(link | json_field old_frames)" -eq 0
check "  disarm held through the reboot is not a press: still armed" bash -c "status | grep -q '\"armed\":true'"
check "  the gain is back at 0.5 on the LCD" eventually 3 bash -c "grep '^lcd |T' '$TMP/handheld.log' | tail -1 | grep -q ' G0.5|'"
say "release disarm"

# Silence (2 s; the disarm timeout is 3 s). Judged from what was recorded on the wire: the
# handheld's commands have one gap of the silence's length (the gateway invented nothing to
# cover it), and from 0.7 s into that gap (propulsion's pilot timeout is 0.5 s) every thruster
# sample is neutral and every status names pilot loss.
silent_from=$(date +%s%N)
say "silent 2"
sleep 2.2
check "handheld back (forward still held): driven again" eventually 3 positive h_port
outage_gap "$silent_from"
check "  no handheld command on the wire for the silence (longest gap ${gap} s)" awk -v g="$gap" 'BEGIN { exit !(g >= 1.8 && g < 2.6) }'
check "  thrusters neutral through the silence" neutral_in_gap
echo "     ($n thruster samples from 0.7 s into the gap, $driven driven)"
n=$(in_gap "$TMP/status.json" | wc -l)
loss=$(in_gap "$TMP/status.json" | grep -c '"failsafe_reason":"FAILSAFE_PILOT_LOSS"')
check "  failsafe pilot loss through the silence ($loss of $n status samples)" test "$n" -ge 3 -a "$loss" -eq "$n"
check "  gateway/link showed the handheld disconnected (after it was connected)" \
    awk '/"connected":true/ { c = 1 } /"connected":false/ && c { found = 1 } END { exit !found }' "$TMP/links.json"

# The topside's teleop (strength 40 > 10), driven through tmux, overrides by ownership: 's' held
# (auto-repeat, every 0.1 s) is surge back. Quitting teleop hands control back to the handheld.
# teleop is started as an argument vector, not a shell string: tmux runs a string with the
# user's login shell, and where that is nologin (a CI account) the pane dies at once, silently.
sock=gateway$$
cleanup_hooks+=("tmux -L $sock kill-server 2>/dev/null")
tmux -f /dev/null -L "$sock" new-session -d -s teleop -x 220 -y 20 \
    env TRITONZ_DOMAIN="$TRITONZ_DOMAIN" TRITONZ_VEHICLE="$TRITONZ_VEHICLE" "$CLI" teleop
teleop_screen() { tmux -L "$sock" capture-pane -p -t teleop 2>&1; }
show_teleop() { echo "     teleop's screen:"; teleop_screen | grep -v '^$' | sed 's/^/       | /'; }
check "teleop runs in tmux and shows propulsion's status" \
    eventually 10 bash -c "tmux -L '$sock' capture-pane -p -t teleop | grep -q 'in control:'" || show_teleop
check "  depth and heading beside it" \
    eventually 3 bash -c "tmux -L '$sock' capture-pane -p -t teleop | grep -qE '\| depth -?[0-9]+\.[0-9]{2} m hdg [0-9]{3} \|'" || show_teleop
check "  and who armed it, since teleop did not" \
    eventually 3 bash -c "tmux -L '$sock' capture-pane -p -t teleop | grep -q '(armed by tritonz-gateway)'" || show_teleop
(while :; do tmux -L "$sock" send-keys -t teleop s 2>/dev/null; sleep 0.1; done) &
keys=$!
pids+=($keys)
check "topside teleop takes over: thrusters reverse" eventually 5 negative h_port || show_teleop
check "  and the topside is in control" source_is PILOT_SOURCE_TOPSIDE
check "  the LCD says who drives" eventually 3 bash -c "grep '^lcd ' '$TMP/handheld.log' | tail -1 | grep -q ' TOP L'"
# Only the pilot in control arms (ArduSub's rule); anyone disarms.
say "tap arm"
check "the handheld's arm while teleop drives is refused: the LCD says another pilot is in control" \
    eventually 5 bash -c "grep -F 'lcd |another pilot is|in control:     |' '$TMP/handheld.log' | grep -q 'notice=1'"
check "  status gives teleop as the pilot in control" \
    bash -c "status | grep -qF '\"last_refusal\":\"another pilot is in control: TOPSIDE '\\''tritonz-teleop'\\'' (strength 40); arm from it\"'"
say "tap disarm"
check "  the handheld's disarm is obeyed: disarming is everyone's" eventually 3 bash -c "status | grep -q '\"armed\":false'"
check "  and teleop says who disarmed" \
    eventually 3 bash -c "tmux -L '$sock' capture-pane -p -t teleop | grep -q '(disarmed by tritonz-gateway)'" || show_teleop
kill $keys
tmux -L "$sock" send-keys -t teleop Escape
check "teleop quits: the handheld is the active source again" eventually 3 source_is PILOT_SOURCE_HANDHELD
say "release all"
say "tap arm"
check "  and arms: it is in control now" eventually 5 bash -c "status | grep -q '\"armed\":true'"
say "press forward"
check "  and drives" eventually 3 positive h_port
tmux -L "$sock" kill-server 2>/dev/null

# Unplug the radio's USB (close the pty) and plug it back within propulsion's disarm timeout.
unplug_from=$(date +%s%N)
say "unplug 1"
check "unplugged: the gateway says the device went away" eventually 3 grep -q "device hung up" "$TMP/gateway.log"
check "plugged back: the gateway reopens the port" eventually 4 bash -c "test \$(grep -c 'radio bridge on' '$TMP/gateway.log') -ge 2"
check "  and the handheld drives again, still armed" eventually 3 positive h_port
outage_gap "$unplug_from"
check "  no handheld command while unplugged (gap ${gap} s), thrusters neutral meanwhile" neutral_in_gap
echo "     ($n thruster samples from 0.7 s into the gap, $driven driven)"
check "  gateway still the same process" kill -0 $gate_pid

# Corrupt frames: counted on gateway/link, never a command, the link goes on.
say "release all"
check "released: thrusters back to neutral (a real command, not a timeout)" eventually 3 neutral h_port
crc_before=$(link | json_field crc_errors)
say "corrupt 20"
say "press back"
check "corrupt frames are counted as CRC errors on gateway/link" eventually 5 bash -c "test \$(link | json_field crc_errors) -gt $crc_before"
check "  and the next good frames still drive (back)" eventually 3 negative h_port
check "  and the gateway logs them at a bounded rate" bash -c "test \$(grep -c 'frames dropped' '$TMP/gateway.log') -le 5"

# Replayed frames (old sequence numbers) carrying forward: never acted on.
say "release all"
say "press forward"
sleep 2.3
say "release all"
say "wait 0.4"
replay_from=$(date +%s%N)
say "replay 20"
sleep 1.8
in_window() {  # the thruster samples from 0.6 s to 1.2 s after the replay was asked for
    awk -v a="$replay_from" '{ if (match($0, /"stamp_ns":[0-9]+/)) { t = substr($0, RSTART + 11, RLENGTH - 11) + 0;
        if (t > a + 0.6e9 && t < a + 1.2e9) print } }' "$TMP/thrusters.json"
}
n=$(in_window | wc -l)
driven=$(in_window | grep -cE '"effort":-?0?\.[0-9]*[1-9]|"effort":-?[1-9]')
check "replayed forward frames do not drive ($n thruster samples, $driven driven)" test "$n" -ge 5 -a "$driven" -eq 0
check "  and the gateway logs them as ignored" grep -q 'replayed or late frames ignored' "$TMP/gateway.log"
check "  and counts them on gateway/link" test "$(link | json_field old_frames)" -gt 0

# A reopen of the port resets no count: gateway/link counts since the gateway started.
crc_before=$(link | json_field crc_errors)
say "unplug 0.3"
check "unplugged and plugged again" eventually 4 bash -c "test \$(grep -c 'radio bridge on' '$TMP/gateway.log') -ge 3"
check "  the CRC error count is kept across the reopen ($crc_before)" eventually 3 bash -c "link | grep -q '\"connected\":true' && test \$(link | json_field crc_errors) -ge $crc_before"

say "quit"
exec 7>&-
finish
