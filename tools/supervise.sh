#!/usr/bin/env bash
# supervise.sh NAME COMMAND...: what systemd's Restart=on-failure does for the units
# (deploy/systemd), for the demo outside systemd. Runs COMMAND, and again 0.2 s after it dies any
# other way than on request (a tritonz service stopped by SIGINT or SIGTERM exits 0); gives up
# after 10 restarts within a minute, as the units' StartLimitBurst does. SIGINT or SIGTERM here is
# passed on to COMMAND (as SIGTERM), and this exits when COMMAND has. Stop it with SIGTERM: a shell
# starts background commands with SIGINT ignored, and an ignored signal cannot be trapped.
set -uo pipefail
name=$1
shift
child=""
stopping=0
on_stop() {
    stopping=1
    [ -n "$child" ] && kill -TERM "$child" 2>/dev/null
}
trap on_stop INT TERM
starts=()
while true; do
    "$@" &
    child=$!
    # `wait` also returns when a trapped signal arrives: wait again while the child is there.
    while true; do
        wait "$child"
        rc=$?
        kill -0 "$child" 2>/dev/null || break
    done
    if [ "$stopping" -eq 1 ] || [ "$rc" -eq 0 ]; then
        exit 0
    fi
    now=$(date +%s)
    starts+=("$now")
    recent=0
    for t in "${starts[@]}"; do [ $((now - t)) -lt 60 ] && recent=$((recent + 1)); done
    if [ "$recent" -gt 10 ]; then
        echo "supervise: $name failed $recent times within a minute; not restarting it again" >&2
        exit "$rc"
    fi
    echo "supervise: $name exited with status $rc; restarting it" >&2
    sleep 0.2
done
