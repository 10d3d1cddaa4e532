// A stress-controlled campaign through every reader of N_U: the store's outcome codes, the farm's stopping
// rule, the campaign analysis, Morris, the calibration and the convergence study. Under stress control N_U
// is criterion (a′), the double-amplitude strain, whatever test.nu_criterion says; (a) is censored at the
// cycles run there. The fake tasks (--fake-stress) give every test a known N_U by (a′) and a different
// value by (a), and every reader must report the (a′) one, worked out here from the records themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "Campaign.h"
#include "CampaignAnalysis.h"
#include "CampaignSummary.h"
#include "ConvergenceStudy.h"
#include "FakeTask.h"
#include "FarmTestSupport.h"
#include "MorrisCampaign.h"
#include "TaskList.h"
#include "StoppingRule.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {
namespace {

test::FakeConfig stressConfig() {
  test::FakeConfig c;
  c.steps = 20;
  c.stressControl = true;
  return c;
}

// Writes NAME.yaml in `dir`, runs it with stress-controlled fake tasks on `ranks` ranks, and returns its spec.
CampaignSpec runStressControlled(const test::TempDir& dir, const std::string& name, const std::string& text, int ranks) {
  dir.write(name + ".yaml", text);
  const test::RunResult run = test::runFake(dir.path(), ranks, name + ".yaml --fake-steps 20 --fake-stress");
  if (run.code != 0) throw std::runtime_error(name + ".yaml: exit " + std::to_string(run.code) + ": " + run.err);
  return parseCampaign(dir.file(name + ".yaml"), text, LoadOptions{dir.file(name + ".h5")});
}

// The record of task `key` as the farm produced it.
RealizationResult recordOf(const CampaignSpec& spec, const TaskKey& key) {
  return test::fakeResult(spec, key, stressConfig());
}

// N_U per test read from criterion (a′) or, as a reader that ignored the control would, from (a); NaN
// where the test failed or did not liquefy by (a′).
std::vector<double> nuRead(const RealizationResult& r, bool byStrain) {
  std::vector<double> v;
  for (const TestRecord& t : r.tests) {
    const CyclicTestResult& x = t.result;
    EXPECT_EQ(x.control, CyclicControl::Stress);
    const bool liquefied = t.failure.empty() && x.byStrain.met;
    v.push_back(liquefied ? (byStrain ? x.byStrain.cycles : x.byDegradation.cycles) : NAN);
  }
  return v;
}

TEST(StressControlNu, TestNuReadsTheCriterionOfTheControl) {
  TestRecord t;
  t.result.byDegradation = {true, 4.25};
  t.result.byPressure = {true, 5.5};
  t.result.byStrain = {false, 9};
  const TestNu a = testNu(t, NuCriterion::Degradation), b = testNu(t, NuCriterion::PressureRatio);
  EXPECT_EQ(a.criterion, LiquefactionCriterion::Degradation);
  EXPECT_EQ(a.outcome, TestOutcome::Liquefied);
  EXPECT_EQ(a.cycles, 4.25);
  EXPECT_EQ(b.criterion, LiquefactionCriterion::PressureRatio);
  EXPECT_EQ(b.cycles, 5.5);
  // Under stress control (a′) gives N_U whatever the campaign chose: here not met, censored at 9 cycles.
  t.result.control = CyclicControl::Stress;
  for (NuCriterion c : {NuCriterion::Degradation, NuCriterion::PressureRatio}) {
    const TestNu s = testNu(t, c);
    EXPECT_EQ(s.criterion, LiquefactionCriterion::DoubleAmplitudeStrain);
    EXPECT_EQ(s.outcome, TestOutcome::Censored);
    EXPECT_EQ(s.cycles, 9);
  }
  t.result.byStrain = {true, 7.5};
  EXPECT_EQ(testNu(t, NuCriterion::Degradation).cycles, 7.5);
  EXPECT_TRUE(testNu(t, NuCriterion::Degradation).liquefied());
  // A failed test's partial result gives no N_U.
  t.failure = "time step collapsed";
  const TestNu f = testNu(t, NuCriterion::Degradation);
  EXPECT_EQ(f.outcome, TestOutcome::Failed);
  EXPECT_TRUE(std::isnan(f.cycles));
  EXPECT_EQ(static_cast<int>(f.outcome), 3) << "the store's code";
  t.result = {};
  t.failure.clear();
  t.result.byStrain = {true, 7.5};
  t.result.control = CyclicControl::Stress;
  RealizationResult r;
  r.tests = {t, t};
  r.tests[1].result.byStrain.met = false;
  const std::vector<double> nu = liquefiedNu(r, NuCriterion::Degradation);
  ASSERT_EQ(nu.size(), 2u);
  EXPECT_EQ(nu[0], 7.5);
  EXPECT_TRUE(std::isnan(nu[1]));
}

std::string sweepText() {
  return "schema: 1\ncampaign: {name: s, seed: 9}\n"
         "sample: {cov: [0, 0.05], realizations: 40, particles: 100, target_standard_error: 0.15,"
         " min_realizations: 5}\ntest: {csa_percent: [0.1, 0.2], max_cycles: 30}\n";
}

TEST(StressControlNu, TheStoreTheStoppingRuleAndTheAnalysisReadCriterionAPrime) {
  test::TempDir dir;
  // One rank runs the realizations in order, so every one below a level's stop ran and none above it.
  const CampaignSpec spec = runStressControlled(dir, "s", sweepText(), 1);
  const TaskList plan = makeTaskList(spec);
  const std::size_t L = spec.sample.cov.size(), R = 40, C = spec.test.csa.size();
  ASSERT_EQ(plan.tasks.size(), L * R);

  // The stop each level must reach: the rule on the (a′) readings of realizations in index order; a
  // reader of (a) would stop elsewhere, so the farm's stop tells which criterion it read.
  std::vector<RealizationResult> records;
  std::vector<std::size_t> expectedStop, decoyStop;
  for (std::size_t l = 0; l < L; ++l) {
    std::vector<std::optional<std::vector<double>>> byStrain, byDegradation;
    for (std::size_t r = 0; r < R; ++r) {
      const TaskKey& key = plan.tasks.at(l * R + r).key;
      ASSERT_EQ(key.covIndex, l);
      ASSERT_EQ(key.realization, static_cast<std::int64_t>(r));
      records.push_back(recordOf(spec, key));
      byStrain.emplace_back(nuRead(records.back(), true));
      byDegradation.emplace_back(nuRead(records.back(), false));
    }
    expectedStop.push_back(realizationsNeeded(byStrain, 0.15, 5));
    decoyStop.push_back(realizationsNeeded(byDegradation, 0.15, 5));
    ASSERT_LT(expectedStop.back(), R) << "level " << l << " stops early";
  }
  ASSERT_NE(expectedStop, decoyStop) << "the campaign tells (a′) from (a) in the stopping rule";

  const StoreReader store(dir.file("s.h5"));
  const std::vector<TaskStatus> status = store.statuses();
  for (std::size_t l = 0; l < L; ++l)
    for (std::size_t r = 0; r < R; ++r)
      EXPECT_EQ(status[l * R + r], r < expectedStop[l] ? TaskStatus::Done : TaskStatus::Pending)
          << "level " << l << " realization " << r << ": the farm stops at " << expectedStop[l];

  // The store's outcome codes: 1 liquefied by (a′), 2 censored, 3 failed, 0 not run.
  const std::vector<double> outcome = store.numeric("/tests/outcome");
  ASSERT_EQ(outcome.size(), L * R * C);
  for (std::size_t t = 0; t < L * R; ++t)
    for (std::size_t c = 0; c < C; ++c) {
      const TestRecord& rec = records[t].tests[c];
      const double code = status[t] == TaskStatus::Pending ? 0
                          : !rec.failure.empty()           ? 3
                          : rec.result.byStrain.met        ? 1
                                                           : 2;
      EXPECT_EQ(outcome[t * C + c], code) << "task " << t << " CSA " << c;
    }

  // The analysis: the same stop, and every test's N_U and outcome by (a′).
  AnalysisOptions o;
  o.targetStandardError = 0.15;
  o.minRealizations = 5;
  const CampaignAnalysis a = analyzeCampaign(store, o);
  for (std::size_t l = 0; l < L; ++l) EXPECT_EQ(a.samples[l].stoppedAt, expectedStop[l]);
  std::size_t analyzed = 0, liquefied = 0;
  for (const AnalyzedTest& x : a.tests) {
    const TestRecord& rec = records.at(x.task).tests.at(x.csaIndex);
    const double expected = nuRead(records[x.task], true)[x.csaIndex];
    ++analyzed;
    if (!rec.failure.empty()) {
      EXPECT_EQ(x.outcome, TestOutcome::Failed);
      EXPECT_TRUE(std::isnan(x.nu));
    } else if (std::isfinite(expected)) {
      ++liquefied;
      EXPECT_EQ(x.outcome, TestOutcome::Liquefied);
      EXPECT_EQ(x.nu, expected) << "task " << x.task << " CSA " << x.csaIndex;
      EXPECT_NE(x.nu, rec.result.byDegradation.cycles);
    } else {
      EXPECT_EQ(x.outcome, TestOutcome::Censored);
      EXPECT_EQ(x.nu, rec.result.byStrain.cycles) << "censored at the cycles run by (a′)";
    }
  }
  EXPECT_EQ(analyzed, (expectedStop[0] + expectedStop[1]) * C);
  EXPECT_GT(liquefied, analyzed / 2);
  // And the cells' N_U samples are those values, in task order; the table the run ends with shows
  // their mean and range.
  const std::string summary = campaignSummary(store);
  for (const NuCell& n : a.nu) {
    std::vector<double> expected;
    int failed = 0;
    for (std::size_t r = 0; r < expectedStop[n.covIndex]; ++r) {
      const RealizationResult& rec = records[n.covIndex * R + r];
      const double v = nuRead(rec, true)[n.csaIndex];
      if (std::isfinite(v)) expected.push_back(v);
      failed += !rec.tests[n.csaIndex].failure.empty();
    }
    EXPECT_EQ(n.nu.values, expected) << "COV level " << n.covIndex << " CSA " << n.csaIndex;
    ASSERT_FALSE(expected.empty());
    double mean = 0;
    for (double v : expected) mean += v / static_cast<double>(expected.size());
    const int liquefied = static_cast<int>(expected.size());
    const int censored = static_cast<int>(expectedStop[n.covIndex]) - liquefied - failed;
    char line[160];
    std::snprintf(line, sizeof line, "  %-6.3g  %-7.3g  %-9d  %-8d  %-6d   %-9.3g", n.cov, 100 * n.csa, liquefied,
                  censored, failed, mean);
    EXPECT_NE(summary.find(line), std::string::npos) << line << " in\n" << summary;
  }
}

std::string morrisText() {
  return "schema: 1\ncampaign: {name: m, type: morris, seed: 5}\nsample: {cov: [0.05], particles: 100}\n"
         "test: {csa_percent: [0.1, 0.2], max_cycles: 1000}\n"
         "morris:\n  trajectories: 3\n  levels: 4\n  seeds: 2\n"
         "  parameters:\n    - {name: k_per_m, lo: 1.0e7, hi: 5.0e7, log: true}\n"
         "    - {name: friction_deg, lo: 10, hi: 35}\n";
}

TEST(StressControlNu, MorrisOutputsAreTheSeedMeansOfCriterionAPrime) {
  test::TempDir dir;
  const CampaignSpec spec = runStressControlled(dir, "m", morrisText(), 2);
  const MorrisCampaignAnalysis a = analyzeMorrisCampaign(StoreReader(dir.file("m.h5")), spec);
  const TaskList plan = makeTaskList(spec);
  const std::size_t P = 3 * 3, S = 2, C = 2;
  ASSERT_EQ(a.pointsComplete, static_cast<int>(P));
  ASSERT_EQ(a.outputs.size(), 3 * C);
  int compared = 0, censored = 0;
  for (std::size_t i = 0; i < P; ++i)
    for (std::size_t c = 0; c < C; ++c) {
      double nu = 0, lognu = 0;
      bool all = true;
      for (std::size_t s = 0; s < S; ++s) {
        const RealizationResult r = recordOf(spec, plan.tasks.at(i * S + s).key);
        const double v = nuRead(r, true)[c];
        all = all && std::isfinite(v);
        censored += !std::isfinite(v);
        nu += v / S;
        lognu += std::log10(v) / S;
        EXPECT_NE(v, r.tests[c].result.byDegradation.cycles);
      }
      if (!all) {
        EXPECT_TRUE(std::isnan(a.outputs[3 * c].values[i]));
        continue;
      }
      ++compared;
      EXPECT_DOUBLE_EQ(a.outputs[3 * c].values[i], nu) << a.outputs[3 * c].name << ", point " << i;
      EXPECT_DOUBLE_EQ(a.outputs[3 * c + 1].values[i], lognu) << a.outputs[3 * c + 1].name << ", point " << i;
    }
  EXPECT_GT(compared, static_cast<int>(P));
  EXPECT_EQ(a.testsCensored, censored);
  // The model behind (a′): log10 N_U rises by 1.5·log10(5) over k's range at CSA 0.2 %.
  EXPECT_NEAR(a.effects[4][0].mu, 1.5 * std::log10(5.0), 0.03);
}

std::vector<std::vector<double>> csvRows(const std::string& path, std::vector<std::string>* header) {
  std::ifstream f(path);
  std::string line, cell;
  std::getline(f, line);
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) header->push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    rows.emplace_back();
    while (std::getline(ss, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  return rows;
}

std::string calibrationText() {
  return "schema: 1\ncampaign: {name: c, type: calibrate, seed: 2}\nsample: {cov: [0], particles: 100}\n"
         "test: {max_cycles: 400}\ncalibrate:\n  method: gauss_newton\n  seeds: 2\n  max_evaluations: 8\n"
         "  parameters:\n    - {name: k_per_m, lo: 5.0e6, hi: 1.0e8, start: 1.5e7, log: true}\n"
         "    - {name: friction_deg, lo: 5, hi: 35, start: 25}\n"
         "  targets:\n    - {csa_percent: 0.2, cycles: 18}\n    - {csa_percent: 0.1, cycles: 60}\n";
}

TEST(StressControlNu, TheCalibrationFitsTheGeometricMeanOfCriterionAPrime) {
  test::TempDir dir;
  const CampaignSpec spec = runStressControlled(dir, "c", calibrationText(), 2);
  std::vector<std::string> header;
  const auto rows = csvRows(dir.file("c-calibration/history.csv"), &header);
  ASSERT_EQ(header.at(5), "nu_csa0.2");
  ASSERT_EQ(header.at(6), "nu_csa0.1");
  ASSERT_GE(rows.size(), 3u);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 9u);
    for (std::size_t c = 0; c < 2; ++c) {
      // One seed censored makes the point's N_U a lower bound at the cycles it ran by (a′).
      double logSum = 0, decoy = 0;
      for (std::int64_t s = 0; s < 2; ++s) {
        TaskKey key;
        key.realization = s;
        key.point = {row[2], row[3]};
        const RealizationResult r = recordOf(spec, key);
        logSum += std::log(r.tests[c].result.byStrain.cycles) / 2;
        decoy += std::log(r.tests[c].result.byDegradation.cycles) / 2;
      }
      // The history keeps 10 digits of the point and of N_U.
      EXPECT_NEAR(row[5 + c] / std::exp(logSum), 1, 1e-8) << "evaluation " << row[0] << ", " << header[5 + c];
      EXPECT_GT(std::abs(row[5 + c] / std::exp(decoy) - 1), 1e-3);
    }
  }
}

