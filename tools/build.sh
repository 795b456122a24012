#!/usr/bin/env bash
# Installs the Debian packages, then configures and builds TritonZ into build/ (incremental).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
bash "$ROOT/tools/install-deps.sh"
# ccache where it is installed: an optional speed-up for rebuilds, never needed.
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT" -B "$ROOT/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" > /dev/null
cmake --build "$ROOT/build" -j "$(nproc)"
