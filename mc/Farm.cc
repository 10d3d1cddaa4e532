#include "Farm.h"

#include "Cpus.h"
#include "Calibration.h"
#include "MpiSupport.h"
#include "StoppingRule.h"

#include "CampaignSummary.h"

#include <dirent.h>
#include <mpi.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "BuildInfo.h"
#include "CampaignPlan.h"
#include "Cpus.h"
#include "CampaignStoreCheck.h"
#include "Checkpoint.h"
#include "Error.h"
#include "Progress.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---------------------------------------------------------------------------------------------------
// Test hooks

std::uint64_t envCount(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  return end && *end == '\0' ? n : 0;
}

struct Hooks {
  std::uint64_t killAfterTasks = envCount("SGF_TEST_KILL_AFTER_TASKS");
  std::uint64_t killDuringWrite = envCount("SGF_TEST_KILL_DURING_WRITE");
  std::uint64_t killMidTask = envCount("SGF_TEST_KILL_MID_TASK");
  std::uint64_t interruptAfterTasks = envCount("SGF_TEST_INTERRUPT_AFTER_TASKS");
  std::uint64_t killDuringCheckpoint = envCount("SGF_TEST_KILL_DURING_CHECKPOINT");
  std::uint64_t checkpoints = 0;  // checkpoint writes begun
  std::uint64_t written = 0;  // tasks this process has written completely
  std::uint64_t writes = 0;   // task writes begun
};

[[noreturn]] void killSelf() {
  std::fflush(nullptr);
  ::raise(SIGKILL);
  std::abort();
}

// ---------------------------------------------------------------------------------------------------
// Messages. Reports go to rank 0 with kTagReport; rank 0 answers with ASSIGN, INTERRUPT or STOP.

constexpr int kTagReport = 71, kTagAssign = 72, kTagInterrupt = 73, kTagStop = 74;

enum class ReportKind : std::int32_t { Ready = 0, Done = 1, Failed = 2, Interrupted = 3 };

constexpr std::size_t kReportCsa = 16;  // N_U values a report carries (sample.target_standard_error)

struct Report {
  std::int64_t task = -1;
  ReportKind kind = ReportKind::Ready;
  std::int32_t pad = 0;
  double wallSeconds = 0;
  double nu[kReportCsa] = {};         // per CSA: N_U when liquefied, else NaN
  char reason[kStoreReasonLength] = {};
};

void sendReport(const Report& r) {
  MPI_Send(&r, sizeof r, MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD);
}

void sendToWorker(int worker, int tag, std::int64_t task = -1) {
  MPI_Send(&task, 1, MPI_INT64_T, worker, tag, MPI_COMM_WORLD);
}

// ---------------------------------------------------------------------------------------------------
// One task on the rank that runs it.

struct Outcome {
  std::size_t task = 0;
  TaskStatus status = TaskStatus::Pending;
  std::string reason;
  double wallSeconds = 0;
  std::vector<double> nu;             // per CSA: N_U when liquefied, else NaN; empty for a failed task
};

// sample.target_standard_error on rank 0: the finished realizations per COV level, and the levels the
// rule has stopped (analysis/StoppingRule.h; the analysis applies the same rule to the store).
class StoppingState {
 public:
  StoppingState(const CampaignSpec& spec, const FarmPlan& plan) : spec_(spec), plan_(plan) {
    for (std::size_t c = 0; c < spec.sample.cov.size(); ++c)
      nu_.emplace_back(static_cast<std::size_t>(spec.sample.realizationsOf(c)));
    stopAt_.assign(spec.sample.cov.size(), kNoStop);
  }
  bool active() const { return spec_.sample.targetStandardError > 0; }
  /// Records a finished task; true when this made its level stop.
  bool record(std::size_t task, bool failed, const std::vector<double>& nu) {
    if (!active()) return false;
    const TaskKey& k = plan_.tasks.at(task).key;
    nu_[k.covIndex][static_cast<std::size_t>(k.realization)] = failed ? std::vector<double>{} : nu;
    if (stopAt_[k.covIndex] != kNoStop) return false;
    stopAt_[k.covIndex] = realizationsNeeded(nu_[k.covIndex], spec_.sample.targetStandardError,
                                             static_cast<std::size_t>(spec_.sample.minRealizations));
    return stopAt_[k.covIndex] != kNoStop;
  }
  /// Whether a task is beyond its level's stop (it need not run).
  bool notNeeded(std::size_t task) const {
    const TaskKey& k = plan_.tasks.at(task).key;
    return active() && static_cast<std::size_t>(k.realization) >= stopAt_[k.covIndex];
  }
  std::size_t stopAt(std::size_t level) const { return stopAt_[level]; }

