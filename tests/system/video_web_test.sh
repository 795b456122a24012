#!/usr/bin/env bash
# System tier, in sim: tritonz-video (sim scene) and a subscriber that saves what it receives:
# frames decode, arrive in order and stamped, detections name their frames. Then `tritonz web`
# in a real headless Chromium (Debian's chromium over its DevTools pipe, tools/browser): the page
# loads, the video updates, telemetry shows live values, a click on "Arm" reaches propulsion and
# the status shows it, and closing the page makes propulsion fail safe (its commands stop).
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
VIDEO=$BUILD/services/video/tritonz-video
CLI=$BUILD/tools/tritonz
CDP=$BUILD/tools/browser/tritonz-cdp
export TRITONZ_VEHICLE=video$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"
PORT=$(tcp_port)
status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
export CLI
export -f status json_field

# The shipped config's cpu_policy idle: every thread of the service, started after it was set.
# An idle-class process runs only when a core is free, so on a loaded machine its threads take
# seconds to appear (up to 30 s allowed). Every other tritonz-video of this test runs at
# cpu_policy normal (the shipped nice 10): beside two CPU hogs an idle-class one sent its first
# frame 15 s late and printed a missing camera after 3.5 s, as the policy intends.
TRITONZ_VEHICLE=idle$$ "$VIDEO" --config "$(dirname "$0")/../../deploy/config/video.yaml" > "$TMP/idle-video.log" 2>&1 &
idle_pid=$!
check "tritonz-video runs every thread under SCHED_IDLE (cpu_policy: idle)" bash -c "
    for _ in \$(seq 300); do [ \$(ls /proc/$idle_pid/task | wc -l) -gt 3 ] && break; sleep 0.1; done
    for t in /proc/$idle_pid/task/*; do chrt -p \${t##*/} | grep -q SCHED_IDLE || exit 1; done"
# SIGKILL, not SIGTERM: on a machine with no idle CPU (two busy loops on 2 cores) a SCHED_IDLE
# process gets almost no time, and its orderly shutdown took minutes (a run timed out here).
kill -9 $idle_pid; wait $idle_pid 2>/dev/null

# A camera that is not there: one line, health degraded, the process keeps running and retrying.
sed 's|^backend: sim .*|backend: v4l2|; s|^device: .*|device: /dev/video-not-plugged|; s|^cpu_policy: .*|cpu_policy: normal|' \
    "$(dirname "$0")/../../deploy/config/video.yaml" > "$TMP/v4l2.yaml"
"$VIDEO" --config "$TMP/v4l2.yaml" > "$TMP/v4l2.log" 2>&1 &
v4l2_pid=$!
sleep 3.5
check "missing camera: said once, still running, retrying" \
    bash -c "kill -0 $v4l2_pid && test \$(grep -c '/dev/video-not-plugged does not exist' '$TMP/v4l2.log') -eq 1"
kill $v4l2_pid; wait $v4l2_pid 2>/dev/null

"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($prop_pid)
"$SENS" > "$TMP/sensing.log" 2>&1 &
sens_pid=$!
pids+=($sens_pid)
# Adaptation at 60 %: a loaded CI machine makes real receivers' frames late, and this test must
# step the level itself (below) from a known start. cpu_policy normal: see the SCHED_IDLE check.
sed 's|^  step_down_pct: .*|  step_down_pct: 60|; s|^cpu_policy: .*|cpu_policy: normal|' \
    "$(dirname "$0")/../../deploy/config/video.yaml" > "$TMP/video.yaml"
"$VIDEO" --config "$TMP/video.yaml" > "$TMP/video.log" 2>&1 &
video_pid=$!
pids+=($video_pid)

"$CLI" topic echo video/detections --json > "$TMP/detections.json" 2>&1 &
det_pid=$!
pids+=($det_pid)
"$CLI" video save --snapshots "$TMP/frames" --every-frame --frames 60 --timeout 10 > "$TMP/save.out" 2>&1; rc=$?
cat "$TMP/save.out"
check "video save: 60 frames received, none out of order or undecodable" \
    bash -c "test $rc -eq 0 && grep -qE '^saved 60 frames .* 0 out of order, 0 undecodable' '$TMP/save.out'"
