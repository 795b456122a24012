#!/usr/bin/env bash
# System tier (issue 10): deployment as the Pi gets it. The Debian package (CPack) is installed
# with apt into a clean Debian 12 root made by debootstrap; its binaries run and its units pass
# `systemd-analyze verify`. Then that root boots systemd as PID 1 of its own PID, mount and network
# namespaces, `systemctl enable --now tritonz.target` (and the simulator) brings the vehicle up as
# the unprivileged user with the units' hardening, and services are killed (-9) and frozen
# (SIGSTOP) while it flies: systemd restarts them, propulsion comes back disarmed, the others
# keep working, the topside sees the restart.
# Needs root, debootstrap and a Debian mirror (the one apt uses here, or TRITONZ_DEBIAN_MIRROR);
# downloads about 200 MB. TRITONZ_PACKAGE_ROOT=DIR reuses a root from an earlier run (by hand).
set -uo pipefail
BUILD=$(cd "$1" && pwd)
source "$(dirname "$0")/lib.sh"
if [ "$(id -u)" -ne 0 ]; then
    echo "package test: needs root (debootstrap, chroot, namespaces)" >&2
    exit 1
fi
run_with_private_shm "$@"  # a mount namespace of our own: the chroot's mounts go with it
command -v debootstrap > /dev/null || { echo "package test: debootstrap missing (tools/install-deps.sh)" >&2; exit 1; }

ROOT=$TMP/root
SYSD=""  # systemd's pid, as this host sees it
# Before lib.sh removes $TMP: no mount may be left under it (rm -rf would walk into /proc).
stop_root() {
    [ -n "$SYSD" ] && kill -9 "$SYSD" 2>/dev/null && while kill -0 "$SYSD" 2>/dev/null; do sleep 0.1; done
    umount -R "$ROOT/proc" 2>/dev/null
    SYSD=""
}
cleanup_hooks+=(stop_root)

# --- the package and a clean root -----------------------------------------------------------
deb=$(cd "$BUILD" && cpack -G DEB -B "$TMP/pkg" 2>&1 | sed -nE 's/.*package: (.*\.deb) generated.*/\1/p')
check "cpack made a Debian package: $(basename "${deb:-none}") ($(du -h "${deb:-/dev/null}" | cut -f1))" test -f "${deb:-}"
[ -f "${deb:-}" ] || { finish; exit 1; }

# Depends: the runtime's libraries (shlibdeps), systemd, nftables; nothing that only tests use.
depends=$(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed -E 's/^ +//; s/[ |].*//' | sort -u)
deps=$(dirname "$0")/../../tools/install-deps.sh
test_only=$(comm -23 <(bash "$deps" --list --test | sort) <(bash "$deps" --list --runtime --build | sort))
check "the package's Depends ($(wc -l <<< "$depends") packages) names no test tool and no development package" \
    bash -c "[ -n '$depends' ] && [ -z \"\$(comm -12 <(echo '$depends') <(echo '$test_only'))\" ] && ! grep -q -- '-dev$' <<< '$depends'" ||
    echo "   Depends: $(echo $depends)"
# A name in Depends may be virtual (libspdlog1.10-fmt9): a --runtime package that provides it counts.
runtime=$( (bash "$deps" --list --runtime; dpkg-query -W -f='${Provides}\n' $(bash "$deps" --list --runtime) 2>/dev/null |
    tr ',' '\n' | sed -E 's/^ +//; s/ .*//') | grep . | sort -u)
not_runtime=$(comm -23 <(echo "$depends") <(echo "$runtime"))
check "tools/install-deps.sh --runtime installs every package the Depends names" test -z "$not_runtime" ||
    echo "   not in --runtime: $(echo $not_runtime)"

