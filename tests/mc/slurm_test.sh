#!/bin/bash
# CTest label `slurm`: jobs/slurm/campaign.sbatch on a real single-node Slurm. Installs nothing: when
# slurmctld, slurmd, munged and the client commands exist (Debian: slurm-wlm, munge) and we are root,
# it starts munge and Slurm in a temporary folder (own ports, own state, own socket), submits the script
# on a tiny fake campaign (sgf-mc-fake), then a second job that it interrupts with SIGUSR1 the way
# --signal=B:USR1@300 does before the time limit: that job must checkpoint, requeue itself and finish.
# Otherwise it prints "SKIPPED: ..." and exits 77 (the test's SKIP_RETURN_CODE).
#
#   slurm_test.sh SGF_MC_FAKE SGF_MC SOURCE_DIR
set -u

fake=$(realpath "$1")
sgfmc=$(realpath "$2")
source_dir=$(realpath "$3")
skip() {
  echo "SKIPPED: $*"
  exit 77
}

[ "$(id -u)" = 0 ] || skip "the single-node Slurm test runs as root only"
for tool in slurmctld slurmd munged sbatch scontrol squeue sinfo scancel; do
  command -v "$tool" > /dev/null || skip "$tool not found (install the Debian packages slurm-wlm and munge)"
done
keygen=$(command -v mungekey || command -v create-munge-key || true)

