// sgf-mc seismic FILE.yaml [--out DIR] [--realizations N]: the Monte Carlo seismic analysis of the
// monopile turbine on degrading p-y springs (analysis/seismic/README.md). Per event: the
// non-degrading run, the ensemble-mean baseline and one run per ensemble realization, farmed out over
// MPI ranks by a simple dynamic master/worker (rank 0 also computes, in slices, answering the workers
// between them). Rank 0 prints the summary table and writes the CSV files and plots to DIR.
//
// Every rank reads and checks the files and builds the model and the motions itself; the ranks agree
// on the outcome, so bad input ends every rank with exit code 2 and nothing written. A run whose Newton
// iterations fail is reported (summary, runs.csv) and left out of the statistics; the exit code is 1
// when a non-degrading or baseline run failed (no DEL_norm then), else 0.
#include <mpi.h>
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "MpiSupport.h"
#include "BinaryStream.h"
#include "Error.h"
#include "Log.h"
#include "SeismicConfig.h"
#include "SeismicStudy.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct SeismicOptions {
  std::string file, out;
  std::int64_t realizations = -1;  // −1: the file's
  std::size_t sliceSamples = 200;
  bool checkOnly = false;
};

constexpr int kTagReady = 91, kTagResult = 92, kTagAssign = 93, kTagStop = 94;

std::string encodeOutcome(std::int64_t task, const TaskOutcome& o) {
  std::ostringstream out(std::ios::binary);
  binary::put(out, task);
  binary::put(out, static_cast<std::int32_t>(o.ok));
  binary::putString(out, o.failure);
  binary::putString(out, o.ok ? encodeResult(o.result) : std::string());
  return out.str();
}

std::pair<std::int64_t, TaskOutcome> decodeOutcome(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  std::int64_t task = -1;
  std::int32_t ok = 0;
  binary::get(in, task);
  binary::get(in, ok);
  TaskOutcome o;
  o.ok = ok != 0;
  o.failure = binary::getString(in);
  const std::string r = binary::getString(in);
  if (o.ok) o.result = decodeResult(r);
  return {task, std::move(o)};
}

// A task on this rank, advanced in slices.
class Runner {
 public:
  explicit Runner(const SeismicCase& c) : case_(c) {}
  bool busy() const { return run_ != nullptr; }
  std::size_t task() const { return task_; }
  void start(std::size_t task) {
    task_ = task;
    failure_.clear();
    try {
      const SeismicTask& t = case_.tasks[task];
      run_ = std::make_unique<SeismicRun>(case_.system, case_.motions[t.event], case_.degradation(t), case_.runOptions());
    } catch (const Error& e) {
      failure_ = e.what();
      run_.reset();
      pendingFailure_ = true;
    }
  }
  // True once the task is finished (outcome() then gives it).
  bool slice(std::size_t samples) {
    if (pendingFailure_) return true;
    try {
      return run_->advance(samples);
    } catch (const Error& e) {
      failure_ = e.what();
      return true;
    }
  }
  TaskOutcome outcome() {
    TaskOutcome o;
    o.ok = failure_.empty();
    o.failure = failure_;
    if (o.ok) o.result = run_->result();
    run_.reset();
    pendingFailure_ = false;
    return o;
  }
  bool hasPendingFailure() const { return pendingFailure_; }

 private:
  const SeismicCase& case_;
  std::unique_ptr<SeismicRun> run_;
  std::size_t task_ = 0;
  std::string failure_;
  bool pendingFailure_ = false;
};

void sendBytes(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// Rank 0: hands out tasks longest first, runs its own between serving the workers.
std::vector<TaskOutcome> runMaster(const SeismicCase& c, int ranks, std::size_t slice) {
  std::vector<TaskOutcome> outcomes(c.tasks.size());
  std::vector<std::size_t> order(c.tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.cost(c.tasks[a]) > c.cost(c.tasks[b]); });
  std::deque<std::size_t> queue(order.begin(), order.end());
  std::size_t done = 0;
  int stopped = 0;
  Runner mine(c);
  Backoff backoff;
  const auto t0 = std::chrono::steady_clock::now();
  const auto report = [&](std::size_t task, int rank, const TaskOutcome& o) {
    ++done;
    log::sgfmc.write(o.ok ? log::Level::info : log::Level::warn,
                     fmt::format("seismic: [{}/{}] {} on rank {}: {} ({:g} s)", done, c.tasks.size(),
                                 c.label(c.tasks[task]), rank, o.ok ? "done" : "FAILED: " + o.failure,
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  };
  const auto assignOrStop = [&](int w) {
    if (!queue.empty()) {
      const std::int64_t t = static_cast<std::int64_t>(queue.front());
      queue.pop_front();
      MPI_Send(&t, 1, MPI_INT64_T, w, kTagAssign, MPI_COMM_WORLD);
    } else {
      const std::int64_t none = -1;
      MPI_Send(&none, 1, MPI_INT64_T, w, kTagStop, MPI_COMM_WORLD);
      ++stopped;
    }
  };
  while (done < c.tasks.size() || stopped < ranks - 1) {
    bool served = false;
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) break;
      served = true;
      int count = 0;
      MPI_Get_count(&st, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kTagResult) {
        auto [task, o] = decodeOutcome(bytes);
        report(static_cast<std::size_t>(task), st.MPI_SOURCE, o);
        outcomes[static_cast<std::size_t>(task)] = std::move(o);
      }
      assignOrStop(st.MPI_SOURCE);  // after READY or RESULT the worker wants its next task
    }
    if (mine.busy() || mine.hasPendingFailure()) {
      if (mine.slice(slice)) {
        const std::size_t task = mine.task();
        outcomes[task] = mine.outcome();
        report(task, 0, outcomes[task]);
      }
      backoff.reset();
      continue;
    }
    if (!queue.empty()) {
      mine.start(queue.front());
      queue.pop_front();
      backoff.reset();
      continue;
    }
    if (served) backoff.reset();
    else backoff.pause();
  }
  return outcomes;
}

