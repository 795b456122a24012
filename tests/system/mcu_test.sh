#!/usr/bin/env bash
# System tier: the mcu backends against tritonz mcu-emulator on a pseudo-terminal, as a vehicle
# built like the paper's (an Arduino Mega I/O board) would run. Propulsion drives the emulated
# board's ESCs; killed with SIGKILL, the board goes neutral by its own 0.5 s rule. Sensing reads
# the board's DHT11, battery and leak probe; manipulation drives the board's servo. A missing
# board: one line naming it, exit 1.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
PROP=$BUILD/services/propulsion/tritonz-propulsion
SENS=$BUILD/services/sensing/tritonz-sensing
MANI=$BUILD/services/manipulation/tritonz-manipulation
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=mcu$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

# The board's latest outputs from its record: "reason relays p0 p1 ... servo".
board_now() { tail -1 "$TMP/board.csv" | awk -F, '{ $1 = ""; print }' | sed 's/^ //'; }
board_is() { board_now | grep -qE "$1"; }
export TMP
export -f board_now

for svc in propulsion sensing manipulation; do
    sed "s|  device: /dev/ttyACM0|  device: $TMP/board|; s|^frame_file: frame.yaml|frame_file: $DEPLOY/config/frame.yaml|" \
        "$DEPLOY/config/$svc.yaml" > "$TMP/$svc.yaml"
done

"$PROP" --config "$TMP/propulsion.yaml" --backend mcu 2> "$TMP/missing.err"; rc=$?
check "propulsion without its I/O board: exit 1, one line naming the device" \
    bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/missing.err') -eq 1 && grep -q 'cannot open serial port $TMP/board' '$TMP/missing.err'"

mkfifo "$TMP/board.in"
"$CLI" mcu-emulator --device "$TMP/board" --record "$TMP/board.csv" --temperature 23.4 --humidity 51 \
    < "$TMP/board.in" > "$TMP/board.log" 2>&1 &
pids+=($!)
exec 7> "$TMP/board.in"
# A line to the emulated board. In a subshell: if the emulator has died, SIGPIPE ends the
# subshell, not this script (which would leave its services holding ctest's output open until
# the test's timeout, with no logs printed).
board_says() { ( echo "$1" >&7 ) 2>/dev/null || echo "    (the board emulator is gone: '$1' not sent)"; }
check "the emulated board is up" eventually 5 test -e "$TMP/board"

"$PROP" --config "$TMP/propulsion.yaml" --backend mcu > "$TMP/prop.log" 2>&1 &
prop_pid=$!
pids+=($prop_pid)
"$SENS" --config "$TMP/sensing.yaml" --backend mcu > "$TMP/sensing.log" 2>&1 &
pids+=($!)
"$MANI" --config "$TMP/manipulation.yaml" --backend mcu > "$TMP/manipulation.log" 2>&1 &
pids+=($!)
check "propulsion starts the board at neutral" eventually 5 board_is '^0 0 1500 1500 1500 1500 1500 1500 '
"$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pub=$!
pids+=($pub)
check "armed" arm_when_ready
kill $pub
"$CLI" topic pub pilot/command '{surge: 0.5, gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
pids+=($!)
# Surge 0.5: both horizontals at half; h_stbd is wired reversed (propulsion.yaml).
check "surge: the board drives the horizontals (1700 and 1300 us)" eventually 5 board_is '^0 0 1700 1300 1500 1500 1500 1500 '

kill -9 $prop_pid
check "propulsion killed: the board goes neutral by itself" eventually 3 board_is '^1 0 1500 1500 1500 1500 1500 1500 '
after=$(grep -oE 'no valid Thrusters frame for [0-9.]+ s' "$TMP/board.log" | tail -1 | grep -oE '[0-9.]+ s' | cut -d' ' -f1)
check "  0.5 s after the last frame (${after:-never} s)" awk -v a="${after:-0}" 'BEGIN { exit !(a >= 0.5 && a < 0.6) }'

env_json=$("$CLI" topic echo sensing/environment --json --once --timeout 5)
check "sensing reads the board's DHT11 (23.4 C, 51 %)" \
    bash -c "echo '$env_json' | grep -q '\"temperature_c\":23.4' && echo '$env_json' | grep -q '\"humidity_pct\":51' && echo '$env_json' | grep -q '\"valid\":true'"
check "  and its battery (12.4 V)" bash -c "'$CLI' topic echo sensing/battery --json --once --timeout 5 | grep -q '\"voltage_v\":12.4'"
board_says "set leak 1"
check "the board's probe goes wet: sensing reports the leak" \
    eventually 5 bash -c "'$CLI' topic echo sensing/leak --json --once --timeout 2 | grep -q '\"detected\":true'"
board_says "set dht fail"
check "the board's DHT11 fails: sensing says so" \
    eventually 8 bash -c "'$CLI' topic echo sensing/environment --json --once --timeout 2 | grep -q '\"valid\":false'"

"$CLI" gripper close --timeout 8 > "$TMP/gripper.txt" 2>&1
check "gripper close: the board's servo goes to the closed end (1100 us)" eventually 3 bash -c "board_now | grep -qE ' 1100\$'"
board_says "quit"
exec 7>&-
check "the board switched off: sensing says its heartbeat stopped, once" \
    eventually 4 bash -c "test \$(grep -c 'I/O board on .* silent for 1 s' '$TMP/sensing.log') -eq 1"
check "  and sensing keeps running" bash -c "sleep 1; test \$(grep -c 'I/O board on .* silent for 1 s' '$TMP/sensing.log') -eq 1 && pgrep -f 'tritonz-sensing --config $TMP/sensing.yaml' > /dev/null"
finish
