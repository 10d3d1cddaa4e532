// sgf-mc status STORE [--json]: what a campaign's store holds: tasks per state, test outcomes, the
// failures with their reasons, and an ETA from the done tasks' wall times. Reads only (serially, no
// MPI), so it also works while a run is writing the store.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Checkpoint.h"
#include "Progress.h"
#include "Store.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct Options {
  std::string store;
  bool json = false;
};

int status(const Options& o) {
  const StoreReader reader(o.store);
  const StoreInfo& info = reader.info();
  const std::vector<TaskStatus> states = reader.statuses();
  const std::vector<std::string> reasons = reader.reasons();
  const std::vector<double> wall = reader.wallSeconds();
  const std::vector<double> cov = reader.numeric("/tasks/cov");
  const std::vector<double> realization = reader.numeric("/tasks/realization");
  const std::vector<double> outcome = reader.numeric("/tests/outcome");

  std::size_t done = 0, failed = 0, pending = 0, checkpointed = 0;
  double wallDone = 0;
  nlohmann::json failures = nlohmann::json::array();
  for (std::size_t t = 0; t < states.size(); ++t) {
    switch (states[t]) {
      case TaskStatus::Done:
        ++done;
        if (std::isfinite(wall[t])) wallDone += wall[t];
        break;
      case TaskStatus::Failed:
        ++failed;
        failures.push_back({{"task", t}, {"cov", cov[t]}, {"realization", static_cast<long long>(realization[t])},
                            {"reason", reasons[t]}});
        break;
      case TaskStatus::Pending: {
        ++pending;
        struct stat st {};
        if (::stat(checkpointPath(o.store, t).c_str(), &st) == 0) ++checkpointed;
        break;
      }
    }
  }
  std::size_t tests[4] = {0, 0, 0, 0};
  for (double v : outcome)
    if (v >= 0 && v <= 3) ++tests[static_cast<int>(v)];
  const double mean = done ? wallDone / static_cast<double>(done) : NAN;
  const double remaining = done ? mean * static_cast<double>(pending) : NAN;
  const int ranks = std::max(1, reader.lastRanks());
  const double eta = remaining / ranks;

  if (o.json) {
    nlohmann::json j;
    j["store"] = o.store;
    j["campaign"] = info.campaignName;
    j["sgf_version"] = info.version;
    j["git_revision"] = info.gitRevision;
    j["schema_version"] = info.schemaVersion;
    j["created_utc"] = info.createdUtc;
    j["tasks"] = {{"total", states.size()}, {"done", done}, {"failed", failed}, {"pending", pending},
                  {"checkpointed", checkpointed}};
    j["tests"] = {{"total", outcome.size()}, {"liquefied", tests[1]}, {"censored", tests[2]}, {"failed", tests[3]},
                  {"pending", tests[0]}};
    j["failures"] = failures;
    j["mean_task_seconds"] = done ? nlohmann::json(mean) : nlohmann::json(nullptr);
    j["remaining_core_seconds"] = done ? nlohmann::json(remaining) : nlohmann::json(nullptr);
    j["ranks"] = ranks;
    j["eta_seconds"] = done ? nlohmann::json(eta) : nlohmann::json(nullptr);
    j["complete"] = pending == 0;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::ostringstream os;
  os << "store " << o.store << ": campaign " << info.campaignName << " (sgf-mc " << info.version << ", git "
     << info.gitRevision << ", schema " << info.schemaVersion << ", created " << info.createdUtc << ")\n";
  os << "tasks: " << states.size() << " total, " << done << " done, " << failed << " failed, " << pending << " pending";
  if (checkpointed) os << " (" << checkpointed << " with a checkpoint)";
  os << "\n";
  os << "tests: " << outcome.size() << " total, " << tests[1] << " liquefied, " << tests[2] << " censored, " << tests[3]
     << " failed, " << tests[0] << " pending\n";
  if (!failures.empty()) {
    os << "failures:\n";
    for (const auto& f : failures)
      os << "  task " << f["task"].get<std::size_t>() << " (cov " << f["cov"].get<double>() << ", realization "
         << f["realization"].get<long long>() << "): " << f["reason"].get<std::string>() << "\n";
  }
  if (pending == 0) os << "complete\n";
  else if (done == 0) os << "ETA: unknown until a task is done\n";
  else
    os << "ETA: " << Progress::duration(eta) << " on " << ranks << (ranks == 1 ? " rank" : " ranks")
       << " (the latest run's; " << pending << " pending x " << Progress::duration(mean) << " mean per done task)\n";
  std::cout << os.str();
  return 0;
}

}  // namespace

Action addStatusVerb(CLI::App& app) {
  auto* sub = app.add_subcommand("status", "Summarise a campaign's store: tasks per state, failures, ETA; reads only");
  auto o = std::make_shared<Options>();
  sub->add_option("store", o->store, "the campaign's HDF5 store")->required();
  sub->add_flag("--json", o->json, "print the summary as JSON");
  return [o] { return status(*o); };
}

}  // namespace sgf::cli
