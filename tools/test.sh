#!/usr/bin/env bash
# Set-up, build, and every test tier (unit, functional, system, fuzz, bench smoke) through ctest;
# then the unit and functional test binaries again, built with AddressSanitizer and UBSan
# (build-asan/: the libraries and those binaries only, compiled at low priority while ctest runs);
# then the tests labelled "idle" (they measure only on idle CPUs), alone. Prints each phase's time.
#   --no-sanitize   skip the sanitizer pass
#   other arguments go to the first ctest run (e.g. -R unit_codec)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sanitize=1
args=()
for a in "$@"; do
  if [ "$a" = "--no-sanitize" ]; then sanitize=0; else args+=("$a"); fi
done

phases=()
phase_start=$SECONDS
phase_name=""
phase() {  # phase NAME: ends the running phase, starts NAME
  [ -n "$phase_name" ] && phases+=("$(printf '%-34s %4d s' "$phase_name" $((SECONDS - phase_start)))")
  phase_name=$1
  phase_start=$SECONDS
}
asan_pid=""
report() {
  local rc=$?
  [ -n "$asan_pid" ] && kill -- "-$asan_pid" 2> /dev/null
  phase ""
  echo "== phase times (exit $rc)"
  printf '   %s\n' "${phases[@]}"
  printf '   %-34s %4d s\n' "total" "$SECONDS"
}
trap report EXIT

phase "install and build"
bash "$ROOT/tools/build.sh"

# The sanitizer build compiles at nice 19 while ctest runs: the system tests spend most of their
# time waiting on the services, and their windows hold beside two CPU hogs at normal priority.
if [ "$sanitize" -eq 1 ]; then
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$ROOT" -B "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRITONZ_SANITIZE=ON "${launcher[@]}" > /dev/null
  setsid nice -n 19 cmake --build "$ROOT/build-asan" -j "$(nproc)" --target gtests > "$ROOT/build-asan/build.log" 2>&1 &
  asan_pid=$!
fi

phase "ctest (every tier)"
cd "$ROOT/build"
ctest --output-on-failure -j 2 -LE idle "${args[@]}"

if [ "$sanitize" -eq 1 ]; then
  phase "ASan+UBSan build (rest after ctest)"
  echo "== unit and functional test binaries under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)"
  if ! wait "$asan_pid"; then
    asan_pid=""
    tail -n 40 "$ROOT/build-asan/build.log"
    echo "test.sh: the sanitizer build failed (build-asan/build.log)" >&2
    exit 1
  fi
  asan_pid=""
  phase "ASan+UBSan ctest"
  cd "$ROOT/build-asan"
  # One check is off: Debian's Fast DDS 2.9 deletes its statistics writers and readers through a
  # base class of another size (new-delete-type-mismatch inside libfastrtps, not our code).
  # Everything else, leaks included, fails the run.
  ASAN_OPTIONS=new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j 2 -L gtest
fi

# Tests that measure only on idle CPUs (label "idle"), alone once nothing compiles.
phase "ctest (idle-CPU tests, alone)"
cd "$ROOT/build"
ctest --output-on-failure -L idle "${args[@]}"
