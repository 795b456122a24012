#!/usr/bin/env bash
# System tier, in sim: flying from a gamepad. `tritonz teleop --gamepad` reads SDL's virtual pad
# (SDL_JoystickAttachVirtualEx, driven from a FIFO) through SDL's GameController API, as it reads
# a real one: a half stick gives the shaped, proportional command on the wire and the thrust that
# follows; unplugging stops the commands and propulsion is neutral at its 0.5 s pilot timeout; a
# pad plugged in with a stick held neither drives nor arms. Then the web page in headless
# Chromium with a scripted pad (navigator.getGamepads replaced before the page loads): the same
# half stick, the same loss.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
CDP=$BUILD/tools/browser/tritonz-cdp
export TRITONZ_VEHICLE=pad$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

command_now() { "$CLI" topic echo pilot/command --json --once --timeout 1; }  # 20 Hz while anything sends
status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
thrusters() { "$CLI" topic echo propulsion/thrusters --json --once --timeout 3; }
# The default mapping's surge at half stick: dead band 0.08, expo 0.3.
half=$(awk 'BEGIN { x = (0.5 - 0.08) / 0.92; printf "%.4f", 0.7 * x + 0.3 * x * x * x }')
near() { awk -v a="$1" -v b="$2" -v tol="${3:-0.002}" 'BEGIN { d = a - b; exit !(d < tol && d > -tol) }'; }
# stop_and_neutral T0_NS COMMANDS.jsonl THRUSTERS.jsonl: "STOP NEUTRAL" in ms: the last pilot
# command's source stamp after T0, and from it the first sample with every thruster at 1500 us
# (propulsion's clock and ours are this host's). Timed from the last command, not from the shell,
# so a loaded machine's scheduling moves both ends alike.
stop_and_neutral() {
    local last
    last=$(grep -oE '"stamp_ns":[0-9]+' "$2" | cut -d: -f2 | sort -n | tail -1)
    grep -oE '"stamp_ns":[0-9]+|"pwm_us":[0-9]+' "$3" |
        awk -F: -v t0="$1" -v last="$last" '
            function judge() { if (s > last && n && !found) { found = 1; printf "%.0f %.0f", (last - t0) / 1e6, (s - last) / 1e6 } }
            /stamp_ns/ { judge(); s = $2; n = 1; next }
            { if ($2 != 1500) n = 0 }
            END { judge() }'
}
export CLI half
export -f command_now status thrusters json_field near

# The mapping: shown as a file to start from, read back, a mistake named in one line.
"$CLI" teleop --show-mapping > "$TMP/mapping.yaml" 2>&1
check "teleop --show-mapping prints the built-in layout as a gamepad.yaml" \
    bash -c "grep -q '^  surge: {axis: righty, invert: true, deadband: 0.08, expo: 0.3}' '$TMP/mapping.yaml' && grep -q '^  arm: start' '$TMP/mapping.yaml'"
sed 's/^  yaw: {axis: leftx,/  yaw: {axis: lefx,/' "$TMP/mapping.yaml" > "$TMP/broken.yaml"
"$CLI" teleop --gamepad --mapping "$TMP/broken.yaml" > "$TMP/broken.out" 2>&1 < /dev/null; rc=$?
check "a broken mapping: exit 1, one line naming the file, line and key" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/broken.out') -eq 1 && grep -q 'broken.yaml:[0-9]*.*axes.yaw.axis' '$TMP/broken.out'" ||
    cat "$TMP/broken.out"

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)

# The virtual pad's script: a FIFO this shell holds open (read-write, so neither side blocks).
mkfifo "$TMP/pad"
exec 7<> "$TMP/pad"
pad() { printf '%b' "$1" >&7; }
sock=pad$$
cleanup_hooks+=("tmux -L $sock kill-server 2>/dev/null")
tmux -f /dev/null -L "$sock" new-session -d -s teleop -x 400 -y 40 \
    env TRITONZ_DOMAIN="$TRITONZ_DOMAIN" TRITONZ_VEHICLE="$TRITONZ_VEHICLE" "$CLI" teleop --gamepad "TritonZ virtual" --virtual-pad "$TMP/pad"
