#!/usr/bin/env bash
# The demo's own goal ("ik-goal-sampler" mode): PlanarManipulatorIKGoal, EE within 1e-3 of the goal
# point, valid goal states made by the demo's background FABRIK thread.
# One process per (problem, n, planner), one at a time, under nice -n 5; 3 runs of 10 s each.
# usage: bash bench/ompl-native/run-ik.sh [N ...]     (default: 10 20 30 50 100)
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/common.sh"
NS=${*:-"10 20 30 50 100"}
for n in $NS; do
    phase_load "ik n=$n start"
    for p in corridor constricted; do for pl in $PLANNERS; do one ik "$p" "$n" "$pl"; done; done
    phase_load "ik n=$n end"
done
