#!/usr/bin/env bash
# Set-up, build, and every test tier (unit, functional, system, bench smoke) through ctest; then
# the unit and functional tiers again built with AddressSanitizer and UBSan (build-asan/).
#   --no-sanitize   skip the sanitizer pass
#   other arguments go to the first ctest run (e.g. -R unit_codec)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
sanitize=1
args=()
for a in "$@"; do
  if [ "$a" = "--no-sanitize" ]; then sanitize=0; else args+=("$a"); fi
done
bash "$ROOT/tools/build.sh"
cd "$ROOT/build"
ctest --output-on-failure -j 2 "${args[@]}"

if [ "$sanitize" -eq 1 ]; then
  echo "== unit and functional tiers under AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)"
  cmake -S "$ROOT" -B "$ROOT/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRITONZ_SANITIZE=ON > /dev/null
  cmake --build "$ROOT/build-asan" -j "$(nproc)"
  cd "$ROOT/build-asan"
  # One check is off: Debian's Fast DDS 2.9 deletes its statistics writers and readers through a
  # base class of another size (new-delete-type-mismatch inside libfastrtps, not our code).
  # Everything else, leaks included, fails the run.
  ASAN_OPTIONS=new_delete_type_mismatch=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure -j 2 -L 'unit|functional'
fi
