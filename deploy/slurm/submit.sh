#!/usr/bin/env bash
# submit.sh: run a sharded `hgpp assemble` search on a Slurm cluster.
#
#   deploy/slurm/submit.sh [--wait] TASK CATALOGUE OUT [SHARDS] [SEED]
#
# Submits assemble.sbatch as a job array of SHARDS tasks (default 3; task i
# writes OUT/shard-i) and merge.sbatch depending on it (afterok: it runs only
# if every shard succeeded, and is cancelled otherwise), which writes
# OUT/merged: the same summary.json ranking and front.csv as an unsharded
# `hgpp assemble TASK --catalogue CATALOGUE --seed SEED` (SEED default 1).
# Slurm logs go to OUT/logs/.
#
# Prints the two job ids as shell assignments:
#   ARRAY_JOB_ID=123
#   MERGE_JOB_ID=124
# With --wait it then waits for the merge job to finish, prints the final
# state of every job, and exits 0 only if the merge COMPLETED. Without it,
# follow the jobs with `squeue -j 123,124` (or `sacct -j 123,124`), or wait
# later with `srun --dependency=afterany:124 true`.
#
# Environment:
#   HGPP           the hgpp binary, a path valid on the compute nodes
#                  (default: hgpp on PATH there)
#   CPUS_PER_TASK  cores per shard, passed on as --threads (default 1)
#   TIME_LIMIT     time limit per shard (default: assemble.sbatch's 01:00:00)
#   SBATCH_ARGS    extra sbatch options for both jobs, e.g.
#                  "--partition=short --account=proj42" (split on spaces)
#   WAIT_POLL      seconds between checks with --wait (default 5)
# sbatch's own input variables (SBATCH_PARTITION, SBATCH_ACCOUNT, ...) work too.
set -euo pipefail

usage() {
    sed -n '3p' "$0" | sed 's/^# *//' >&2
    echo "(see the header of $0)" >&2
    exit 2
}

wait=0
if [[ "${1:-}" == "--wait" ]]; then
    wait=1
    shift
fi
if (( $# < 3 || $# > 5 )); then
    usage
fi

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
absolute() { # an absolute path, for the compute nodes
    case "$1" in
        /*) printf '%s\n' "$1" ;;
        *) printf '%s\n' "$PWD/$1" ;;
    esac
}

TASK="$(absolute "$1")"
CATALOGUE="$(absolute "$2")"
OUT="$(absolute "$3")"
SHARDS="${4:-3}"
SEED="${5:-1}"
HGPP="${HGPP:-hgpp}"
if [[ "$HGPP" == */* ]]; then
    HGPP="$(absolute "$HGPP")"
fi
CPUS_PER_TASK="${CPUS_PER_TASK:-1}"

[[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] || { echo "SHARDS must be a positive integer, not '$SHARDS'" >&2; exit 2; }
[[ "$SEED" =~ ^[0-9]+$ ]] || { echo "SEED must be a non-negative integer, not '$SEED'" >&2; exit 2; }
[[ "$CPUS_PER_TASK" =~ ^[1-9][0-9]*$ ]] || { echo "CPUS_PER_TASK must be a positive integer" >&2; exit 2; }
for f in "$TASK" "$CATALOGUE"; do
    [[ -f "$f" ]] || { echo "no such file: $f" >&2; exit 2; }
done
if [[ "$HGPP" == */* && ! -x "$HGPP" ]]; then
    echo "HGPP=$HGPP is not an executable" >&2
    exit 2
fi
shopt -s nullglob
stale=("$OUT"/shard-*)
shopt -u nullglob
if [[ -e "$OUT/merged" ]]; then
    stale+=("$OUT/merged")
fi
if (( ${#stale[@]} > 0 )); then
    echo "$OUT already holds results (${stale[*]}): remove them or choose another OUT" >&2
    exit 2
fi
mkdir -p "$OUT/logs"

export TASK CATALOGUE OUT SHARDS SEED HGPP
read -r -a extra <<< "${SBATCH_ARGS:-}"
time_limit=()
if [[ -n "${TIME_LIMIT:-}" ]]; then
    time_limit=(--time="$TIME_LIMIT")
fi

array_id="$(sbatch --parsable --export=ALL --array="1-$SHARDS" \
    --cpus-per-task="$CPUS_PER_TASK" "${time_limit[@]}" \
    --output="$OUT/logs/assemble-%A_%a.out" "${extra[@]}" \
    "$here/assemble.sbatch")"
array_id="${array_id%%;*}" # --parsable prints "id;cluster" on multi-cluster sites
echo "ARRAY_JOB_ID=$array_id"

merge_id="$(sbatch --parsable --export=ALL \
    --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
    --output="$OUT/logs/merge-%j.out" "${extra[@]}" \
    "$here/merge.sbatch")"
merge_id="${merge_id%%;*}"
echo "MERGE_JOB_ID=$merge_id"

if (( ! wait )); then
    exit 0
fi

# The state of job $1 (an array's first line for an array): scontrol while the
# controller remembers the job (MinJobAge), then the accounting database.
job_state() {
    local state=""
    state="$(scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1 | cut -d= -f2)" || true
    if [[ -z "$state" ]] && command -v sacct > /dev/null; then
        state="$(sacct -n -X -P -j "$1" -o State 2>/dev/null | head -n 1 | awk '{print $1}')" || true
    fi
    printf '%s\n' "$state"
}

# Not `sbatch --wait`: it exits 0 for a job cancelled before it started,
# which is what happens to the merge when a shard fails.
poll="${WAIT_POLL:-5}"
unknown=0
while :; do
    state="$(job_state "$merge_id")"
    case "$state" in
        PENDING | CONFIGURING | RUNNING | COMPLETING | SUSPENDED | REQUEUED | RESIZING | REQUEUE_HOLD | REQUEUE_FED | SIGNALING | STAGE_OUT)
            unknown=0 ;;
        "")
            unknown=$((unknown + 1))
            if (( unknown >= 3 )); then
                echo "cannot find the state of the merge job $merge_id (neither scontrol nor sacct knows it)" >&2
                exit 1
            fi ;;
        *) break ;;
    esac
    sleep "$poll"
done

echo "array job $array_id:"
{ scontrol show job -o "$array_id" 2>/dev/null |
    grep -o 'ArrayTaskId=[^ ]* .*JobState=[A-Z_]*' |
    sed -E 's/^ArrayTaskId=([^ ]*) .*JobState=([A-Z_]*)$/  task \1 \2/'; } ||
    { sacct -n -X -j "$array_id" -o JobID,State,ExitCode 2>/dev/null | sed 's/^/  /'; } || true
echo "merge job $merge_id: $state"
if [[ "$state" != COMPLETED ]]; then
    echo "the merge did not complete: see the logs in $OUT/logs/" >&2
    exit 1
fi
echo "merged results in $OUT/merged"
