#include "Farm.h"

#include "Cpus.h"
#include "CampaignTypes.h"
#include "MpiSupport.h"
#include "StoppingRule.h"


#include <dirent.h>
#include <mpi.h>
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

#include "BuildInfo.h"
#include "CostEstimate.h"
#include "Cpus.h"
#include "CampaignStoreCheck.h"
#include "Checkpoint.h"
#include "Error.h"
#include "Log.h"
#include "FaultInjection.h"
#include "Progress.h"
#include "Store.h"
#include "TaskFarm.h"
#include "TestOutcome.h"

namespace sgf {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---------------------------------------------------------------------------------------------------
// One task on the rank that runs it.

// A finished task's report carries its N_U per CSA (N_U when liquefied, else NaN; none for a failed
// task) to rank 0's stopping rule.
std::string encodeNu(const std::vector<double>& nu) {
  return {reinterpret_cast<const char*>(nu.data()), nu.size() * sizeof(double)};
}

std::vector<double> decodeNu(const std::string& bytes) {
  std::vector<double> nu(bytes.size() / sizeof(double));
  if (!nu.empty()) std::memcpy(nu.data(), bytes.data(), nu.size() * sizeof(double));
  return nu;
}

// sample.target_standard_error on rank 0: the finished realizations per COV level, and the levels the
// rule has stopped (analysis/StoppingRule.h; the analysis applies the same rule to the store).
class StoppingState {
 public:
  StoppingState(const CampaignSpec& spec, const TaskList& plan) : spec_(spec), plan_(plan) {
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
  const TaskList& plan_;
  std::vector<std::vector<std::optional<std::vector<double>>>> nu_;
  std::vector<std::size_t> stopAt_;
};

// A DEM task on the rank that runs it: made by the factory (from its checkpoint when it has one),
// checkpointed every spec.checkpoint.interval seconds, written into the store by this rank.
class Runner : public TaskRunner {
 public:
  Runner(const CampaignSpec& spec, const TaskList& plan, const TaskFactory& factory, const FarmOptions& options,
         StoreWriter& store, int rank)
      : spec_(spec), plan_(plan), factory_(factory), options_(options), store_(store), rank_(rank) {
    header_.campaign = campaignFingerprint(spec.sourceText);
    header_.producer = std::string(SGF_VERSION) + " " + SGF_GIT_REVISION;
  }

  bool busy() const override { return running_; }
  double computeSeconds() const { return compute_; }
  double writeSeconds() const { return write_; }

