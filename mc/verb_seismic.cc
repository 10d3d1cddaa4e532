// sgf-mc seismic FILE.yaml [--out DIR] [--realizations N]: the Monte Carlo seismic analysis of the
// monopile turbine on degrading p-y springs (analysis/seismic/README.md). Per event: the
// non-degrading run, the ensemble-mean baseline and one run per ensemble realization, farmed out over
// MPI ranks on the DEM campaigns' master/worker loop (mc/TaskFarm.h: rank 0 also computes, in slices,
// answering the workers between them), with a line per run and the progress line on stderr. Rank 0
// prints the summary table and writes the CSV files and plots to DIR.
//
// No resume: the runs' results live in rank 0's memory until the outputs are written, and a signal
// ends the study as it ends any process (the whole study takes seconds to minutes).
//
// Every rank reads and checks the files and builds the model and the motions itself; the ranks agree
// on the outcome, so bad input ends every rank with exit code 2 and nothing written. A run whose Newton
// iterations fail is reported (summary, runs.csv) and left out of the statistics; the exit code is 1
// when a non-degrading or baseline run failed (no DEL_norm then), else 0.
#include <mpi.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "Error.h"
#include "Log.h"
#include "Farm.h"
#include "MpiSupport.h"
#include "Progress.h"
#include "SeismicConfig.h"
#include "SeismicStudy.h"
#include "TaskFarm.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct SeismicOptions {
  std::string file, out;
  std::int64_t realizations = -1;  // −1: the file's
  std::size_t sliceSamples = 200;
  bool checkOnly = false;
};

// A seismic run on the rank that runs it, advanced `sliceSamples` record samples at a time. Its whole
// result goes to rank 0 in the report; nothing is kept on disk until rank 0 writes the outputs.
class SeismicRunner : public TaskRunner {
 public:
  SeismicRunner(const SeismicCase& c, std::size_t sliceSamples) : case_(c), slice_(sliceSamples) {}
  bool busy() const override { return busy_; }
  void start(std::size_t task) override {
    task_ = task;
    busy_ = true;
    failed_ = false;
    failure_.clear();
    try {
      const SeismicTask& t = case_.tasks[task];
      run_ = std::make_unique<SeismicSimulation>(case_.system, case_.motions[t.event], case_.degradation(t), case_.runOptions());
    } catch (const Error& e) {
      fail(e.what());
      run_.reset();
    }
  }
  bool slice() override {
    if (!run_) return true;
    try {
      return run_->advance(slice_);
    } catch (const Error& e) {
      fail(e.what());
      return true;
    }
  }
  TaskReport finish() override {
    TaskReport r;
    r.task = task_;
    r.failed = failed_;
    r.reason = failure_;
    if (!failed_) {
      const SeismicSimulationResult result = run_->result();
      r.wallSeconds = result.wallSeconds;
      r.payload = encodeResult(result);
    }
    run_.reset();
    busy_ = false;
    return r;
  }
  // Not reached: the study installs no interrupt handlers, so a signal ends it as before.
  void abandon() override {
    run_.reset();
    busy_ = false;
  }

 private:
  const SeismicCase& case_;
  std::size_t slice_;
  std::unique_ptr<SeismicSimulation> run_;
  std::size_t task_ = 0;
  std::string failure_;
  bool busy_ = false, failed_ = false;

  void fail(const std::string& why) {
    failed_ = true;
    failure_ = why;
  }
};

// Rank 0: every finished run's outcome, a line per run and the progress line.
class SeismicMaster : public FarmMaster {
 public:
  SeismicMaster(const SeismicCase& c, Progress& progress) : case_(c), progress_(progress), outcomes_(c.tasks.size()) {}
  void finished(const TaskReport& r, int rank, std::deque<std::size_t>&) override {
    TaskOutcome& o = outcomes_.at(r.task);
    o.ok = !r.failed;
    o.failure = r.reason;
    if (o.ok) o.result = decodeResult(r.payload);
    ++done_;
    std::ostringstream line;
    line << "seismic: [" << done_ << "/" << case_.tasks.size() << "] " << case_.label(case_.tasks[r.task]) << " on rank "
         << rank << ": " << (o.ok ? "done" : "FAILED: " + o.failure) << " ("
         << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() << " s)";
    if (o.ok) {
      progress_.taskDone(r.wallSeconds);
      progress_.note(line.str());
    } else {
      progress_.taskFailed(line.str());
    }
  }
  void tick() override { progress_.tick(); }
  std::vector<TaskOutcome>& outcomes() { return outcomes_; }

 private:
  const SeismicCase& case_;
  Progress& progress_;
  std::vector<TaskOutcome> outcomes_;
  std::size_t done_ = 0;
  const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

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

  // Longest first (ties in file order), so that a long event's runs do not end the study alone.
  std::vector<std::size_t> order(c.tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.cost(c.tasks[a]) > c.cost(c.tasks[b]); });
  Progress progress(std::cerr, ::isatty(2) != 0, c.tasks.size(), 0, 0);
  SeismicMaster master(c, progress);
  SeismicRunner runner(c, o.sliceSamples);
  try {
    runTaskFarm(runner, {order.begin(), order.end()}, &master, FarmOptions{}.prefetch);
  } catch (const std::exception& e) {
    log::error("rank {}: {} (aborting the job)", mpi.rank(), e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (mpi.rank() == 0) progress.finish();
  const std::vector<TaskOutcome>& outcomes = master.outcomes();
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
