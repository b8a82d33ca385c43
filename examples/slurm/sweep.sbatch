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
#     jid=$(sbatch --parsable --array=0-$((N-1)) --cpus-per-task=4 --mem-per-cpu=500M \
#         --export=ALL,N=$N,STAGE=shard examples/slurm/sweep.sbatch)
#     sbatch --dependency=afterok:$jid --export=ALL,N=$N,STAGE=merge examples/slurm/sweep.sbatch
#
# Each array task runs the interleaved shard K = $SLURM_ARRAY_TASK_ID of N
# (K from 0) into its own folder; the merge job checks that the shards belong
# to one sweep, that no point is missing or duplicated, and writes the same
# sweep.parquet / poincare.parquet an unsharded run writes, byte for byte.
#
# A task that is killed (time limit, pre-emption, node failure, scancel) can
# simply be re-queued: `rotordyn sweep` with the same command and --out folder
# skips the points already in its journal. The merge's dependency on the whole
# array fails with the killed task and stays failed after a requeue, so re-arm
# it on the requeued task (tests/cluster/slurm.sh does exactly this):
#
#     scontrol requeue <array job>_3
#     scontrol update JobId=<merge job> Dependency=afterok:<array job>_3
#
# (a requeued task may start only after Slurm's credential lifetime, 2 min by
# default). If the merge job is gone (`kill_invalid_depend`), submit it anew:
# `STAGE=merge N=16 sbatch --dependency=afterok:<array job>_3 examples/slurm/sweep.sbatch`.
#
# Threads: each task uses the cores Slurm gives it (--cpus-per-task); results
# do not depend on the thread count.
#
# Resources (cores, memory, time limit) are set in the parameter block below,
# not in #SBATCH lines: #SBATCH lines cannot read variables, so the submit
# step passes them on the sbatch command line (which overrides #SBATCH). Every
# value in the block can also be given in the environment instead of editing
# the file, e.g. `N=4 CPUS=1 bash examples/slurm/sweep.sbatch`; the jobs get
# the submitting environment (--export=ALL).

#SBATCH --job-name=rotordyn-sweep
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
CPUS=${CPUS:-4}                             # cores per shard task (= its --threads)
MEM_PER_CPU=${MEM_PER_CPU:-500M}            # memory per core of a shard task
TIME_LIMIT=${TIME_LIMIT:-02:00:00}          # time limit of one shard task (and of the merge)
SBATCH_OPTIONS=${SBATCH_OPTIONS:-}          # more sbatch options, e.g. "--partition=short --account=me"
# --------------------------------------------------------------------------

mkdir -p logs "$OUT"

case "${STAGE:-submit}" in
submit)
    # On the login node: submit the array and the dependent merge.
    if [[ -n "${SLURM_JOB_ID:-}" ]]; then
        echo "run 'bash $0' on the login node (or set STAGE=shard/merge)" >&2
        exit 2
    fi
    # shellcheck disable=SC2086  # SBATCH_OPTIONS is a word list on purpose
    jid=$(sbatch --parsable $SBATCH_OPTIONS --array=0-$((N - 1)) \
        --cpus-per-task="$CPUS" --mem-per-cpu="$MEM_PER_CPU" --time="$TIME_LIMIT" \
        --export=ALL,N="$N",STAGE=shard "$0")
    # shellcheck disable=SC2086
    mid=$(sbatch --parsable $SBATCH_OPTIONS --dependency=afterok:"$jid" \
        --cpus-per-task=1 --mem-per-cpu="$MEM_PER_CPU" --time="$TIME_LIMIT" \
        --export=ALL,N="$N",STAGE=merge "$0")
    echo "submitted shards as job $jid (0..$((N - 1))) and the merge as job $mid"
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
