// The DEM task end to end on Ottawa F65: the campaign's own sample generation and
// consolidation reach σ0 and e0; an unreachable e0 fails the realization with both void ratios named.
#include <gtest/gtest.h>

#include <sstream>

#include "Campaign.h"
#include "RealizationTask.h"

namespace sgf {
namespace {

CampaignSpec ottawa(double sigma0kPa, double e0, int particles = 1000) {
  const std::string text = "schema: 1\ncampaign: {name: ottawa, seed: 3}\nmaterial: {file: ottawa_f65}\n"
                           "sample: {cov: [0], realizations: 1, particles: " + std::to_string(particles) + "}\n"
                           "consolidation: {sigma0_kPa: " + std::to_string(sigma0kPa) + ", e0: " + std::to_string(e0) + "}\n"
                           "test: {csa_percent: [0.2]}\n";
  return parseCampaign("ottawa.yaml", text);
}

TEST(Realization, OttawaF65ConsolidatesToSigma0AndE0At100And200kPa) {
  for (const double sigma0 : {100.0, 200.0}) {
    const CampaignSpec spec = ottawa(sigma0, 0.608);
    RealizationTask run(spec, TaskKey{0, 0, 0, {}});
    run.advance(0);  // the first slice: sample and consolidation
    const RealizationResult& r = run.result();
    ASSERT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_EQ(r.particles, 1000u);
    EXPECT_NEAR(r.consolidation.pressure, sigma0 * 1e3, 0.01 * sigma0 * 1e3) << sigma0;
    EXPECT_NEAR(r.consolidation.voidRatio, 0.608, 0.002) << sigma0;
    EXPECT_NEAR(r.byMass.cu, 1.49, 0.1);  // the generated grading follows the curve
    ASSERT_NE(run.consolidated(), nullptr);
    EXPECT_NEAR(run.consolidated()->voidRatio(), r.consolidation.voidRatio, 1e-12);
  }
}

TEST(Realization, UnreachableVoidRatioFailsTheRealizationNamingBoth) {
  const CampaignSpec spec = ottawa(100, 0.45, 300);
  RealizationTask run(spec, TaskKey{0, 0, 0, {}});
  EXPECT_TRUE(run.advance(0));  // finished: failed
  const std::string& why = run.result().failure;
  EXPECT_NE(why.find("e0 = 0.45 is out of reach"), std::string::npos) << why;
  EXPECT_NE(why.find("at zero friction"), std::string::npos) << why;
  EXPECT_TRUE(run.result().tests.empty());
}

// A sample cut into 3 METIS parts (core/README.md §3): the task's result is the same bit for bit on 1 and 2
// threads, and when a 2-thread run is checkpointed mid-test and resumed on 1 thread.
CampaignSpec partitioned(int threads) {
  const std::string text = "schema: 1\ncampaign: {name: parts, seed: 5}\nmaterial: {file: ottawa_f65}\n"
                           "sample: {cov: [0], realizations: 1, particles: 300}\n"
                           "consolidation: {sigma0_kPa: 100, e0: 0.608}\n"
                           "test: {csa_percent: [0.4], max_cycles: 3, time_scaling: frequency, "
                           "target_inertial_number: 5.0e-3}\n"
                           "numerics: {inertial_limit: 1.0e-2, particles_per_part: 100, threads: " +
                           std::to_string(threads) + "}\n";
  return parseCampaign("parts.yaml", text);
}

std::string resultBytes(const RealizationResult& r) {
  RealizationResult copy = r;
  copy.wallSeconds = 0;
  for (TestRecord& t : copy.tests) t.result.wallSeconds = 0;
  std::ostringstream out;
  saveResult(out, copy);
  return out.str();
}

TEST(Realization, PartitionedSampleGivesTheSameResultOnAnyThreadCountAndAcrossAResume) {
  std::string reference;
  for (const int threads : {1, 2}) {
    RealizationTask run(partitioned(threads), TaskKey{0, 0, 0, {}});
    while (!run.advance(5000)) {
    }
    ASSERT_TRUE(run.result().failure.empty()) << run.result().failure;
    ASSERT_EQ(run.result().tests.size(), 1u);
    EXPECT_GT(run.result().tests[0].result.cycles.size(), 0u);
    if (threads == 1) reference = resultBytes(run.result());
    else EXPECT_EQ(resultBytes(run.result()), reference);
  }
  RealizationTask first(partitioned(2), TaskKey{0, 0, 0, {}});
  first.advance(0);     // sample and consolidation
  first.advance(3000);  // into the test
  std::stringstream checkpoint;
  first.save(checkpoint);
  RealizationTask resumed(partitioned(1), TaskKey{0, 0, 0, {}}, checkpoint);
  while (!resumed.advance(5000)) {
  }
  EXPECT_EQ(resultBytes(resumed.result()), reference);
}

// The calibrated law (io/materials/laws/ottawa_f65_leap.yaml) on a small sample: 600 particles at
// 100 kPa, e0 0.608, CSA 0.4 %, I = 1e-3. Measured on campaign seeds 1-8 (one sample each, 2026-12-18):
// N_U 1.96-5.56 (geometric mean 3.2; seed 1: 2.92), CSR 0.54-1.08; Table 1 on the same samples: N_U 8.3-15.6,
// 1.8-5.5 times the calibrated law's (seed 1: 13.8, 4.7 times). The band below is the seeds' range widened by
// about a quarter: the sample of seed 1 must liquefy inside it, and Table 1 must need at least twice its cycles.
CampaignSpec small(const std::string& law) {
  const std::string text = "schema: 1\ncampaign: {name: small600, seed: 1}\nmaterial: {file: ottawa_f65}\n"
                           "sample: {cov: [0], realizations: 1, particles: 600}\ncontact: {file: " + law + "}\n"
                           "consolidation: {sigma0_kPa: 100, e0: 0.608}\n"
                           "test: {csa_percent: [0.4], max_cycles: 30, time_scaling: frequency, "
                           "target_inertial_number: 1.0e-3}\n";
  return parseCampaign("small600.yaml", text);
}

const CyclicTestResult& runToEnd(RealizationTask& run) {
  while (!run.advance(50000)) {
  }
  EXPECT_TRUE(run.result().failure.empty()) << run.result().failure;
  EXPECT_EQ(run.result().tests.size(), 1u);
  return run.result().tests.at(0).result;
}

TEST(Realization, CalibratedLawLiquefiesASmallSampleAt04PercentWithinItsBand) {
  RealizationTask calibrated(small("ottawa_f65_leap"), TaskKey{0, 0, 0, {}});
  const CyclicTestResult& c = runToEnd(calibrated);
  ASSERT_TRUE(c.byDegradation.met);
  EXPECT_GE(c.byDegradation.cycles, 1.5);
  EXPECT_LE(c.byDegradation.cycles, 7.0);
  EXPECT_GE(c.csr, 0.5);
  EXPECT_LE(c.csr, 1.1);
  RealizationTask table1(small("paper_table1"), TaskKey{0, 0, 0, {}});
  const CyclicTestResult& t = runToEnd(table1);
  EXPECT_GE(t.byDegradation.cycles, 2 * c.byDegradation.cycles);
}


// test.time_step_factor changes c in the cyclic test only: the consolidation is the same to the bit, and a
// cycle takes 1/c as many steps (what lets a convergence ladder on c pair its rungs sample by sample).
// Without it the test runs at 0.7, or at numerics.time_step_factor when the campaign gives that.
TEST(Realization, TestTimeStepFactorDefaultsTo07UnlessTheCampaignGivesC) {
  const auto c = [](const std::string& sections) {
    return testTimeStepFactor(parseCampaign("c.yaml", "schema: 1\n" + sections));
  };
  EXPECT_EQ(c(""), 0.7);
  EXPECT_EQ(c("numerics: {time_step_factor: 0.4}\n"), 0.4);
  EXPECT_EQ(c("numerics: {time_step_factor: 0.4}\ntest: {time_step_factor: 0.3}\n"), 0.3);
  EXPECT_EQ(c("test: {time_step_factor: 0.8}\n"), 0.8);
}

TEST(Realization, TestTimeStepFactorChangesTheTestOnly) {
  const auto spec = [](const std::string& testC) {
    return parseCampaign("c.yaml", "schema: 1\ncampaign: {name: c, seed: 2}\nmaterial: {file: ottawa_f65}\n"
                                   "sample: {cov: [0], realizations: 1, particles: 300}\ncontact: {file: ottawa_f65_leap}\n"
                                   "consolidation: {sigma0_kPa: 100, e0: 0.62}\n"
                                   "test: {csa_percent: [0.4], max_cycles: 1, cycles_after_first: 0" + testC + "}\n");
  };
  RealizationTask same(spec(""), TaskKey{0, 0, 0, {}});  // 0.7
  RealizationTask half(spec(", time_step_factor: 0.35"), TaskKey{0, 0, 0, {}});
  for (RealizationTask* run : {&same, &half})
    while (!run->advance(50000)) {
    }
  const RealizationResult &a = same.result(), &b = half.result();
  ASSERT_TRUE(a.failure.empty()) << a.failure;
  ASSERT_TRUE(b.failure.empty()) << b.failure;
  EXPECT_EQ(a.consolidation.steps, b.consolidation.steps);
  EXPECT_EQ(a.consolidation.voidRatio, b.consolidation.voidRatio);
  EXPECT_EQ(a.consolidation.pressure, b.consolidation.pressure);
  const double ratio = static_cast<double>(b.tests.at(0).result.steps) / static_cast<double>(a.tests.at(0).result.steps);
  EXPECT_NEAR(ratio, 2.0, 0.01);
  // Same physics at half the step: the first cycle's peak deviator stress within 1 %.
  EXPECT_NEAR(b.tests.at(0).result.cycles.at(0).qMax / a.tests.at(0).result.cycles.at(0).qMax, 1.0, 0.01);
}

// ---- the user's own samples (sample.packing) ----------------------------------------------------------

std::string ownPacking(const std::string& contact, const std::string& consolidation, const std::string& extra = "") {
  return "schema: 1\ncampaign: {name: own}\nmaterial: {file: ottawa_f65}\n"
         "sample: {packing: " SGF_SOURCE_DIR "/tests/data/packing-500.txt" + extra + "}\n"
         "contact: {" + contact + "}\nconsolidation: {" + consolidation + "}\n"
         "test: {csa_percent: [0.4], max_cycles: 2, time_scaling: frequency, target_inertial_number: 5.0e-3}\n"
         "numerics: {inertial_limit: 1.0e-2}\n";
}

TEST(Realization, ImportedPacking_AsIsWithYoungsModulusKeepsThePositions) {
  // YADE's CohFrictMat: k_i = 2·E·r_i; E = 550 MPa is about the pressure-scaled law's stiffness here.
  // ... and another code's time step, in seconds.
  std::string text = ownPacking("law: young, young_modulus_MPa: 550", "mode: as_is");
  text.replace(text.find("inertial_limit"), 0, "fixed_time_step_s: 0.002, ");
  const CampaignSpec spec = parseCampaign("own.yaml", text);
  RealizationTask run(spec, TaskKey{0, 0, 0, {}});
  run.advance(0);
  const RealizationResult& r = run.result();
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  const ConsolidationResult& c = r.consolidation;
  EXPECT_TRUE(c.asIs);
  EXPECT_EQ(r.particles, 500u);
  EXPECT_NEAR(c.voidRatioBefore, spec.sample.packings[0].voidRatio, 1e-12);
  EXPECT_EQ(c.voidRatio, c.voidRatioBefore);
  EXPECT_NEAR(c.pressureBefore, 110e3, 10e3);  // k·overlap of the exported packing under the stiffer law
  EXPECT_NEAR(c.pressure, c.pressureBefore, 0.05 * c.pressureBefore);
  EXPECT_GT(c.coordination, 3.5);
  EXPECT_NEAR(r.byMass.cu, 1.46, 0.05);  // the grading measured from the file
  EXPECT_EQ(run.consolidated()->contactParams().law, StiffnessLaw::Young);
  EXPECT_EQ(run.consolidated()->timeStep(), 0.002);
  while (!run.advance(1u << 16)) {
  }
  EXPECT_TRUE(r.tests.at(0).failure.empty());
  EXPECT_GT(r.tests[0].result.csr, 0.5);
}

TEST(Realization, ImportedPacking_AsIsRunsAStatedNumberOfSteps) {
  const CampaignSpec spec = parseCampaign(
      "own.yaml", ownPacking("friction_deg: 12", "mode: as_is, restabilise_steps: 3000, restabilise_change: 0"));
  RealizationTask run(spec, TaskKey{0, 0, 0, {}});
  run.advance(0);
  const ConsolidationResult& c = run.result().consolidation;
  EXPECT_EQ(c.steps, 3000u);
  EXPECT_FALSE(c.settled);  // no criterion: the steps were stated
}

TEST(Realization, ImportedPacking_ReconsolidateReachesSigma0AndE0) {
  const CampaignSpec spec = parseCampaign("own.yaml", ownPacking("friction_deg: 12", "sigma0_kPa: 100, e0: 0.60"));
  RealizationTask run(spec, TaskKey{0, 0, 0, {}});
  run.advance(0);
  const ConsolidationResult& c = run.result().consolidation;
  ASSERT_TRUE(run.result().failure.empty()) << run.result().failure;
  EXPECT_FALSE(c.asIs);
  EXPECT_NEAR(c.voidRatioBefore, 0.6075, 1e-3);
  EXPECT_NEAR(c.voidRatio, 0.60, 0.002);
  EXPECT_NEAR(c.pressure, 100e3, 1e3);
  EXPECT_GT(c.frictionSteps, 0);
}

TEST(Realization, ImportedPacking_AFileListGivesOneSampleEach) {
  const std::string f = SGF_SOURCE_DIR "/tests/data/packing-500.txt";
  const std::string text = ownPacking("friction_deg: 12", "mode: as_is");
  std::string list = text;
  list.replace(list.find("packing: "), std::string("packing: ").size() + f.size(), "packing: [" + f + ", " + f + "]");
  const CampaignSpec spec = parseCampaign("own.yaml", list);
  EXPECT_EQ(spec.sample.packings.size(), 2u);
  EXPECT_EQ(spec.samples(), 2u);
  EXPECT_EQ(spec.sample.realizations, 2);
  EXPECT_EQ(spec.sample.packings[1].format, PackingFormat::Sgf);
  EXPECT_TRUE(spec.sample.packings[1].detected);
}

}  // namespace
}  // namespace sgf
