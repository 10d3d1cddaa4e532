// Parameter-point campaigns (Morris, calibrate) through the real farm and store with fake tasks: the Morris
// plan is the design with common random numbers and its points land in the store; a calibration on a
// model with known parameters finds them, and one killed half-way resumes by replay to exactly the
// history of an uninterrupted run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "Campaign.h"
#include "CampaignTypes.h"
#include "Error.h"
#include "FarmTestSupport.h"
#include "ConvergenceStudy.h"
#include "MorrisCampaign.h"
#include "TaskList.h"
#include "Store.h"

namespace sgf {
namespace {

std::string morrisText(int seeds) {
  return "schema: 1\ncampaign: {name: m, type: morris, seed: 5}\nsample: {cov: [0.05], particles: 100}\n"
         "test: {csa_percent: [0.1, 0.2], max_cycles: 1000}\n"
         "morris:\n  trajectories: 3\n  levels: 4\n  seeds: " + std::to_string(seeds) + "\n"
         "  parameters:\n    - {name: k_per_m, lo: 1.0e7, hi: 5.0e7, log: true}\n"
         "    - {name: friction_deg, lo: 10, hi: 35}\n    - {name: shear_ratio, lo: 0.15, hi: 0.3}\n";
}

TEST(Points, MorrisPlanIsTheDesignOnCommonSamples) {
  test::TempDir dir;
  const CampaignSpec spec = parseCampaign(dir.file("m.yaml"), morrisText(2), LoadOptions{dir.file("m.h5")});
  ASSERT_EQ(spec.type, CampaignType::Morris);
  const MorrisDesign design = morrisDesignOf(spec);
  const TaskList plan = makeTaskList(spec);
  ASSERT_EQ(plan.tasks.size(), 3u * 4u * 2u);
  for (std::size_t i = 0; i < design.points().size(); ++i)
    for (std::size_t s = 0; s < 2; ++s) {
      const TaskEntry& t = plan.tasks[i * 2 + s];
      EXPECT_EQ(t.key.point, design.points()[i].value);
      EXPECT_EQ(t.key.realization, static_cast<std::int64_t>(s));
      // Common random numbers: seed s is the same sample at every point.
      EXPECT_EQ(t.seedPsd, plan.tasks[s].seedPsd);
      EXPECT_EQ(t.seedPlacement, plan.tasks[s].seedPlacement);
    }
  EXPECT_NE(plan.tasks[0].seedPsd, plan.tasks[1].seedPsd);
  // The point sets the campaign's keys.
  const CampaignSpec at = withPoint(spec, plan.tasks[4].key.point);
  EXPECT_EQ(at.contact.k, plan.tasks[4].key.point[0]);
  EXPECT_EQ(at.contact.frictionDeg, plan.tasks[4].key.point[1]);
  EXPECT_EQ(at.contact.shearRatio, plan.tasks[4].key.point[2]);
  // And the store keeps the points from its creation on.
  createStore(spec.storePath, storeCreateInfo(spec, plan));
  const StoreReader store(spec.storePath);
  EXPECT_EQ(store.info().campaignType, "morris");
  EXPECT_EQ(store.info().parameterNames, (std::vector<std::string>{"k_per_m", "friction_deg", "shear_ratio"}));
  std::vector<std::size_t> dims;
  const std::vector<double> points = store.numeric("/tasks/parameters", &dims);
  ASSERT_EQ(dims, (std::vector<std::size_t>{24, 3}));
  for (std::size_t t = 0; t < 24; ++t)
    for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(points[t * 3 + j], plan.tasks[t].key.point[j]);
}

// Every campaign type has its actions' row, in CampaignType order; what `check --layout` may run at
// once is a whole plan, but for a calibration one point's seeds.
TEST(Points, EveryCampaignTypeHasItsActions) {
  for (const CampaignTypeInfo& t : campaignTypes()) {
    const CampaignTypeActions& a = campaignTypeActions(t.type);
    EXPECT_EQ(a.type, t.type) << t.name;
    EXPECT_NE(a.run, nullptr) << t.name;
    EXPECT_NE(a.analyze, nullptr) << t.name;
    EXPECT_NE(a.concurrentTasks, nullptr) << t.name;
    EXPECT_EQ(a.points == nullptr, t.type == CampaignType::Sweep) << t.name;
  }
  test::TempDir dir;
  const CampaignSpec m = parseCampaign(dir.file("m.yaml"), morrisText(2), LoadOptions{dir.file("m.h5")});
  EXPECT_EQ(campaignTypeActions(m.type).concurrentTasks(m), 3u * 4u * 2u);
  EXPECT_EQ(campaignTypeActions(m.type).points(m).size(), 3u * 4u);
}

TEST(Points, MorrisCampaignRunsAndItsEffectsFollowTheModel) {
  test::TempDir dir;
  dir.write("m.yaml", morrisText(1));
  const test::RunResult run = test::runFake(dir.path(), 2, "m.yaml --fake-steps 50");
  ASSERT_EQ(run.code, 0) << run.err;
  const StoreReader reader(dir.file("m.h5"));
  const CampaignSpec spec = parseCampaign(dir.file("m.yaml"), morrisText(1), LoadOptions{dir.file("m.h5")});
  const MorrisCampaignAnalysis a = analyzeMorrisCampaign(reader, spec);
  EXPECT_EQ(a.pointsComplete, 12);
  // log10 N_U = const + 1.5 log10(k) − (μ/10)·log10(CSA/0.2 %) + noise: at CSA 0.2 % the effect of k is
  // 1.5·log10(5) per normalised (log) range, μ's is 0 up to the 2 % noise, υ's 0 up to the noise.
  const std::size_t log10At02 = 4;  // outputs: N_U, log10 N_U, CSR at 0.1 %, then at 0.2 %
  ASSERT_EQ(a.outputs[log10At02].key, "log10_nu_csa0.2");
  EXPECT_NEAR(a.effects[log10At02][0].mu, 1.5 * std::log10(5.0), 0.03);
  EXPECT_LT(a.effects[log10At02][1].muStar, 0.03);
  EXPECT_LT(a.effects[log10At02][2].muStar, 0.03);
  // At 0.1 %, μ acts: −(Δμ/10)·log10(0.5) per unit range, Δμ = 25°.
  EXPECT_NEAR(a.effects[1][1].mu, -2.5 * std::log10(0.5), 0.03);
  EXPECT_EQ(a.ranking[1], (std::vector<int>{0, 1, 2})) << "k (1.05) above μ (0.75) above υ (0)";
}

std::string calibrationText(int budget, const std::string& method = "simplex") {
  // Targets of the fake model at k = 3e7, μ = 18°: N_U = 5·1.5^1.5·(CSA/0.2 %)^(−1.8).
  const double c = 5 * std::pow(1.5, 1.5);
  std::ostringstream t;
  t << "schema: 1\ncampaign: {name: c, type: calibrate, seed: 2}\nsample: {cov: [0], particles: 100}\n"
    << "test: {max_cycles: 400}\ncalibrate:\n  method: " << method << "\n  seeds: 1\n  max_evaluations: " << budget
    << "\n  size_tolerance: 1.0e-4\n  parameters:\n"
    << "    - {name: k_per_m, lo: 5.0e6, hi: 1.0e8, start: 1.5e7, log: true}\n"
    << "    - {name: friction_deg, lo: 5, hi: 35, start: 25}\n  targets:\n";
  for (double csa : {0.2, 0.1, 0.05})
    t << "    - {csa_percent: " << csa << ", cycles: " << c * std::pow(csa / 0.2, -1.8) << "}\n";
  return t.str();
}

std::string bestLine(const std::string& historyCsv) {
  std::ifstream f(historyCsv);
  std::string line, best;
  double bestObjective = INFINITY;
  std::getline(f, line);
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() > 4 && std::stod(cells[4]) < bestObjective) {
      bestObjective = std::stod(cells[4]);
      best = line;
    }
  }
  return best;
}

