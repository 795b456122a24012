#!/usr/bin/env bash
# The table of docs/tether.md: tests/system/tether.sh at 0, 5, 10, 20 and 30 % random loss each
# way, 10 Mbit/s, with the given profile. Needs root. usage: tether_sweep.sh BUILD [SECONDS] [PROFILE] [--video]
set -uo pipefail
BUILD=$1 seconds=${2:-120} profile=${3:-tether} extra=${4:-}
here=$(dirname "$0")/../../tests/system
echo "| loss each way | commands applied | gap p99 / max | failsafe trips | arm from a running tool (p50 / p99) | fresh \`tritonz arm\` answered (p50 / p99) | telemetry age p99 |"
echo "|---|---|---|---|---|---|---|"
for loss in 0 5 10 20 30; do
    row=$(bash "$here/tether.sh" "$BUILD" --loss "$loss" --seconds "$seconds" --profile "$profile" $extra | tail -1)
    get() { grep -oE "(^| )$1=[^ ]*" <<< "$row" | cut -d= -f2; }
    echo "| $loss % | $(get applied) of $(get offered) | $(get gap_p99_ms) / $(get gap_max_ms) ms | $(get trips) |" \
         "$(get tool_arm) ($(get tool_arm_p50_ms) / $(get tool_arm_p99_ms) ms) | $(get fresh_arm) ($(get fresh_arm_p50_ms) / $(get fresh_arm_p99_ms) ms) |" \
         "$(get telemetry_age_p99_ms) ms |${extra:+ $(get video_fps) fps |}"
done
