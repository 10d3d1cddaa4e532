#pragma once
// The MPI master/worker loop that every farmed study runs on (the DEM campaigns of mc/Farm.h, the
// seismic study of mc/verb_seismic.cc). Every rank of MPI_COMM_WORLD calls runTaskFarm(). Rank 0 is
// the master and also computes: between slices of its own task it serves the workers with
// non-blocking probes, handing out its queue in order. What a task is, where its result goes and what
// rank 0 does with a finished one belong to the caller (TaskRunner, FarmMaster); the farm only
// schedules, carries the reports and spreads an interruption.
//
// Waiting never spins a core: a rank without work polls (MPI_Iprobe) with sleeps growing from 1 ms
// to 20 ms after a brief yield phase (Backoff). A worker holds `prefetch` tasks beyond the one it runs
// while the queue is long, so the master's unsplittable slices do not stall it; near the end only one.
//
// Interruption (mc/Interrupt.h): once interruptRequested() on any rank, the master sends INTERRUPT to
// every busy worker, each rank abandons its running task (TaskRunner::abandon) and the loop returns
// with `interrupted` set; tasks not reported stay where the caller's own bookkeeping has them.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>

namespace sgf {

/// What rank 0 learns of a finished task. `payload` is the caller's (e.g. N_U per CSA for the DEM
/// stopping rule, the whole result for the seismic study); the farm carries it as bytes.
struct TaskReport {
  std::size_t task = 0;
  bool failed = false;
  std::string reason;      // why, when failed
  double wallSeconds = 0;
  std::string payload;
};

/// One rank's side of the work: runs the tasks the farm hands it, a slice at a time.
class TaskRunner {
 public:
  virtual ~TaskRunner() = default;
  virtual bool busy() const = 0;
  /// Makes task `index` (fresh, or from what an earlier run left); a task that cannot be made is a
  /// failed task, finished at the next slice().
  virtual void start(std::size_t index) = 0;
  /// One slice of the running task; true once it is finished (failed or not): then finish().
  virtual bool slice() = 0;
  /// Puts the finished task's result where it belongs and says what rank 0 needs of it.
  virtual TaskReport finish() = 0;
  /// Interrupted: keep what can be kept of the running task (a checkpoint) and drop it.
  virtual void abandon() = 0;
};

/// Rank 0's side: told of every finished task, in the order they finish, with the rank that ran it.
/// `queue` holds the tasks not handed out yet; the master may drop some (a stopping rule).
class FarmMaster {
 public:
  virtual ~FarmMaster() = default;
  virtual void finished(const TaskReport& report, int rank, std::deque<std::size_t>& queue) = 0;
  /// Called on every turn of the master's loop (cheap): progress redraws.
  virtual void tick() {}
};

struct TaskFarmResult {
  std::size_t ran = 0;     // tasks reported finished to rank 0
  bool interrupted = false;
};

/// Collective over MPI_COMM_WORLD. `queue` and `master` are read on rank 0 only. Throws what the
/// runner throws (a rank cannot leave the others waiting: the caller aborts the job).
TaskFarmResult runTaskFarm(TaskRunner& runner, std::deque<std::size_t> queue, FarmMaster* master, int prefetch);

}  // namespace sgf