// A finished calibration rerun is a no-op: its report, written after the store's last change, is
// current and is printed, not rewritten (so a finished calibration reruns in a read-only folder too).
TEST(Points, AFinishedCalibrationRerunLeavesItsReportAsItIs) {
  test::TempDir dir;
  dir.write("c.yaml", calibrationText(8, "gauss_newton"));
  ASSERT_EQ(test::runFake(dir.path(), 2, "c.yaml --fake-steps 20").code, 0);
  const std::string report = dir.file("c-calibration/report.md");
  const auto written = test::fs::last_write_time(report);
  const std::string text = test::readText(report);
  const test::RunResult again = test::runFake(dir.path(), 2, "c.yaml --fake-steps 20");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(test::fs::last_write_time(report), written);
  EXPECT_EQ(test::readText(report), text);
  EXPECT_NE(again.out.find("(current: written after the store's last change)"), std::string::npos) << again.out;
}

TEST(Points, CalibrationFindsTheModelsParametersAndResumesByReplay) {
  test::TempDir dir;
  dir.write("c.yaml", calibrationText(45));
  const test::RunResult full = test::runFake(dir.path(), 2, "c.yaml --fake-steps 20");
  ASSERT_EQ(full.code, 0) << full.err;
  const std::string history = test::readText(dir.file("c-calibration/history.csv"));
  ASSERT_FALSE(history.empty()) << full.err;
  std::stringstream best(bestLine(dir.file("c-calibration/history.csv")));
  std::string cell;
  std::vector<double> v;
  while (std::getline(best, cell, ',')) v.push_back(std::stod(cell));
  ASSERT_GE(v.size(), 5u);
  EXPECT_NEAR(v[2] / 3e7, 1, 0.05) << history;  // the 2 % seed noise bounds how well k is known
  EXPECT_NEAR(v[3] / 18, 1, 0.05) << history;

  // The same calibration killed after a few tasks, then rerun: the same history, bit for bit.
  test::TempDir again;
  again.write("c.yaml", calibrationText(45));
  const test::RunResult killed = test::runFake(again.path(), 2, "c.yaml --fake-steps 20", "SGF_TEST_KILL_AFTER_TASKS=6");
  EXPECT_NE(killed.code, 0);
  EXPECT_FALSE(test::fs::exists(again.file("c-calibration/history.csv")));
  const test::RunResult resumed = test::runFake(again.path(), 2, "c.yaml --fake-steps 20");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("calibration resumed"), std::string::npos) << resumed.err;
  EXPECT_EQ(test::readText(again.file("c-calibration/history.csv")), history);
}

