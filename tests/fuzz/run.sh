#!/usr/bin/env bash
# Builds the libFuzzer target with clang (ASan + UBSan) and fuzzes the RTPS guard, Fast DDS
# behind it, for a bounded time from the recorded corpus. Exit 0: no crash, abort, sanitizer
# report or hang (an input taking over 10 s). A finding is written under BUILD/fuzz/findings and
# its path printed: add it to the unit tests once fixed.
#   tests/fuzz/run.sh BUILD_DIR [SECONDS]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(mkdir -p "$1" && cd "$1" && pwd)
SECONDS_TO_RUN=${2:-60}
cmake -S "$HERE" -B "$BUILD/fuzz" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
cmake --build "$BUILD/fuzz" -j "$(nproc)" > /dev/null
work=$BUILD/fuzz/run
rm -rf "$work" && mkdir -p "$work/corpus" "$BUILD/fuzz/findings"
cp "$HERE"/corpus/* "$work/corpus/"
# Fast DDS's own statistics writers trip ASan's new-delete-type-mismatch (not our code), and its
# participant lives until exit: leaks at exit are not findings.
export ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=0
export UBSAN_OPTIONS=print_stacktrace=1
cd "$BUILD/fuzz/findings"
if "$BUILD/fuzz/rtps_guard_fuzz" -max_total_time="$SECONDS_TO_RUN" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$work/corpus" > "$work/fuzz.log" 2>&1; then
    grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added)" "$work/fuzz.log"
    echo "fuzz: no finding in ${SECONDS_TO_RUN} s"
else
    grep -v '^#' "$work/fuzz.log" | tail -40
    echo "fuzz: FINDING, see $(ls -t "$BUILD/fuzz/findings" | head -1) in $BUILD/fuzz/findings" >&2
    exit 1
fi