std::string convergenceText() {
  return "schema: 1\ncampaign: {name: v, type: convergence, seed: 4}\nsample: {cov: [0], particles: 100}\n"
         "test: {csa_percent: [0.2], max_cycles: 400, time_scaling: frequency, target_inertial_number: 1.0e-3}\n"
         "numerics: {time_step_factor: 0.5}\n"
         "convergence:\n  seeds: 4\n  settings:\n    - {name: time_step_factor, values: [0.25, 0.5]}\n";
}

TEST(StressControlNu, TheConvergenceStudyAveragesCriterionAPrime) {
  test::TempDir dir;
  const CampaignSpec spec = runStressControlled(dir, "v", convergenceText(), 2);
  const ConvergenceAnalysis a = analyzeConvergence(StoreReader(dir.file("v.h5")), spec);
  ASSERT_EQ(a.rows.size(), 2u);
  const TaskList plan = makeTaskList(spec);
  for (const ConvergenceRow& row : a.rows) {
    // The fake N_U does not depend on the time step: the mean over the seeds' (a′) readings at each.
    double sum = 0;
    int liquefied = 0;
    for (const TaskEntry& t : plan.tasks) {
      if (t.key.point.at(0) != row.value) continue;
      const RealizationResult r = recordOf(spec, t.key);
      const double v = nuRead(r, true)[0];
      EXPECT_NE(v, r.tests[0].result.byDegradation.cycles);
      if (std::isfinite(v)) {
        sum += v;
        ++liquefied;
      }
    }
    ASSERT_EQ(row.liquefied, 4) << row.setting << " " << row.value;
    EXPECT_EQ(liquefied, 4);
    EXPECT_NEAR(row.nuMean, sum / liquefied, 1e-12 * row.nuMean) << row.setting << " " << row.value;
  }
}

}  // namespace
}  // namespace sgf
