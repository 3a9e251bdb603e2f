#!/usr/bin/env bash
# "goal-state" mode: for every file GOALDIR/{problem}-{n}.txt (n comma-separated joint angles, rad),
# benchmark all five planners with --goal-config FILE: the goal is an ompl::base::GoalState at that
# configuration, joint-space threshold 1e-3, no IK goal-sampling thread. Same problem, state space,
# checker, motion validator and planners as the demo. Raw logs go to the same $RESULTS/raw as run-ik.sh.
# The driver first checks each goal (bounds + the demo's validity checker) and the file is skipped,
# with an error, if it fails.
# usage: bash bench/ompl-native/run-goal.sh GOALDIR
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/common.sh"
GOALDIR=${1:?usage: run-goal.sh GOALDIR (files named corridor-100.txt, constricted-10.txt, ...)}
[ -d "$GOALDIR" ] || { echo "no folder $GOALDIR" >&2; exit 1; }
GOALDIR=$(cd "$GOALDIR" && pwd)
shopt -s nullglob
files=("$GOALDIR"/*.txt)
[ ${#files[@]} -gt 0 ] || { echo "no *.txt in $GOALDIR" >&2; exit 1; }
for f in "${files[@]}"; do
    b=$(basename "$f" .txt)
    if [[ ! $b =~ ^(corridor|constricted)-([0-9]+)$ ]]; then echo "skipping $f: name is not {corridor|constricted}-{n}.txt" >&2; continue; fi
    p=${BASH_REMATCH[1]}; n=${BASH_REMATCH[2]}
    if ! "$BIN" -p "$p" -l "$n" -r 0 --goal-config "$f" > "$RAW/${p}_n${n}_goalcheck.txt" 2>&1; then
        cat "$RAW/${p}_n${n}_goalcheck.txt" | grep -E "GOALCONFIG|ERROR" >&2; echo "skipping $f" >&2; continue
    fi
    grep GOALCONFIG "$RAW/${p}_n${n}_goalcheck.txt"
    phase_load "goal $p n=$n start"
    for pl in $PLANNERS; do one goal "$p" "$n" "$pl" "$f"; done
    phase_load "goal $p n=$n end"
done
