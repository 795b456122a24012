#!/usr/bin/env bash
# System tier (issue 29, part 5): `tritonz web` beyond localhost. Without a pilot token it does not
# start; with one, every control call without the token gets 401 and is logged (a flood of them
# in a line a second), with it (a Bearer header, or the cookie the sign-in sets) it drives
# propulsion; video and telemetry are closed too unless --open-telemetry. In headless Chromium
# the page asks for the token, posts nothing before it, and drives once signed in. HTTPS with the
# web identity that `tritonz keys` makes, checked against its CA.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SIM=$BUILD/services/simulator/tritonz-sim
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
CDP=$BUILD/tools/browser/tritonz-cdp
export TRITONZ_VEHICLE=webtoken$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"
PORT=$(tcp_port 0)
status() { "$CLI" topic echo propulsion/status --json --once --timeout 3; }
export CLI
export -f status json_field
TOKEN=q8Vd3-xKf0_LmZ2pA7sT9wYb
echo "$TOKEN" > "$TMP/web.token"
echo "short" > "$TMP/short.token"

# --- refusals at start ----------------------------------------------------------------------
"$CLI" web --bind 0.0.0.0 --port "$PORT" > "$TMP/open.out" 2>&1; rc=$?
check "--bind 0.0.0.0 without a token: exit 1, one line naming --token-file" \
    bash -c "[ $rc -eq 1 ] && [ \$(wc -l < '$TMP/open.out') -eq 1 ] && grep -q -- '--bind 0.0.0.0 lets the network drive: give --token-file' '$TMP/open.out'" ||
    cat "$TMP/open.out"
"$CLI" web --bind 0.0.0.0 --port "$PORT" --token-file "$TMP/short.token" > "$TMP/short.out" 2>&1; rc=$?
check "a token of 5 characters: exit 1 naming the file and the minimum" \
    bash -c "[ $rc -eq 1 ] && grep -q 'short.token is 5 characters; at least 16' '$TMP/short.out'" || cat "$TMP/short.out"
"$CLI" web --bind 0.0.0.0 --port "$PORT" --token-file "$TMP/none.token" > "$TMP/none.out" 2>&1; rc=$?
check "a token file that is not there: exit 1 naming it" \
    bash -c "[ $rc -eq 1 ] && grep -q 'cannot read the pilot token .*none.token' '$TMP/none.out'" || cat "$TMP/none.out"

# --- the vehicle and the guarded server ------------------------------------------------------
"$SIM" > "$TMP/sim.log" 2>&1 &
pids+=($!)
"$PROP" > "$TMP/prop.log" 2>&1 &
pids+=($!)
"$CLI" web --bind 0.0.0.0 --port "$PORT" --token-file "$TMP/web.token" > "$TMP/web.log" 2>&1 &
pids+=($!)
listening() { grep -q "tritonz web: http://0.0.0.0:$PORT/ (.*the pilot token needed)" "$TMP/web.log"; }
check "listening on 0.0.0.0 with the token in force" eventually 10 listening || give_up "tritonz web did not start"
URL=http://127.0.0.1:$PORT
# code METHOD PATH [CURL ARGS...]: the HTTP status of one request (streams cut after 1 s).
code() { local m=$1 p=$2; shift 2; curl -s -o "$TMP/body" -w '%{http_code}' --max-time 1 -X "$m" "$@" "$URL$p"; }
bearer=(-H "Authorization: Bearer $TOKEN")

check "the page's files and the session are open: 200" bash -c \
    "for p in /index.html /app.js /style.css /api/session; do [ \$(curl -s -o /dev/null -w '%{http_code}' $URL\$p) = 200 ] || exit 1; done"
check "  the session says a token is needed and this caller has none" \
    bash -c "curl -s $URL/api/session | grep -qx '{\"token_needed\":true,\"signed_in\":false,\"open_telemetry\":false}'"
for call in "POST /api/arm" "POST /api/disarm" "POST /api/drive?surge=1" "POST /api/gripper?action=open" "POST /api/mode?mode=manual" "GET /events" "GET /video.mjpg" "GET /api/gamepad"; do
    c=$(code $call -H 'Content-Length: 0')
    check "no token: $call is 401" test "$c" = 401
done
check "  with the reason" grep -q '"message":"the pilot token is needed' "$TMP/body"
c=$(code POST /api/arm -H "Authorization: Bearer ${TOKEN}x" -H 'Content-Length: 0')
check "a wrong token: 401" test "$c" = 401
check "refused calls are logged with the caller's address" grep -q 'refused POST /api/arm from 127.0.0.1: no pilot token' "$TMP/web.log"
check "  propulsion heard none of them: disarmed, no web source" \
    bash -c "status | grep -q '\"armed\":false' && ! status | grep -q PILOT_SOURCE_WEB"

