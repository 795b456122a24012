#!/usr/bin/env bash
# Set-up, build, and every test tier (unit, functional, system, fuzz, bench smoke) through ctest;
# then the unit and functional test binaries again, built with AddressSanitizer and UBSan
# (build-asan/: the libraries and those binaries only). Prints each phase's time at the end.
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
report() {
  local rc=$?
  phase ""
  echo "== phase times (exit $rc)"
  printf '   %s\n' "${phases[@]}"
  printf '   %-34s %4d s\n' "total" "$SECONDS"
}
trap report EXIT

phase "install and build"
bash "$ROOT/tools/build.sh"
phase "ctest (every tier)"
cd "$ROOT/build"
ctest --output-on-failure -j 2 "${args[@]}"

if [ "$sanitize" -eq 1 ]; then
  phase "ASan+UBSan build (test binaries)"
  echo "== unit and functional test binaries under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)"
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$ROOT" -B "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRITONZ_SANITIZE=ON "${launcher[@]}" > /dev/null
  cmake --build "$ROOT/build-asan" -j "$(nproc)" --target gtests
  phase "ASan+UBSan ctest"
  cd "$ROOT/build-asan"
  # One check is off: Debian's Fast DDS 2.9 deletes its statistics writers and readers through a
  # base class of another size (new-delete-type-mismatch inside libfastrtps, not our code).
  # Everything else, leaks included, fails the run.
  ASAN_OPTIONS=new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j 2 -L gtest
fi