// The Gauss–Newton method through the farm and the store: the same answer from a third of the budget,
// and resume by replay, bit for bit.
TEST(Points, GaussNewtonCalibrationNeedsFewEvaluationsAndResumesByReplay) {
  test::TempDir dir;
  dir.write("c.yaml", calibrationText(14, "gauss_newton"));
  const test::RunResult full = test::runFake(dir.path(), 2, "c.yaml --fake-steps 20");
  ASSERT_EQ(full.code, 0) << full.err;
  const std::string history = test::readText(dir.file("c-calibration/history.csv"));
  std::stringstream best(bestLine(dir.file("c-calibration/history.csv")));
  std::string cell;
  std::vector<double> v;
  while (std::getline(best, cell, ',')) v.push_back(std::stod(cell));
  ASSERT_GE(v.size(), 5u);
  EXPECT_NEAR(v[2] / 3e7, 1, 0.05) << history;
  EXPECT_NEAR(v[3] / 18, 1, 0.05) << history;
  EXPECT_NE(test::readText(dir.file("c-calibration/report.md")).find("Gauss-Newton"), std::string::npos);

  test::TempDir again;
  again.write("c.yaml", calibrationText(14, "gauss_newton"));
  const test::RunResult killed = test::runFake(again.path(), 2, "c.yaml --fake-steps 20", "SGF_TEST_KILL_AFTER_TASKS=2");
  EXPECT_NE(killed.code, 0);
  const test::RunResult resumed = test::runFake(again.path(), 2, "c.yaml --fake-steps 20");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(test::readText(again.file("c-calibration/history.csv")), history);
}

std::string convergenceText() {
  return "schema: 1\ncampaign: {name: v, type: convergence, seed: 4}\nsample: {cov: [0], particles: 100}\n"
         "test: {csa_percent: [0.2], max_cycles: 400, time_scaling: frequency, target_inertial_number: 1.0e-3}\n"
         "numerics: {time_step_factor: 0.5}\n"
         "convergence:\n  seeds: 4\n  settings:\n    - {name: time_step_factor, values: [0.25, 0.5, 0.8]}\n"
         "    - {name: particles, values: [50, 100, 200]}\n";
}