# A page without the token posting 20 commands a second for 2 s: at most a line a second.
before=$(grep -c 'refused' "$TMP/web.log")
for _ in $(seq 40); do curl -s -o /dev/null -X POST -H 'Content-Length: 0' "$URL/api/drive?surge=0.5"; sleep 0.05; done
after=$(grep -c 'refused' "$TMP/web.log")
check "40 refused drives in about 2 s: $((after - before)) log lines (1 to 4), the count in them" \
    bash -c "[ $((after - before)) -ge 1 ] && [ $((after - before)) -le 4 ] && grep -qE 'more refused since the last line' '$TMP/web.log'"

# With the token as a Bearer header: the commands reach propulsion, the arm works.
drive_loop() { while :; do curl -s -o /dev/null -X POST -H 'Content-Length: 0' -H "Authorization: Bearer $TOKEN" "$URL/api/drive?surge=0"; sleep 0.05; done; }
drive_loop &
drive_pid=$!
pids+=($drive_pid)
check "Bearer token: the drive commands reach propulsion as the web source" \
    eventually 10 bash -c "status | grep -q '\"active_source\":\"PILOT_SOURCE_WEB\"'"
armed_by_web() { [ "$(code POST /api/arm "${bearer[@]}" -H 'Content-Length: 0')" = 200 ]; }
check "  POST /api/arm with it: 200, and propulsion is armed" eventually 10 armed_by_web
check "  armed" eventually 5 bash -c "status | grep -q '\"armed\":true'"
check "  telemetry with it: /events streams (200)" test "$(code GET /events "${bearer[@]}")" = 200
kill $drive_pid; wait $drive_pid 2>/dev/null

# The sign-in: a wrong token 401 and logged; the right one sets an HttpOnly, SameSite cookie.
c=$(code POST /api/login -d "token=${TOKEN:0:20}")
check "sign-in with a wrong token: 401, logged" \
    bash -c "[ $c = 401 ] && grep -q 'refused a sign-in from 127.0.0.1: not the pilot token' '$TMP/web.log'"
curl -s -D "$TMP/headers" -o /dev/null -X POST -d "token=$TOKEN" "$URL/api/login"
session=$(sed -nE 's/^Set-Cookie: tritonz_pilot=([0-9a-f]+); Path=\/; HttpOnly; SameSite=Strict\r?$/\1/Ip' "$TMP/headers")
check "sign-in with the token: a session cookie (48 hex digits, not the token), HttpOnly, SameSite=Strict" \
    test "${#session}" = 48 || cat "$TMP/headers"
check "  that session disarms: 200" test "$(code POST /api/disarm -H "Cookie: tritonz_pilot=$session" -H 'Content-Length: 0')" = 200
check "  the token itself as the cookie: 401" test "$(code POST /api/disarm -H "Cookie: tritonz_pilot=$TOKEN" -H 'Content-Length: 0')" = 401
# A form another site's page sends to the vehicle from the pilot's browser, session and all.
c=$(code POST /api/arm -H "Cookie: tritonz_pilot=$session" -H 'Origin: http://evil.example' -H 'Content-Length: 0')
check "a POST another site's page sends (Origin elsewhere), with the session: 403, logged" \
    bash -c "[ $c = 403 ] && grep -q 'refused POST /api/arm from 127.0.0.1: sent by a page from http://evil.example' '$TMP/web.log'"
check "  the page's own origin: 200" \
    test "$(code POST /api/disarm -H "Cookie: tritonz_pilot=$session" -H "Origin: $URL" -H 'Content-Length: 0')" = 200
# (Logged once the last refusal from this address is a second old: retried until then.)
forged_logged() {
    curl -s -o /dev/null -X POST -H 'Content-Length: 0' "$URL/api/x%0Atritonz%20web:%20forged"
    grep -q 'refused POST /api/x\\x0atritonz web: forged from' "$TMP/web.log"
}
check "a path with a newline is logged on one line, escaped" eventually 3 forged_logged
check "  and no forged line" bash -c "! grep -q '^tritonz web: forged' '$TMP/web.log'"
check "  disarmed" eventually 5 bash -c "status | grep -q '\"armed\":false'"

