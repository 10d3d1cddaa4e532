#pragma once
// The MPI sample farm of a DEM campaign. Every rank of MPI_COMM_WORLD calls runFarm(). The tasks run
// on the master/worker loop of mc/TaskFarm.h (rank 0 also computes, between slices of its own task
// (Task::advance(sliceSteps)); tasks go out longest-expected-first). Every rank writes its own tasks'
// rows into the store independently (a fixed slot per task); nothing is collective per task.
//
// Resume: done tasks are skipped; failed tasks stay failed unless retryFailed. A task with a checkpoint
// (`<store>.checkpoints/task-<i>.bin`, written every spec.checkpoint.interval seconds of its wall time)
// restarts from it through the factory.
//
// Interruption (mc/Interrupt.h): SIGTERM, SIGINT or SIGUSR1 (the job scripts' time-limit handler) sets
// a flag that every rank checks between slices (consolidation polls it too); the master spreads it,
// each rank checkpoints its running task, and runFarm returns with `interrupted` set (exit 3,
// "interrupted by SIGTERM, resume with `<command>`").
//
// Nothing to run (every task of the plan done, or failed and not retried): runFarm reads the store
// and returns without its lock, its checkpoint folder or a write, so a complete store in a read-only
// place is a no-op.
//
// Kills and signals for the tests come in through mc/FaultInjection.h (a no-op in sgf-mc).
#include <cstdint>
#include <functional>
#include <string>

#include "Campaign.h"
#include "Interrupt.h"
#include "TaskList.h"
#include "Task.h"

namespace sgf {

struct FarmOptions {
  std::uint64_t sliceSteps = 200;   // steps per Task::advance between two serves
  bool retryFailed = false;         // rerun tasks the store records as failed
  bool progress = true;             // rank 0's progress lines on stderr
  double progressInterval = 30;     // [s] between plain progress lines (not a terminal)
  int prefetch = 1;                 // tasks a worker holds beyond the one it runs (while the queue is long)
  CostModel cost;                   // empty: the plan's estimate
  /// Called on every rank on the plan before anything runs, identically: a calibration sets the points
  /// of one evaluation's tasks and restricts `order` to them (only tasks in `order` run).
  std::function<void(TaskList&)> adjustTaskList;
};

struct FarmSummary {
  std::size_t total = 0, done = 0, failed = 0, pending = 0;  // the store's task table after the run
  std::size_t ranThisRun = 0;       // tasks finished (done or failed) by this run
  bool interrupted = false;
  int ranks = 1;
  double wallSeconds = 0;           // of runFarm on rank 0 (store creation, opening and closing included)
  double loopSeconds = 0;           // of the run loop alone on rank 0 (from the first to the last task)
  double computeSeconds = 0;        // Task::advance and the factory, summed over ranks
  double writeSeconds = 0;          // store writes, summed over ranks
};

/// Collective over MPI_COMM_WORLD (MPI initialised). Creates the store (or resumes it), runs every
/// task still to run and closes the store. Throws Error(BadInput) (identically on every rank, nothing
/// written) for a store that does not fit the campaign, Error(Runtime) for an unwritable store path;
/// a failure inside the run loop aborts the job (MPI_Abort, exit 1): the resume finishes it.
FarmSummary runFarm(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options);

/// runFarm with rank 0's closing message; the exit code (0 complete, 3 interrupted).
int runCampaign(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options);

struct RunRequest {
  std::string campaignFile, output;
  FarmOptions farm;
  bool summary = false;  // end with the N_U table of the store (analysis/CampaignSummary)
};

/// Everything `sgf-mc CAMPAIGN.yaml` does after parsing: MPI_Init … MPI_Finalize, the campaign and
/// its store validated on every rank with one agreed outcome (bad input: exit 2 everywhere, nothing
/// written), the plan on rank 0's stdout, then runCampaign with the factory `makeFactory` returns
/// (called on every rank before anything is written, so a factory that cannot be made writes nothing).
int runVerb(const RunRequest& request, const std::function<TaskFactory()>& makeFactory);


}  // namespace sgf
