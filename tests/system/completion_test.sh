#!/usr/bin/env bash
# deploy/bash-completion/tritonz: completes verbs, topic names and options, and does not drift
# from the CLI (its topic names are exactly the contract's; every option it offers a verb exists).
set -uo pipefail
CLI=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
COMPLETION=$2
source "$(dirname "$0")/lib.sh"
source "$COMPLETION"
complete_line() {  # complete_line WORDS...: what <Tab> after the last word offers
    COMP_WORDS=("$@")
    COMP_CWORD=$(($# - 1))
    COMPREPLY=()
    _tritonz
    printf '%s\n' "${COMPREPLY[@]}"
}
check "verbs" bash -c "test \"\$(echo \$(source '$COMPLETION'; COMP_WORDS=(tritonz t); COMP_CWORD=1; _tritonz; echo \${COMPREPLY[@]}))\" = 'topic teleop trial'"
check "gripper actions" test "$(echo $(complete_line tritonz gripper ''))" = "open close stop set"
check "topic subverbs" grep -qx echo <<< "$(complete_line tritonz topic e)"
check "topic names after a topic verb" grep -qx pilot/command <<< "$(complete_line tritonz topic echo pil)"
check "topic names after global options" grep -qx propulsion/status <<< "$(complete_line tritonz --vehicle rov topic info propulsion/st)"
check "options of topic pub" grep -qx -- --rate <<< "$(complete_line tritonz topic pub pilot/command --ra)"
check "no completion for an option's value" test -z "$(complete_line tritonz topic pub pilot/command --rate '')"
check "modes" grep -qx depth-hold <<< "$(complete_line tritonz mode d)"

contract=$("$CLI" topic type no/such 2>&1 | sed 's/.*the TritonZ topics are: //; s/, /\n/g' | sort)
script=$(tr ' ' '\n' <<< "$_tritonz_topics" | sort)
check "topic names are exactly the contract's" test "$contract" = "$script"
for verb in "teleop" "web" "topic list" "topic info" "topic type" "topic echo" "topic hz" "topic pub" "status" "arm" "gripper close" "mode stabilize" "trial surge" "trial depth" "trial heading" "handheld" "mcu-emulator" "keys" "record" "play x.mcap" "bag export x.mcap" "bag plot x.mcap" "bag repair x.mcap" "doctor"; do
    offered=$(complete_line tritonz $verb pilot/command -- | grep -vE '^--(domain|vehicle|profiles|help|version)$')
    known=$("$CLI" $verb --help 2>&1 | grep -oE '^\s+(-[a-z],)?--[a-z-]+' | sed 's/.*--/--/')
    missing=$(comm -23 <(sort <<< "$offered") <(sort <<< "$known"))
    check "every option offered for '$verb' exists" test -z "$missing" || echo "  not in --help: $missing"
done
finish