 private:
  const CampaignSpec& spec_;
  const FarmPlan& plan_;
  std::vector<std::vector<std::optional<std::vector<double>>>> nu_;
  std::vector<std::size_t> stopAt_;
};

class Runner {
 public:
  Runner(const CampaignSpec& spec, const FarmPlan& plan, const TaskFactory& factory, const FarmOptions& options,
         StoreWriter& store, Hooks& hooks, int rank)
      : spec_(spec), plan_(plan), factory_(factory), options_(options), store_(store), hooks_(hooks), rank_(rank) {
    header_.campaign = campaignFingerprint(spec.sourceText);
    header_.producer = std::string(SGF_VERSION) + " " + SGF_GIT_REVISION;
  }

  bool busy() const { return running_; }
  std::size_t task() const { return key_.index; }
  double computeSeconds() const { return compute_; }
  double writeSeconds() const { return write_; }

  void start(std::size_t index) {
    const PlannedTask& p = plan_.tasks.at(index);
    key_ = p.key;
    running_ = true;
    failed_ = false;
    stale_ = false;
    reason_.clear();
    slices_ = 0;
    started_ = lastCheckpoint_ = Clock::now();
    task_.reset();
    const auto t0 = Clock::now();
    const std::string path = checkpointPath(spec_.storePath, index);
    header_.task = index;
    const CheckpointRead ck = readCheckpoint(path, header_);
    try {
      if (ck.valid) {
        std::istringstream in(ck.payload);
        try {
          task_ = factory_(spec_, key_, &in);
          warn("task " + std::to_string(index) + " resumes from its checkpoint");
        } catch (const Error& e) {
          warn("task " + std::to_string(index) + ": its checkpoint cannot be loaded (" + e.what() +
               "), restarting the task");
          task_.reset();
        }
      } else if (ck.found) {
        warn("task " + std::to_string(index) + ": ignoring its checkpoint " + path + " (" + ck.problem +
             "), restarting the task");
      }
      if (!task_) task_ = factory_(spec_, key_, nullptr);
    } catch (const Error& e) {
      if (!recoverable(e)) throw;
      fail(e.what());
    }
    compute_ += secondsSince(t0);
  }

  // One slice; true once the task is finished (then finish() writes it).
  bool slice() {
    if (failed_) return true;
    const auto t0 = Clock::now();
    bool finished = false;
    try {
      finished = task_->advance(options_.sliceSteps);
    } catch (const Error& e) {
      if (e.kind() == ErrorKind::Interrupted) {
        // Stopped inside a stage that cannot be split: the task's state is half-way through it, so
        // it is not checkpointed; it resumes from its last checkpoint (or from the start).
        stale_ = true;
        compute_ += secondsSince(t0);
        return false;
      }
      if (!recoverable(e)) throw;
      fail(e.what());
      finished = true;
    }
    compute_ += secondsSince(t0);
    ++slices_;
    if (finished) return true;
    if (hooks_.killMidTask && slices_ * options_.sliceSteps >= hooks_.killMidTask) {
      checkpoint();
      killSelf();
    }
    if (spec_.checkpoint.interval > 0 && secondsSince(lastCheckpoint_) >= spec_.checkpoint.interval) checkpoint();
    return false;
  }