TEST(Points, ConvergenceLaddersOneAtATimeOnCommonSamples) {
  test::TempDir dir;
  dir.write("v.yaml", convergenceText());
  const CampaignSpec spec = parseCampaign(dir.file("v.yaml"), convergenceText(), LoadOptions{dir.file("v.h5")});
  ASSERT_EQ(spec.type, CampaignType::Convergence);
  // The campaign's own point first, then each ladder's other values: 1 + 2 + 2 distinct points.
  ASSERT_EQ(spec.convergence.points.size(), 5u);
  EXPECT_EQ(spec.convergence.points[0], (std::vector<double>{0.5, 100}));
  EXPECT_EQ(spec.convergence.ladders[0].reference, 0.25);  // the smallest step is the most accurate
  EXPECT_EQ(spec.convergence.ladders[1].reference, 200);   // the most particles
  const CampaignSpec at = withPoint(spec, {0.8, 200});
  EXPECT_EQ(at.numerics.timeStepFactor, 0.8);
  EXPECT_EQ(at.sample.particles, 200);
  // The plan costs each point on its own: 200 particles cost twice 100.
  const TaskList plan = makeTaskList(spec);
  ASSERT_EQ(plan.tasks.size(), 20u);
  const auto costOf = [&](const std::vector<double>& p) {
    for (const TaskEntry& t : plan.tasks)
      if (t.key.point == p) return t.expectedCost;
    return -1.0;
  };
  EXPECT_NEAR(costOf({0.5, 200}) / costOf({0.5, 100}), 2, 1e-9);
  EXPECT_NEAR(costOf({0.25, 100}) / costOf({0.5, 100}), 2, 1e-9);
  // Through the farm: the fake N_U does not depend on these settings, and the same seeds give the same
  // samples at every setting, so every bias is exactly 0 and inside the reference's interval.
  const test::RunResult run = test::runFake(dir.path(), 2, "v.yaml --fake-steps 20");
  ASSERT_EQ(run.code, 0) << run.err;
  const ConvergenceAnalysis a = analyzeConvergence(StoreReader(dir.file("v.h5")), spec);
  ASSERT_EQ(a.rows.size(), 6u);
  for (const ConvergenceRow& r : a.rows) {
    EXPECT_EQ(r.liquefied, 4) << r.setting << " " << r.value;
    EXPECT_EQ(r.nuBias, 0) << r.setting << " " << r.value;
    EXPECT_TRUE(r.insideReferenceInterval);
    // Sample by sample the differences are all 0, so the paired interval is [0, 0] over 4 pairs.
    EXPECT_EQ(r.pairs, 4);
    EXPECT_EQ(r.nuPairedLo, 0);
    EXPECT_EQ(r.nuPairedHi, 0);
    EXPECT_EQ(r.tolerance, 0.05);
    if (!r.reference) {
      EXPECT_TRUE(r.acceptable) << r.setting << " " << r.value;
    }
    EXPECT_GT(r.particleSteps, 0);
  }
  ASSERT_EQ(a.monteCarlo.size(), 1u);
  EXPECT_EQ(a.monteCarlo[0].realizations, (std::vector<int>{2, 3, 4}));
  EXPECT_NEAR(a.monteCarlo[0].standardError[0] / a.monteCarlo[0].standardError[2], std::sqrt(2.0), 1e-12);
}

// Kills at two moments (during a task's write, then mid-task during the resume) and a resume: every
// result dataset as an uninterrupted run wrote it, for both kinds of point campaign stores.
TEST(Points, MorrisAndConvergenceStoresResumeAfterTwoKillsToTheUninterruptedStore) {
  for (const auto& [file, text] : {std::pair<std::string, std::string>{"m", morrisText(1)}, {"v", convergenceText()}}) {
    const std::string args = file + ".yaml --fake-steps 200 --slice-steps 50";
    test::TempDir plain, killed;
    plain.write(file + ".yaml", text);
    killed.write(file + ".yaml", text);
    ASSERT_EQ(test::runFake(plain.path(), 2, args).code, 0) << file;
    EXPECT_NE(test::runFake(killed.path(), 2, args, "SGF_TEST_KILL_DURING_WRITE=2").code, 0) << file;
    const test::RunResult second = test::runFake(killed.path(), 2, args, "SGF_TEST_KILL_MID_TASK=100");
    EXPECT_NE(second.code, 0) << file << ": " << second.err;
    const test::RunResult resumed = test::runFake(killed.path(), 2, args);
    ASSERT_EQ(resumed.code, 0) << file << ": " << resumed.err;
    EXPECT_NE(resumed.err.find("resumes from its checkpoint"), std::string::npos) << resumed.err;
    EXPECT_EQ(test::storeDifferences(plain.file(file + ".h5"), killed.file(file + ".h5")), "") << file;
  }
}

