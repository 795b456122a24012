#!/usr/bin/env bash
# Set-up, build, and every test tier (unit, functional, system) through ctest.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
bash "$ROOT/tools/build.sh"
cd "$ROOT/build"
ctest --output-on-failure -j 2 "$@"