tmp=$(mktemp -d /tmp/sgf-slurm-XXXXXX)
pids=()
cleanup() {
  # Only the daemons this script started, by their pids.
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2> /dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT

mkdir -p "$tmp"/{munge,state,spool,log,work}
chmod 700 "$tmp/munge"
key="$tmp/munge/munge.key"
if [ -n "$keygen" ] && [ "$(basename "$keygen")" = mungekey ]; then
  mungekey --create --keyfile="$key" > /dev/null 2>&1 || dd if=/dev/urandom of="$key" bs=1024 count=1 2> /dev/null
else
  dd if=/dev/urandom of="$key" bs=1024 count=1 2> /dev/null
fi
chmod 400 "$key"
socket="$tmp/munge/munge.socket"
# Every daemon in the foreground as a child of this script, so that the cleanup can stop and reap it.
munged --foreground --force --key-file="$key" --socket="$socket" --pid-file="$tmp/munge/munged.pid" \
       --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" > /dev/null 2>&1 &
pids+=("$!")
for _ in $(seq 1 20); do [ -S "$socket" ] && break; sleep 0.25; done
[ -S "$socket" ] || skip "munged cannot start: $(tail -n 3 "$tmp/log/munged.log" 2> /dev/null)"

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
cpus=$(nproc)
cat > "$tmp/slurm.conf" <<EOF
ClusterName=sgftest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
KillWait=30
InactiveLimit=0
MinJobAge=300
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$tmp/log/slurmctld.out" 2>&1 &
pids+=("$!")
sleep 1
kill -0 "${pids[-1]}" 2> /dev/null ||
  skip "slurmctld cannot start: $(tail -n 5 "$tmp/log/slurmctld.log" "$tmp/log/slurmctld.out" 2> /dev/null)"
slurmd -D -f "$SLURM_CONF" > "$tmp/log/slurmd.out" 2>&1 &
pids+=("$!")
sleep 1
kill -0 "${pids[-1]}" 2> /dev/null ||
  skip "slurmd cannot start: $(tail -n 5 "$tmp/log/slurmd.log" "$tmp/log/slurmd.out" 2> /dev/null)"

up=0
for _ in $(seq 1 60); do
  state=$(sinfo -h -N -o '%t' 2> /dev/null | head -n 1)
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.5
done
[ "$up" = 1 ] || skip "the single-node Slurm did not come up (node state '${state:-none}'): $(tail -n 5 "$tmp/log/slurmd.log" "$tmp/log/slurmctld.log" 2> /dev/null)"
echo "single-node Slurm up on $host (port $port)"

cd "$tmp/work" || exit 1
cat > fake.yaml <<'EOF'
schema: 1
campaign: {name: fake, seed: 7}
sample: {cov: [0, 0.05, 0.1], realizations: 4, particles: 100}
test: {csa_percent: [0.1, 0.2], max_cycles: 12}
checkpoint: {interval_s: 0}
EOF
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
common="ALL,SGF_MC=$fake,SGF_NP=2,SGF_MPIRUN_ARGS=--oversubscribe --mca mpi_yield_when_idle 1"

wait_job() {  # JOBID SECONDS: until the job has left the queue
  for _ in $(seq 1 $(($2 * 2))); do
    [ -z "$(squeue -h -j "$1" 2> /dev/null)" ] && return 0
    sleep 0.5
  done
  return 1
}
fail() {
  echo "FAILED: $*"
  for f in "$tmp"/work/*.log "$tmp"/log/slurmd.log; do echo "--- $f"; tail -n 30 "$f"; done
  exit 1
}

# 1. A plain job runs the campaign to completion.
job=$(sbatch --parsable -n 2 --time=5 --export="$common" --output=plain.log \
             "$source_dir/jobs/slurm/campaign.sbatch" fake.yaml) || fail "sbatch refused the script"
echo "submitted job $job"
wait_job "$job" 180 || fail "job $job did not finish in 180 s"
"$sgfmc" status fake.h5 --json > status.json || fail "no store after job $job"
grep -q '"complete": true' status.json || fail "job $job left the campaign incomplete: $(cat status.json)"
grep -q '"done": 12' status.json || fail "job $job: not 12 done: $(cat status.json)"
echo "job $job: campaign complete"

# 2. A job interrupted before its time limit checkpoints, requeues itself and completes.
job=$(sbatch --parsable -n 2 --time=10 \
             --export="$common,SGF_OUTPUT=limit.h5,SGF_EXTRA_ARGS=--fake-steps 20000 --fake-step-us 50" \
             --output=limit.log "$source_dir/jobs/slurm/campaign.sbatch" fake.yaml) ||
  fail "sbatch refused the second job"
echo "submitted job $job (to be interrupted)"
for _ in $(seq 1 120); do [ -e limit.h5 ] && break; sleep 0.5; done
[ -e limit.h5 ] || fail "job $job never created its store"
sleep 3
scancel --batch --signal=USR1 "$job" || fail "scancel --signal=USR1 failed"
# Slurm holds a requeued batch job about two minutes (BeginTime); as the test's admin, release it now.
for _ in $(seq 1 120); do
  scontrol show job "$job" 2> /dev/null | grep -q "Restarts=1" && break
  sleep 0.5
done
# slurmd refuses, for a moment, to launch a job id it has just killed ("already killed, do not launch
# batch job"): release the requeued job only after a pause, and if the launch was refused all the
# same (the job leaves the queue without a second run), requeue and release it again, up to 3 times.
for attempt in 1 2 3; do
  sleep 5
  scontrol update JobId="$job" StartTime=now > /dev/null 2>&1
  wait_job "$job" 240 || fail "job $job did not finish in 240 s after its requeue"
  grep -q "restart [1-9]" limit.log && break
  echo "job $job: launch after the requeue refused (attempt $attempt), requeueing it again"
  scontrol requeue "$job" > /dev/null 2>&1 || break
done
grep -q "interrupted by SIGUSR1, resume with \`" limit.log || fail "job $job was not interrupted cleanly"
grep -q "sgf-mc exited with 3" limit.log || fail "job $job: the interruption did not exit with 3"
grep -q "requeueing job $job" limit.log || fail "job $job did not requeue itself"
grep -q "restart [1-9]" limit.log || fail "job $job did not run again after its requeue"
"$sgfmc" status limit.h5 --json > limit.json || fail "no store after job $job"
grep -q '"complete": true' limit.json || fail "the requeued job left the campaign incomplete: $(cat limit.json)"
# Nothing lost or duplicated: every result dataset as an uninterrupted run of the same options has it.
mpirun -n 2 --oversubscribe --mca mpi_yield_when_idle 1 "$fake" fake.yaml --output plain.h5 --fake-steps 20000 \
       --fake-step-us 50 > plain.out 2>&1 || fail "the uninterrupted reference run failed: $(tail -n 3 plain.out)"
HDF5_USE_FILE_LOCKING=FALSE /usr/bin/python3 - plain.h5 limit.h5 <<'PY' || fail "the requeued job's store differs from an uninterrupted run's"
import sys, h5py, numpy as np
# The checksums cover the wall times too, so they differ where the wall times do.
timing = {"tasks/wall_seconds", "tests/wall_seconds", "run/ranks", "tasks/checksum"}
def datasets(path):
    out = {}
    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and name not in timing:
            v = np.asarray(obj[()])
            out[name] = repr(v.tolist()).encode() if v.dtype == object else v.tobytes()
    with h5py.File(path, "r") as f:
        f.visititems(visit)
    return out
a, b = datasets(sys.argv[1]), datasets(sys.argv[2])
bad = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
if bad:
    print("differ:", " ".join(bad))
    sys.exit(1)
print(len(a), "result datasets equal")
PY
echo "job $job: interrupted, requeued, resumed, complete"
echo "PASSED"