// A calibration stopped by a signal exits 3 with the resume line; the resume ends in the history and
// the store of an uninterrupted calibration.
TEST(Points, AnInterruptedCalibrationResumesToTheUninterruptedStoreAndHistory) {
  test::TempDir plain, stopped;
  plain.write("c.yaml", calibrationText(14, "gauss_newton"));
  stopped.write("c.yaml", calibrationText(14, "gauss_newton"));
  ASSERT_EQ(test::runFake(plain.path(), 2, "c.yaml --fake-steps 200 --slice-steps 50").code, 0);
  const test::RunResult r =
      test::runFake(stopped.path(), 2, "c.yaml --fake-steps 200 --slice-steps 50", "SGF_TEST_INTERRUPT_AFTER_TASKS=3");
  EXPECT_EQ(r.code, 3) << r.err;
  // Each rank raises SIGUSR1 after its third task; rank 0 names it if its own came first.
  EXPECT_TRUE(r.err.find("interrupted by SIGUSR1, resume with `") != std::string::npos ||
              r.err.find("interrupted by a signal to another rank, resume with `") != std::string::npos)
      << r.err;
  const test::RunResult resumed = test::runFake(stopped.path(), 2, "c.yaml --fake-steps 200 --slice-steps 50");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(test::readText(stopped.file("c-calibration/history.csv")), test::readText(plain.file("c-calibration/history.csv")));
  EXPECT_EQ(test::storeDifferences(plain.file("c.h5"), stopped.file("c.h5")), "");
}

TEST(Points, BadDesignsAreRefusedNamingTheKey) {
  test::TempDir dir;
  auto refuse = [&](const std::string& text, const std::string& expected) {
    try {
      parseCampaign(dir.file("x.yaml"), text, LoadOptions{dir.file("x.h5")});
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput);
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const std::string head = "schema: 1\ncampaign: {type: morris}\n";
  refuse(head + "sample: {cov: [0, 0.1]}\nmorris: {parameters: [{name: k_per_m, lo: 1.0e7, hi: 2.0e7}]}\n", "sample.cov");
  refuse(head + "morris: {parameters: [{name: stiffness, lo: 1, hi: 2}]}\n", "is not a parameter a point can set");
  refuse(head + "morris: {levels: 5, parameters: [{name: k_per_m, lo: 1.0e7, hi: 2.0e7}]}\n", "morris.levels");
  refuse(head + "morris: {parameters: [{name: eta_r, lo: 2, hi: 1}]}\n", "is not above lo");
  refuse("schema: 1\ncampaign: {type: calibrate}\ntest: {csa_percent: [0.2]}\n"
         "calibrate: {parameters: [{name: k_per_m, lo: 1.0e7, hi: 2.0e7}], targets: [{csa_percent: 0.2, cycles: 5}]}\n",
         "test.csa_percent");
  refuse("schema: 1\ncampaign: {type: calibrate}\ntest: {max_cycles: 50}\n"
         "calibrate: {parameters: [{name: k_per_m, lo: 1.0e7, hi: 2.0e7}], targets: [{csa_percent: 0.05, cycles: 97}]}\n",
         "test.max_cycles");
  refuse("schema: 1\nmorris: {parameters: [{name: k_per_m, lo: 1.0e7, hi: 2.0e7}]}\n", "campaign.type: morris");
  refuse("schema: 1\ncampaign: {type: convergence}\ntest: {time_scaling: none}\n"
         "convergence: {settings: [{name: target_inertial_number, values: [1.0e-3, 2.0e-3]}]}\n",
         "test.time_scaling");
  refuse("schema: 1\ncampaign: {type: convergence}\nconvergence: {settings: [{name: target_inertial_number, values: [1, 2]}]}\n",
         "accepted: a number in (0, 1]");
  refuse("schema: 1\ncampaign: {type: convergence}\nconvergence: {settings: [{name: skin, values: [0.1, 0.2]}]}\n",
         "did you mean 'skin_factor'?");
  refuse("schema: 1\ncampaign: {type: convergence}\nsample: {cell_policy: fixed_cell}\n"
         "convergence: {settings: [{name: particles, values: [100, 200]}]}\n",
         "sample.cell_policy");
  refuse(head + "contact: {rolling: false}\nmorris: {parameters: [{name: alpha_r, lo: 1, hi: 2}]}\n",
         "contact.rolling: false");
}

}  // namespace
}  // namespace sgf
