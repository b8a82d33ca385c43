#!/usr/bin/env bash
# A real single-node Slurm cluster, started for this test only, runs
# examples/slurm/sweep.sbatch: a job array of sweep shards plus the dependent
# merge job. The merged sweep.parquet must equal, byte for byte, the unsharded
# sweep run directly. Then one array task is cancelled mid-run (scancel),
# requeued, and the merge must still equal the reference.
#
#     tests/cluster/slurm.sh [path/to/rotordyn]
#
# Default binary: target/debug/rotordyn (under $CARGO_TARGET_DIR if set; built if
# missing). Called by .ci/run.
#
# What it does:
#   * installs Debian's slurm-wlm and munge with apt-get when they are missing
#     (as root, or with `sudo -n`); if they cannot be installed it prints
#     "SKIP: ..." and exits 0 — the only case that is not a failure;
#   * writes a munge key and a minimal slurm.conf into a fresh temporary
#     folder: one node with this machine's core count (nproc) and memory
#     (/proc/meminfo), read at run time, on free local ports, with its own
#     munge socket, so nothing in /etc is used or changed and a system Slurm
#     (if any) is not touched;
#   * starts munged, slurmctld and slurmd in the foreground as background
#     processes of this script (as root here; as the calling user otherwise:
#     SlurmUser and SlurmdUser are then that user, which runs jobs of that
#     user only) and stops each by its process id on exit, also on failure;
#   * submits the sbatch script unchanged, its parameter block given through
#     the environment (MODEL, PARAMS, OPTIONS, OUT, N, CPUS, MEM_PER_CPU, TIME_LIMIT,
#     ROTORDYN).
#
# Environment: ROTORDYN_SLURM_KEEP=1 keeps the temporary folder (logs).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SBATCH_SCRIPT="$ROOT/examples/slurm/sweep.sbatch"
T_START=$SECONDS

say() { echo "slurm test: $*"; }
fail() {
    echo "slurm test: FAIL: $*" >&2
    exit 1
}
skip() {
    echo "SKIP slurm test: $*"
    exit 0
}

# ---- the packages ----------------------------------------------------------
have_slurm() {
    command -v munged >/dev/null 2>&1 && command -v slurmctld >/dev/null 2>&1 &&
        command -v slurmd >/dev/null 2>&1 && command -v sbatch >/dev/null 2>&1
}
if ! have_slurm; then
    if [[ $(id -u) -eq 0 ]]; then
        SUDO=()
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
        SUDO=(sudo -n)
    else
        skip "slurm-wlm and munge are not installed and this user cannot run apt-get (not root, no passwordless sudo)"
    fi
    say "installing slurm-wlm and munge with apt-get"
    if ! { "${SUDO[@]}" apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends \
            slurm-wlm munge >/dev/null; }; then
        skip "apt-get could not install slurm-wlm and munge"
    fi
    have_slurm || skip "slurm-wlm and munge installed, but munged/slurmctld/slurmd/sbatch are not on PATH"
fi

