// sample.target_standard_error (analysis/README.md §9): the rule's known answers, and a campaign through the farm
// that stops adding realizations, with the same analysis on 1 rank and on 3.
#include <gtest/gtest.h>

#include <cmath>

#include "Campaign.h"
#include "CampaignAnalysis.h"
#include "FarmTestSupport.h"
#include "Store.h"
#include "StoppingRule.h"

namespace sgf {
namespace {

using Row = std::optional<std::vector<double>>;

TEST(StoppingRule, KnownAnswers) {
  // Equal N_U: the standard error is 0 as soon as the minimum is there.
  EXPECT_EQ(realizationsNeeded({Row{{10}}, Row{{10}}, Row{{10}}, Row{{10}}}, 0.05, 3), 3u);
  // 10, 20, 10, 20, ...: sd = 5.77 (n = 4) … ; SE/mean = sd/(√n·15). n = 2: 7.07/1.41/15 = 0.333;
  // n = 4: 5.77/2/15 = 0.192; n = 6: 5.48/2.45/15 = 0.149; n = 8: 5.35/2.83/15 = 0.126.
  std::vector<Row> alternating;
  for (int i = 0; i < 10; ++i) alternating.push_back(Row{{i % 2 ? 20.0 : 10.0}});
  EXPECT_EQ(realizationsNeeded(alternating, 0.2, 2), 4u);
  EXPECT_EQ(realizationsNeeded(alternating, 0.15, 2), 6u);
  EXPECT_EQ(realizationsNeeded(alternating, 0.13, 2), 8u);
  EXPECT_EQ(realizationsNeeded(alternating, 0.05, 2), kNoStop);
  // Only an unbroken prefix counts: realization 2 still running holds the level at n < 3.
  std::vector<Row> gap = {Row{{10}}, Row{{10}}, std::nullopt, Row{{10}}, Row{{10}}};
  EXPECT_EQ(realizationsNeeded(gap, 0.05, 3), kNoStop);
  // Every CSA must be small; censored (NaN) and failed (empty) rows are finished but not averaged.
  std::vector<Row> two = {Row{{10, 5}}, Row{{10, NAN}}, Row{std::vector<double>{}}, Row{{10, 5}}, Row{{10, 5}}};
  EXPECT_EQ(realizationsNeeded(two, 0.05, 3), 4u) << "CSA 2 has two liquefied tests (5, 5) only at n = 4";
  EXPECT_EQ(realizationsNeeded({Row{{10, NAN}}, Row{{10, NAN}}, Row{{10, 5}}}, 0.05, 2), kNoStop)
      << "fewer than two liquefied at a CSA never stops";
  EXPECT_EQ(realizationsNeeded(alternating, 0, 2), kNoStop) << "0 is off";
}

std::string campaign() {
  return "schema: 1\ncampaign: {name: s, seed: 9}\n"
         "sample: {cov: [0, 0.05], realizations: 40, particles: 100, target_standard_error: 0.15,"
         " min_realizations: 5}\ntest: {csa_percent: [0.1, 0.2], max_cycles: 30}\n";
}

TEST(StoppingRule, TheFarmStopsLevelsAndTheAnalysisDoesNotDependOnTheRankCount) {
  std::vector<std::vector<double>> nus;
  std::vector<std::size_t> pending, notNeeded;
  for (int ranks : {1, 3}) {
    test::TempDir dir;
    dir.write("s.yaml", campaign());
    const test::RunResult run = test::runFake(dir.path(), ranks, "s.yaml --fake-steps 50");
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.err.find("stops at"), std::string::npos) << run.err;
    const StoreReader store(dir.file("s.h5"));
    const auto status = store.statuses();
    pending.push_back(test::countOf(status, TaskStatus::Pending));
    AnalysisOptions o;
    o.targetStandardError = 0.15;
    o.minRealizations = 5;
    const CampaignAnalysis a = analyzeCampaign(store, o);
    notNeeded.push_back(a.tasksNotNeeded);
    std::vector<double> v;
    for (const NuCell& n : a.nu) v.insert(v.end(), n.nu.values.begin(), n.nu.values.end());
    for (const SampleCell& s : a.samples) v.push_back(static_cast<double>(s.stoppedAt));
    nus.push_back(v);
  }
  EXPECT_GT(pending[0], 20u) << "most of the 80 realizations are not needed";
  EXPECT_EQ(nus[0], nus[1]) << "the same realizations enter the analysis on 1 and 3 ranks";
  // On 3 ranks some realizations past the stop may have started before it; they are run but left out.
  EXPECT_GE(notNeeded[1], pending[1]);
  EXPECT_EQ(notNeeded[0], pending[0]);
}

}  // namespace
}  // namespace sgf