mirror=${TRITONZ_DEBIAN_MIRROR:-$(sed -nE 's/^URIs: *([^ ]+).*/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -1)}
mirror=${mirror:-http://deb.debian.org/debian}
if [ -n "${TRITONZ_PACKAGE_ROOT:-}" ] && [ -d "$TRITONZ_PACKAGE_ROOT/usr" ]; then
    ROOT=$TRITONZ_PACKAGE_ROOT
else
    start=$(date +%s)
    check "debootstrap: a minimal Debian 12 root from $mirror" \
        debootstrap --variant=minbase bookworm "$ROOT" "$mirror" > "$TMP/debootstrap.log" 2>&1 ||
        { tail -20 "$TMP/debootstrap.log"; finish; exit 1; }
    echo "   ($(( $(date +%s) - start )) s)"
fi
cp /etc/resolv.conf "$ROOT/etc/resolv.conf"
cp "$deb" "$ROOT/tmp/tritonz.deb"
mount -t proc proc "$ROOT/proc"
start=$(date +%s)
check "apt installs the package and what it depends on into the clean root" \
    chroot "$ROOT" sh -c 'apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --reinstall --no-install-recommends /tmp/tritonz.deb' \
    > "$TMP/apt.log" 2>&1 || { tail -20 "$TMP/apt.log"; finish; exit 1; }
echo "   ($(( $(date +%s) - start )) s; $(grep -oE 'Need to get [^ ]+ [kMG]?B' "$TMP/apt.log" | head -1))"

# --- what got installed ---------------------------------------------------------------------
check "tritonz --version runs" chroot "$ROOT" tritonz --version
for s in propulsion manipulation sensing video gateway sim; do
    check "tritonz-$s runs and takes its config from /etc/tritonz" \
        bash -c "chroot '$ROOT' tritonz-$s --help | grep -qE -- '--config TEXT=/etc/tritonz/[a-z]+\.yaml'"
done
check "propulsion --write-neutral (systemd's ExecStopPost) runs with the installed config" \
    chroot "$ROOT" tritonz-propulsion --write-neutral
check "the configs and the environment file are conffiles (an upgrade keeps local edits)" bash -c \
    "chroot '$ROOT' dpkg-query -W -f='\${Conffiles}' tritonz | grep -q '/etc/tritonz/propulsion.yaml' &&
     chroot '$ROOT' dpkg-query -W -f='\${Conffiles}' tritonz | grep -q '/etc/tritonz/tritonz.env'"
check "system user tritonz made on install, no login shell" \
    bash -c "chroot '$ROOT' getent passwd tritonz | grep -qE ':/usr/sbin/nologin$|:/sbin/nologin$'"
check "the device groups the units name exist (i2c, gpio, dialout, video)" \
    bash -c "for g in i2c gpio dialout video; do chroot '$ROOT' getent group \$g > /dev/null || exit 1; done"
units="tritonz.target nft-tritonz.service tritonz-propulsion.service tritonz-manipulation.service tritonz-sensing.service tritonz-video.service tritonz-gateway.service tritonz-sim.service tritonz-recorder.service tritonz-web.service"
# verify exits 0 on some findings (an unknown key is only a warning): any output is a failure.
chroot "$ROOT" sh -c "cd /usr/lib/systemd/system && systemd-analyze verify $units" > "$TMP/verify.log" 2>&1
verify_rc=$?
check "systemd-analyze verify: every unit, no finding" bash -c "[ $verify_rc -eq 0 ] && ! [ -s '$TMP/verify.log' ]" ||
    cat "$TMP/verify.log"
exposure=$(chroot "$ROOT" systemd-analyze security --offline=yes /usr/lib/systemd/system/tritonz-propulsion.service 2>/dev/null |
    grep -oE 'Overall exposure level[^:]*: [0-9.]+ [A-Z]+' | sed 's/.*: //')
check "systemd-analyze security rates propulsion's unit OK or better: $exposure" bash -c "[[ '$exposure' =~ (OK|SAFE)$ ]]"
umount "$ROOT/proc"

# --- boot it --------------------------------------------------------------------------------
cat > "$TMP/boot.sh" <<EOF
set -e
mount --bind "$ROOT" "$ROOT"
mount -t proc proc "$ROOT/proc"
mount --rbind /dev "$ROOT/dev"
mount -t tmpfs tmpfs "$ROOT/dev/shm"
mount -t sysfs sysfs "$ROOT/sys"
mount -t cgroup2 cgroup2 "$ROOT/sys/fs/cgroup"
mount -t tmpfs tmpfs "$ROOT/run"
exec chroot "$ROOT" /lib/systemd/systemd --system --log-target=journal
EOF
unshare --pid --fork --mount --uts --net bash "$TMP/boot.sh" > "$TMP/boot.log" 2>&1 &
boot=$!
pids+=($boot)
for _ in $(seq 100); do
    SYSD=$(pgrep -P "$boot" | head -1)
    [ -n "$SYSD" ] && [ "$(cat /proc/$SYSD/comm 2>/dev/null)" = systemd ] && break
    sleep 0.1
done
IN() { nsenter -t "$SYSD" -m -p -n -r -w "$@"; }
nsenter -t "$SYSD" -n ip link set lo up
# The topside's CLI on the vehicle itself, with the vehicle's environment file.
VCLI() { IN sh -c 'set -a; . /etc/tritonz/tritonz.env; exec tritonz "$@"' tritonz "$@"; }
booted() { [[ $(IN systemctl is-system-running 2>/dev/null) =~ ^(starting|running|degraded)$ ]]; }
check "systemd boots the root as PID 1 of its namespaces" eventually 20 booted ||
    { echo "   is-system-running: $(IN systemctl is-system-running 2>&1)"; cat "$TMP/boot.log"; }
check "systemctl enable --now tritonz.target tritonz-sim.service" \
    IN systemctl enable --now tritonz.target tritonz-sim.service > "$TMP/enable.log" 2>&1 || cat "$TMP/enable.log"
services="propulsion manipulation sensing video gateway sim"
all_active() { for s in $services; do IN systemctl is-active -q "tritonz-$s" || return 1; done; }
check "all six services active (each said READY=1)" eventually 20 all_active
# journal_has UNIT PATTERN (not a pipe: under pipefail, grep -q leaving early would fail it)
journal_has() { grep -q "$2" <<< "$(IN journalctl -u "$1" --no-pager)"; }
check "the firewall unit loaded its table" bash -c "nsenter -t $SYSD -n nft list table inet tritonz > /dev/null"
main_pid() { IN systemctl show -p MainPID --value "tritonz-$1"; }
restarts() { IN systemctl show -p NRestarts --value "tritonz-$1"; }
check "the services run as user tritonz" test "$(IN stat -c %U /proc/$(main_pid propulsion))" = tritonz
VCLI status --once > "$TMP/status0.txt" 2>&1
check "tritonz status on the vehicle: every service reports OK or DEGRADED (the gateway has no radio)" bash -c \
    "for s in propulsion manipulation sensing video simulator; do grep -qE \"^  \$s +OK \" '$TMP/status0.txt' || exit 1; done;
     grep -qE '^  gateway +(OK|DEGRADED) ' '$TMP/status0.txt'" || cat "$TMP/status0.txt"

# The recorder: off until enabled; enabled, it records as user tritonz into its state directory.
check "tritonz-recorder is not started by the target" bash -c "! nsenter -t $SYSD -m -p -n -r -w systemctl is-active -q tritonz-recorder"
IN systemctl enable --now tritonz-recorder.service > "$TMP/recorder-enable.log" 2>&1
dive_written() { IN sh -c 'stat -c %U /var/lib/tritonz/dives/dive-*.mcap 2>/dev/null' | grep -q '^tritonz$'; }
check "  enabled, it writes a dive into /var/lib/tritonz/dives as user tritonz" eventually 30 dive_written ||
    IN journalctl -u tritonz-recorder --no-pager | tail -5
IN systemctl disable --now tritonz-recorder.service > /dev/null 2>&1  # the rest of this test measures the flying services alone

# The web page from the vehicle: off until enabled; the pilot token made on install guards it.
check "tritonz-web is not started by the target" bash -c "! nsenter -t $SYSD -m -p -n -r -w systemctl is-active -q tritonz-web"
token_stat=$(IN stat -c '%U:%G %a %s' /etc/tritonz/web.token 2>&1)
check "the install made the pilot token /etc/tritonz/web.token: root:tritonz, mode 640, 24 characters ($token_stat)" \
    test "$token_stat" = "root:tritonz 640 25"
IN systemctl enable --now tritonz-web.service > "$TMP/web-enable.log" 2>&1
check "  enabled, it says READY=1 (active)" eventually 20 IN systemctl is-active -q tritonz-web ||
    IN journalctl -u tritonz-web --no-pager | tail -5
check "  as user tritonz" test "$(IN stat -c %U /proc/"$(IN systemctl show -p MainPID --value tritonz-web)")" = tritonz
web_code() { nsenter -t "$SYSD" -n curl -s -o /dev/null -w '%{http_code}' -X POST -H 'Content-Length: 0' "$@" http://127.0.0.1:8080/api/disarm; }
check "  a control call without the token: 401; with it: 200" \
    bash -c "[ \"\$1\" = 401 ] && [ \"\$2\" = 200 ]" _ "$(web_code)" "$(web_code -H "Authorization: Bearer $(IN cat /etc/tritonz/web.token)")"
IN systemctl disable --now tritonz-web.service > /dev/null 2>&1

# --- flying ---------------------------------------------------------------------------------
VCLI topic echo propulsion/thrusters --json > "$TMP/thrusters.json" 2>&1 &
pids+=($!)
# The topside's pilot writer (its pid is in systemd's namespace; procps is not in the root).
# Started in a subshell: not a job of this shell, whose "Killed" notices would fill the log.
pilot() { (VCLI topic pub pilot/command "{surge: $1, gain: 1, source: TOPSIDE}" --rate 20 --strength 40 --quiet > /dev/null 2>&1 &); }
pilot_kill() {
    IN sh -c 'for p in /proc/[0-9]*; do
        [ "$(cat $p/comm 2>/dev/null)" = tritonz ] && tr "\0" " " < $p/cmdline | grep -q "topic pub pilot/command" && kill -9 ${p#/proc/}
    done; true'
}
# Propulsion arms only with the stick centred: centred, armed, then surge 0.5.
CLI=VCLI  # for lib.sh's arm_when_ready
arm() {
    local rc
    pilot_kill
    pilot 0
    arm_when_ready 5 > "$TMP/arm.txt"
    rc=$?
    pilot_kill
    pilot 0.5
    [ $rc -eq 0 ] || cat "$TMP/arm.txt"
    return $rc
}
flying() { tail -n 5 "$TMP/thrusters.json" | grep -q '"name":"h_port","effort":0.5,'; }
check "armed" arm && check "  flying: surge 0.5 on the thrusters" eventually 5 flying

# kill_and_wait SERVICE SIGNAL: sends it, waits for a new main pid that systemd calls running (it
# said READY=1 again: in the data space with its hardware open); prints ms from the signal.
kill_and_wait() {
    local old new since _
    old=$(main_pid "$1")
    since=$(date +%s%N)
    IN sh -c "kill -$2 $old"  # a pid of systemd's namespace
    for _ in $(seq 150); do
        new=$(main_pid "$1")
        if [ "$new" != 0 ] && [ "$new" != "$old" ] && [ "$(IN systemctl show -p SubState --value "tritonz-$1")" = running ]; then
            echo $(( ($(date +%s%N) - since) / 1000000 ))
            return 0
        fi
        sleep 0.05
    done
    echo "never"
    return 1
}

# kill -9 of propulsion while flying.
before=$(date +%s%N)
others_before=$(for s in manipulation sensing video gateway sim; do echo -n "$(main_pid $s) "; done)
ready_ms=$(kill_and_wait propulsion 9)
check "kill -9 propulsion: systemd restarts it, READY again after ${ready_ms} ms" test "$ready_ms" != never
sleep 1.5
outage=$(longest_gap_after "$TMP/thrusters.json" "$before")
check "  its outputs back in the data space within 2 s: longest gap in propulsion/thrusters ${outage} ms" \
    test "${outage:-99999}" -lt 2000
check "  it came back disarmed: all thrusters neutral though the pilot still streams surge 0.5" \
    bash -c "tail -n 3 '$TMP/thrusters.json' | grep -q '\"name\":\"h_port\",\"effort\":0,' && ! tail -n 3 '$TMP/thrusters.json' | grep -q '\"effort\":0.5,'"
VCLI topic echo propulsion/status --json --once --timeout 5 > "$TMP/status_after.json" 2>&1
check "  propulsion/status says disarmed" grep -q '"armed":false' "$TMP/status_after.json"
# Under the unit's hardening the record of an armed process survives the restart only in its
# RuntimeDirectory (kept across restarts): the new process says why the vehicle stopped.
check "  and why: the previous process was lost while armed" \
    grep -qE '"reason":"FAILSAFE_PROPULSION_RESTART","disarmed":true,"detail":"previous process \(pid [0-9]+\) lost at [0-9:]{8} while armed"' \
    "$TMP/status_after.json" || grep -o '"last_event":{[^}]*}' "$TMP/status_after.json"
check "  the other five services kept running (same pids, not restarted)" \
    test "$others_before" = "$(for s in manipulation sensing video gateway sim; do echo -n "$(main_pid $s) "; done)"
new_pid=$(main_pid propulsion)
# The new process's first health sample can trail its outputs by a second (discovery).
shows_restart() { VCLI status --once > "$TMP/status1.txt" 2>&1; grep -qE "^  propulsion .*pid $new_pid  up [0-9.]+ s" "$TMP/status1.txt"; }
check "  tritonz status shows the restart: propulsion pid $new_pid, up a few seconds" eventually 10 shows_restart ||
    cat "$TMP/status1.txt"
check "  systemd's ExecStopPost wrote neutral after the kill" \
    journal_has tritonz-propulsion 'nothing to make neutral\|neutral (.* us) written'
check "  and the pilot re-arms it" arm &&
    check "  flying again" eventually 5 flying

# kill -9 of each other service: restarted, propulsion flies on untouched.
for s in manipulation sensing video gateway sim; do
    prop=$(main_pid propulsion)
    ms=$(kill_and_wait "$s" 9)
    sleep 0.3
    check "kill -9 $s: restarted, READY after ${ms} ms; propulsion still flying, same pid" \
        bash -c "[ '$ms' != never ] && [ '$(main_pid propulsion)' = '$prop' ]" && check "  flying" flying
done

# The pilot path breaks (the topside's writer killed): propulsion's failsafe, not systemd.
pilot_kill
neutral() { tail -n 2 "$TMP/thrusters.json" | grep -q '"name":"h_port","effort":0,'; }
check "pilot killed: propulsion's failsafe makes the thrusters neutral within 1 s" eventually 1 neutral
VCLI topic echo propulsion/status --json --once --timeout 5 > "$TMP/failsafe.json" 2>&1
check "  failsafe PILOT_LOSS in propulsion/status" grep -q '"failsafe_reason":"FAILSAFE_PILOT_LOSS"' "$TMP/failsafe.json" ||
    cat "$TMP/failsafe.json"

# A frozen propulsion (SIGSTOP): the watchdog catches it, systemd aborts and restarts it.
check "re-armed and flying" arm && check "  thrusters follow the pilot" eventually 5 flying
before=$(date +%s%N)
ms=$(kill_and_wait propulsion STOP)
check "SIGSTOP propulsion: the watchdog fires, systemd restarts it, READY after ${ms} ms (WatchdogSec=2s)" \
    bash -c "[ '$ms' != never ] && [ '$ms' -lt 4000 ]"
check "  systemd says why: Result=watchdog" \
    journal_has tritonz-propulsion 'Watchdog timeout'
sleep 1
check "  the thawed-and-aborted process replayed nothing: back disarmed, neutral, pilot still streaming" \
    bash -c "tail -n 3 '$TMP/thrusters.json' | grep -q '\"name\":\"h_port\",\"effort\":0,'"
echo "   outage in propulsion/thrusters: $(longest_gap_after "$TMP/thrusters.json" "$before") ms"

# --- DDS Security, set up as docs/deployment.md says for the Pi -------------------------------------------
"$BUILD/tools/tritonz" keys --out "$TMP/keys" > /dev/null
mkdir -p "$ROOT/etc/tritonz/keys"
cp -r "$TMP/keys/ca.pem" "$TMP/keys/governance.p7s" "$TMP/keys/vehicle" "$TMP/keys/gateway" "$TMP/keys/topside" \
    "$ROOT/etc/tritonz/keys/"
IN sh -c 'chown -R root:tritonz /etc/tritonz/keys && chmod 640 /etc/tritonz/keys/*/key.pem &&
          echo TRITONZ_KEYS=/etc/tritonz/keys >> /etc/tritonz/tritonz.env'
pilot_kill
IN systemctl restart tritonz.target tritonz-sim.service > "$TMP/restart.log" 2>&1
check "TRITONZ_KEYS in the env file: all six services come back as user tritonz, READY" eventually 30 all_active ||
    IN journalctl -u tritonz-propulsion --no-pager | tail -5
# A secure participant is only listed once its handshake with each service is done: asked up to
# five times (one run saw the simulator missing 2 s after the restart).
all_report_secure() {
    local s _
    for _ in 1 2 3 4 5; do
        VCLI status --once > "$TMP/status_secure.txt" 2>&1
        for s in propulsion manipulation sensing video simulator gateway; do
            grep -qE "^  $s +(OK|DEGRADED) " "$TMP/status_secure.txt" || continue 2
        done
        return 0
    done
    return 1
}
check "  tritonz status with the topside's keys: every service reports" all_report_secure ||
    cat "$TMP/status_secure.txt"
check "  a participant without keys reads nothing" bash -c "! nsenter -t $SYSD -m -p -n -r -w sh -c \
    'set -a; . /etc/tritonz/tritonz.env; unset TRITONZ_KEYS; tritonz topic echo propulsion/thrusters --once --timeout 5' > /dev/null 2>&1"
finish
