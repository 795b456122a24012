#!/usr/bin/env bash
# README.md's sh blocks, run as a reader would run them (issue 29, part 1): every block but "The
# two commands" (CI runs those: .ci/run is the second), each in the source tree against its
# build, each within 3 minutes and exiting 0. The blocks' commands name build/ as README does;
# with another build directory this test is skipped (exit 77).
set -uo pipefail
SRC=$(cd "$1" && pwd)
BUILD=$(cd "$2" && pwd)
source "$(dirname "$0")/lib.sh"
if [ "$BUILD" != "$SRC/build" ]; then
    echo "readme test: README's commands use build/, this build is $BUILD: skipped"
    exit 77
fi
# Each block into its own file, named by its section: awk prints "== SECTION" before each.
awk -v dir="$TMP" '
    /^## / { section = substr($0, 4) }
    /^```sh$/ { n++; f = sprintf("%s/block%02d.sh", dir, n); print section > (f ".section"); inside = 1; next }
    /^```/ && inside { inside = 0; close(f); next }
    inside { print > f }' "$SRC/README.md"
blocks=0
for f in "$TMP"/block*.sh; do
    section=$(cat "$f.section")
    [ "$section" = "The two commands" ] && continue
    blocks=$((blocks + 1))
    first=$(grep -m1 -v '^\s*$' "$f" | sed 's/ *#.*//')
    (cd "$SRC" && timeout 180 bash -e -o pipefail "$f") > "$f.log" 2>&1
    rc=$?
    check "README, \"$section\": $first ... exits 0 ($(wc -l < "$f") lines)" test "$rc" = 0 ||
        { echo "   exit $rc; the last lines:"; tail -15 "$f.log"; }
done
check "README has blocks to run besides the two commands ($blocks)" test "$blocks" -ge 2

# Every relative link of README, docs/ and PROTOCOL.md reaches a file, and a #part a heading in it
# (GitHub's anchors: lower case, punctuation dropped, spaces as hyphens).
anchors_of() { sed -nE 's/^#+ (.*)/\1/p' "$1" | tr 'A-Z' 'a-z' | sed -E 's/[^a-z0-9 _-]//g; s/ /-/g'; }
broken=()
links=0
for doc in "$SRC/README.md" "$SRC"/docs/*.md "$SRC/gateway/PROTOCOL.md"; do
    while read -r target; do
        links=$((links + 1))
        file=${target%%#*}; part=${target#"$file"}; part=${part#\#}
        path=$(dirname "$doc")/$file
        [ -z "$file" ] && path=$doc
        if [ ! -e "$path" ]; then broken+=("${doc#$SRC/}: $target (no such file)"); continue; fi
        if [ -n "$part" ] && ! anchors_of "$path" | grep -qx -- "$part"; then broken+=("${doc#$SRC/}: $target (no such heading)"); fi
    done < <(grep -oE '\]\([^)]+\)' "$doc" | sed -E 's/^\]\(//; s/\)$//' | grep -vE '^(https?|file|mailto):')
done
check "every relative link in README, docs/ and PROTOCOL.md reaches its file and heading ($links links)" test "${#broken[@]}" -eq 0 ||
    printf '   %s\n' "${broken[@]}"
finish