# ---- the binary --------------------------------------------------------------
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
[[ $TARGET == /* ]] || TARGET=$ROOT/$TARGET
BIN=${1:-$TARGET/debug/rotordyn}
if [[ ! -x "$BIN" ]]; then
    say "building $BIN"
    (cd "$ROOT" && cargo build -q -p rotordyn-cli --bin rotordyn)
fi
[[ -x "$BIN" ]] || fail "no rotordyn binary at $BIN"
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")

# ---- a private cluster -------------------------------------------------------
STATE=$(mktemp -d "${TMPDIR:-/tmp}/rotordyn-slurm.XXXXXX")
chmod 0755 "$STATE"
PIDS=()
stop_daemons() {
    local rc=$?
    # jobs still queued or running (a failure mid-test) are cancelled first:
    # their step daemons would outlive slurmd (the private cluster's jobs only)
    if [[ ${#PIDS[@]} -ge 3 ]] && kill -0 "${PIDS[1]}" 2>/dev/null; then
        scancel --quiet --user="$USER_NAME" 2>/dev/null || true
        for _ in $(seq 50); do
            [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
            sleep 0.2
        done
    fi
    # newest first: slurmd, slurmctld, munged; each by the id this script started
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        kill "${PIDS[i]}" 2>/dev/null || true
    done
    for pid in "${PIDS[@]}"; do
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        kill -9 "$pid" 2>/dev/null || true
    done
    if [[ $rc -ne 0 ]]; then
        for log in "$STATE"/*.log "$STATE"/work/logs/*; do
            [[ -f $log ]] || continue
            echo "---- $log (last 30 lines)" >&2
            tail -n 30 "$log" >&2
        done
    fi
    if [[ -n "${ROTORDYN_SLURM_KEEP:-}" ]]; then
        echo "slurm test: kept $STATE"
    else
        rm -rf "$STATE"
    fi
    exit $rc
}
trap stop_daemons EXIT
trap 'exit 130' INT TERM

USER_NAME=$(id -un)
HOST=$(hostname -s)
CPUS_TOTAL=$(nproc)
MEM_MB=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)
[[ $CPUS_TOTAL -ge 1 && $MEM_MB -ge 256 ]] || fail "cannot read this machine's cores ($CPUS_TOTAL) or memory ($MEM_MB MB)"

listening() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
PORT=""
for p in $(seq 16817 2 16999); do
    if ! listening "$p" && ! listening $((p + 1)); then
        PORT=$p
        break
    fi
done
[[ -n $PORT ]] || fail "no two free local ports in 16817..17000"

mkdir -p "$STATE/munge" "$STATE/ctld" "$STATE/spool" "$STATE/work"
chmod 0700 "$STATE/munge"
head -c 1024 /dev/urandom >"$STATE/munge/munge.key"
chmod 0400 "$STATE/munge/munge.key"
MUNGE_SOCKET=$STATE/munge/munge.socket

export SLURM_CONF=$STATE/slurm.conf
cat >"$SLURM_CONF" <<EOF
# written by tests/cluster/slurm.sh for one test run
ClusterName=rotordyn-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=$USER_NAME
SlurmdUser=$USER_NAME
AuthType=auth/munge
CredType=cred/munge
# cred_expire: a requeued job waits this long before it may start again (default 120 s)
AuthInfo=socket=$MUNGE_SOCKET,cred_expire=5
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
# a requeued task is started as soon as it may (the default backfill pass is every 30 s)
SchedulerParameters=bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS_TOTAL RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

say "node $CPUS_TOTAL cores, $MEM_MB MB; ports $PORT/$((PORT + 1)); state in $STATE"
munged --foreground --force --socket="$MUNGE_SOCKET" --key-file="$STATE/munge/munge.key" \
    --pid-file="$STATE/munge/munged.pid" --log-file="$STATE/munged.log" \
    --seed-file="$STATE/munge/munged.seed" >"$STATE/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
    [[ -S $MUNGE_SOCKET ]] && break
    kill -0 "${PIDS[0]}" 2>/dev/null || fail "munged exited: $(cat "$STATE/munged.out")"
    sleep 0.1
done
[[ -S $MUNGE_SOCKET ]] || fail "munged did not create its socket"

slurmctld -D -i -f "$SLURM_CONF" >"$STATE/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$STATE/slurmd.out" 2>&1 &
PIDS+=($!)

idle=""
for _ in $(seq 120); do
    for pid in "${PIDS[@]}"; do
        kill -0 "$pid" 2>/dev/null || fail "a daemon (pid $pid) exited; see the logs below"
    done
    state=$(sinfo -h -N -n "$HOST" -o '%t' 2>/dev/null || true)
    if [[ $state == idle ]]; then
        idle=1
        break
    fi
    sleep 0.5
done
[[ -n $idle ]] || fail "the node is not idle after 60 s (sinfo: ${state:-no answer})"
say "cluster up in $((SECONDS - T_START)) s: $(sinfo -h -o '%P %a %D %t %c cores %m MB')"

# ---- the sweep ---------------------------------------------------------------
# 16 points of the paper sweep (1500 revolutions, 128 steps/rev: about 1 s a
# point, so a task can be cancelled mid-run), 4 shards of
# 4 points, 1 core each: two tasks run at once on a 2-core node.
export MODEL=paper
export PARAMS="--param speed=3000:4500:100"
export OPTIONS="--observe node4.y --ic cold --revs 1500 --discard 10 --steps-per-rev 128"
export N=4 CPUS=1 MEM_PER_CPU=256M TIME_LIMIT=00:10:00 ROTORDYN=$BIN
WORK=$STATE/work
cd "$WORK"

say "reference: the unsharded sweep, run directly"
# shellcheck disable=SC2086
"$BIN" sweep "$MODEL" $PARAMS $OPTIONS --threads "$CPUS_TOTAL" --figures none --quiet --out ref >/dev/null

job_state() { # job id (or id_index) → state, empty when unknown
    scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1
}
wait_done() { # job id, seconds → waits until the job (every array task) has ended
    local deadline=$((SECONDS + $2)) s
    while ((SECONDS < deadline)); do
        s=$(squeue -h -j "$1" -o '%T' 2>/dev/null || true)
        [[ -z $s ]] && return 0
        sleep 1
    done
    fail "job $1 still queued or running after $2 s: $(squeue -j "$1" 2>&1)"
}
submit() { # OUT → "array_id merge_id"
    local line
    line=$(OUT=$1 bash "$SBATCH_SCRIPT") || fail "bash $SBATCH_SCRIPT failed: $line"
    echo "$line" >&2
    sed -n 's/^submitted shards as job \([0-9]*\) .* merge as job \([0-9]*\)$/\1 \2/p' <<<"$line"
}
same_as_reference() { # merged folder → compares the tables with the reference
    for f in sweep.parquet poincare.parquet sweep.json; do
        [[ -f $1/$f ]] || fail "$1/$f was not written"
        cmp -s "ref/$f" "$1/$f" || fail "$1/$f differs from the unsharded sweep's $f"
    done
}
journal_lines() { # shard folder → number of journaled points
    local n=0
    [[ -f $1/journal.jsonl ]] && n=$(grep -c '"record"' "$1/journal.jsonl" || true)
    echo "${n:-0}"
}

say "1. the job array of $N shards and the dependent merge"
t1=$SECONDS
read -r jid mid < <(submit out1)
[[ -n $jid && -n $mid ]] || fail "could not read the job ids from the sbatch script's output"
wait_done "$jid" 300
wait_done "$mid" 120
for ((k = 0; k < N; k++)); do
    s=$(job_state "${jid}_$k")
    [[ $s == COMPLETED ]] || fail "array task ${jid}_$k ended $s"
done
[[ $(job_state "$mid") == COMPLETED ]] || fail "merge job $mid ended $(job_state "$mid")"
same_as_reference out1/merged
say "   merged sweep.parquet, poincare.parquet and sweep.json equal the unsharded sweep's ($((SECONDS - t1)) s)"

say "2. one array task cancelled mid-run, requeued"
t2=$SECONDS
read -r jid mid < <(submit out2)
[[ -n $jid && -n $mid ]] || fail "could not read the job ids from the sbatch script's output"
K=1
per_shard=$(((16 + N - 1 - K) / N)) # points of the interleaved shard K of 16
deadline=$((SECONDS + 240))
until [[ $(job_state "${jid}_$K") == RUNNING && $(journal_lines "out2/shard-$K") -ge 1 ]]; do
    ((SECONDS < deadline)) || fail "task ${jid}_$K never ran"
    s=$(job_state "${jid}_$K")
    [[ $s == COMPLETED ]] && fail "task ${jid}_$K finished before it could be cancelled; make the sweep longer"
    sleep 0.2
done
scancel "${jid}_$K"
for _ in $(seq 100); do
    [[ $(job_state "${jid}_$K") == CANCELLED ]] && break
    sleep 0.2
done
[[ $(job_state "${jid}_$K") == CANCELLED ]] || fail "task ${jid}_$K is $(job_state "${jid}_$K") after scancel"
cut=$(journal_lines "out2/shard-$K")
((cut < per_shard)) || fail "task ${jid}_$K had finished its $per_shard points when cancelled"
say "   task ${jid}_$K cancelled after $cut of its $per_shard points"
# the merge waits on the whole array (afterok) and now can never start
wait_done "$jid" 300
mstate=$(job_state "$mid")
[[ $mstate == PENDING || $mstate == CANCELLED || -z $mstate ]] ||
    fail "merge job $mid is $mstate with a cancelled shard: it must not have run"
[[ ! -e out2/merged/sweep.parquet ]] || fail "a merge ran with a cancelled shard"
scontrol requeue "${jid}_$K" || fail "scontrol requeue ${jid}_$K was refused"
# The merge's dependency on the whole array failed with the cancelled task and
# stays failed after the requeue (Slurm keeps the array's failure): re-arm it on
# the requeued task, the others having completed (checked below).
scontrol update JobId="$mid" Dependency=afterok:"${jid}_$K" ||
    fail "scontrol update JobId=$mid Dependency=afterok:${jid}_$K was refused"
wait_done "$jid" 300
for ((k = 0; k < N; k++)); do
    s=$(job_state "${jid}_$k")
    [[ $s == COMPLETED ]] || fail "array task ${jid}_$k ended $s"
done
[[ $(job_state "${jid}_$K") == COMPLETED ]] || fail "requeued task ${jid}_$K ended $(job_state "${jid}_$K")"
grep -q "($cut resumed from the journal)" logs/rotordyn-sweep-"${jid}_$K".out ||
    fail "the requeued task did not resume the $cut journaled points: $(tail -n 3 logs/rotordyn-sweep-"${jid}_$K".out)"
wait_done "$mid" 120
[[ $(job_state "$mid") == COMPLETED ]] || fail "merge job $mid ended $(job_state "$mid") after the requeue"
same_as_reference out2/merged
say "   requeued task resumed its $cut journaled points; merged tables equal the unsharded sweep's ($((SECONDS - t2)) s)"

say "PASS in $((SECONDS - T_START)) s"