  void start(std::size_t index) override {
    const TaskEntry& p = plan_.tasks.at(index);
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

  bool slice() override {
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
    faultInjection().afterSlice(slices_ * options_.sliceSteps, [this] { checkpoint(); });
    if (spec_.checkpoint.interval > 0 && secondsSince(lastCheckpoint_) >= spec_.checkpoint.interval) checkpoint();
    return false;
  }

  // Writes the finished task into the store, removes its checkpoint.
  TaskReport finish() override {
    RealizationResult result = task_ ? task_->result() : RealizationResult{};
    const TaskEntry& p = plan_.tasks.at(key_.index);
    result.covIndex = p.key.covIndex;
    result.realization = p.key.realization;
    result.cov = p.cov;
    result.parameters = p.key.point;
    TaskReport o;
    o.task = key_.index;
    TaskStatus status = TaskStatus::Done;
    if (failed_) {
      status = TaskStatus::Failed;
      o.reason = reason_;
      for (TestRecord& t : result.tests)
        if (t.failure.empty()) t.failure = "the task failed: " + reason_;
    } else if (!result.failure.empty()) {
      status = TaskStatus::Failed;
      o.reason = result.failure;
    }
    o.failed = status == TaskStatus::Failed;
    if (!(result.wallSeconds > 0)) result.wallSeconds = secondsSince(started_);
    o.wallSeconds = result.wallSeconds;
    if (status == TaskStatus::Done) o.payload = encodeNu(liquefiedNu(result, spec_.test.nuCriterion));
    const auto t0 = Clock::now();
    store_.writeTask(key_.index, result, status, o.reason, spec_.test.nuCriterion,
                     [] { faultInjection().duringTaskWrite(); });
    write_ += secondsSince(t0);
    removeCheckpoint(checkpointPath(spec_.storePath, key_.index));
    task_.reset();
    running_ = false;
    faultInjection().afterTaskWrite();
    return o;
  }

  // Interrupted: checkpoint the running task (if it can be saved) and drop it; it stays pending.
  void abandon() override {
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
  void warn(const std::string& what) const { log::warn("rank {}: {}", rank_, what); }
  void checkpoint() {
    const auto t0 = Clock::now();
    std::ostringstream out;
    task_->save(out);
    header_.task = key_.index;
    writeCheckpoint(checkpointPath(spec_.storePath, key_.index), header_, out.str(),
                    [] { faultInjection().duringCheckpointWrite(); });
    lastCheckpoint_ = Clock::now();
    write_ += secondsSince(t0);
  }

  const CampaignSpec& spec_;
  const TaskList& plan_;
  const TaskFactory& factory_;
  const FarmOptions& options_;
  StoreWriter& store_;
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

std::string taskLabel(const TaskList& plan, std::size_t task) {
  const TaskEntry& p = plan.tasks.at(task);
  std::ostringstream os;
  os << "task " << task << " (cov " << p.cov << ", realization " << p.key.realization << ")";
  return os.str();
}

// Rank 0's side of a DEM campaign: the stopping rule and the progress lines.
class CampaignMaster : public FarmMaster {
 public:
  CampaignMaster(const CampaignSpec& spec, const TaskList& plan, const FarmOptions& options, Progress* progress,
                 StoppingState& stopping)
      : spec_(spec), plan_(plan), options_(options), progress_(progress), stopping_(stopping) {}

  void finished(const TaskReport& o, int, std::deque<std::size_t>& queue) override {
    if (stopping_.record(o.task, o.failed, decodeNu(o.payload))) {
      // The level's standard error is small enough: its realizations not started yet are not needed.
      const std::size_t before = queue.size();
      queue.erase(std::remove_if(queue.begin(), queue.end(), [&](std::size_t t) { return stopping_.notNeeded(t); }),
                  queue.end());
      const TaskKey& k = plan_.tasks.at(o.task).key;
      if (options_.progress)
        log::info("COV level {:g} stops at {} realizations (standard error of mean N_U <= {:g}); {} tasks not needed",
                  spec_.sample.cov[k.covIndex].value, stopping_.stopAt(k.covIndex), spec_.sample.targetStandardError,
                  before - queue.size());
    }
    if (!progress_) return;
    if (o.failed) progress_->taskFailed(taskLabel(plan_, o.task) + " failed: " + o.reason);
    else progress_->taskDone(o.wallSeconds);
  }
  void tick() override {
    if (progress_) progress_->tick();
  }

 private:
  const CampaignSpec& spec_;
  const TaskList& plan_;
  const FarmOptions& options_;
  Progress* progress_;
  StoppingState& stopping_;
};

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

  TaskList plan = makeTaskList(spec, options.cost);
  if (options.adjustTaskList) options.adjustTaskList(plan);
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
        log::warn("warning: the store was created by sgf-mc {} (git {}), this is {} (git {}): results are "
                  "bit-identical only on the same binary",
                  reader.info().version, reader.info().gitRevision, SGF_VERSION, SGF_GIT_REVISION);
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
      log::info("campaign {}: {} tasks; store {} (resumed: {} done, {} failed, 0 to run)", spec.name,
                plan.tasks.size(), path, summary.done, summary.failed);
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
      log::warn("{}: {} {} to recompute, the first: {}", path, tasks.size(),
                tasks.size() == 1 ? "damaged task" : "damaged tasks", describe(damage.front()));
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
    log::info("campaign {}: {} tasks ({} tests) on {} {}; store {}{}", spec.name, plan.tasks.size(), spec.tests(),
              ranks, ranks == 1 ? "rank" : "ranks", path,
              doneBefore + failedBefore > 0
                  ? fmt::format(" (resumed: {} done, {} failed, {} to run)", doneBefore, failedBefore, queue.size())
                  : "");
    log::debug("{} tasks queued, longest expected first; checkpoints in {}", queue.size(), ckDir);
    progress = std::make_unique<Progress>(std::cerr, ::isatty(2) != 0, plan.tasks.size(), doneBefore, failedBefore,
                                          options.progressInterval);
  }

  // 4. The run. An exception here is fatal for the job (a rank cannot leave the others waiting).
  Runner runner(spec, plan, factory, options, *store, rank);
  CampaignMaster campaignMaster(spec, plan, options, progress.get(), stopping);
  TaskFarmResult master;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto loop0 = Clock::now();
  try {
    master = runTaskFarm(runner, std::move(queue), &campaignMaster, options.prefetch);
  } catch (const std::exception& e) {
    log::error("rank {}: {} (aborting the job; rerun the same command to resume)", rank, e.what());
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
      log::error("{}", interruptedLine(s.ranks, "(" + std::to_string(s.done) + " done, " + std::to_string(s.failed) +
                                                  " failed, " + std::to_string(s.pending) + " pending; store " +
                                                  spec.storePath + ")"));
    } else {
      log::info("campaign {} complete: {} done, {} failed (store {}{})", spec.name, s.done, s.failed, spec.storePath,
                s.failed ? "; `sgf-mc status " + spec.storePath + "` lists the failures" : "");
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
  const CostEstimate plan = estimateCost(spec);
  if (plan.parts <= 1 || mpi.rank() != (mpi.size() > 1 ? 1 : 0)) return;
  const int threads = std::min(plan.parts, taskThreads(spec)), cpus = cpusAvailable();
  std::string line = fmt::format("rank {} runs each task on {} thread{} over {} parts ({} CPU{} available to it)",
                                 mpi.rank(), threads, threads > 1 ? "s" : "", plan.parts, cpus, cpus > 1 ? "s" : "");
  if (threads > cpus)
    line += fmt::format("; warning: more threads than CPUs: bind each rank to its cores (mpirun --map-by slot:PE={}) "
                        "or lower numerics.threads", threads);
  else if (threads == 1 && spec.numerics.threads == 0)
    line += "; give each rank several cores (mpirun --map-by slot:PE=T, sbatch --cpus-per-task=T) to thread them";
  // The first worker says it for all of them: with workers, rank 0 is the master and runs no task.
  log::sgfmc.write(threads > cpus ? log::Level::warn : log::Level::info, line, log::From::ThisRank);
}

int runVerb(const RunRequest& request, const std::function<TaskFactory()>& makeFactory) {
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
      plan = checkText(*spec, estimateCost(*spec), store, mpi.size());
    });
    collectively([&] { factory = makeFactory(); });
    if (mpi.rank() == 0) std::cout << plan << std::flush;
    reportTaskThreads(*spec, mpi);
    return campaignTypeActions(spec->type).run(*spec, factory, request.farm, request.summary);
  } catch (const Error& e) {
    if (mpi.rank() == 0) log::error("{}", e.what());
    return e.exitCode();
  }
}

}  // namespace sgf
