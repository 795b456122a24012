# Shared by the system tests: process cleanup, checks that count, JSON field reading.
TMP=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$TMP"; }
trap cleanup EXIT
failures=0
checks=0
check() {  # check NAME COMMAND...: runs the command, counts a failure when it fails
    local name=$1; shift
    checks=$((checks + 1))
    if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; failures=$((failures + 1)); fi
}
json_field() { sed -E "s/.*\"$1\":(\"[^\"]*\"|-?[0-9.e+-]+|null|true|false).*/\1/"; }
finish() {
    echo "$(( checks - failures )) passed, $failures failed"
    test "$failures" -eq 0
}
