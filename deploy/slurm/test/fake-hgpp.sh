#!/bin/sh
# The stand-in for hgpp of the smoke check of hgpp-slurm-test
# (`cargo xtask slurm-test`): `assemble` records its arguments and array
# task, `merge-assemblies` concatenates the shards' task ids in the order
# given; FAKE_FAIL_SHARD=k makes shard k fail.
set -eu
cmd=$1
shift
case "$cmd" in
assemble)
    all="$*"
    shard=""
    out=""
    while [ $# -gt 0 ]; do
        case "$1" in
        --shard) shard=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        *) shift ;;
        esac
    done
    mkdir -p "$out"
    printf '%s\n' "$all" > "$out/args.txt"
    printf '%s\n' "${SLURM_ARRAY_TASK_ID:-none}" > "$out/task-id.txt"
    if [ "${FAKE_FAIL_SHARD:-}" = "${shard%%/*}" ]; then
        echo "failing shard $shard on purpose" >&2
        exit 3
    fi
    ;;
merge-assemblies)
    out=""
    dirs=""
    while [ $# -gt 0 ]; do
        case "$1" in
        --out) out=$2; shift 2 ;;
        *) dirs="$dirs $1"; shift ;;
        esac
    done
    mkdir -p "$out"
    for d in $dirs; do cat "$d/task-id.txt"; done > "$out/merged.txt"
    ;;
*)
    echo "fake hgpp: unknown command $cmd" >&2
    exit 2
    ;;
esac
