#pragma once
// Helpers of the farm tests (beside tests/TestSupport.h): the fake campaign, running sgf-mc-fake (under
// mpiexec or alone) with an environment, and store comparisons dataset by dataset.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "Store.h"
#include "TestSupport.h"

namespace sgf::test {

/// The fake campaign of the farm tests: 3 COV levels × 4 realizations = 12 tasks, 2 CSAs, cap 12.
inline std::string fakeCampaign(std::uint64_t seed = 7) {
  return "schema: 1\n"
         "campaign: {name: fake, seed: " + std::to_string(seed) + "}\n"
         "sample: {cov: [0, 0.05, 0.1], realizations: 4, particles: 100}\n"
         "test: {csa_percent: [0.1, 0.2], max_cycles: 12}\n"
         "checkpoint: {interval_s: 0}\n";
}

/// Runs `env BINARY args` (ranks > 0: under mpiexec -n ranks --oversubscribe) in `cwd`.
inline RunResult runFake(const fs::path& cwd, int ranks, const std::string& args, const std::string& env = "",
                         const std::string& binary = SGF_FAKE_BINARY) {
  std::string launcher;
  if (ranks > 0)
    launcher = quote(SGF_MPIEXEC) + " -n " + std::to_string(ranks) + " --oversubscribe --mca mpi_yield_when_idle 1";
  return runCaptured(cwd, "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + env + " timeout 300 " +
                              launcher + " " + quote(binary) + " " + args);
}

/// The store of `sgf-mc-fake ARGS` on the fake campaign, run once per test program on 1 rank in a
/// folder that lives as long as the program: the uninterrupted reference of kill, resume and damage tests.
inline const std::string& referenceStore(const std::string& args) {
  static std::map<std::string, std::pair<std::unique_ptr<TempDir>, std::string>> made;
  auto& [dir, path] = made[args];
  if (!dir) {
    dir = std::make_unique<TempDir>();
    dir->write("fake.yaml", fakeCampaign());
    const RunResult r = runFake(dir->path(), 0, args);
    if (r.code != 0) throw std::runtime_error("reference run failed: " + r.err);
    path = dir->file("fake.h5");
  }
  return path;
}

/// Datasets that hold wall-clock times or the rank count, or checksums over wall times: they may
/// differ between equal runs.
inline bool timingDataset(const std::string& name) {
  return name == "/tasks/wall_seconds" || name == "/tests/wall_seconds" || name == "/run/ranks" ||
         name == "/tasks/checksum";
}

/// The names of the result datasets whose bytes differ between two stores ("" when equal).
inline std::string storeDifferences(const std::string& a, const std::string& b) {
  const StoreReader ra(a), rb(b);
  std::string diff;
  if (ra.info().campaignYaml != rb.info().campaignYaml) diff += " campaign_yaml";
  if (ra.datasets() != rb.datasets()) return diff + " <dataset lists differ>";
  for (const std::string& name : ra.datasets()) {
    if (timingDataset(name)) continue;
    if (ra.raw(name) != rb.raw(name)) diff += " " + name;
  }
  return diff;
}

inline std::size_t countOf(const std::vector<TaskStatus>& v, TaskStatus s) {
  std::size_t n = 0;
  for (TaskStatus x : v) n += x == s;
  return n;
}

}  // namespace sgf::test
