#!/usr/bin/env bash
# merge.sbatch: merge the shard directories of an assemble.sbatch array into
# OUT/merged with `hgpp merge-assemblies`. The result is exactly that of an
# unsharded `hgpp assemble` (same summary.json ranking, same front.csv).
#
# Submit it after the array, depending on it (submit.sh does this):
#   sbatch --dependency=afterok:$ARRAY_ID --kill-on-invalid-dep=yes \
#       --export=ALL,OUT=$PWD/out,SHARDS=3 deploy/slurm/merge.sbatch
#
# Parameters from the environment:
#   OUT     the array's output directory (holds shard-1 .. shard-n)  required
#   SHARDS  n: merge exactly shard-1 .. shard-n  default: every OUT/shard-*
#   HGPP    the hgpp binary                       default: hgpp on PATH
#
#SBATCH --job-name=hgpp-merge
#SBATCH --output=hgpp-merge-%j.out
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail

: "${OUT:?set OUT (the output directory of the array) in the job environment}"
HGPP="${HGPP:-hgpp}"

shards=()
if [[ -n "${SHARDS:-}" ]]; then
    # Exactly the shards of this run, in order (not a stale shard-k of an
    # earlier, larger run).
    for ((i = 1; i <= SHARDS; i++)); do
        if [[ ! -d "$OUT/shard-$i" ]]; then
            echo "missing shard directory $OUT/shard-$i" >&2
            exit 1
        fi
        shards+=("$OUT/shard-$i")
    done
else
    shopt -s nullglob
    shards=("$OUT"/shard-*)
    if (( ${#shards[@]} == 0 )); then
        echo "no shard directories $OUT/shard-*" >&2
        exit 1
    fi
fi

echo "hgpp merge-assemblies of ${#shards[@]} shards in $OUT on $(hostname) at $(date -Is)"
"$HGPP" merge-assemblies "${shards[@]}" --out "$OUT/merged"
echo "merged into $OUT/merged"