screen() { tmux -L "$sock" capture-pane -p -t teleop -S -40 2>&1; }
status_line() { screen | grep -v '^$' | tail -1; }
export -f screen status_line
export sock
check "teleop --gamepad opens SDL's virtual pad" eventually 15 bash -c "screen | grep -q 'gamepad: TritonZ virtual pad (index [0-9]*): centre the sticks to drive'" ||
    { screen; give_up "teleop did not open the pad"; }
check "  centred, it drives (neutral on the wire, gain 0.5)" \
    eventually 10 bash -c "status_line | grep -q '| pad surge +0.00 sway +0.00 heave +0.00 yaw +0.00 |' &&
                           c=\$(command_now) && near \$(json_field surge <<< \"\$c\") 0 && near \$(json_field gain <<< \"\$c\") 0.5" ||
    status_line

# Plugged in with the stick held forward: neutral, and the arm is refused.
pad 'detach\nattach\naxis righty -0.5\n'
check "a pad plugged in with the stick forward: neutral goes out, not forward" \
    eventually 5 bash -c "status_line | grep -q 'pad: centre the sticks to drive (surge +0.35' && near \$(json_field surge <<< \"\$(command_now)\") 0" ||
    status_line
sleep 0.5
check "  still neutral half a second on" bash -c "near \$(json_field surge <<< \"\$(command_now)\") 0"
pad 'button start 1\n'; sleep 0.2; pad 'button start 0\n'
check "  its start button does not arm: refused on the screen, the pad's reason" \
    eventually 5 bash -c "status_line | grep -q 'arm refused: the pad.s surge stick is off centre (-0.50); centre it first'" || status_line
check "  propulsion stays disarmed" bash -c "status | grep -q '\"armed\":false'"

pad 'axis righty 0\n'
check "centred: the pad drives" eventually 5 bash -c "status_line | grep -q '| pad surge +0.00'"
armed=false
for _ in 1 2 3 4 5; do
    pad 'button start 1\n'; sleep 0.2; pad 'button start 0\n'
    eventually 4 bash -c "status | grep -q '\"armed\":true'" && { armed=true; break; }
done
check "start arms" $armed || { status_line; give_up "the pad could not arm"; }

pad 'axis righty -0.5\n'
check "half a stick forward: surge $half on the wire (dead band, expo), gain 0.5" \
    eventually 5 bash -c "c=\$(command_now) && near \$(json_field surge <<< \"\$c\") $half && near \$(json_field gain <<< \"\$c\") 0.5" ||
    command_now
# Thrust follows it: the horizontal thrusters at surge times gain (slew-limited, so allow it to settle).
effort() { thrusters | grep -oE '"name":"h_port","effort":-?[0-9.e-]+' | grep -oE '[-0-9.e]+$'; }
export -f effort
expected_effort=$(awk -v s="$half" 'BEGIN { printf "%.4f", s * 0.5 }')
check "  and h_port's effort follows: $expected_effort" eventually 5 bash -c "near \$(effort) $expected_effort 0.01" ||
    echo "h_port effort $(effort)"
check "  the screen shows the pad's axes live" bash -c "status_line | grep -q \"| pad surge +$(printf '%.2f' "$half") sway +0.00 heave +0.00 yaw +0.00 |\"" ||
    status_line
pad 'button rightshoulder 1\n'; sleep 0.2; pad 'button rightshoulder 0\n'
check "the right shoulder steps the gain to 0.6" eventually 5 bash -c "near \$(json_field gain <<< \"\$(command_now)\") 0.6"

# Unplugged: the commands stop at once; propulsion is neutral at its pilot timeout (0.5 s).
record_wire() {  # record_wire NAME: pilot/command and propulsion/thrusters into $TMP/NAME-*.jsonl
    "$CLI" topic echo pilot/command --json > "$TMP/$1-commands.jsonl" 2>&1 &
    pids+=($!); wire_pids=($!)
    "$CLI" topic echo propulsion/thrusters --json > "$TMP/$1-thrusters.jsonl" 2>&1 &
    pids+=($!); wire_pids+=($!)
    eventually 10 bash -c "test -s '$TMP/$1-commands.jsonl' && test -s '$TMP/$1-thrusters.jsonl'"
}
# judge_loss NAME T0_NS WHO: 1.5 s after a pad lost at T0 (recorded by record_wire NAME), the
# commands stopped within a tick and propulsion went neutral at its pilot timeout.
judge_loss() {
    local stop_ms neutral_ms
    sleep 1.5
    kill "${wire_pids[@]}"; wait "${wire_pids[@]}" 2>/dev/null
    read -r stop_ms neutral_ms <<< "$(stop_and_neutral "$2" "$TMP/$1-commands.jsonl" "$TMP/$1-thrusters.jsonl")"
    check "  $3's last command ${stop_ms:-?} ms after the pad went (its next 50 ms tick; <= 300 on a loaded machine)" \
        bash -c "test -n '$stop_ms' && test '$stop_ms' -le 300"
    check "  every thruster neutral ${neutral_ms:-never} ms after that last command (the 500 ms pilot timeout and a 20 ms control tick: 480-700)" \
        bash -c "test -n '$neutral_ms' && test '$neutral_ms' -ge 480 && test '$neutral_ms' -le 700"
}
record_wire teleop
detached_ns=$(date +%s%N)
pad 'detach\n'
check "unplugged: teleop says so and sends nothing" \
    eventually 5 bash -c "screen | grep -q 'gamepad lost (unplugged): commands stopped' && status_line | grep -q 'pad: NONE, commands stopped.*NOT SENDING'" ||
    status_line
judge_loss teleop "$detached_ns" teleop
check "  propulsion names the pilot loss" eventually 5 bash -c "grep -q 'PILOT_LOSS\|pilot input lost' '$TMP/prop.log'"

# Plugged in again with the stick still forward: it drives nothing and cannot arm.
pad 'attach\naxis righty -1\n'
check "plugged in again, stick forward: neutral on the wire" \
    eventually 5 bash -c "status_line | grep -q 'pad: centre the sticks to drive' && near \$(json_field surge <<< \"\$(command_now)\") 0"
pad 'button start 1\n'; sleep 0.2; pad 'button start 0\n'
sleep 1
check "  start refused; propulsion still disarmed" \
    bash -c "screen | grep -q 'arm refused: the pad.s surge stick is off centre (-1.00)' && status | grep -q '\"armed\":false'"
tmux -L "$sock" send-keys -t teleop Escape
# Its tmux session closes as it exits, so the pane's last words may be gone before they are read.
check "Esc ends teleop --gamepad" eventually 5 bash -c "! tmux -L '$sock' has-session -t teleop 2> /dev/null"

# ---- the web page, with a scripted pad --------------------------------------------------------
if ! command -v chromium > /dev/null; then
    check "chromium is installed (tools/install-deps.sh)" false
    finish; exit
fi
PORT=$(tcp_port)
"$CLI" web --port "$PORT" > "$TMP/web.log" 2>&1 &
pids+=($!)
eventually 10 grep -q "tritonz web: http://127.0.0.1:$PORT/" "$TMP/web.log"
mapping=$(exec 8<>"/dev/tcp/127.0.0.1/$PORT"; printf 'GET /api/gamepad HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n' >&8; timeout 5 cat <&8)
check "GET /api/gamepad: teleop's mapping as JSON" grep -q '"surge":{"axis":"righty","invert":true,"deadband":0.08,"expo":0.3}' <<< "$mapping"
check "chromium answers on its DevTools pipe" start_browser || give_up "no browser"
# A standard-layout pad the test moves: window.testPad; present while window.testPadPresent.
preload="window.testPad = { id: 'Scripted pad (STANDARD GAMEPAD)', connected: true, mapping: 'standard', timestamp: 0, axes: [0, 0, 0, 0], buttons: Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 })) }; window.testPadPresent = true; Object.defineProperty(navigator, 'getGamepads', { configurable: true, value: () => [window.testPadPresent ? window.testPad : null, null, null, null] });"
answered_ok "preload $preload" > /dev/null
check "the page loads with the scripted pad" answered_ok "open http://127.0.0.1:$PORT/"
check "  the page sees the pad centred and drives from it" \
    answered_ok "wait 10 window.tritonz.pad.phase === 'driving' && !document.querySelector('#pad').hidden"
check "  its commands reach propulsion as the web source" \
    eventually 10 bash -c "status | grep -q '\"active_source\":\"PILOT_SOURCE_WEB\"'"
check "half a stick forward" answered_ok "eval window.testPad.axes[3] = -0.5"
check "  surge $half on the wire from the page, gain 0.5" \
    eventually 5 bash -c "c=\$(command_now) && grep -q '\"source\":\"PILOT_SOURCE_WEB\"' <<< \"\$c\" && near \$(json_field surge <<< \"\$c\") $half && near \$(json_field gain <<< \"\$c\") 0.5" ||
    command_now
check "  the page shows the pad's axes" answered_ok "wait 3 document.querySelector('#pad').textContent === 'pad surge +$(printf '%.2f' "$half") sway +0.00 heave +0.00 yaw +0.00'"
# Checks made of several steps: each step must pass.
steps() { local s; for s in "$@"; do answered_ok "$s" || return 1; done; }
check "  arm refused on the page while the stick is off centre" \
    steps "click #arm" "wait 3 document.querySelector('#answer').textContent === \"arm refused: the pad's surge stick is off centre; centre it first\""
check "  and propulsion stays disarmed" bash -c "sleep 0.5; status | grep -q '\"armed\":false'"
answered_ok "eval window.testPad.axes[3] = 0" > /dev/null
armed=false
for _ in 1 2 3 4 5; do
    answered_ok "click #arm" > /dev/null
    eventually 4 bash -c "status | grep -q '\"armed\":true'" && { armed=true; break; }
done
check "centred, the page's Arm arms" $armed || { ask "eval document.querySelector('#answer').textContent"; give_up "the page could not arm"; }
answered_ok "eval window.testPad.axes[3] = -0.5" > /dev/null
check "  half a stick: h_port's effort $expected_effort" eventually 5 bash -c "near \$(effort) $expected_effort 0.01" ||
    echo "h_port effort $(effort)"
record_wire web
gone_ns=$(date +%s%N)
check "the pad disappears from the page" answered_ok "eval window.testPadPresent = false"
judge_loss web "$gone_ns" "the page"
check "  the page says the pad is lost" answered_ok "wait 3 document.querySelector('#pad').textContent === 'pad: LOST, commands stopped'"
check "  and sends nothing more" answered_ok "wait 3 (async () => { const a = window.tritonz.commandsSent; await new Promise(r => setTimeout(r, 500)); return window.tritonz.commandsSent === a; })()"
back_neutral() {
    answered_ok "eval window.testPadPresent = true" &&
        eventually 5 bash -c "c=\$(command_now) && grep -q '\"source\":\"PILOT_SOURCE_WEB\"' <<< \"\$c\" && near \$(json_field surge <<< \"\$c\") 0" &&
        answered_ok "wait 3 document.querySelector('#pad').textContent.startsWith('pad: centre the sticks to drive')"
}
check "the pad back with the stick still forward: neutral from the page, waiting for centred sticks" back_neutral
check "  a NaN on an axis: the page ignores the pad and sends nothing" \
    steps "eval window.testPad.axes[0] = NaN" \
          "wait 3 document.querySelector('#pad').textContent === 'pad: IGNORED (invalid values), commands stopped'" \
          "wait 3 (async () => { const a = window.tritonz.commandsSent; await new Promise(r => setTimeout(r, 500)); return window.tritonz.commandsSent === a; })()"
check "  valid and centred again: it drives" \
    steps "eval (window.testPad.axes = [0, 0, 0, 0], true)" "wait 3 window.tritonz.pad.phase === 'driving'"
check "  a pad in another layout is ignored, not misread" \
    steps "eval (window.testPad.mapping = '', true)" "wait 3 window.tritonz.pad.phase === 'ignored' && document.querySelector('#pad').title.includes('standard layout')"
ask "quit" > /dev/null
finish
