#!/usr/bin/env bash
# Usage errors of every TritonZ program (issue 23, items 10-12): one line on stderr, naming the
# option or argument at fault, exit 2; never CLI11's "Run with --help" or its raw ranges. Then the
# sentences of the commonest failures: nothing answering an arm, a config moved away from the
# files it names.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
DEPLOY=$(cd "$2" && pwd)
CLI=$BUILD/tools/tritonz
PROP=$BUILD/services/propulsion/tritonz-propulsion
export TRITONZ_VEHICLE=usage$$
source "$(dirname "$0")/lib.sh"

# usage LINE ARGS...: `tritonz ARGS` exits 2 and prints exactly LINE on stderr, nothing else.
usage() {
    local want=$1; shift
    "$CLI" "$@" > "$TMP/out" 2> "$TMP/err"
    local rc=$?
    check "tritonz $*: exit 2, '$want'" bash -c "test $rc -eq 2 && test \"\$(cat '$TMP/err')\" = \"\$1\" && ! test -s '$TMP/out'" _ "$want" ||
        { echo "   exit $rc, stderr:"; sed 's/^/   | /' "$TMP/err"; }
}
usage "tritonz topic pub: --count: must be a whole number of at least 1, not '0'" topic pub pilot/command '{}' --rate 10 --count 0
usage "tritonz status: --domain: must be a whole number from 0 to 232, not 'abc'" --domain abc status --once
usage "tritonz status: --domain: must be a whole number from 0 to 232, not '233'" status --once --domain 233
usage "tritonz mode: must be one of manual, depth-hold, heading-hold, stabilize, not 'hover'" mode hover
usage "tritonz topic echo: topic: '-1' is an unknown option" topic echo -1 sensing/leak
usage "tritonz status: unknown option '--bogus'" status --bogus
usage "tritonz status: --interval: must be a number from 0.05 to 3600, not '0'" status --interval 0
usage "tritonz gripper: action is required" gripper
usage "tritonz gripper: position: must be a number from 0 to 1, not '2'" gripper set 2
usage "tritonz gripper: action: must be one of open, close, stop, set, not 'grab'" gripper grab
usage "tritonz topic hz: --timeout: must be a number over 0, not 'nan'" topic hz pilot/command --timeout nan
usage "tritonz topic pub: --rate: must be a number from 0.01 to 10000, not 'fast'" topic pub pilot/command '{}' --rate fast
usage "tritonz: status --json goes with --once" status --json
usage "tritonz: --count and --duration go with --rate: without it one sample is sent" topic pub pilot/command '{surge: 0.5}' --count 5
usage "tritonz topic echo: unexpected argument 'frobnicate'" topic echo pilot/command frobnicate

# A service's usage errors have the same shape, with its own name.
"$PROP" --domain 999 > /dev/null 2> "$TMP/perr"; rc=$?
check "tritonz-propulsion --domain 999: exit 2, one line naming the option" \
    bash -c "test $rc -eq 2 && test \"\$(cat '$TMP/perr')\" = \"tritonz-propulsion: --domain: must be a whole number from 0 to 232, not '999'\"" ||
    cat "$TMP/perr"
"$PROP" --backend gpio > /dev/null 2> "$TMP/perr"; rc=$?
check "tritonz-propulsion --backend gpio: exit 2, the backends there are" \
    bash -c "test $rc -eq 2 && test \"\$(cat '$TMP/perr')\" = \"tritonz-propulsion: --backend: must be one of sim, pca9685, sysfs-pwm, mcu, not 'gpio'\"" ||
    cat "$TMP/perr"

# Nothing answers an arm: said as a sentence, with the two reasons a running vehicle may not answer.
"$CLI" arm --timeout 1 > /dev/null 2> "$TMP/arm.err"; rc=$?
check "arm with no propulsion: exit 1, one sentence, security named as a cause" bash -c "test $rc -eq 1 && test \$(wc -l < '$TMP/arm.err') -eq 1 &&
    grep -qx 'tritonz: arm: no propulsion service answers on propulsion/arm: tritonz-propulsion is not running or not reachable, or the vehicle runs DDS Security and this side has no TRITONZ_KEYS' '$TMP/arm.err'" ||
    cat "$TMP/arm.err"

