// The farm in-process under mpiexec (-n 2, -n 3): every rank calls runFarm on a fake campaign; rank 0
// then checks that every task's rows are exactly what the task produces on its own (so the store does
// not depend on the rank count or the order), and measures the scheduling overhead with trivial tasks.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "Campaign.h"
#include "FakeTask.h"
#include "Farm.h"
#include "FarmTestSupport.h"

namespace sgf {
namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// A folder that rank 0 makes and every rank knows.
std::string sharedFolder() {
  char buf[4096] = {};
  if (rank() == 0) {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/sgf-mc-mpi-XXXXXX";
    if (::mkdtemp(pattern.data())) std::strncpy(buf, pattern.c_str(), sizeof buf - 1);
  }
  MPI_Bcast(buf, sizeof buf, MPI_CHAR, 0, MPI_COMM_WORLD);
  return buf;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(FarmMpi, EveryTaskHoldsExactlyWhatItProducesAlone) {
  const std::string dir = sharedFolder();
  ASSERT_FALSE(dir.empty());
  const std::string file = dir + "/fake.yaml";
  if (rank() == 0) std::ofstream(file) << test::fakeCampaign(11);
  MPI_Barrier(MPI_COMM_WORLD);
  const CampaignSpec spec = loadCampaign(file, LoadOptions{dir + "/fake.h5"});
  test::FakeConfig config;
  config.steps = 700;
  config.throwIn = {4};
  config.costSpread = true;
  FarmOptions options;
  options.sliceSteps = 50;
  options.progress = false;
  options.cost = [](const CampaignSpec& s, const TaskKey& k) { return test::fakeCost(s, k, true); };
  const FarmSummary summary = runFarm(spec, test::fakeTaskFactory(config), options);
  EXPECT_FALSE(summary.interrupted);
  EXPECT_EQ(summary.done, 11u);
  EXPECT_EQ(summary.failed, 1u);
  EXPECT_EQ(summary.pending, 0u);
  if (rank() == 0) {
    const StoreReader store(spec.storePath);
    const TaskList plan = makeTaskList(spec);
    for (std::size_t t = 0; t < plan.tasks.size(); ++t) {
      if (t == 4) {
        EXPECT_EQ(store.statuses()[t], TaskStatus::Failed);
        continue;
      }
      const RealizationResult alone = test::fakeResult(spec, plan.tasks[t].key, config);
      const RealizationResult stored = store.realization(t);
      ASSERT_EQ(stored.tests.size(), alone.tests.size());
      for (std::size_t j = 0; j < alone.tests.size(); ++j) {
        EXPECT_TRUE(same(stored.tests[j].result.byDegradation.cycles, alone.tests[j].result.byDegradation.cycles));
        EXPECT_EQ(stored.tests[j].result.cycles.size(), alone.tests[j].result.cycles.size());
      }
      EXPECT_TRUE(same(stored.consolidation.voidRatio, alone.consolidation.voidRatio));
      EXPECT_EQ(stored.byMass.percentFiner, alone.byMass.percentFiner);
    }
    std::error_code ec;
    test::fs::remove_all(dir, ec);
  }
}

// Scheduling overhead per task with trivial tasks (one step each): reported, not asserted.
TEST(FarmMpi, SchedulingOverheadPerTask) {
  const std::string dir = sharedFolder();
  const std::string file = dir + "/bench.yaml";
  if (rank() == 0)
    std::ofstream(file) << "schema: 1\ncampaign: {name: bench, seed: 1}\n"
                           "sample: {cov: [0, 0.05], realizations: 1000, particles: 100}\n"
                           "test: {csa_percent: [0.1], max_cycles: 4}\ncheckpoint: {interval_s: 0}\n";
  MPI_Barrier(MPI_COMM_WORLD);
  const CampaignSpec spec = loadCampaign(file, LoadOptions{dir + "/bench.h5"});
  test::FakeConfig config;
  config.steps = 1;
  FarmOptions options;
  options.progress = false;
  options.cost = [](const CampaignSpec& s, const TaskKey& k) { return test::fakeCost(s, k, false); };
  const FarmSummary s = runFarm(spec, test::fakeTaskFactory(config), options);
  EXPECT_EQ(s.done, 2000u);
  if (rank() == 0) {
    const double n = static_cast<double>(s.ranThisRun);
    const double rankMs = 1e3 * s.loopSeconds * s.ranks / n;
    const double writeMs = 1e3 * s.writeSeconds / n;
    const double computeMs = 1e3 * s.computeSeconds / n;
    std::cout << "[ bench    ] " << s.ranks << " ranks, " << s.ranThisRun << " trivial tasks in " << s.loopSeconds
              << " s: " << rankMs << " rank-ms per task = " << computeMs << " compute + " << writeMs
              << " store write + " << rankMs - computeMs - writeMs << " scheduling/messages/waiting" << std::endl;
    ::testing::Test::RecordProperty("rank_ms_per_task", std::to_string(rankMs));
    ::testing::Test::RecordProperty("overhead_ms_per_task", std::to_string(rankMs - computeMs - writeMs));
    std::error_code ec;
    test::fs::remove_all(dir, ec);
  }
}

}  // namespace
}  // namespace sgf

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS() != 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any;
}
