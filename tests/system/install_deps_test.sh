#!/usr/bin/env bash
# tools/install-deps.sh's three sets (issue 29, part 4): --runtime is what the built binaries
# link and nothing to build or test with; --build adds no test tool; an unknown option is a
# usage error. The Debian package's Depends is checked against the test set in package_test.sh.
set -uo pipefail
DEPS=$1
shift
bins=("$@")  # the binaries the package ships
source "$(dirname "$0")/lib.sh"

runtime=$(bash "$DEPS" --list --runtime)
build=$(bash "$DEPS" --list --build)
testset=$(bash "$DEPS" --list --test)
all=$(bash "$DEPS" --list)
check "--runtime lists packages" test "$(wc -l <<< "$runtime")" -gt 10
check "--runtime has no development package" bash -c "! grep -E -- '-dev$|^build-essential$|^cmake$' <<< '$runtime'"
test_only=$(comm -23 <(sort <<< "$testset") <(sort <<< "$runtime"$'\n'"$build"))
check "the test set has tools of its own (chromium, debootstrap, clang)" bash -c \
    "for p in chromium debootstrap clang; do grep -qx \$p <<< '$test_only' || exit 1; done"
check "--build has no test tool" test -z "$(comm -12 <(sort <<< "$build") <(sort <<< "$test_only"))"
check "no option is all three sets" test "$(sort -u <<< "$all")" = "$(sort -u <<< "$runtime"$'\n'"$build"$'\n'"$testset")"
out=$(bash "$DEPS" --everything 2>&1); rc=$?
check "an unknown option: exit 2, one line naming it" bash -c "[ $rc -eq 2 ] && [ \$(wc -l <<< '$out') -eq 1 ] && grep -q -- '--everything' <<< '$out'"

# Every library a shipped binary needs (its ELF NEEDED entries, resolved as the loader does)
# comes from a --runtime package or from one every Debian has (priority required).
# The libraries each binary names, resolved; then their packages in one dpkg call.
declare -A user_of  # resolved path -> "binary: soname"
for b in "${bins[@]}"; do
    needed=$(objdump -p "$b" | awk '/NEEDED/ { print $2 }')
    while read -r name path; do
        grep -qx "$name" <<< "$needed" && user_of[$(readlink -f "$path")]="$(basename "$b"): $name"
    done < <(ldd "$b" | awk '$2 == "=>" && $3 ~ /^\// { print $1, $3 }')
done
check "the binaries link libraries (${#user_of[@]} distinct)" test "${#user_of[@]}" -gt 10
# dpkg knows a file by the path its package ships: /lib/... for some, /usr/lib/... for others
# (a merged /usr shows both), so each is asked for under both names.
declare -A key_of
for path in "${!user_of[@]}"; do key_of[$path]=$path; key_of[${path#/usr}]=$path; done
uncovered=()
while IFS= read -r line; do
    pkg=${line%%:*}; pkg=${pkg%%,*}; key=${key_of[${line#*: }]:-}
    [ -n "$key" ] && [ -n "${user_of[$key]:-}" ] || continue
    grep -qx "$pkg" <<< "$runtime" || uncovered+=("${user_of[$key]} ($pkg)")
    unset "user_of[$key]"
done < <(dpkg -S "${!key_of[@]}" 2>/dev/null)
for path in "${!user_of[@]}"; do uncovered+=("${user_of[$path]} (no package owns $path)"); done
check "every library the binaries link is in --runtime" test "${#uncovered[@]}" -eq 0 ||
    printf '  not covered: %s\n' "${uncovered[@]}" | sort -u
finish
