#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and fuzzes one for a bounded time:
#   rtps_guard_fuzz    the RTPS guard, Fast DDS behind it, from the recorded corpus (tests/fuzz/corpus)
#                      and the CVE shapes of unit_common (RtpsGuardCves)
#   serial_frame_fuzz  the serial frame decoder, from gateway/PROTOCOL.md's worked examples
#   mcap_reader_fuzz   the MCAP reader (tritonz bag, play), from unit_recording's sample files
# Exit 0: no crash, abort, sanitizer report or hang (an input taking over 10 s). A finding is
# written under BUILD/fuzz/findings and its path printed: add it to the unit tests once fixed.
# Every run also starts from tests/fuzz/seeds/TARGET: inputs earlier long runs found that add
# coverage. --keep merges this run's new ones in there (libFuzzer -merge=1: only what adds
# coverage), for a developer to commit after a clean long run.
#   tests/fuzz/run.sh BUILD_DIR [SECONDS] [TARGET] [--keep]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(mkdir -p "$1" && cd "$1" && pwd)
SECONDS_TO_RUN=${2:-60}
TARGET=${3:-rtps_guard_fuzz}
KEEP=0
[ "${4:-}" = --keep ] && KEEP=1
SEEDS=$HERE/seeds/$TARGET
# Both targets share one build tree: two tests building it at once would race.
exec 9> "$BUILD/fuzz.lock"
flock 9
cmake -S "$HERE" -B "$BUILD/fuzz" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$BUILD/fuzz" -j "$(nproc)" --target "$TARGET" > /dev/null
flock -u 9
work=$BUILD/fuzz/run-$TARGET
rm -rf "$work" && mkdir -p "$work/corpus" "$BUILD/fuzz/findings"
case $TARGET in
    rtps_guard_fuzz)
        cp "$HERE"/corpus/* "$work/corpus/"
        # And the shape of every published Fast DDS parser fix the guard stands in for (unit_common's
        # RtpsGuardCves writes them), so mutations around each start from it.
        TRITONZ_FUZZ_SEEDS_OUT="$work/corpus" "$BUILD/tests/unit_common" --gtest_filter='RtpsGuardCves.*' > /dev/null ||
            { echo "fuzz: $BUILD/tests/unit_common did not write the CVE seeds (build it first)" >&2; exit 1; } ;;
    serial_frame_fuzz)
        # Every "wire:" line of PROTOCOL.md, one seed file each.
        n=0
        while read -r hex; do
            n=$((n + 1))
            printf '%b' "\\x${hex// /\\x}" > "$work/corpus/protocol-$n"
        done < <(sed -n 's/^    wire: //p' "$HERE/../../gateway/PROTOCOL.md")
        [ "$n" -gt 0 ] || { echo "fuzz: no worked examples found in gateway/PROTOCOL.md" >&2; exit 1; } ;;
    mcap_reader_fuzz)
        TRITONZ_FUZZ_SEEDS_OUT="$work/corpus" "$BUILD/tests/unit_recording" --gtest_filter='McapSeeds.*' > /dev/null ||
            { echo "fuzz: $BUILD/tests/unit_recording did not write the MCAP seeds (build it first)" >&2; exit 1; } ;;
    *) echo "fuzz: unknown target $TARGET" >&2; exit 2 ;;
esac
[ -d "$SEEDS" ] && cp "$SEEDS"/* "$work/corpus/" 2>/dev/null
# Fast DDS's own statistics writers trip ASan's new-delete-type-mismatch (not our code), and its
# participant lives until exit: leaks at exit are not findings.
export ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=0
export UBSAN_OPTIONS=print_stacktrace=1
cd "$BUILD/fuzz/findings"
if "$BUILD/fuzz/$TARGET" -max_total_time="$SECONDS_TO_RUN" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$work/corpus" > "$work/fuzz.log" 2>&1; then
    grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added)" "$work/fuzz.log"
    echo "fuzz: $TARGET, no finding in ${SECONDS_TO_RUN} s"
    if [ "$KEEP" -eq 1 ]; then
        mkdir -p "$SEEDS"
        before=$(ls "$SEEDS" | wc -l)
        "$BUILD/fuzz/$TARGET" -merge=1 "$SEEDS" "$work/corpus" > "$work/merge.log" 2>&1
        echo "fuzz: kept $(( $(ls "$SEEDS" | wc -l) - before )) new seeds in $SEEDS"
    fi
else
    grep -v '^#' "$work/fuzz.log" | tail -40
    finding=$(ls -t "$BUILD/fuzz/findings" | head -1)
    echo "fuzz: $TARGET FINDING, see $finding in $BUILD/fuzz/findings" >&2
    exit 1
fi
