#!/usr/bin/env bash
# assemble.sbatch: one shard of an `hgpp assemble` search, as a Slurm job array.
#
# Array task i of an array 1..n runs
#   $HGPP assemble "$TASK" --catalogue "$CATALOGUE" --seed "$SEED" \
#       --threads "$SLURM_CPUS_PER_TASK" --shard "i/n" --out "$OUT/shard-i"
# so the n tasks together evaluate every assembly exactly once (each one a
# deterministic 1/n of them). Merge the shards afterwards with merge.sbatch
# (`hgpp merge-assemblies`); submit.sh submits both, the merge depending on
# the array.
#
# Parameters come from the environment (sbatch exports the submitting
# environment by default, or pass them with --export):
#   TASK       task file (.ron)                              required
#   CATALOGUE  module catalogue (.ron)                       required
#   OUT        output directory; shard i writes OUT/shard-i  required
#   SHARDS     n, the number of shards       default: the array's largest index
#   SEED       search seed                                   default: 1
#   HGPP       the hgpp binary                               default: hgpp on PATH
# Paths must be valid on the compute nodes (a shared file system); use
# absolute paths. --export takes a comma-separated list, so with --export the
# values must not contain commas (submit.sh exports the environment instead).
#
# Submit (normally through submit.sh, which also submits the merge):
#   sbatch --array=1-3 --export=ALL,TASK=$PWD/task.ron,CATALOGUE=$PWD/catalogue.ron,OUT=$PWD/out,SHARDS=3 \
#       deploy/slurm/assemble.sbatch
# Options given to sbatch on the command line override the #SBATCH lines
# below (e.g. --cpus-per-task=8 --time=02:00:00 --output=...).
#
#SBATCH --job-name=hgpp-assemble
#SBATCH --output=hgpp-assemble-%A_%a.out
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?assemble.sbatch must run as a job array: sbatch --array=1-N ...}"
: "${TASK:?set TASK (the task file) in the job environment}"
: "${CATALOGUE:?set CATALOGUE (the module catalogue) in the job environment}"
: "${OUT:?set OUT (the output directory) in the job environment}"
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_MAX:?set SHARDS}}"
SEED="${SEED:-1}"
HGPP="${HGPP:-hgpp}"

if (( SLURM_ARRAY_TASK_ID < 1 || SLURM_ARRAY_TASK_ID > SHARDS )); then
    echo "array task $SLURM_ARRAY_TASK_ID is outside the shards 1..$SHARDS (submit with --array=1-$SHARDS)" >&2
    exit 2
fi

echo "hgpp assemble shard $SLURM_ARRAY_TASK_ID/$SHARDS of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname) at $(date -Is)"
start=$SECONDS
"$HGPP" assemble "$TASK" --catalogue "$CATALOGUE" --seed "$SEED" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
    --out "$OUT/shard-$SLURM_ARRAY_TASK_ID"
echo "shard $SLURM_ARRAY_TASK_ID/$SHARDS done in $((SECONDS - start)) s"