# A config copied alone to another folder: the error names the key that names the missing file and
# where it was looked for.
mkdir -p "$TMP/moved"
cp "$DEPLOY/config/propulsion.yaml" "$TMP/moved/"
timeout 20 "$PROP" --config "$TMP/moved/propulsion.yaml" > /dev/null 2> "$TMP/moved.err"; rc=$?
check "a config moved away from frame.yaml: exit 1, the key and the path in one line" bash -c "test $rc -eq 1 &&
    test \$(grep -c . '$TMP/moved.err') -eq 1 &&
    grep -qF \"frame_file: cannot open '$TMP/moved/frame.yaml'\" '$TMP/moved.err'" || cat "$TMP/moved.err"

# topside.yaml (issue 29): every verb starts from it, the environment overrides it, options both;
# `config show` says where each setting came from; a broken file stops every verb with its line.
mkdir -p "$TMP/xdg/tritonz"
printf 'vehicle: filed%s\nprofile: tether\npeers: 127.0.0.1, 127.0.0.2\n' $$ > "$TMP/xdg/tritonz/topside.yaml"
topside() { XDG_CONFIG_HOME=$TMP/xdg env -u TRITONZ_VEHICLE -u TRITONZ_TOPSIDE_CONFIG "$CLI" "$@"; }
topside config show > "$TMP/show" 2>&1; rc=$?
check "config show: the file's vehicle, profile and peers, the environment's domain, each with its source" bash -c "test $rc -eq 0 &&
    grep -qxE 'vehicle +filed$$ +$TMP/xdg/tritonz/topside.yaml' '$TMP/show' &&
    grep -qxE 'profile +tether +$TMP/xdg/tritonz/topside.yaml' '$TMP/show' &&
    grep -qxE 'peers +127.0.0.1,127.0.0.2 +$TMP/xdg/tritonz/topside.yaml' '$TMP/show' &&
    grep -qxE 'domain +$TRITONZ_DOMAIN +environment TRITONZ_DOMAIN' '$TMP/show' &&
    grep -qxE 'keys +\(none: DDS Security off\) +default' '$TMP/show'" || cat "$TMP/show"
TRITONZ_PROFILE=lan topside config show --vehicle opt$$ > "$TMP/show2" 2>&1
check "  the environment over the file, an option over both" bash -c "
    grep -qxE 'vehicle +opt$$ +option --vehicle' '$TMP/show2' && grep -qxE 'profile +lan +environment TRITONZ_PROFILE' '$TMP/show2'" ||
    cat "$TMP/show2"
# A verb that names no vehicle reaches the file's: its echo hears a sample published to filed$$.
printf 'vehicle: filed%s\n' $$ > "$TMP/xdg/tritonz/topside.yaml"
topside topic echo pilot/command --once --timeout 10 --json > "$TMP/echo" 2>&1 &
echo_pid=$!
"$CLI" topic pub pilot/command '{surge: 0.25}' --vehicle filed$$ --rate 5 --duration 8 --quiet &
pub_pid=$!
wait $echo_pid; rc=$?
kill $pub_pid 2>/dev/null
check "topic echo with no --vehicle hears the topside file's vehicle" bash -c "test $rc -eq 0 && grep -q '\"surge\":0.25' '$TMP/echo'" ||
    cat "$TMP/echo"
printf 'vehicle: x\ndomian: 3\n' > "$TMP/xdg/tritonz/topside.yaml"
topside status --once > /dev/null 2> "$TMP/bad"; rc=$?
check "a misspelt key in topside.yaml: exit 2, one line with the file, line and key" bash -c "test $rc -eq 2 &&
    test \"\$(cat '$TMP/bad')\" = 'tritonz: $TMP/xdg/tritonz/topside.yaml:2: domian: unknown key'" || cat "$TMP/bad"
finish
