#!/usr/bin/env bash
# Builds bench_PlanarManipulator: OMPL 1.5.2's PlanarManipulator demo with the anchor's driver patch
# plus the goal-config patch (goal-config.diff), exactly like the anchor's build.sh
# (g++ -O3 -DNDEBUG, against Debian's libompl-dev 1.5.2). The demo sources (src/, verbatim from the
# OMPL tag 1.5.2) are taken from the anchor directory ANCHOR.
# usage: ANCHOR=/work/shared/ompl-native BUILD=$HOME/ompl-native bash bench/ompl-native/build.sh
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ANCHOR=${ANCHOR:-$HERE/../../../shared/ompl-native}
BUILD=${BUILD:-$HOME/ompl-native}
mkdir -p "$BUILD"
OMPL_LIBS=$(pkg-config --libs ompl | sed 's/-L_link_dirs-NOTFOUND//')
g++ -O3 -DNDEBUG -std=c++14 $(pkg-config --cflags ompl) -I/usr/include/eigen3 -I"$ANCHOR"/src \
    "$HERE"/PlanarManipulatorBench.cpp "$ANCHOR"/src/PlanarManipulator.cpp "$ANCHOR"/src/PolyWorld.cpp \
    -o "$BUILD"/bench_PlanarManipulator_goal \
    $OMPL_LIBS -lboost_program_options $(pkg-config --libs yaml-cpp)
echo "built $BUILD/bench_PlanarManipulator_goal"