  // Writes the finished task into the store, removes its checkpoint.
  Outcome finish() {
    RealizationResult result = task_ ? task_->result() : RealizationResult{};
    const PlannedTask& p = plan_.tasks.at(key_.index);
    result.covIndex = p.key.covIndex;
    result.realization = p.key.realization;
    result.cov = p.cov;
    result.parameters = p.key.point;
    Outcome o;
    o.task = key_.index;
    if (failed_) {
      o.status = TaskStatus::Failed;
      o.reason = reason_;
      for (TestRecord& t : result.tests)
        if (t.failure.empty()) t.failure = "the task failed: " + reason_;
    } else if (!result.failure.empty()) {
      o.status = TaskStatus::Failed;
      o.reason = result.failure;
    } else {
      o.status = TaskStatus::Done;
    }
    if (!(result.wallSeconds > 0)) result.wallSeconds = secondsSince(started_);
    o.wallSeconds = result.wallSeconds;
    if (o.status == TaskStatus::Done) o.nu = liquefiedNu(result, spec_.test.nuCriterion);
    const auto t0 = Clock::now();
    const std::uint64_t write = ++hooks_.writes;
    store_.writeTask(key_.index, result, o.status, o.reason, spec_.test.nuCriterion, [&] {
      if (hooks_.killDuringWrite && write == hooks_.killDuringWrite) killSelf();
    });
    write_ += secondsSince(t0);
    removeCheckpoint(checkpointPath(spec_.storePath, key_.index));
    task_.reset();
    running_ = false;
    ++hooks_.written;
    if (hooks_.killAfterTasks && hooks_.written == hooks_.killAfterTasks) killSelf();
    if (hooks_.interruptAfterTasks && hooks_.written == hooks_.interruptAfterTasks) ::raise(SIGUSR1);
    return o;
  }

  // Interrupted: checkpoint the running task (if it can be saved) and drop it; it stays pending.
  void abandon() {
    if (running_ && task_ && !failed_ && !stale_) checkpoint();
    task_.reset();
    running_ = false;
  }

 private:
  static bool recoverable(const Error& e) {
    return e.kind() == ErrorKind::Numerical || e.kind() == ErrorKind::Physical || e.kind() == ErrorKind::BadInput;
  }
  void fail(const std::string& why) {
    failed_ = true;
    reason_ = why;
  }
  void warn(const std::string& what) const { std::cerr << "sgf-mc: rank " << rank_ << ": " << what << std::endl; }
  void checkpoint() {
    const auto t0 = Clock::now();
    std::ostringstream out;
    task_->save(out);
    header_.task = key_.index;
    const std::uint64_t write = ++hooks_.checkpoints;
    writeCheckpoint(checkpointPath(spec_.storePath, key_.index), header_, out.str(), [&] {
      if (hooks_.killDuringCheckpoint && write == hooks_.killDuringCheckpoint) killSelf();
    });
    lastCheckpoint_ = Clock::now();
    write_ += secondsSince(t0);
  }

  const CampaignSpec& spec_;
  const FarmPlan& plan_;
  const TaskFactory& factory_;
  const FarmOptions& options_;
  StoreWriter& store_;
  Hooks& hooks_;
  int rank_;
  CheckpointHeader header_;
  TaskKey key_;
  std::unique_ptr<Task> task_;
  bool running_ = false, failed_ = false, stale_ = false;
  std::string reason_;
  std::uint64_t slices_ = 0;
  Clock::time_point started_, lastCheckpoint_;
  double compute_ = 0, write_ = 0;
};

std::string taskLabel(const FarmPlan& plan, std::size_t task) {
  const PlannedTask& p = plan.tasks.at(task);
  std::ostringstream os;
  os << "task " << task << " (cov " << p.cov << ", realization " << p.key.realization << ")";
  return os.str();
}

// ---------------------------------------------------------------------------------------------------
// The master (rank 0).

struct MasterResult {
  std::size_t ran = 0;
  bool interrupted = false;
};

