#!/usr/bin/env bash
# The README's Slurm array recipe on a real one-node Slurm, scaled down to 4 tasks.
#
#   sudo scripts/slurm_smoke.sh [path/to/hevis]      (default: target/release/hevis, built if missing)
#
# Needs root on a Debian-like machine without a running Slurm: installs Debian's slurm-wlm and
# munge if missing, starts munged (unless one runs), slurmctld and slurmd with a minimal
# configuration of its own (SLURM_CONF in a temporary directory; /etc/slurm is not touched),
# submits the array, makes task 2 fail once (its hevis is stopped by SIGTERM mid-write, as a
# preempted task is, and the task exits 1), requeues it, merges the four shards and checks the
# result byte-identical to the unsharded run. Every daemon it started is stopped at the end by
# its PID. Prints PASS and exits 0, or names what failed and exits 1.
set -euo pipefail

repo="$(cd "$(dirname "$0")/.." && pwd)"
hevis="${1:-$repo/target/release/hevis}"
if [[ $(id -u) -ne 0 ]]; then
    echo "slurm_smoke: needs root (installs packages, starts munged, slurmctld, slurmd)" >&2
    exit 1
fi
if [[ ! -x $hevis ]]; then
    (cd "$repo" && cargo build --release -p hevis-cli)
fi
hevis="$(realpath "$hevis")"

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "slurm_smoke: installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq slurm-wlm munge >/dev/null
fi
if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null; then
    echo "slurm_smoke: a Slurm daemon already runs here; not starting a second cluster" >&2
    exit 1
fi

work="$(mktemp -d /tmp/hevis-slurm.XXXXXX)"
chmod 755 "$work"
mkdir -p "$work"/{state,spool,log,run}
host="$(hostname -s)"
memory=$(( $(free -m | awk '/^Mem:/ {print $2}') * 8 / 10 ))
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=hevis-smoke
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
ReturnToService=2
SlurmctldPidFile=$work/state/slurmctld.pid
SlurmdPidFile=$work/state/slurmd.pid
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

started_munge=""
stop_daemons() {
    local pidfile
    for pidfile in "$work/state/slurmd.pid" "$work/state/slurmctld.pid" $started_munge; do
        if [[ -s $pidfile ]]; then
            local pid
            pid="$(cat "$pidfile")"
            kill "$pid" 2>/dev/null || true
            # The daemon removes its pid file as it ends: wait on the number read before.
            for _ in $(seq 50); do
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.1
            done
        fi
    done
}
fail() {
    echo "slurm_smoke: FAIL: $*" >&2
    echo "slurm_smoke: logs and outputs kept in $work" >&2
    exit 1
}
trap stop_daemons EXIT

mkdir -p /run/munge
chown munge:munge /run/munge
if ! pgrep -x munged >/dev/null; then
    runuser -u munge -- /usr/sbin/munged
    started_munge=/run/munge/munged.pid
fi
slurmctld
slurmd
for _ in $(seq 100); do
    sinfo -h -o '%T' 2>/dev/null | grep -qx idle && break
    sleep 0.2
done
sinfo -h -o '%T' | grep -qx idle || fail "the node never became idle: $(sinfo 2>&1)"
echo "slurm_smoke: $(sinfo -h -o '%P %a %D %T %N')"

# The README's recipe with 4 tasks and a smaller grid; task 2's first attempt is stopped by
# SIGTERM while it writes (the shard's temporary file must go) and then fails.
sweep=(sweep stack --b-over-a lin:0.05:0.95:61 --d-over-c lin:0.05:0.9:57 --e-mm lin:3:27:33 --quiet)
cat >"$work/array.sh" <<EOF
#!/bin/bash
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=$work/log/task-%a.log
#SBATCH --open-mode=append
cd "$work/run"
echo "task \$SLURM_ARRAY_TASK_ID attempt \${SLURM_RESTART_COUNT:-0}"
if [[ \$SLURM_ARRAY_TASK_ID == 2 && \${SLURM_RESTART_COUNT:-0} == 0 ]]; then
    "$hevis" ${sweep[*]} --out-dir results &
    pid=\$!
    for _ in \$(seq 500); do
        ls -a results 2>/dev/null | grep -q '^\.shard-0002-of-0004\.csv\..*\.tmp$' && break
        sleep 0.01
    done
    kill -TERM \$pid
    wait \$pid
    echo "hevis exited with \$?"
    ls -a results
    exit 1
fi
exec "$hevis" ${sweep[*]} --out-dir results
EOF

job="$(sbatch --parsable "$work/array.sh")"
job="${job%%;*}"
echo "slurm_smoke: submitted array job $job"
# The state of every task of the array (scontrol answers for a while after a job ends).
states() {
    scontrol show job "$job" 2>/dev/null | awk '
        /JobId=/ { for (i = 1; i <= NF; i++) if ($i ~ /^ArrayTaskId=/) { split($i, a, "="); t = a[2] } }
        /JobState=/ { for (i = 1; i <= NF; i++) if ($i ~ /^JobState=/) { split($i, s, "="); print t, s[2] } }' | sort -n
}
wait_done() {
    local state
    for _ in $(seq 600); do
        state="$(states)"
        if [[ $(wc -l <<<"$state") -eq 4 ]] && ! grep -Eq 'PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED' <<<"$state"; then
            return 0
        fi
        sleep 0.5
    done
    fail "the array did not finish: $state"
}
wait_done
echo "slurm_smoke: first pass: $(states | tr '\n' ' ')"
[[ $(states) == $'0 COMPLETED\n1 COMPLETED\n2 FAILED\n3 COMPLETED' ]] || fail "expected task 2 alone failed"
grep -q "hevis exited with 143" "$work/log/task-2.log" || echo "slurm_smoke: note: task 2's hevis finished before SIGTERM reached it"
echo "slurm_smoke: task 2, first attempt: $(grep -h 'hevis exited' "$work/log/task-2.log")"
left="$(find "$work/run" -name '*.tmp')"
[[ -z $left ]] || fail "temporary files left: $left"
[[ ! -e $work/run/results/shard-0002-of-0004.csv ]] || fail "the interrupted shard exists"

scontrol requeue "${job}_2"
scontrol update JobId="${job}_2" StartTime=now
sleep 1
wait_done
echo "slurm_smoke: after the requeue: $(states | tr '\n' ' ')"
[[ $(states) == $'0 COMPLETED\n1 COMPLETED\n2 COMPLETED\n3 COMPLETED' ]] || fail "the requeued task did not complete"
grep -q "attempt 1" "$work/log/task-2.log" || fail "task 2 ran once only"

cd "$work/run"
"$hevis" merge -o merged.csv results/shard-*.csv
"$hevis" "${sweep[@]}" -o whole.csv
cmp merged.csv whole.csv || fail "the merged shards differ from the unsharded run"
echo "slurm_smoke: PASS: 4-task array, task 2 failed once and was requeued; merged $(wc -l <whole.csv) lines, $(stat -c %s whole.csv) bytes, identical to the unsharded run"
stop_daemons
trap - EXIT
rm -rf "$work"
