#!/usr/bin/env bash
# README's two commands, word for word, on a minimal Debian 12 as a new user gets it: debootstrap
# --variant=minbase bookworm, a clean clone of this repository's HEAD (committed work only) in
# /root/tritonz, each command run there under systemd-nspawn (own mount, PID and IPC namespaces,
# every capability, the host's network so apt reaches the mirror; tests make their own network
# namespaces). Prints each command's result and time, and the packages the first one installed.
# Run it before resolving an issue that adds a dependency: CI on a developer's machine cannot see
# a missing install step. Needs root; installs debootstrap and systemd-container if missing.
#   tools/fresh-check.sh [--only demo|test] [--keep] [--mirror URL]
#     --only   run one of the two commands (default: both, in README's order, in one root)
#     --keep   leave the root under /var/tmp for a look afterwards
# Exit 0 when every command run exited 0. The whole run takes about as long as .ci/run plus the
# demo (an hour on the 2-core machine) and downloads about 1 GB.
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
only=""
keep=0
mirror=${TRITONZ_DEBIAN_MIRROR:-$(sed -nE 's/^URIs: *([^ ]+).*/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -1)}
mirror=${mirror:-http://deb.debian.org/debian}
while [ $# -gt 0 ]; do
    case $1 in
        --only) only=${2:?--only takes demo or test}; shift 2 ;;
        --keep) keep=1; shift ;;
        --mirror) mirror=${2:?--mirror takes a URL}; shift 2 ;;
        *) echo "fresh-check: unknown option $1 (see the comment at the top of $0)" >&2; exit 2 ;;
    esac
done
case $only in ""|demo|test) ;; *) echo "fresh-check: --only takes demo or test, not '$only'" >&2; exit 2 ;; esac
[ "$(id -u)" -eq 0 ] || { echo "fresh-check: needs root (debootstrap, systemd-nspawn)" >&2; exit 1; }

# README's commands: the lines of the first sh block under "The two commands", comments cut.
mapfile -t commands < <(awk '/^## The two commands/ { s = 1 } s && /^```sh/ { b = 1; next } b && /^```/ { exit }
                             b { sub(/[ \t]*#.*/, ""); if ($0 != "") print }' "$SRC/README.md")
[ "${#commands[@]}" -eq 2 ] || { echo "fresh-check: README.md's 'The two commands' block has ${#commands[@]} commands, not 2" >&2; exit 1; }

missing=()
command -v debootstrap > /dev/null || missing+=(debootstrap)
command -v systemd-nspawn > /dev/null || missing+=(systemd-container)
command -v git > /dev/null || missing+=(git)
if [ ${#missing[@]} -gt 0 ]; then
    echo "fresh-check: installing ${missing[*]}"
    apt-get update -q > /dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" > /dev/null
fi

work=$(mktemp -d /var/tmp/tritonz-fresh.XXXXXX)
root=$work/root
# Each command's whole output, kept after the root is gone.
logs=$(mktemp -d /var/tmp/tritonz-fresh-logs.XXXXXX)
commit=$(git -C "$SRC" rev-parse --short HEAD)
cleanup() {
    if [ "$keep" -eq 1 ]; then echo "fresh-check: the root is kept in $root"; else rm -rf --one-file-system "$work"; fi
}
trap cleanup EXIT

start=$SECONDS
echo "fresh-check: debootstrap --variant=minbase bookworm from $mirror"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log"; echo "fresh-check: debootstrap failed" >&2; exit 1; }
cp /etc/resolv.conf "$root/etc/resolv.conf"
git clone -q --no-local "$SRC" "$root/root/tritonz"
mkdir -m 1777 "$work/tmp"
echo "fresh-check: minimal root ready in $((SECONDS - start)) s, $(chroot "$root" dpkg-query -W -f '.\n' | wc -l) packages; clone of $commit"
chroot "$root" dpkg-query -W -f '${Package}\n' | sort > "$work/packages-before"

run_in_root() {  # run_in_root LOG COMMAND: the command as README gives it, in the clone, as root
    # /proc/sys and /sys writable, as on a real machine (the tests' network namespaces set sysctls);
    # /tmp on disk as on a default Debian 12, not nspawn's nodev tmpfs (the package test's
    # debootstrap makes device nodes there).
    SYSTEMD_NSPAWN_API_VFS_WRITABLE=1 systemd-nspawn -q --register=no --keep-unit --as-pid2 --capability=all \
        --bind="$work/tmp:/tmp" \
        --system-call-filter='@mount @privileged @raw-io @clock @module @swap @reboot @obsolete @cpu-emulation @debug' \
        -D "$root" --chdir=/root/tritonz --pipe -E LANG=C.UTF-8 bash -c "$2" < /dev/null > "$1" 2>&1
}

results=()
failed=0
n=0
for cmd in "${commands[@]}"; do
    n=$((n + 1))
    name=$([ $n -eq 1 ] && echo demo || echo test)
    [ -z "$only" ] || [ "$only" = "$name" ] || continue
    log=$logs/$name.log
    echo "fresh-check: running '$cmd' (log: $log)"
    t0=$SECONDS
    rc=0
    run_in_root "$log" "$cmd" || rc=$?
    [ "$rc" -eq 0 ] || failed=1
    line=$(printf "%-24s exit %d in %d min %02d s" "$cmd" "$rc" $(((SECONDS - t0) / 60)) $(((SECONDS - t0) % 60)))
    results+=("$line")
    echo "fresh-check: $line; its last lines:"
    tail -15 "$log" | sed 's/^/    /'
    if [ $n -eq 1 ] || [ ${#results[@]} -eq 1 ]; then
        chroot "$root" dpkg-query -W -f '${Package}\n' | sort > "$work/packages-after"
        installed=$(comm -13 "$work/packages-before" "$work/packages-after")
        echo "fresh-check: '$cmd' installed $(wc -w <<< "$installed") packages:"
        tr '\n' ' ' <<< "$installed" | fold -s -w 100 | sed 's/^/    /'
        echo
    fi
done
echo "== fresh-check on minimal Debian 12 ($commit, $((SECONDS / 60)) min in all; logs in $logs)"
printf '   %s\n' "${results[@]}"
[ "$failed" -eq 0 ] && echo "fresh-check: passed" || echo "fresh-check: FAILED"
exit "$failed"
