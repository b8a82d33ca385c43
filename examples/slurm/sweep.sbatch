#!/bin/bash
# rotordyn parameter sweep as a Slurm job array, then one dependent merge job.
#
# Submit from a login node with (the script then submits itself twice: the
# array, then the merge that waits for it):
#
#     bash examples/slurm/sweep.sbatch
#
# or do the two steps by hand:
#
#     N=16
#     jid=$(sbatch --parsable --array=0-$((N-1)) --export=ALL,N=$N,STAGE=shard examples/slurm/sweep.sbatch)
#     sbatch --dependency=afterok:$jid --export=ALL,N=$N,STAGE=merge examples/slurm/sweep.sbatch
#
# Each array task runs the interleaved shard K = $SLURM_ARRAY_TASK_ID of N
# (K from 0) into its own folder; the merge job checks that the shards belong
# to one sweep, that no point is missing or duplicated, and writes the same
# sweep.parquet / poincare.parquet an unsharded run writes, byte for byte.
#
# A task that is killed (time limit, pre-emption, node failure) can simply be
# re-queued: `rotordyn sweep` with the same command and --out folder skips the
# points already in its journal. Use `--requeue` or resubmit the failed indices
# with `--array=3,7`.
#
# Threads: each task uses the cores Slurm gives it (--cpus-per-task); results
# do not depend on the thread count.

#SBATCH --job-name=rotordyn-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --mem-per-cpu=500M
#SBATCH --output=logs/%x-%A_%a.out
#SBATCH --open-mode=append

set -euo pipefail

# ---- the sweep: edit here ------------------------------------------------
MODEL=${MODEL:-paper}                       # model file or preset name
PARAMS=${PARAMS:-"--param speed=500:8000:10 --param rub.k_r=1e5:1e8:40:log"}
OPTIONS=${OPTIONS:-"--observe node4.y --ic continue --direction up"}
OUT=${OUT:-sweep-out}                       # shards in $OUT/shard-K, result in $OUT/merged
N=${N:-16}                                  # number of shards = array size
ROTORDYN=${ROTORDYN:-rotordyn}              # path to the binary
# --------------------------------------------------------------------------

mkdir -p logs "$OUT"

case "${STAGE:-submit}" in
submit)
    # On the login node: submit the array and the dependent merge.
    if [[ -n "${SLURM_JOB_ID:-}" ]]; then
        echo "run 'bash $0' on the login node (or set STAGE=shard/merge)" >&2
        exit 2
    fi
    jid=$(sbatch --parsable --array=0-$((N - 1)) --export=ALL,N="$N",STAGE=shard "$0")
    sbatch --dependency=afterok:"$jid" --cpus-per-task=1 --export=ALL,N="$N",STAGE=merge "$0"
    echo "submitted shards as job $jid (0..$((N - 1))) and a dependent merge"
    ;;
shard)
    K=${SLURM_ARRAY_TASK_ID:?not in a job array}
    # shellcheck disable=SC2086  # PARAMS/OPTIONS are word lists on purpose
    "$ROTORDYN" sweep "$MODEL" $PARAMS $OPTIONS \
        --shard "$K/$N" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet \
        --out "$OUT/shard-$K"
    ;;
merge)
    shards=()
    for ((k = 0; k < N; k++)); do shards+=("$OUT/shard-$k"); done
    "$ROTORDYN" merge "${shards[@]}" --out "$OUT/merged"
    ;;
*)
    echo "unknown STAGE=$STAGE (submit, shard, merge)" >&2
    exit 2
    ;;
esac