check "  each a JPEG (FF D8), named by increasing sequence, capture-stamped" bash -c "
    ls '$TMP/frames' | head -60 > '$TMP/names'
    test \$(wc -l < '$TMP/names') -eq 60 && sort -c '$TMP/names' &&
    for f in \$(cat '$TMP/names'); do
        test \"\$(head -c 2 '$TMP/frames/'\$f | od -An -tx1 | tr -d ' ')\" = ffd8 || exit 1
        ns=\${f##*-}; ns=\${ns%.jpg}; test \$ns -gt 1700000000000000000 || exit 1
    done"
check "  capture to receipt under 100 ms (median, loopback)" \
    bash -c "awk '/median/ { for (i = 1; i <= NF; i++) if (\$i == \"median\") exit !(\$(i+1) < 100) }' '$TMP/save.out'"
kill $det_pid
sleep 0.3
check "detections name a frame and find the scene's markers" \
    bash -c "grep -q '\"frame_seq\":[1-9]' '$TMP/detections.json' && grep -q '\"label\":\"aruco:7\"' '$TMP/detections.json' && grep -q '\"label\":\"orange\"' '$TMP/detections.json'"
check "tritonz status shows the camera's setting" \
    bash -c "'$CLI' status --once | grep -qE '^video +sim [0-9]+x[0-9]+ at [0-9]+ fps  quality [0-9]+  level [0-3]/3'"

# A budget below what the stream needs (quality 95, 150 kB/s, adaptation off): frames are held
# back to fit and still arrive whole. (Handing them all to the flow controller delivered none:
# each was replaced, newest-only, before its slices were out.)
sed 's|^jpeg_quality: .*|jpeg_quality: 95|; s|^budget_bytes_per_s: .*|budget_bytes_per_s: 150000|; s|^  step_down_pct: .*|  step_down_pct: 100|; s|^cpu_policy: .*|cpu_policy: normal|' \
    "$(dirname "$0")/../../deploy/config/video.yaml" > "$TMP/thin.yaml"
TRITONZ_VEHICLE=thin$$ "$VIDEO" --config "$TMP/thin.yaml" > "$TMP/thin-video.log" 2>&1 &
thin_pid=$!
# 8 s, a new receiver's discovery included (seconds beside a loaded neighbour; 4 s once saw only 2
# frames); at most the budget's worth over them, one second of slack.
TRITONZ_VEHICLE=thin$$ "$CLI" video save --snapshots "$TMP/thin" --every-frame --seconds 8 --timeout 8 > "$TMP/thin.out" 2>&1
kill $thin_pid; wait $thin_pid 2>/dev/null
cat "$TMP/thin.out"
thin_n=$(ls "$TMP/thin" 2>/dev/null | wc -l); thin_bytes=$(cat "$TMP/thin"/* 2>/dev/null | wc -c)
check "video over a thin budget: whole frames still arrive ($thin_n, >= 3), at most the budget's worth ($thin_bytes bytes in 8 s, <= 1350000)" \
    bash -c "test $thin_n -ge 3 && test $thin_bytes -le $((150000 * 9))"

# Snapshots on a key: two presses of s (from a pipe), then q.
(sleep 2; printf s; sleep 0.5; printf ' '; sleep 0.5; printf q) | "$CLI" video save --snapshots "$TMP/snaps" > "$TMP/snaps.out" 2>&1
check "video save --snapshots: one JPEG per key press" \
    bash -c "grep -q '^2 snapshots in' '$TMP/snaps.out' && test \$(ls '$TMP/snaps' | wc -l) -eq 2"
DISPLAY= WAYLAND_DISPLAY= "$CLI" video view > "$TMP/view.out" 2>&1; rc=$?
check "video view without a display: exit 1 saying so" bash -c "test $rc -eq 1 && grep -q 'needs a display' '$TMP/view.out'"

# Adaptation: a receiver that lost a third of its frames steps the quality down (once: the next
# two reports fall within the 2 s hold; three are sent because a best-effort first one may go unseen); clean
# reports for 5 s bring it back (no other receiver is running now).
setting() { "$CLI" topic echo video/setting --json --once --timeout 3; }
export -f setting
check "the configured level, before the test steps it" eventually 15 bash -c "setting | grep -q '\"level\":0'"
"$CLI" topic pub video/feedback '{receiver: lossy-test, window_ms: 1000, received: 10, lost: 30}' --wait 3 --rate 2 --count 3 > /dev/null 2>&1
check "a receiver losing frames: one level down, quality 50, the reason names it" \
    eventually 5 bash -c "setting | grep -q '\"jpeg_quality\":50' && setting | grep -q '\"level\":1' && setting | grep -q 'lossy-test lost or got late 75 %'"
"$CLI" topic pub video/feedback '{receiver: lossy-test, window_ms: 1000, received: 30, lost: 0}' --wait 3 --rate 2 --count 14 > /dev/null 2>&1
check "  frames flow again for 5 s: back to the configured setting" \
    eventually 4 bash -c "setting | grep -q '\"level\":0' && setting | grep -q '\"jpeg_quality\":80'"

# The web page in headless Chromium.
if ! command -v chromium > /dev/null; then
    check "chromium is installed (tools/install-deps.sh)" false
    finish; exit
fi
"$CLI" web --port "$PORT" > "$TMP/web.log" 2>&1 &
web_pid=$!
pids+=($web_pid)
# A second server on the same port is an error, not a twin that takes half the requests.
listening() { grep -q "tritonz web: http://127.0.0.1:$PORT/" "$TMP/web.log"; }
eventually 10 listening
"$CLI" web --port "$PORT" > "$TMP/web2.log" 2>&1 &
await_exit $! 10
check "a second tritonz web on port $PORT: exit 1, one line naming the port" \
    bash -c "[ '$rc' = 1 ] && [ \$(wc -l < '$TMP/web2.log') -eq 1 ] && grep -q 'cannot listen on 127.0.0.1:$PORT' '$TMP/web2.log'" ||
    cat "$TMP/web2.log"
check "chromium answers on its DevTools pipe" start_browser || { finish; exit; }
sleep 0.5
check "the page loads" answered_ok "open http://127.0.0.1:$PORT/"
check "  its title and controls are there" answered_ok "wait 10 document.title === 'TritonZ pilot' && document.querySelector('#arm') !== null"
check "  the video updates (frames drawn, newer sequence numbers)" \
    answered_ok "wait 15 (async () => { const a = window.tritonz.lastSeq; await new Promise(r => setTimeout(r, 1000)); return a > 0 && window.tritonz.lastSeq > a + 10; })()"
check "  the telemetry shows live values (propulsion disarmed, six thrusters)" \
    answered_ok "wait 10 document.querySelector('#state').textContent === 'disarmed' && document.querySelectorAll('#thrusters .thruster').length === 6"
check "  detections arrive and are drawn over their frame" \
    answered_ok "wait 10 window.tritonz.detections && window.tritonz.detections.objects.some(o => o.label === 'aruco:3')"
check "  page commands reach propulsion as the web source" \
    bash -c "for i in \$(seq 30); do status | grep -q '\"active_source\":\"PILOT_SOURCE_WEB\"' && exit 0; sleep 0.2; done; exit 1"
check "  the page's badge names it as status does: WEB 'tritonz-web' (strength 30)" \
    answered_ok "wait 5 document.querySelector('#source').textContent === \"in control: WEB 'tritonz-web' (strength 30)\""
check "  the simulator's ground truth, live" \
    answered_ok "wait 5 /^-?[0-9]+\\.[0-9]{2} m, heading [0-9]{3} \\(ground truth\\)$/.test(document.querySelector('#navigation').textContent)"
check "  depth and heading from sensing, large, and the attitude drawn" \
    answered_ok "wait 10 /^-?[0-9]+\\.[0-9]{2} m$/.test(document.querySelector('#depth').textContent) && /^[0-9]{3}$/.test(document.querySelector('#heading').textContent) && window.tritonz.attitudeDrawn !== null"
check "a click on Stabilize" answered_ok "click [data-mode=stabilize]"
check "  propulsion holds both" bash -c "for i in \$(seq 30); do status | grep -q '\"mode\":\"VEHICLE_MODE_STABILIZE\"' && exit 0; sleep 0.2; done; exit 1"
# Disarmed, nothing holds yet: the arm engages the holds where the vehicle is then.
check "  the page marks the mode; disarmed, its holds engage at the arm (no target shown as held)" \
    answered_ok "wait 5 document.querySelector('[data-mode=stabilize]').classList.contains('active') && document.querySelector('#depth-target').textContent === 'engages at the arm' && document.querySelector('#heading-target').textContent === 'engages at the arm'"
check "key 1: manual" answered_ok "key 1"
check "  on the page and in propulsion" \
    answered_ok "wait 5 document.querySelector('[data-mode=manual]').classList.contains('active') && document.querySelector('#depth-target').textContent === ''"
# Sensing frozen: its depth and heading are never drawn as live once older than 1 s.
kill -STOP "$sens_pid"
check "sensing frozen: depth and heading read STALE, no number, the horizon crossed out" \
    answered_ok "wait 5 /^STALE [0-9.]+ s$/.test(document.querySelector('#depth').textContent) && /^STALE/.test(document.querySelector('#heading').textContent) && window.tritonz.attitudeDrawn === null"
kill -CONT "$sens_pid"
check "  live again once it is back" answered_ok "wait 5 /^-?[0-9]+\\.[0-9]{2} m$/.test(document.querySelector('#depth').textContent)"
# The page's keys are teleop's: + and - step the gain by 0.1, and the commands carry it.
check "key + reaches the page" answered_ok "key +"
check "  the gain slider steps to 0.6" \
    answered_ok "wait 3 document.querySelector('#gain').value === '0.6' && document.querySelector('#gain-value').textContent === '0.6'"
check "  and propulsion applies gain 0.6 from the page" \
    bash -c "for i in \$(seq 30); do status | grep -q '\"gain\":0.6' && exit 0; sleep 0.2; done; exit 1"
check "key -: back to 0.5" answered_ok "key -"
check "  on the slider" answered_ok "wait 3 document.querySelector('#gain').value === '0.5'"
# A small laptop: every control in view at 800x600, and the thruster bars' zero points in one line.
check "the window at 800x600" answered_ok "viewport 800 600"
controls="[...document.querySelectorAll('#arm, #disarm, [data-axis], #gain, [data-grip], [data-mode], #depth, #heading, #attitude')]"
check "  arm, disarm, the pad, the gain, the gripper, the modes, depth, heading and attitude all in view, no sideways scrolling" \
    answered_ok "wait 5 window.scrollY === 0 && $controls.every(e => { const r = e.getBoundingClientRect(); return r.width > 0 && r.left >= 0 && r.top >= 0 && r.right <= 800 && r.bottom <= 600; }) && document.documentElement.scrollWidth <= 800" ||
    ask "eval $controls.map(e => (e.id || e.textContent) + ' ' + JSON.stringify(e.getBoundingClientRect())).join(' ')"
check "  the six thruster bars start and end at the same x (their zeros line up)" \
    answered_ok "wait 5 (() => { const b = [...document.querySelectorAll('#thrusters .bar')].map(e => e.getBoundingClientRect()); return b.length === 6 && b.every(r => Math.abs(r.left - b[0].left) < 0.5 && Math.abs(r.width - b[0].width) < 0.5); })()"
answered_ok "viewport 1400 1000" > /dev/null
# A POST the server cannot read gets its reason, not a bare 400.
exec 8<>"/dev/tcp/127.0.0.1/$PORT"
printf 'POST /api/drive?surge=0.5 HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n' >&8
timeout 5 cat <&8 | tr -d '\r' > "$TMP/bare.txt"
exec 8>&-
check "a POST without a body or Content-Length: 400 with the reason" \
    bash -c "grep -q '^HTTP/1.1 400' '$TMP/bare.txt' && grep -q 'a POST needs a body' '$TMP/bare.txt'" || cat "$TMP/bare.txt"
check "a JSON body (not read): 415 with the reason, not a command of zeros" \
    answered_ok "wait 5 (async () => { const r = await fetch('/api/drive', {method: 'POST', headers: {'Content-Type': 'application/json'}, body: '{\"surge\": 0.5}'}); return r.status === 415 && (await r.json()).message.includes('query string'); })()"
check "a click on Arm arms" answered_ok "click #arm"
check "  the page shows ARMED" answered_ok "wait 10 document.querySelector('#state').textContent === 'ARMED'"
check "  and the tether as the topside sees it" answered_ok "wait 10 /^telemetry \\d+ ms ago, loss [0-9.]+ %/.test(document.querySelector('#tether').textContent)"
check "  and so does propulsion" bash -c "status | grep -q '\"armed\":true' && grep -q \"armed by 'tritonz-web'\" '$TMP/prop.log'"
check "  no failsafe while the page is open" bash -c "sleep 1; status | grep -q '\"failsafe_active\":false'"
check "key 4, armed: stabilize" answered_ok "key 4"
check "  the page shows the targets held and their errors" \
    answered_ok "wait 5 /^holding [0-9.]+ m \\([-+][0-9.]+\\)$/.test(document.querySelector('#depth-target').textContent) && /^holding [0-9]{3} \\([-0-9.]+ deg\\)$/.test(document.querySelector('#heading-target').textContent)"
check "key 1: manual again, for the drive below" answered_ok "key 1"
check "  on the page" answered_ok "wait 5 document.querySelector('[data-mode=manual]').classList.contains('active')"
"$CLI" topic echo propulsion/thrusters --json --max-rate 20 > "$TMP/thrusters.json" 2>&1 &
rec_pid=$!
sleep 1
check "holding the forward button" answered_ok 'hold 1.5 [data-axis="surge"][data-value="1"]'
sleep 1.2
kill $rec_pid; wait $rec_pid 2>/dev/null
efforts=$(grep -oE '"name":"h_port","effort":-?[0-9.e+-]+' "$TMP/thrusters.json" | sed 's/.*"effort"://')
check "  drives the horizontal thrusters forward" awk -v e="$(echo "$efforts" | sort -g | tail -1)" 'BEGIN { exit !(e > 0.2) }'
check "  and releasing it brings them back to neutral" awk -v e="$(echo "$efforts" | tail -1)" 'BEGIN { exit !(e == 0) }'
check "a NaN or out-of-range command from the page is refused with HTTP 400" \
    answered_ok "wait 5 (async () => (await fetch('/api/drive?surge=NaN', {method: 'POST'})).status === 400 && (await fetch('/api/drive?yaw=2', {method: 'POST'})).status === 400)()"
check "key space disarms" answered_ok "key  "
check "  the page shows disarmed" answered_ok "wait 10 document.querySelector('#state').textContent === 'disarmed'"
check "key x arms" answered_ok "key x"
check "  the page shows ARMED again" answered_ok "wait 10 document.querySelector('#state').textContent === 'ARMED'"
check "  no alarm meanwhile" answered_ok "wait 3 document.querySelector('#alarm').hidden && window.tritonz.alarms.length === 0"
# Measured, not asserted (the benchmark's job): the last 60 frames, well after the page loaded.
lat=$(ask "eval (() => { const l = window.tritonz.latenciesMs.slice(-60).sort((a, b) => a - b); return l[l.length >> 1]; })()")
echo "    capture to screen in the browser, median of the last 60 frames: ${lat#ok } ms"
check "closing the page" answered_ok "close"
check "  makes propulsion fail safe (pilot loss)" \
    bash -c "for i in \$(seq 15); do status | grep -q '\"failsafe_reason\":\"FAILSAFE_PILOT_LOSS\"' && exit 0; sleep 0.1; done; exit 1"
# Propulsion frozen for 2.5 s (no status: stale after 1.5 s): a red band says so, with a sound,
# and goes when propulsion is back.
check "the page again" answered_ok "open http://127.0.0.1:$PORT/"
check "  live, no alarm" answered_ok "wait 10 document.querySelector('#state').textContent !== 'connecting' && document.querySelector('#alarm').hidden"
sounds=$(ask "eval window.tritonz.alarmSounds"); sounds=${sounds#ok }
kill -STOP "$prop_pid"
check "propulsion frozen: the alarm band shows PROPULSION LOST" \
    answered_ok "wait 4 !document.querySelector('#alarm').hidden && document.querySelector('#alarm').textContent.includes('PROPULSION LOST')"
kill -CONT "$prop_pid"
check "  with a sound" answered_ok "wait 1 window.tritonz.alarmSounds > $sounds"
check "  and the band goes when propulsion is back" answered_ok "wait 6 document.querySelector('#alarm').hidden"
ask "quit" > /dev/null
finish
