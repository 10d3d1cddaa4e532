#!/bin/bash
# One MPI job per campaign: runs (or resumes) CAMPAIGN.yaml with sgf-mc under mpirun.
#
#   sbatch jobs/slurm/campaign.sbatch CAMPAIGN.yaml            # or SGF_CAMPAIGN=... sbatch ...
#   sbatch --ntasks=64 --time=2-00:00:00 jobs/slurm/campaign.sbatch CAMPAIGN.yaml
#
# Time limit: Slurm sends SIGUSR1 to this script (--signal=B:USR1@300: 5 minutes) before the
# wall-clock limit; the trap forwards it to mpirun, which forwards it to every rank: each rank
# checkpoints its running task (<store>.checkpoints/) and sgf-mc exits 3 with "interrupted by SIGUSR1,
# resume with `...`". The script then requeues the job (scontrol requeue; the job must be requeueable,
# hence --requeue) or resubmits it, and the next run resumes: done tasks are skipped, checkpointed
# tasks continue where they stopped. A campaign that is complete ends the chain.
#
# Variables (set them in the environment; sbatch exports it by default):
#   SGF_CAMPAIGN      the campaign file (or the first argument)
#   SGF_OUTPUT        store path overriding campaign.output (passed as --output)
#   SGF_MC            the sgf-mc binary (default: sgf-mc on PATH, else build/sgf-mc of this checkout)
#   SGF_MPIRUN        the MPI launcher (default: mpirun)
#   SGF_MPIRUN_ARGS   launcher options (default: --mca mpi_yield_when_idle 1, so that ranks sharing a
#                     core, e.g. with --oversubscribe, yield when idle)
#   SGF_NP            ranks (default: $SLURM_NTASKS, or the plan's layout, see SGF_THREADS)
#   SGF_THREADS       cores per rank. Default: $SLURM_CPUS_PER_TASK when it is above 1, else chosen
#                     from the plan (`sgf-mc check CAMPAIGN --layout CORES`): one rank per core while
#                     there are tasks for every core, and for campaigns of few large samples (cut into
#                     METIS parts) fewer ranks with several threads each. Above 1 each rank is bound to
#                     that many cores (--map-by slot:PE=T). Results do not depend on it.
#   SGF_EXTRA_ARGS    more sgf-mc options (e.g. --retry-failed)
#   SGF_REQUEUE       after an interruption: requeue (default), resubmit (sbatch this script again
#                     with --dependency=afterany on this job), or none (e.g. in a prepared chain)
#   SGF_MAX_REQUEUES  stop requeueing after this many restarts (default 20)
#   SGF_SCRIPT        this script's path for resubmit (default: the path sbatch was given)
#
# A chain of dependent jobs instead of requeueing (each resumes the campaign; once it is complete the
# later ones exit at once):
#   jid=$(sbatch --parsable --export=ALL,SGF_REQUEUE=none jobs/slurm/campaign.sbatch c.yaml)
#   for i in 1 2 3; do
#     jid=$(sbatch --parsable --dependency=afterany:$jid --export=ALL,SGF_REQUEUE=none \
#           jobs/slurm/campaign.sbatch c.yaml)
#   done
#
#SBATCH --job-name=sgf-mc
#SBATCH --ntasks=4
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=sgf-mc-%x-%j.log

set -u

campaign=${1:-${SGF_CAMPAIGN:-}}
if [ -z "$campaign" ]; then
  echo "campaign.sbatch: no campaign file (pass it as the first argument or set SGF_CAMPAIGN)" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -z "${SGF_MC:-}" ]; then
  if command -v sgf-mc > /dev/null; then SGF_MC=sgf-mc; else SGF_MC="$here/../../build/sgf-mc"; fi
fi
mpirun=${SGF_MPIRUN:-mpirun}
read -r -a launcher_args <<< "${SGF_MPIRUN_ARGS:---mca mpi_yield_when_idle 1}"
read -r -a extra_args <<< "${SGF_EXTRA_ARGS:-}"
cores=$(( ${SLURM_NTASKS:-1} * ${SLURM_CPUS_PER_TASK:-1} ))
if [ -n "${SGF_THREADS:-}" ]; then
  threads=$SGF_THREADS
  np=${SGF_NP:-$(( cores / threads > 0 ? cores / threads : 1 ))}
elif [ -n "${SGF_NP:-}" ] || [ "${SLURM_CPUS_PER_TASK:-1}" -gt 1 ]; then
  threads=${SLURM_CPUS_PER_TASK:-1}
  np=${SGF_NP:-${SLURM_NTASKS:-1}}
else
  layout=$("$SGF_MC" check "$campaign" --layout "$cores" 2> /dev/null || echo "$cores 1")
  read -r np threads <<< "$layout"
fi
if [ "$threads" -gt 1 ] 2> /dev/null; then launcher_args+=(--map-by "slot:PE=$threads"); fi
args=("$campaign")
[ -n "${SGF_OUTPUT:-}" ] && args+=(--output "$SGF_OUTPUT")
args+=("${extra_args[@]}")

echo "campaign.sbatch: job ${SLURM_JOB_ID:-?} (restart ${SLURM_RESTART_COUNT:-0}) on $(hostname): $np ranks x $threads cores, $campaign"

pid=
on_limit() {
  echo "campaign.sbatch: time limit near: asking sgf-mc to checkpoint and stop"
  [ -n "$pid" ] && kill -USR1 "$pid" 2> /dev/null
}
trap on_limit USR1 TERM

"$mpirun" -n "$np" "${launcher_args[@]}" "$SGF_MC" "${args[@]}" &
pid=$!
rc=0
wait "$pid" || rc=$?
while kill -0 "$pid" 2> /dev/null; do  # a trapped signal interrupts wait: wait again for the real exit
  rc=0
  wait "$pid" || rc=$?
done
trap - USR1 TERM
echo "campaign.sbatch: sgf-mc exited with $rc"

# 3: sgf-mc stopped cleanly on a signal and its store resumes (README, "The command line").
if [ "$rc" = 3 ]; then
  restarts=${SLURM_RESTART_COUNT:-0}
  if [ "$restarts" -ge "${SGF_MAX_REQUEUES:-20}" ]; then
    echo "campaign.sbatch: $restarts restarts already: not requeueing; resubmit to go on" >&2
    exit "$rc"
  fi
  case "${SGF_REQUEUE:-requeue}" in
    requeue)
      echo "campaign.sbatch: requeueing job $SLURM_JOB_ID"
      scontrol requeue "$SLURM_JOB_ID" && exit 0 ;;
    resubmit)
      echo "campaign.sbatch: resubmitting"
      sbatch --dependency=afterany:"$SLURM_JOB_ID" "${SGF_SCRIPT:-$0}" "$campaign" && exit 0 ;;
    none) ;;
    *) echo "campaign.sbatch: SGF_REQUEUE must be requeue, resubmit or none" >&2 ;;
  esac
fi
exit "$rc"