MasterResult runMaster(const CampaignSpec& spec, const FarmPlan& plan, const FarmOptions& options, Runner& runner,
                       std::deque<std::size_t> queue, int ranks, Progress* progress, StoppingState& stopping_) {
  MasterResult out;
  std::vector<int> outstanding(static_cast<std::size_t>(ranks), 0);
  std::vector<bool> stopped(static_cast<std::size_t>(ranks), false), interruptSent(static_cast<std::size_t>(ranks), false);
  int active = ranks - 1;
  bool stopping = false;
  Backoff backoff;

  const auto record = [&](const Outcome& o) {
    ++out.ran;
    if (stopping_.record(o.task, o.status == TaskStatus::Failed, o.nu)) {
      // The level's standard error is small enough: its realizations not started yet are not needed.
      const std::size_t before = queue.size();
      queue.erase(std::remove_if(queue.begin(), queue.end(), [&](std::size_t t) { return stopping_.notNeeded(t); }),
                  queue.end());
      const TaskKey& k = plan.tasks.at(o.task).key;
      if (options.progress)
        std::cerr << "sgf-mc: COV level " << spec.sample.cov[k.covIndex].value << " stops at "
                  << stopping_.stopAt(k.covIndex) << " realizations (standard error of mean N_U <= "
                  << spec.sample.targetStandardError << "); " << before - queue.size() << " tasks not needed"
                  << std::endl;
    }
    if (!progress) return;
    if (o.status == TaskStatus::Failed) progress->taskFailed(taskLabel(plan, o.task) + " failed: " + o.reason);
    else progress->taskDone(o.wallSeconds);
  };
  const auto stop = [&](int w) {
    if (stopped[w]) return;
    sendToWorker(w, kTagStop);
    stopped[w] = true;
    outstanding[w] = 0;
    --active;
  };
  const auto topUp = [&](int w) {
    const int target = 1 + (queue.size() >= 2 * static_cast<std::size_t>(ranks) ? options.prefetch : 0);
    while (outstanding[w] < target && !queue.empty()) {
      sendToWorker(w, kTagAssign, static_cast<std::int64_t>(queue.front()));
      queue.pop_front();
      ++outstanding[w];
    }
    if (outstanding[w] == 0) stop(w);
  };
  const auto beginStop = [&] {
    if (stopping) return;
    stopping = true;
    out.interrupted = true;
    for (int w = 1; w < ranks; ++w) {
      if (stopped[w]) continue;
      if (outstanding[w] == 0) stop(w);
      else if (!interruptSent[w]) {
        sendToWorker(w, kTagInterrupt);
        interruptSent[w] = true;
      }
    }
  };
  const auto serve = [&] {
    bool any = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      any = true;
      Report r;
      MPI_Recv(&r, sizeof r, MPI_BYTE, st.MPI_SOURCE, kTagReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const int w = st.MPI_SOURCE;
      switch (r.kind) {
        case ReportKind::Ready:
          if (stopping) stop(w);
          else topUp(w);
          break;
        case ReportKind::Done:
        case ReportKind::Failed: {
          Outcome o;
          o.task = static_cast<std::size_t>(r.task);
          o.status = r.kind == ReportKind::Done ? TaskStatus::Done : TaskStatus::Failed;
          o.reason.assign(r.reason, ::strnlen(r.reason, sizeof r.reason));
          o.wallSeconds = r.wallSeconds;
          if (o.status == TaskStatus::Done)
            o.nu.assign(r.nu, r.nu + std::min(kReportCsa, spec.test.csa.size()));
          record(o);
          if (outstanding[w] > 0) --outstanding[w];
          if (stopping) {
            if (outstanding[w] == 0) stop(w);
          } else {
            topUp(w);
          }
          break;
        }
        case ReportKind::Interrupted:
          outstanding[w] = 0;
          beginStop();
          stop(w);
          break;
      }
    }
    return any;
  };

  for (;;) {
    const bool served = serve();
    if (!stopping && interruptRequested()) beginStop();
    if (stopping && runner.busy()) runner.abandon();
    if (progress) progress->tick();
    if (runner.busy()) {
      if (runner.slice()) record(runner.finish());
      backoff.reset();
      continue;
    }
    if (!stopping && !queue.empty()) {
      const std::size_t next = queue.front();
      queue.pop_front();
      runner.start(next);
      backoff.reset();
      continue;
    }
    if (active == 0) break;
    if (served) backoff.reset();
    else backoff.pause();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// A worker (rank > 0).

void runWorker(Runner& runner) {
  // A consolidation on this rank serves no messages for tens of seconds: it looks for the master's
  // INTERRUPT itself (the loop below receives it).
  setInterruptProbe([] {
    int flag = 0;
    MPI_Iprobe(0, kTagInterrupt, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    return flag != 0;
  });
  struct ProbeOff {
    ~ProbeOff() { setInterruptProbe({}); }
  } probeOff;
  std::deque<std::size_t> mine;
  bool stop = false, interruptAsked = false, interrupted = false;
  Backoff backoff;
  Report ready;
  sendReport(ready);
  for (;;) {
    bool got = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      got = true;
      std::int64_t task = -1;
      MPI_Recv(&task, 1, MPI_INT64_T, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kTagAssign) {
        if (!interrupted) mine.push_back(static_cast<std::size_t>(task));
      } else if (st.MPI_TAG == kTagInterrupt) {
        interruptAsked = true;
      } else if (st.MPI_TAG == kTagStop) {
        stop = true;
      }
    }
    if (stop) break;
    if (!interrupted && (interruptAsked || interruptRequested()) && (runner.busy() || !mine.empty())) {
      // Checkpoint and drop the running task, drop the ones held; the master answers with STOP.
      runner.abandon();
      mine.clear();
      Report r;
      r.kind = ReportKind::Interrupted;
      sendReport(r);
      interrupted = true;
      continue;
    }
    if (!interrupted && runner.busy()) {
      if (runner.slice()) {
        const Outcome o = runner.finish();
        Report r;
        r.task = static_cast<std::int64_t>(o.task);
        r.kind = o.status == TaskStatus::Done ? ReportKind::Done : ReportKind::Failed;
        r.wallSeconds = o.wallSeconds;
        for (std::size_t c = 0; c < kReportCsa; ++c) r.nu[c] = c < o.nu.size() ? o.nu[c] : NAN;
        std::strncpy(r.reason, o.reason.c_str(), sizeof r.reason - 1);
        sendReport(r);
      }
      backoff.reset();
      continue;
    }
    if (!interrupted && !mine.empty()) {
      runner.start(mine.front());
      mine.pop_front();
      backoff.reset();
      continue;
    }
    if (got) backoff.reset();
    else backoff.pause();
  }
}

std::string parentFolder(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// Removes checkpoints of tasks that will not run (a kill between a task's status and the removal of
// its checkpoint leaves one behind), and every checkpoint temporary (a kill during a checkpoint's write
// leaves one; this run holds the lock, so no other process writes them).
void sweepCheckpoints(const std::string& dir, const std::vector<bool>& toRun) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(d)) {
    unsigned long long task = 0;
    char tail[8] = {};
    const std::string name = e->d_name;
    if (std::sscanf(e->d_name, "task-%llu.bi%1s", &task, tail) == 2 &&
        ((name.ends_with(".bin") && (task >= toRun.size() || !toRun[task])) || name.find(".bin.tmp-") != std::string::npos))
      stale.push_back(dir + "/" + name);
  }
  ::closedir(d);
  for (const std::string& f : stale) ::unlink(f.c_str());
}

}  // namespace

