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
    if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; failures=$((failures + 1)); return 1; fi
}
json_field() { sed -E "s/.*\"$1\":(\"[^\"]*\"|-?[0-9.e+-]+|null|true|false).*/\1/"; }
finish() {
    echo "$(( checks - failures )) passed, $failures failed"
    test "$failures" -eq 0
}
# Re-runs the calling script (with its arguments) in its own mount namespace with a private
# /dev/shm, when this is root: Fast DDS processes that abort or are killed leave shared-memory
# files there that can break later tests on the same domain. Call it before starting anything.
run_with_private_shm() {
    if [ -z "${TRITONZ_PRIVATE_SHM:-}" ] && [ "$(id -u)" -eq 0 ] && unshare --mount true 2>/dev/null; then
        rm -rf "$TMP"
        trap - EXIT
        exec env TRITONZ_PRIVATE_SHM=1 unshare --mount bash -c 'mount -t tmpfs tmpfs /dev/shm && exec bash "$0" "$@"' "$0" "$@"
    fi
}
