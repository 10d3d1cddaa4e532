// sgf-mc status STORE [--json] [--verify]: what a campaign's store holds: tasks per state, test
// outcomes, the failures with their reasons, damaged tasks, and an ETA from the done tasks' wall times.
// Reads only (serially, no MPI), so it also works while a run is writing the store. Every status
// checks the checksums (they are what is read anyway); --verify lists each damaged row. A damaged
// store exits 2, as bad input does: its data cannot be used until a resume recomputes them.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "Checkpoint.h"
#include "Error.h"
#include "Progress.h"
#include "Store.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct Options {
  std::string store;
  bool json = false, verify = false;
};

int status(const Options& o) {
  const StoreReader reader(o.store, StoreDamagePolicy::Report);
  const StoreInfo& info = reader.info();
  const std::vector<StoreDamage>& damage = reader.damage();
  std::set<std::size_t> damagedTasks;
  for (const StoreDamage& d : damage)
    if (d.task != StoreDamage::kNoTask) damagedTasks.insert(d.task);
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
        if (damagedTasks.count(t)) break;
        ++pending;
        struct stat st {};
        if (::stat(checkpointPath(o.store, t).c_str(), &st) == 0) ++checkpointed;
        break;
      }
    }
  }
  std::size_t tests[4] = {0, 0, 0, 0};
  const std::size_t csas = info.layout.csaCount;
  for (std::size_t i = 0; i < outcome.size(); ++i)
    if (outcome[i] >= 0 && outcome[i] <= 3 && !damagedTasks.count(csas ? i / csas : 0))
      ++tests[static_cast<int>(outcome[i])];
  const std::size_t remainingTasks = pending + damagedTasks.size();
  const double mean = done ? wallDone / static_cast<double>(done) : NAN;
  const double remaining = done ? mean * static_cast<double>(remainingTasks) : NAN;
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
                  {"checkpointed", checkpointed}, {"damaged", damagedTasks.size()}};
    j["tests"] = {{"total", outcome.size()}, {"liquefied", tests[1]}, {"censored", tests[2]}, {"failed", tests[3]},
                  {"pending", tests[0]}};
    j["failures"] = failures;
    j["verified"] = info.checksummed();
    nlohmann::json damaged = nlohmann::json::array();
    for (const StoreDamage& d : damage)
      damaged.push_back({{"task", d.task == StoreDamage::kNoTask ? nlohmann::json(nullptr) : nlohmann::json(d.task)},
                         {"dataset", d.dataset}, {"what", d.what}});
    j["damaged"] = damaged;
    j["mean_task_seconds"] = done ? nlohmann::json(mean) : nlohmann::json(nullptr);
    j["remaining_core_seconds"] = done ? nlohmann::json(remaining) : nlohmann::json(nullptr);
    j["ranks"] = ranks;
    j["eta_seconds"] = done ? nlohmann::json(eta) : nlohmann::json(nullptr);
    j["complete"] = remainingTasks == 0 && damage.empty();
    std::cout << j.dump(2) << "\n";
    if (!damage.empty()) badInput(damageLine(o.store, damage));
    return 0;
  }
  std::ostringstream os;
  os << "store " << o.store << ": campaign " << info.campaignName << " (sgf-mc " << info.version << ", git "
     << info.gitRevision << ", schema " << info.schemaVersion << ", created " << info.createdUtc << ")\n";
  os << "tasks: " << states.size() << " total, " << done << " done, " << failed << " failed, " << pending << " pending";
  if (checkpointed) os << " (" << checkpointed << " with a checkpoint)";
  if (!damagedTasks.empty()) os << ", " << damagedTasks.size() << " damaged";
  os << "\n";
  os << "tests: " << outcome.size() << " total, " << tests[1] << " liquefied, " << tests[2] << " censored, " << tests[3]
     << " failed, " << tests[0] << " pending\n";
  if (!failures.empty()) {
    os << "failures:\n";
    for (const auto& f : failures)
      os << "  task " << f["task"].get<std::size_t>() << " (cov " << f["cov"].get<double>() << ", realization "
         << f["realization"].get<long long>() << "): " << f["reason"].get<std::string>() << "\n";
  }
  if (!info.checksummed())
    os << "unverified: schema " << info.schemaVersion
       << " was written before checksums; only the plausibility of its values is checked\n";
  if (!damage.empty()) {
    if (o.verify) {
      os << "damaged:\n";
      for (const StoreDamage& d : damage) {
        os << "  " << (d.task == StoreDamage::kNoTask ? std::string("plan") : "task " + std::to_string(d.task));
        if (d.task != StoreDamage::kNoTask)
          os << " (cov " << cov[d.task] << ", realization " << static_cast<long long>(realization[d.task]) << ")";
        os << ": " << d.dataset << ": " << d.what << "\n";
      }
    } else {
      os << "damaged: " << damage.size() << (damage.size() == 1 ? " row" : " rows") << " (`sgf-mc status --verify "
         << o.store << "` lists them)\n";
    }
    if (!damagedTasks.empty()) os << "a resume recomputes the damaged tasks\n";
    if (damage.back().task == StoreDamage::kNoTask)
      os << "the plan is damaged: a resume cannot repair it; run the campaign into a new store\n";
  } else if (o.verify && info.checksummed()) {
    os << "verified: every done and failed task and the plan match their checksums\n";
  }
  if (remainingTasks == 0 && damage.empty()) os << "complete\n";
  else if (done == 0) os << "ETA: unknown until a task is done\n";
  else
    os << "ETA: " << Progress::duration(eta) << " on " << ranks << (ranks == 1 ? " rank" : " ranks")
       << " (the latest run's; " << remainingTasks << " to run x " << Progress::duration(mean) << " mean per done task)\n";
  std::cout << os.str();
  if (!damage.empty()) badInput(damageLine(o.store, damage));
  return 0;
}

}  // namespace

Action addStatusVerb(CLI::App& app) {
  auto* sub = app.add_subcommand("status", "Summarise a campaign's store: tasks per state, failures, ETA; reads only");
  auto o = std::make_shared<Options>();
  sub->add_option("store", o->store, "the campaign's HDF5 store")->required();
  sub->add_flag("--json", o->json, "print the summary as JSON");
  sub->add_flag("--verify", o->verify,
                "list every damaged row (dataset and task whose checksum or value is wrong); exit 2 when any");
  return [o] { return status(*o); };
}

}  // namespace sgf::cli