void runWorker(const SeismicCase& c, std::size_t slice) {
  const char ready = 0;
  MPI_Send(&ready, 1, MPI_BYTE, 0, kTagReady, MPI_COMM_WORLD);
  Runner runner(c);
  Backoff backoff;
  for (;;) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      backoff.pause();
      continue;
    }
    backoff.reset();
    std::int64_t task = -1;
    MPI_Recv(&task, 1, MPI_INT64_T, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagStop) return;
    runner.start(static_cast<std::size_t>(task));
    while (!runner.slice(slice)) {
    }
    sendBytes(encodeOutcome(task, runner.outcome()), 0, kTagResult);
  }
}

int runSeismic(const SeismicOptions& o) {
  const MpiSession mpi;
  std::optional<SeismicCase> study;
  try {
    collectively([&] {
      SeismicLoadOptions lo;
      lo.outputOverride = o.out;
      if (o.realizations >= 0) lo.realizations = o.realizations;
      lo.turbineDirs = builtinTurbineDirs();
      study.emplace(loadSeismicConfig(o.file, lo));
    });
  } catch (const Error& e) {
    if (mpi.rank() == 0) log::error("{}", e.what());
    return e.exitCode();
  }
  const SeismicCase& c = *study;
  if (o.checkOnly) {  // validated: the plan, and nothing run or written
    if (mpi.rank() == 0) std::cout << c.describe() << std::flush;
    return 0;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (mpi.rank() == 0) std::cout << c.describe() << "on " << mpi.size() << (mpi.size() == 1 ? " rank" : " ranks") << "\n" << std::flush;

  std::vector<TaskOutcome> outcomes;
  try {
    if (mpi.rank() == 0) outcomes = runMaster(c, mpi.size(), o.sliceSamples);
    else runWorker(c, o.sliceSamples);
  } catch (const std::exception& e) {
    log::error("rank {}: {} (aborting the job)", mpi.rank(), e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  int code = 0;
  if (mpi.rank() == 0) {
    std::vector<EventReduction> events;
    for (std::size_t e = 0; e < c.spec.events.size(); ++e) events.push_back(reduceEvent(c, e, outcomes));
    std::cout << summaryTable(c, events);
    std::string plotMessage;
    try {
      const std::vector<std::string> files = writeSeismicOutputs(c, outcomes, events, c.spec.outputDir, plotMessage);
      std::size_t pngs = 0;
      for (const std::string& f : files) pngs += f.ends_with(".png");
      std::cout << "\nwrote " << files.size() << " files (" << pngs << " plots) to " << c.spec.outputDir << "/ in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s on "
                << mpi.size() << (mpi.size() == 1 ? " rank" : " ranks") << "\n" << std::flush;
    } catch (const Error& e) {
      log::error("{}", e.what());
      code = 1;
    }
    if (!plotMessage.empty()) log::warn("seismic: {}", plotMessage);
    std::size_t failed = 0;
    bool referenceFailed = false;
    for (std::size_t i = 0; i < outcomes.size(); ++i)
      if (!outcomes[i].ok) {
        ++failed;
        if (c.tasks[i].kind != RunKind::Realization) referenceFailed = true;
      }
    if (failed)
      log::warn("seismic: {} of {} runs failed (listed above and in runs.csv)", failed, outcomes.size());
    if (referenceFailed) code = 1;
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

}  // namespace

Action addSeismicVerb(CLI::App& app) {
  auto o = std::make_shared<SeismicOptions>();
  auto* sub = app.add_subcommand(
      "seismic",
      "Monte Carlo seismic analysis of a monopile turbine on degrading p-y springs (analysis/seismic/README.md)");
  sub->add_option("file", o->file, "seismic file (YAML, schema 1; jobs/examples/seismic.yaml shows every key)")->required();
  sub->add_flag("--check", o->checkOnly, "validate the file and print the study; runs nothing, writes nothing");
  sub->add_option("--out", o->out, "output folder overriding seismic.output (relative to the working directory)");
  sub->add_option("--realizations", o->realizations,
                  "use the first N usable ensemble rows (0: all), overriding degradation.realizations")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10'000'000}));
  sub->add_option("--slice-samples", o->sliceSamples,
                  "record samples rank 0 integrates between two looks at the workers' messages (default 200)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30));
  return [o] { return runSeismic(*o); };
}

}  // namespace sgf::cli