FarmSummary runFarm(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options) {
  const auto wall0 = Clock::now();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  installInterruptHandlers();

  FarmPlan plan = makeFarmPlan(spec, options.cost);
  if (options.adjustPlan) options.adjustPlan(plan);
  const std::string& path = spec.storePath;
  const std::string ckDir = checkpointDirectory(path);

  // 1. The store: created by rank 0 (serially, atomically), or checked against the campaign; rank 0
  // holds the store's run lock until the store is closed.
  std::optional<StoreRunLock> runLock;
  StoppingState stopping(spec, plan);
  int nothingToRun = 0;
  FarmSummary summary;
  summary.total = plan.tasks.size();
  summary.ranks = ranks;
  collectively([&] {
    if (rank != 0) return;
    runLock.emplace(path);
    const StoreState state = inspectStore(spec);
    if (state == StoreState::Absent) {
      struct stat st {};
      const std::string folder = parentFolder(path);
      if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        throw Error(ErrorKind::Runtime, "cannot create the store " + path + ": its folder " + folder +
                                            " does not exist or is not a folder");
      if (::access(folder.c_str(), W_OK) != 0)
        throw Error(ErrorKind::Runtime, "cannot create the store " + path + ": its folder " + folder +
                                            " is not writable: " + std::strerror(errno));
      createStore(path, storeCreateInfo(spec, plan));
    } else {
      const StoreReader reader(path, StoreDamagePolicy::Report);
      // A task's rows are recomputed by its rerun; the plan's only by a new store.
      for (const StoreDamage& d : reader.damage())
        if (d.task == StoreDamage::kNoTask) badInput(damageLine(path, reader.damage()));
      if (!(reader.layout() == storeLayout(spec)))
        badInput(path + ": the store's layout (tasks, CSAs, cycle cap, sieves) does not fit campaign " +
                 spec.sourcePath + "; accepted: the store this campaign created");
      // What earlier runs finished decides which levels have stopped already, and whether anything is
      // left to run: decided read-only, so that a complete store in a read-only place is a no-op.
      const std::vector<TaskStatus> status = reader.statuses();
      if (stopping.active())
        for (std::size_t t = 0; t < status.size(); ++t)
          if (status[t] != TaskStatus::Pending)
            stopping.record(t, status[t] == TaskStatus::Failed, liquefiedNu(reader.realization(t), spec.test.nuCriterion));
      nothingToRun = 1;
      for (std::size_t i : plan.order)
        if ((status.at(i) == TaskStatus::Pending || (status[i] == TaskStatus::Failed && options.retryFailed)) &&
            !stopping.notNeeded(i))
          nothingToRun = 0;
      for (TaskStatus st : status) {
        if (st == TaskStatus::Done) ++summary.done;
        else if (st == TaskStatus::Failed) ++summary.failed;
        else ++summary.pending;
      }
      if (nothingToRun) {
        // What a kill after the last task's write left behind (a no-op where nothing can be removed).
        sweepCheckpoints(ckDir, std::vector<bool>(status.size(), false));
        removeDirectoryIfEmpty(ckDir);
        return;
      }
      if (reader.info().gitRevision != SGF_GIT_REVISION || reader.info().version != SGF_VERSION)
        std::cerr << "sgf-mc: warning: the store was created by sgf-mc " << reader.info().version << " (git "
                  << reader.info().gitRevision << "), this is " << SGF_VERSION << " (git " << SGF_GIT_REVISION
                  << "): results are bit-identical only on the same binary" << std::endl;
    }
    ensureDirectory(ckDir);
  });

  MPI_Bcast(&nothingToRun, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (nothingToRun) {
    unsigned long long counts[3] = {summary.done, summary.failed, summary.pending};
    MPI_Bcast(counts, 3, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    summary.done = counts[0], summary.failed = counts[1], summary.pending = counts[2];
    summary.wallSeconds = secondsSince(wall0);
    if (rank == 0 && options.progress)
      std::cerr << "sgf-mc: campaign " << spec.name << ": " << plan.tasks.size() << " tasks; store " << path
                << " (resumed: " << summary.done << " done, " << summary.failed << " failed, 0 to run)" << std::endl;
    return summary;
  }

  // 2. Every rank opens it with the MPI-IO driver (collective).
  std::optional<StoreWriter> store;
  collectively([&] { store.emplace(path, StoreAccess::MpiWorld); });

  // 3. Rank 0 reads the task table and queues what is to run, longest expected first.
  std::deque<std::size_t> queue;
  summary.done = summary.failed = summary.pending = 0;
  std::size_t doneBefore = 0, failedBefore = 0;
  collectively([&] {
    if (rank != 0) return;
    std::vector<StoreDamage> damage;
    const std::vector<TaskStatus> status = store->statuses(&damage);
    if (!damage.empty() && options.progress) {
      std::set<std::size_t> tasks;
      for (const StoreDamage& d : damage) tasks.insert(d.task);
      std::cerr << "sgf-mc: " << path << ": " << tasks.size() << (tasks.size() == 1 ? " damaged task" : " damaged tasks")
                << " to recompute, the first: " << describe(damage.front()) << std::endl;
    }
    std::vector<bool> toRun(status.size(), false);
    for (std::size_t i = 0; i < status.size(); ++i) {
      toRun[i] = status[i] == TaskStatus::Pending || (status[i] == TaskStatus::Failed && options.retryFailed);
      if (status[i] == TaskStatus::Done) ++doneBefore;
      if (status[i] == TaskStatus::Failed && !options.retryFailed) ++failedBefore;
    }
    for (std::size_t i : plan.order)
      if (toRun[i] && !stopping.notNeeded(i)) queue.push_back(i);
    sweepCheckpoints(ckDir, toRun);
    store->writeRanks(ranks);
  });

  std::unique_ptr<Progress> progress;
  if (rank == 0 && options.progress) {
    std::cerr << "sgf-mc: campaign " << spec.name << ": " << plan.tasks.size() << " tasks ("
              << spec.tests() << " tests) on " << ranks << (ranks == 1 ? " rank" : " ranks") << "; store " << path;
    if (doneBefore + failedBefore > 0)
      std::cerr << " (resumed: " << doneBefore << " done, " << failedBefore << " failed, " << queue.size()
                << " to run)";
    std::cerr << std::endl;
    progress = std::make_unique<Progress>(std::cerr, ::isatty(2) != 0, plan.tasks.size(), doneBefore, failedBefore,
                                          options.progressInterval);
  }

  // 4. The run. An exception here is fatal for the job (a rank cannot leave the others waiting).
  static Hooks hooks;  // per process: a calibration calls runFarm once per evaluation
  Runner runner(spec, plan, factory, options, *store, hooks, rank);
  MasterResult master;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto loop0 = Clock::now();
  try {
    if (rank == 0) master = runMaster(spec, plan, options, runner, std::move(queue), ranks, progress.get(), stopping);
    else runWorker(runner);
  } catch (const std::exception& e) {
    std::cerr << "sgf-mc: rank " << rank << ": " << e.what() << " (aborting the job; rerun the same command to resume)"
              << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }

  // 5. Totals, then the collective close.
  summary.loopSeconds = secondsSince(loop0);
  double local[2] = {runner.computeSeconds(), runner.writeSeconds()}, total[2] = {0, 0};
  MPI_Allreduce(local, total, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  int interrupted = master.interrupted || interruptRequested() ? 1 : 0, anyInterrupted = 0;
  MPI_Allreduce(&interrupted, &anyInterrupted, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  summary.interrupted = anyInterrupted != 0;
  summary.computeSeconds = total[0];
  summary.writeSeconds = total[1];
  summary.ranThisRun = master.ran;
  if (rank == 0) {
    for (TaskStatus s : store->statuses()) {
      if (s == TaskStatus::Done) ++summary.done;
      else if (s == TaskStatus::Failed) ++summary.failed;
      else ++summary.pending;
    }
  }
  collectively([&] { store->close(); });
  if (rank == 0 && summary.pending == 0 && !summary.interrupted) removeDirectoryIfEmpty(ckDir);
  unsigned long long counts[3] = {summary.done, summary.failed, summary.pending};
  MPI_Bcast(counts, 3, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  summary.done = counts[0], summary.failed = counts[1], summary.pending = counts[2];
  summary.wallSeconds = secondsSince(wall0);
  if (progress) progress->finish();
  return summary;
}

int runCampaign(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options) {
  const FarmSummary s = runFarm(spec, factory, options);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) {
    if (s.interrupted) {
      std::cerr << "sgf-mc: "
                << interruptedLine(s.ranks, "(" + std::to_string(s.done) + " done, " + std::to_string(s.failed) +
                                                " failed, " + std::to_string(s.pending) + " pending; store " +
                                                spec.storePath + ")")
                << std::endl;
    } else {
      std::cerr << "sgf-mc: campaign " << spec.name << " complete: " << s.done << " done, " << s.failed
                << " failed (store " << spec.storePath;
      if (s.failed) std::cerr << "; `sgf-mc status " << spec.storePath << "` lists the failures";
      std::cerr << ")" << std::endl;
    }
  }
  // No rank leaves before rank 0 has printed: mpirun aborts the others when one exits with 3, and the
  // interrupted line would be lost with rank 0.
  if (s.interrupted) MPI_Barrier(MPI_COMM_WORLD);
  return s.interrupted ? Error::kInterruptedExitCode : 0;
}

// A partitioned campaign's threads are what the first worker's affinity mask allows (auto) or what
// the campaign asks for; more threads than CPUs would share cores and run slower than one, so say so.
static void reportTaskThreads(const CampaignSpec& spec, const MpiSession& mpi) {
  const CampaignPlan plan = planCampaign(spec);
  if (plan.parts <= 1 || mpi.rank() != (mpi.size() > 1 ? 1 : 0)) return;
  const int threads = std::min(plan.parts, taskThreads(spec)), cpus = cpusAvailable();
  std::cerr << "sgf-mc: rank " << mpi.rank() << " runs each task on " << threads << " thread" << (threads > 1 ? "s" : "")
            << " over " << plan.parts << " parts (" << cpus << " CPU" << (cpus > 1 ? "s" : "") << " available to it)";
  if (threads > cpus)
    std::cerr << "; warning: more threads than CPUs: bind each rank to its cores (mpirun --map-by slot:PE="
              << threads << ") or lower numerics.threads";
  else if (threads == 1 && spec.numerics.threads == 0)
    std::cerr << "; give each rank several cores (mpirun --map-by slot:PE=T, sbatch --cpus-per-task=T) to thread them";
  std::cerr << std::endl;
}

int runCampaignCommand(const RunRequest& request, const std::function<TaskFactory()>& makeFactory) {
  const MpiSession mpi;
  // Every rank validates the same files on its own (reading only), then all agree on the outcome: bad
  // input ends every rank with code 2 and no rank is left waiting.
  std::optional<CampaignSpec> spec;
  TaskFactory factory;
  std::string plan;
  try {
    collectively([&] {
      spec = loadCampaign(request.campaignFile, LoadOptions{request.output});
      const StoreState store = inspectStore(*spec);
      plan = planText(*spec, planCampaign(*spec), store, mpi.size());
    });
    collectively([&] { factory = makeFactory(); });
    if (mpi.rank() == 0) std::cout << plan << std::flush;
    reportTaskThreads(*spec, mpi);
    if (spec->type == CampaignType::Calibrate) return runCalibration(*spec, factory, request.farm);
    const int code = runCampaign(*spec, factory, request.farm);
    if (code == 0 && mpi.rank() == 0 && request.summary && spec->type == CampaignType::Sweep) {
      const StoreReader store(spec->storePath, StoreDamagePolicy::Report);  // an interrupted recompute: pending
      std::cout << "\nN_U per COV level and CSA (" << spec->storePath << "):\n" << campaignSummary(store) << std::flush;
    }
    return code;
  } catch (const Error& e) {
    if (mpi.rank() == 0) std::cerr << "sgf-mc: " << e.what() << std::endl;
    return e.exitCode();
  }
}

}  // namespace sgf
