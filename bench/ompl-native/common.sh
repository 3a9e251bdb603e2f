# Shared by run-ik.sh and run-goal.sh (source it; not meant to be run on its own).
# BIN: the patched driver (build.sh); RESULTS: results folder, raw logs go to $RESULTS/raw.
BUILD=${BUILD:-$HOME/ompl-native}
BIN=$(readlink -f "${BIN:-$BUILD/bench_PlanarManipulator_goal}")
RESULTS=${RESULTS:-$HOME/ompl-native/results}
RAW=$RESULTS/raw
TIMEOUT=${TIMEOUT:-10}   # s per run
RUNS=${RUNS:-3}
NICE=${NICE:-5}
PLANNERS=${PLANNERS:-"RRTConnect KPIECE1 XXL TSRRT STRIDE"}
mkdir -p "$RAW"
RAW=$(cd "$RAW" && pwd)   # absolute: the benchmark runs inside $RAW/console
mkdir -p "$RAW/console"
[ -x "$BIN" ] || { echo "no driver at $BIN; run bench/ompl-native/build.sh first" >&2; exit 1; }

phase_load() {  # label: append the machine load (uptime) to $RAW/load.txt
    echo "$(date -Is) $1: $(uptime)" >> "$RAW/load.txt"
}

one() {  # mode(ik|goal) problem links planner [goalfile]
    local mode=$1 p=$2 n=$3 pl=$4 gf=${5:-}
    local tag=${p}_n${n}_${pl}_${mode}
    if [ -s "$RAW/$tag.log" ] && [ -z "${FORCE:-}" ]; then
        # ik: done already. goal: done already with this very goal configuration (else redo it).
        if [ "$mode" = ik ] || grep -qxF "goal_config: $(tr -d '\n' < "$gf")" "$RAW/$tag.meta"; then
            echo "exists $tag (FORCE=1 to redo)"; return
        fi
        echo "redo $tag: goal configuration changed"
    fi
    local extra=()
    [ "$mode" = goal ] && extra=(--goal-config "$gf")
    local cmd=(nice -n "$NICE" "$BIN" -p "$p" -l "$n" -r "$RUNS" -t "$TIMEOUT" --planners "$pl" --log "$RAW/$tag.log" "${extra[@]}")
    {
        echo "cmd: ${cmd[*]}"
        [ "$mode" = goal ] && echo "goal_config: $(tr -d '\n' < "$gf")"
        echo "start: $(date -Is) load: $(cut -d' ' -f1-3 /proc/loadavg)"
    } > "$RAW/$tag.meta"
    # run inside $RAW/console: OMPL's Benchmark drops an ompl_<host>_<date>.console file into the cwd
    ( cd "$RAW/console" && /usr/bin/time -f "time: wall %e s user %U s sys %S s maxrss %M KB" -a -o "$RAW/$tag.meta" \
        "${cmd[@]}" > "$RAW/$tag.out" 2>&1 )
    local rc=$?
    echo "rc: $rc" >> "$RAW/$tag.meta"
    echo "end: $(date -Is) load: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$RAW/$tag.meta"
    echo "done $tag rc=$rc"
}
