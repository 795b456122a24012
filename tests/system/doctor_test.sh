#!/usr/bin/env bash
# `tritonz doctor` (issue 29, part 2) on this machine's real devices: the shipped configs (every
# backend sim) pass; an I/O board on a pseudo-terminal opens; a bus, a chip and a camera that are
# not there, /dev/null as a serial port or a camera, a tether profile without peers and expired
# keys each fail with their line and exit 1. The fake-board cases are in unit/doctor_test.cpp.
set -uo pipefail
CLI=$1
DEPLOY=$2
source "$(dirname "$0")/lib.sh"
unset TRITONZ_PROFILE TRITONZ_PEERS TRITONZ_KEYS TRITONZ_NODE
unset TRITONZ_TOPSIDE_CONFIG
export XDG_CONFIG_HOME=$TMP/xdg  # no topside file of this machine's user

"$CLI" doctor --config-dir "$DEPLOY/config" > "$TMP/shipped.txt" 2>&1; rc=$?
check "the shipped configs (backend sim): exit 0, no FAIL" bash -c "[ $rc -eq 0 ] && ! grep -q '^FAIL' '$TMP/shipped.txt'" ||
    cat "$TMP/shipped.txt"
check "  a line for each service, the clock, the data space and the keys" bash -c \
    "for s in propulsion manipulation sensing video gateway clock dds keys; do grep -qE \"^(ok|-|WARN|FAIL) +\$s \" '$TMP/shipped.txt' || exit 1; done"

# An edited copy of the configs: what a builder would write for the paper's hardware.
cp -r "$DEPLOY/config" "$TMP/config"
"$CLI" mcu-emulator --device "$TMP/ttyBOARD" > "$TMP/mcu.log" 2>&1 &
pids+=($!)
eventually 10 test -e "$TMP/ttyBOARD"
sed -i "s|^backend: sim .*|backend: mcu|; s|^  device: /dev/ttyACM0|  device: $TMP/ttyBOARD|" "$TMP/config/propulsion.yaml"
sed -i 's|^backend: sim .*|backend: pca9685|; s|^  device: /dev/i2c-1|  device: /dev/i2c-9|' "$TMP/config/manipulation.yaml"
sed -i 's|^backend: sim .*|backend: linux|; s|^  chip: gpiochip0|  chip: gpiochip9|' "$TMP/config/sensing.yaml"
sed -i 's|^backend: sim .*|backend: v4l2|; s|^device: .*|device: /dev/null|' "$TMP/config/video.yaml"
sed -i 's|^  device: /dev/ttyUSB0|  device: /dev/null|' "$TMP/config/gateway.yaml"
"$CLI" keys --out "$TMP/keys" --node vehicle --not-before 2020-01-01 --days 1 > /dev/null
TRITONZ_PROFILE=tether TRITONZ_KEYS="$TMP/keys" "$CLI" doctor --config-dir "$TMP/config" > "$TMP/board.txt" 2>&1; rc=$?
cat "$TMP/board.txt"
check "exit 1 with problems" test "$rc" = 1
has() { grep -qE "$1" "$TMP/board.txt"; }
check "the I/O board on a pseudo-terminal: opens" has "^ok +propulsion +the I/O board on $TMP/ttyBOARD: opens"
check "a bus that is not there: how to enable I2C" has "^FAIL +manipulation +PCA9685 at 0x40 on /dev/i2c-9: no /dev/i2c-9: enable I2C"
check "a GPIO chip that is not there: gpiodetect" has "^FAIL +sensing +DHT11 on gpiochip9 line 4: no gpiochip9: .gpiodetect"
check "/dev/null as a camera: not a V4L2 device" has "^FAIL +video +camera /dev/null: not a V4L2 device"
check "/dev/null as the radio: not a serial device" has "^FAIL +gateway +the handheld's radio on /dev/null: not a serial device"
check "the tether profile without peers" has "^FAIL +dds +profile tether with no peers"
check "expired keys: since when" has "^FAIL +keys +node vehicle: identity certificate .* expired on 2020-01-02"
check "one line each: no line without its tag" bash -c "! grep -vqE '^(ok|-|WARN|FAIL) ' '$TMP/board.txt'"
finish