# --open-telemetry: video and telemetry for anyone, the controls still behind the token.
PORT2=$(tcp_port 1)
"$CLI" web --bind 0.0.0.0 --port "$PORT2" --token-file "$TMP/web.token" --open-telemetry > "$TMP/web-open.log" 2>&1 &
pids+=($!)
eventually 10 grep -q "controls need the pilot token" "$TMP/web-open.log"
check "--open-telemetry: /api/gamepad and /events without the token: 200" bash -c \
    "[ \$(curl -s -o /dev/null -w '%{http_code}' http://127.0.0.1:$PORT2/api/gamepad) = 200 ] &&
     [ \$(curl -s -o /dev/null -w '%{http_code}' --max-time 1 http://127.0.0.1:$PORT2/events) = 200 ]"
check "  and /api/arm without it still 401" \
    test "$(curl -s -o /dev/null -w '%{http_code}' -X POST -H 'Content-Length: 0' "http://127.0.0.1:$PORT2/api/arm")" = 401

# --- the page in headless Chromium ------------------------------------------------------------
if ! command -v chromium > /dev/null; then
    check "chromium is installed (tools/install-deps.sh)" false
    finish; exit
fi
check "chromium answers on its DevTools pipe" start_browser || { finish; exit 1; }
before=$(grep -c 'refused' "$TMP/web.log")
check "the page loads and asks for the pilot token" answered_ok "open $URL/"
check "  the sign-in shows, the state is not live" \
    answered_ok "wait 10 window.tritonz.session && !document.querySelector('#signin').hidden && document.querySelector('#state').textContent !== 'disarmed'"
sleep 1
check "  for a second before the sign-in the page posted nothing (no refusal logged)" \
    test "$(grep -c 'refused' "$TMP/web.log")" = "$before"
check "a wrong token typed in" answered_ok "eval (document.querySelector('#token').value = 'not-the-token-at-all', document.querySelector('#signin button').click(), true)"
check "  the page says so and stays signed out" \
    answered_ok "wait 5 document.querySelector('#signin-answer').textContent === 'not the pilot token' && !document.querySelector('#signin').hidden"
check "the token typed in" answered_ok "eval (document.querySelector('#token').value = '$TOKEN', document.querySelector('#signin button').click(), true)"
check "  the sign-in goes away and telemetry is live (propulsion disarmed)" \
    answered_ok "wait 10 document.querySelector('#signin').hidden && document.querySelector('#state').textContent === 'disarmed'"
check "  the page's commands reach propulsion as the web source" \
    eventually 10 bash -c "status | grep -q '\"active_source\":\"PILOT_SOURCE_WEB\"'"
check "a click on Arm arms" answered_ok "click #arm"
check "  propulsion armed" eventually 10 bash -c "status | grep -q '\"armed\":true'"
check "a click on Disarm" answered_ok "click #disarm"
check "  disarmed" eventually 10 bash -c "status | grep -q '\"armed\":false'"

# --- HTTPS with the web identity of `tritonz keys` -------------------------------------------
"$CLI" keys --out "$TMP/keys" --node web > "$TMP/keys.out" 2>&1
PORT3=$(tcp_port 2)
"$CLI" web --bind 0.0.0.0 --port "$PORT3" --token-file "$TMP/web.token" \
    --cert "$TMP/keys/web/cert.pem" --key "$TMP/keys/web/key.pem" > "$TMP/web-tls.log" 2>&1 &
pids+=($!)
check "HTTPS: tritonz web says https://" eventually 10 grep -q "tritonz web: https://0.0.0.0:$PORT3/" "$TMP/web-tls.log" ||
    cat "$TMP/web-tls.log"
tls() { curl -s -o /dev/null -w '%{http_code}' --cacert "$TMP/keys/ca.pem" --resolve "web:$PORT3:127.0.0.1" "$@"; }
check "  its certificate checks against the keys' CA (name 'web'): the session 200" \
    test "$(tls "https://web:$PORT3/api/session")" = 200
check "  a control call without the token: 401" test "$(tls -X POST -H 'Content-Length: 0' "https://web:$PORT3/api/disarm")" = 401
check "  with it: 200" test "$(tls -X POST -H 'Content-Length: 0' "${bearer[@]}" "https://web:$PORT3/api/disarm")" = 200
curl -s -D "$TMP/tls-headers" -o /dev/null --cacert "$TMP/keys/ca.pem" --resolve "web:$PORT3:127.0.0.1" -X POST -d "token=$TOKEN" "https://web:$PORT3/api/login"
check "  its session cookie is Secure (never sent over plain HTTP)" grep -qiE '^Set-Cookie: tritonz_pilot=[0-9a-f]+; .*SameSite=Strict; Secure' "$TMP/tls-headers"
"$CLI" web --port "$(tcp_port 3)" --cert "$TMP/keys/web/cert.pem" --key "$TMP/sim.log" > "$TMP/badtls.out" 2>&1; rc=$?
check "a key that is not PEM: exit 1, one line naming both files" \
    bash -c "[ $rc -eq 1 ] && [ \$(wc -l < '$TMP/badtls.out') -eq 1 ] && grep -q 'cannot serve HTTPS with .*cert.pem and .*sim.log' '$TMP/badtls.out'" ||
    cat "$TMP/badtls.out"
finish
