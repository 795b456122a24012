#!/usr/bin/env bash
# System tier: tritonz-propulsion on the sysfs-pwm backend, over a pwmchip tree in a temporary
# folder, armed at full surge. An abort (as a Fast DDS assertion would) leaves every channel at
# neutral through the fatal-signal handler; kill -9 leaves full thrust, which the ExecStopPost
# helper `tritonz-propulsion --write-neutral` then clears.
# Aborted and killed processes leave Fast DDS shared-memory files behind, so the test runs in its
# own mount namespace with a private /dev/shm when it can (root; lib.sh).
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
PROP=$BUILD/services/propulsion/tritonz-propulsion
CLI=$BUILD/tools/tritonz
export TRITONZ_VEHICLE=fatal$$
source "$(dirname "$0")/lib.sh"
run_with_private_shm "$@"

CHIP=$TMP/pwmchip0
mkdir -p "$CHIP"
: > "$CHIP/export"
for c in 0 1 2 3 4 5; do mkdir -p "$CHIP/pwm$c"; done
sed -e "s|^backend: sim|backend: sysfs-pwm|" -e "s|^frame_file: .*|frame_file: $DEPLOY/config/frame.yaml|" \
    -e "s|^  chip: .*|  chip: $CHIP|" "$DEPLOY/config/propulsion.yaml" > "$TMP/propulsion.yaml"
duty() { cat "$CHIP/pwm$1/duty_cycle"; }
duties() { for c in 0 1 2 3 4 5; do printf '%s ' "$(duty $c)"; done; }
all_duty_neutral() { for c in 0 1 2 3 4 5; do [ "$(duty $c)" = 1500000 ] || return 1; done; }

fly_full_surge() {  # starts propulsion, arms it and holds full surge; pids in prop_pid, pilot_pid
    "$PROP" --config "$TMP/propulsion.yaml" >> "$TMP/prop.log" 2>&1 &
    prop_pid=$!
    pids+=($prop_pid)
    "$CLI" topic pub pilot/command '{gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
    pilot_pid=$!
    pids+=($pilot_pid)
    sleep 1.5
    arm_when_ready > /dev/null
    kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
    "$CLI" topic pub pilot/command '{surge: 1, gain: 1, source: TOPSIDE}' --rate 20 --strength 40 --quiet &
    pilot_pid=$!
    pids+=($pilot_pid)
    for _ in $(seq 30); do [ "$(duty 0)" = 1900000 ] && break; sleep 0.1; done
}

fly_full_surge
echo "driving: $(duties)"
d0=$(duty 0); d1=$(duty 1)
check "full surge reached the PWM files (the starboard motor reversed)" test "$d0:$d1" = 1900000:1100000
kill -ABRT "$prop_pid"; wait "$prop_pid"; rc=$?
echo "after abort (exit $rc): $(duties)"
check "propulsion died of SIGABRT" test "$rc" -eq 134
check "abort: every channel back to neutral at once" all_duty_neutral
check "abort: the handler said so on stderr" grep -q "fatal signal ABRT (Aborted); making outputs safe" "$TMP/prop.log"
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null

fly_full_surge
kill -9 "$prop_pid"; wait "$prop_pid" 2>/dev/null
sleep 0.5
echo "after kill -9: $(duties)"
check "kill -9 runs no handler: full thrust stays on the device" test "$(duty 0)" = 1900000
kill "$pilot_pid"; wait "$pilot_pid" 2>/dev/null
"$PROP" --config "$TMP/propulsion.yaml" --write-neutral > "$TMP/neutral.log" 2>&1; rc=$?
echo "after --write-neutral (exit $rc): $(duties)"
check "--write-neutral exits 0" test "$rc" -eq 0
check "--write-neutral: every channel neutral" all_duty_neutral
check "--write-neutral says what it did" grep -q "sysfs-pwm: neutral (1500 us) written to 6 thruster channels" "$TMP/neutral.log"
"$PROP" --write-neutral --backend pca9685 2> "$TMP/nodev.err"; rc=$?
check "--write-neutral without the device: exit 1 naming it" \
    bash -c "test $rc -eq 1 && grep -q 'cannot open I2C bus /dev/i2c-1' '$TMP/nodev.err'"
finish
