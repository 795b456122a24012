# Shared by the system tests: process cleanup, checks that count, JSON field reading.
TMP=$(mktemp -d)
pids=()
cleanup_hooks=()  # commands run first by cleanup, e.g. to stop a tmux server
# A process that does not stop within 5 s of SIGTERM is named (a hung service is a finding, not
# a reason for the test to hang until ctest's timeout), then killed.
cleanup() {
    local p waited h
    for h in "${cleanup_hooks[@]}"; do eval "$h"; done
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    for p in "${pids[@]}"; do
        for waited in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        if kill -0 "$p" 2>/dev/null; then
            echo "cleanup: pid $p ($(tr '\0' ' ' < /proc/$p/cmdline 2>/dev/null)) ignored SIGTERM for 5 s; SIGKILL" >&2
            for log in "$TMP"/*.log; do [ -f "$log" ] && { echo "--- $log" >&2; tail -5 "$log" >&2; }; done
            kill -9 "$p" 2>/dev/null
        fi
    done
    wait 2>/dev/null
    rm -rf "$TMP"
    # What a propulsion of this test's vehicle left for a successor (outside systemd: in /tmp).
    [ -n "${TRITONZ_VEHICLE:-}" ] && rm -f "/tmp/tritonz-propulsion-$TRITONZ_VEHICLE.run" "/tmp/tritonz-propulsion-$TRITONZ_VEHICLE.run.new"
}
trap cleanup EXIT
failures=0
checks=0
check() {  # check NAME COMMAND...: runs the command, counts a failure when it fails
    local name=$1; shift
    checks=$((checks + 1))
    if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; failures=$((failures + 1)); return 1; fi
}
# await_exit PID SECONDS: waits up to SECONDS for PID (a child of this shell) to exit; sets rc to its
# exit status, or to "running" after killing it.
await_exit() {
    local pid=$1 _
    for _ in $(seq $(($2 * 10))); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then kill "$pid"; rc=running; else wait "$pid"; rc=$?; fi
}
# bounded SECONDS CMD...: runs CMD with a deadline. One that hangs is named, its threads' stacks
# printed (gdb where installed, else each thread's kernel wait channel) and killed, so the test
# says where instead of running into ctest's timeout. Returns CMD's status, or 124 for a hang.
bounded() {
    local limit=$1 pid _ t; shift
    "$@" &
    pid=$!
    for _ in $(seq $((limit * 10))); do
        kill -0 "$pid" 2>/dev/null || { wait "$pid"; return; }
        sleep 0.1
    done
    echo "bounded: '$*' still running after $limit s; its threads:" >&2
    if command -v gdb > /dev/null; then
        gdb -p "$pid" -batch -ex 'thread apply all bt 12' 2>/dev/null | grep -E '^(Thread|#)' | head -150 >&2
    else
        for t in /proc/"$pid"/task/*; do echo "  $(cat "$t/comm" 2>/dev/null) $(cat "$t/wchan" 2>/dev/null)" >&2; done
    fi
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    return 124
}
eventually() {  # eventually SECONDS COMMAND...: polls every 0.1 s until the command succeeds
    local limit=$(( $1 * 10 )) _; shift
    for _ in $(seq "$limit"); do "$@" > /dev/null 2>&1 && return 0; sleep 0.1; done
    return 1
}
# arm_when_ready [SECONDS]: arms with `$CLI arm`, retrying while propulsion refuses (a pilot
# writer just started may not have reached it yet on a loaded machine); the last answer is printed.
arm_when_ready() {
    local limit=$(( ${1:-10} * 2 )) _ out
    for _ in $(seq "$limit"); do
        out=$("$CLI" arm --timeout 1 2>&1) && { echo "$out"; return 0; }
        sleep 0.4
    done
    echo "$out"
    return 1
}
json_field() { sed -E "s/.*\"$1\":(\"[^\"]*\"|-?[0-9.e+-]+|null|true|false).*/\1/"; }
finish() {
    echo "$(( checks - failures )) passed, $failures failed"
    if [ "$failures" -ne 0 ]; then  # what the services said is the first thing one asks of a CI failure
        for log in "$TMP"/*.log; do [ -f "$log" ] && { echo "--- $log (last 15 lines)"; tail -15 "$log"; }; done
    fi
    test "$failures" -eq 0
}
# give_up WHY: a check that everything after depends on failed (an arm, say): what follows would
# only fail in turn and run into ctest's timeout before finish prints the services' logs. Ends
# the test now, with them.
give_up() {
    echo "giving up: $1"
    finish
    exit 1
}
# Re-runs the calling script (with its arguments) in its own mount namespace with a private
# /dev/shm, when this is root: with a profile that uses shared memory (neither of ours does now),
# Fast DDS processes that abort or are killed leave files there that can break later tests on the
# same domain. Call it before starting anything.
run_with_private_shm() {
    if [ -z "${TRITONZ_PRIVATE_SHM:-}" ] && [ "$(id -u)" -eq 0 ] && unshare --mount true 2>/dev/null; then
        rm -rf "$TMP"
        trap - EXIT
        exec env TRITONZ_PRIVATE_SHM=1 unshare --mount bash -c 'mount -t tmpfs tmpfs /dev/shm && exec bash "$0" "$@"' "$0" "$@"
    fi
}
# start_browser: a headless Chromium driven over its DevTools pipe by tools/browser's $CDP, as
# the coprocess BROWSER (its pipes are not inherited by child processes: answers are read in this
# shell). Succeeds once it said it is ready. ask LINE prints its answer to one command;
# answered_ok LINE succeeds on an "ok" answer (each logged to $TMP/cdp.log).
start_browser() {
    local line
    mkdir -p "$TMP/chromium"
    coproc BROWSER { "$CDP" "$TMP/chromium"; }
    pids+=($BROWSER_PID)
    read -r -t 30 line <&"${BROWSER[0]}" && [[ $line == 'ok ready' ]] && return 0
    tail -5 "$TMP/chromium/chromium.log" 2>/dev/null
    return 1
}
ask() { echo "$1" >&"${BROWSER[1]}"; local line; read -r -t 40 line <&"${BROWSER[0]}" || line="error no answer"; echo "$line"; }
answered_ok() { local a; a=$(ask "$1"); echo "    $a" >> "$TMP/cdp.log"; [[ $a == ok* ]]; }
# tcp_port [N]: the Nth (0-3) TCP port this test listens on, from its pid, below the kernel's
# ephemeral range (32768 up): a port in that range may still be held by a client's socket in
# TIME_WAIT (an earlier run's curl), which a new listener cannot bind over ("cannot listen" in
# 1 of 10 runs of system_web_token).
tcp_port() { echo $((20000 + ($$ * 4) % 12000 + ${1:-0})); }
# longest_gap_after FILE NS: the longest gap (ms) between consecutive samples of a `topic echo
# --json` stream in FILE whose source stamps are after NS (ns since the epoch, this host's clock).
longest_gap_after() {
    grep -oE '"stamp_ns":[0-9]+' "$1" | cut -d: -f2 |
        awk -v t="$2" '$1 > t && p { d = ($1 - p) / 1e6; if (d > m) m = d } { p = $1 } END { printf "%.0f", m }'
}
