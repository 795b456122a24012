#!/usr/bin/env bash
# Runs ctest tests again and again beside CPU hogs, as the check before a stop asks: a test that
# fails one run in ten fails CI one run in ten. Prints passes and failures per test, and keeps
# the output of every failed run.
#   tools/flake-hunt.sh [--runs N] [--hogs N] [--build DIR] [--keep] [TEST...]
#     TEST     ctest names (exact); default: every test labelled system
#     --runs   runs per test (default 10); --hogs: busy loops beside it (default 2)
#     --keep   keep the whole output of passed runs too (ctest -V: the figures a test prints,
#              e.g. frozen_peers' gaps)
# Exit 0 when every run of every test passed.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
build=$ROOT/build
runs=10
hogs=2
keep=0
verbose=""
tests=()
while [ $# -gt 0 ]; do
    case $1 in
        --runs) runs=${2:?--runs takes a number}; shift 2 ;;
        --hogs) hogs=${2:?--hogs takes a number}; shift 2 ;;
        --build) build=${2:?--build takes a directory}; shift 2 ;;
        --keep) keep=1; verbose=1; shift ;;
        -*) echo "flake-hunt: unknown option $1" >&2; exit 2 ;;
        *) tests+=("$1"); shift ;;
    esac
done
[ -f "$build/CTestTestfile.cmake" ] || { echo "flake-hunt: no ctest tree in $build (run tools/build.sh)" >&2; exit 1; }
cd "$build"
if [ ${#tests[@]} -eq 0 ]; then
    mapfile -t tests < <(ctest -N -L system | sed -nE 's/^ *Test +#[0-9]+: (.*)$/\1/p')
fi
[ ${#tests[@]} -gt 0 ] || { echo "flake-hunt: no tests to run" >&2; exit 1; }

hog_pids=()
for _ in $(seq "$hogs"); do sh -c 'while :; do :; done' & hog_pids+=($!); done
trap 'kill "${hog_pids[@]}" 2>/dev/null' EXIT
logs=$(mktemp -d /tmp/flake-hunt.XXXXXX)
echo "flake-hunt: ${#tests[@]} tests x $runs runs beside $hogs CPU hogs; failed runs' output in $logs"
failed=0
summary=()
for t in "${tests[@]}"; do
    pass=0 fail=0 slowest=0
    for i in $(seq "$runs"); do
        t0=$SECONDS
        if ctest -R "^${t}\$" --output-on-failure ${verbose:+-V} > "$logs/$t.$i.log" 2>&1; then
            pass=$((pass + 1)); [ "$keep" = 1 ] || rm -f "$logs/$t.$i.log"
        else
            fail=$((fail + 1)); failed=1
        fi
        [ $((SECONDS - t0)) -gt "$slowest" ] && slowest=$((SECONDS - t0))
    done
    line=$(printf '%-28s %2d/%d passed  slowest %4d s' "$t" "$pass" "$runs" "$slowest")
    [ "$fail" -gt 0 ] && line+="  FAILED $fail: $(cd "$logs" && grep -L '^100% tests passed' "$t".*.log | tr '\n' ' ')"
    echo "$line"
    summary+=("$line")
done
echo "== flake-hunt: $runs runs each, $hogs hogs"
printf '   %s\n' "${summary[@]}"
exit "$failed"
