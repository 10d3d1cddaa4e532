// loadCampaign on good files: defaults filled in, units converted, paths resolved, and the plan's
// cost estimate against core/README.md §2's table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "Campaign.h"
#include "CostEstimate.h"
#include "CampaignStoreCheck.h"
#include "Error.h"
#include "IoTestSupport.h"
#include "RandomStream.h"
#include "YamlSchema.h"

namespace sgf {
namespace {

using test::TempDir;

CampaignSpec load(const TempDir& dir, const std::string& text, const LoadOptions& options = {}) {
  return loadCampaign(dir.write("campaign.yaml", text), options);
}

TEST(Campaign, MinimalFileTakesEveryDefault) {
  TempDir dir;
  const CampaignSpec s = load(dir, "schema: 1\n");
  EXPECT_EQ(s.schema, 1);
  EXPECT_EQ(s.name, "campaign");  // the file's stem
  EXPECT_EQ(s.type, CampaignType::Sweep);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.storePath, dir.file("campaign.h5"));
  EXPECT_EQ(s.sourceText, "schema: 1\n");

  // The built-in Ottawa F65, sizes converted from mm to m.
  EXPECT_EQ(s.material.name, "Ottawa F65");
  ASSERT_EQ(s.material.sieveSize.size(), 20u);
  EXPECT_DOUBLE_EQ(s.material.sieveSize.front(), 0.0803e-3);
  EXPECT_DOUBLE_EQ(s.material.sieveSize.back(), 0.3667e-3);
  EXPECT_DOUBLE_EQ(s.material.percentFiner.front(), 0);
  EXPECT_DOUBLE_EQ(s.material.percentFiner.back(), 100);
  EXPECT_DOUBLE_EQ(s.material.specificGravity, 2.648);
  ASSERT_TRUE(s.material.eMax && s.material.eMin);
  EXPECT_DOUBLE_EQ(*s.material.eMax, 0.78);

  ASSERT_EQ(s.sample.cov.size(), 1u);
  EXPECT_DOUBLE_EQ(s.sample.cov[0].value, 0.05);
  EXPECT_TRUE(s.sample.cov[0].perSieve.empty());
  EXPECT_EQ(s.sample.realizations, 10);
  EXPECT_EQ(s.sample.particles, 3000);
  EXPECT_EQ(s.sample.cellPolicy, CellPolicy::Particles);
  EXPECT_DOUBLE_EQ(s.sample.cellSize, 4e-3);
  EXPECT_EQ(s.sample.drawing, SizeBasis::Mass);
  EXPECT_DOUBLE_EQ(s.sample.dFines, 0.075e-3);

  EXPECT_EQ(s.contact.law, StiffnessLaw::PressureScaled);
  EXPECT_DOUBLE_EQ(s.contact.k, 2e7);
  EXPECT_DOUBLE_EQ(s.contact.frictionDeg, 15);
  EXPECT_DOUBLE_EQ(s.contact.alphaR, 3);
  EXPECT_DOUBLE_EQ(s.contact.etaR, 0.1);
  EXPECT_DOUBLE_EQ(s.contact.shearRatio, 0.2);
  EXPECT_TRUE(s.contact.rolling);
  EXPECT_FALSE(s.contact.twisting);

  EXPECT_DOUBLE_EQ(s.consolidation.sigma0, 1e5);
  EXPECT_DOUBLE_EQ(s.consolidation.e0, 0.608);
  EXPECT_DOUBLE_EQ(s.consolidation.initialFrictionDeg, 30);
  EXPECT_DOUBLE_EQ(s.consolidation.frictionFactor, 0.7);
  EXPECT_DOUBLE_EQ(s.consolidation.frictionStepDeg, 0);
  EXPECT_DOUBLE_EQ(s.consolidation.pressureTolerance, 0.01);
  EXPECT_DOUBLE_EQ(s.consolidation.unbalancedTolerance, 1e-3);

  EXPECT_EQ(s.test.csa, (std::vector<double>{0.001, 0.002, 0.004}));
  EXPECT_DOUBLE_EQ(s.test.frequency, 0.0083);
  EXPECT_EQ(s.test.timeScaling, TimeScaling::Frequency);  // each CSA to its own I (core/README.md §3)
  EXPECT_TRUE(s.test.scaleEachCsa);
  EXPECT_DOUBLE_EQ(s.test.targetInertialNumber, 0);  // none given: the rule per CSA
  EXPECT_DOUBLE_EQ(targetInertialNumberAt(s, 0.001), 2e-3);
  EXPECT_DOUBLE_EQ(targetInertialNumberAt(s, 0.002), 2e-3);
  EXPECT_DOUBLE_EQ(targetInertialNumberAt(s, 0.003), 2e-3 * 0.002 / 0.003);
  EXPECT_DOUBLE_EQ(targetInertialNumberAt(s, 0.004), 1e-3);
  EXPECT_DOUBLE_EQ(targetInertialNumberAt(s, 0.01), 1e-3);
  for (double csa : {0.0005, 0.002, 0.003, 0.004, 0.02}) EXPECT_DOUBLE_EQ(inertialLimitAt(s, csa), targetInertialNumberAt(s, csa));
  EXPECT_EQ(s.test.maxCycles, 200);
  EXPECT_EQ(s.test.cyclesAfterFirst, 3);
  EXPECT_DOUBLE_EQ(s.test.deltaF, 0.05);
  EXPECT_DOUBLE_EQ(s.test.pressureRatio, 0.05);
  EXPECT_EQ(s.test.nuCriterion, NuCriterion::Degradation);

  EXPECT_DOUBLE_EQ(s.numerics.density, 1e13);
  EXPECT_DOUBLE_EQ(s.numerics.damping, 0.2);
  EXPECT_DOUBLE_EQ(s.numerics.timeStepFactor, 0.5);
  EXPECT_DOUBLE_EQ(s.numerics.fixedTimeStep, 0);
  EXPECT_EQ(s.outputs.historyPerCycle, 0);
  EXPECT_DOUBLE_EQ(s.checkpoint.interval, 600);
  EXPECT_EQ(s.samples(), 10u);
  EXPECT_EQ(s.tests(), 30u);
}

TEST(Campaign, AnExplicitFrequencyRunsAsWrittenAndScalingIsPerCsaByDefault) {
  TempDir dir;
  const CampaignSpec paper = load(dir, "schema: 1\ntest: {frequency_Hz: 0.0083}\n");
  EXPECT_EQ(paper.test.timeScaling, TimeScaling::None);
  EXPECT_FALSE(paper.test.scaleEachCsa);
  EXPECT_DOUBLE_EQ(paper.test.frequency, 0.0083);
  const CampaignSpec shared = load(dir, "schema: 1\ntest: {time_scaling: frequency, scale_each_csa: false}\n");
  EXPECT_EQ(shared.test.timeScaling, TimeScaling::Frequency);
  EXPECT_FALSE(shared.test.scaleEachCsa);
  const CampaignSpec none = load(dir, "schema: 1\ntest: {time_scaling: none}\n");
  EXPECT_FALSE(none.test.scaleEachCsa);
}

TEST(Campaign, DefaultsEqualTheEngineDefaults) {
  // The engine's own defaults (except density, which the spec scales) are the paper's calibrated set:
  // a campaign that says nothing must reproduce them.
  TempDir dir;
  const CampaignSpec s = load(dir, "schema: 1\n");
  const ContactParams engine, mine = contactParams(s);
  EXPECT_EQ(mine.law, engine.law);
  EXPECT_EQ(mine.k, engine.k);
  EXPECT_EQ(mine.sigma0, engine.sigma0);
  EXPECT_EQ(mine.youngModulus, engine.youngModulus);
  EXPECT_EQ(mine.combination, engine.combination);
  EXPECT_EQ(mine.shearRatio, engine.shearRatio);
  EXPECT_EQ(mine.frictionDeg, engine.frictionDeg);
  EXPECT_EQ(mine.rolling, engine.rolling);
  EXPECT_EQ(mine.alphaR, engine.alphaR);
  EXPECT_EQ(mine.etaR, engine.etaR);
  EXPECT_EQ(mine.twisting, engine.twisting);
  EXPECT_EQ(mine.alphaTw, engine.alphaTw);
  EXPECT_EQ(mine.etaTw, engine.etaTw);
  const ConsolidationOptions coreConsolidation, consolidation = consolidationOptions(s);
  EXPECT_EQ(consolidation.sigma0, coreConsolidation.sigma0);
  EXPECT_EQ(consolidation.targetVoidRatio, coreConsolidation.targetVoidRatio);
  EXPECT_EQ(consolidation.initialFrictionDeg, coreConsolidation.initialFrictionDeg);
  EXPECT_EQ(consolidation.frictionFactor, coreConsolidation.frictionFactor);
  EXPECT_EQ(consolidation.frictionStepDeg, coreConsolidation.frictionStepDeg);
  EXPECT_EQ(consolidation.minFrictionDeg, coreConsolidation.minFrictionDeg);
  EXPECT_EQ(consolidation.rollingDuringCompression, coreConsolidation.rollingDuringCompression);
  EXPECT_EQ(consolidation.pressureTolerance, coreConsolidation.pressureTolerance);
  EXPECT_EQ(consolidation.unbalancedTolerance, coreConsolidation.unbalancedTolerance);
  EXPECT_EQ(consolidation.maxStrainPerStep, coreConsolidation.maxStrainPerStep);
  EXPECT_EQ(consolidation.maxStepsPerStage, coreConsolidation.maxStepsPerStage);
  const SampleSpec coreSample, sample = sampleSpec(s);
  EXPECT_EQ(sample.policy, coreSample.policy);
  EXPECT_EQ(sample.particleCount, coreSample.particleCount);
  EXPECT_EQ(sample.cellEdge, coreSample.cellEdge);
  EXPECT_EQ(sample.voidRatio, coreSample.voidRatio);
  EXPECT_EQ(sample.cloudSolidFraction, coreSample.cloudSolidFraction);
  EXPECT_EQ(sample.drawBy, coreSample.drawBy);
  EXPECT_EQ(sample.finesSize, coreSample.finesSize);
  // At 0.4 % the campaign's default quasi-static limit is the engine's (1e-3); below it the campaign's is
  // the faster default target (Campaign.MinimalFileTakesEveryDefault).
  const CyclicTestOptions coreTest, test = cyclicTestOptions(s, 0.002);
  EXPECT_DOUBLE_EQ(test.inertialLimit, 2e-3);
  EXPECT_EQ(cyclicTestOptions(s, 0.004).inertialLimit, coreTest.inertialLimit);
  EXPECT_EQ(test.control, CyclicControl::Strain);
  EXPECT_EQ(test.csa, coreTest.csa);
  EXPECT_EQ(test.frequency, coreTest.frequency);
  EXPECT_EQ(test.sigma0, coreTest.sigma0);
  EXPECT_EQ(test.deltaFailure, coreTest.deltaFailure);
  EXPECT_EQ(test.pressureRatio, coreTest.pressureRatio);
  EXPECT_EQ(test.cyclesAfterFirst, coreTest.cyclesAfterFirst);
  EXPECT_EQ(test.cycleCap, coreTest.cycleCap);
  EXPECT_EQ(test.refuseAboveInertialLimit, coreTest.refuseAboveInertialLimit);
  const ParticleSizeDistribution psd = targetPsd(s);
  EXPECT_EQ(psd.sieveCount(), 20u);
  EXPECT_NEAR(psd.d50(), 0.199e-3, 0.001e-3);  // the reference file's derived D50
  const EngineSettings defaults, settings = engineSettings(s);
  EXPECT_EQ(settings.density, 1e13);
  EXPECT_EQ(settings.damping, defaults.damping);
  EXPECT_EQ(settings.timeStepFactor, defaults.timeStepFactor);
  EXPECT_EQ(settings.fixedTimeStep, defaults.fixedTimeStep);
  EXPECT_EQ(settings.skinFactor, defaults.skinFactor);
}

TEST(Campaign, ConvertsUnitsIntoEngineTypes) {
  TempDir dir;
  const CampaignSpec s = load(dir, R"(schema: 1
contact:
  law: young
  k_per_m: 3.5e7
  young_modulus_MPa: 150
  combination: harmonic_mean
  shear_ratio: 0.25
  friction_deg: 20
  rolling: false
  alpha_r: 2
  eta_r: 0.3
  twisting: true
  alpha_tw: 0.5
  eta_tw: 0.2
consolidation:
  sigma0_kPa: 200
  e0: 0.604
  friction_step_deg: 2
  rolling_during_compression: true
  max_steps: 1e5
  damping: 0.6
numerics:
  density_kg_m3: 2.0e12
  damping: 0.1
  time_step_factor: 0.3
  fixed_time_step_s: 1.0e-3
  skin_factor: 0.5
test:
  csa_percent: [0.05, 0.1]
  frequency_Hz: 0.1
sample:
  cell_size_mm: 2.5
  d_fines_mm: 0.1
)");
  const ContactParams p = contactParams(s);
  EXPECT_EQ(p.law, StiffnessLaw::Young);
  EXPECT_DOUBLE_EQ(p.k, 3.5e7);
  EXPECT_DOUBLE_EQ(p.youngModulus, 1.5e8);
  EXPECT_DOUBLE_EQ(p.sigma0, 2e5);
  EXPECT_EQ(p.combination, StiffnessCombination::HarmonicMean);
  EXPECT_DOUBLE_EQ(p.shearRatio, 0.25);
  EXPECT_DOUBLE_EQ(p.frictionDeg, 20);
  EXPECT_FALSE(p.rolling);
  EXPECT_DOUBLE_EQ(p.alphaR, 2);
  EXPECT_DOUBLE_EQ(p.etaR, 0.3);
  EXPECT_TRUE(p.twisting);
  EXPECT_DOUBLE_EQ(p.alphaTw, 0.5);
  EXPECT_DOUBLE_EQ(p.etaTw, 0.2);
  const EngineSettings e = engineSettings(s);
  EXPECT_DOUBLE_EQ(e.density, 2e12);
  EXPECT_DOUBLE_EQ(e.damping, 0.1);
  EXPECT_DOUBLE_EQ(e.timeStepFactor, 0.3);
  EXPECT_DOUBLE_EQ(e.fixedTimeStep, 1e-3);
  EXPECT_DOUBLE_EQ(e.skinFactor, 0.5);
  EXPECT_DOUBLE_EQ(s.consolidation.e0, 0.604);
  const ConsolidationOptions c = consolidationOptions(s);
  EXPECT_DOUBLE_EQ(c.sigma0, 2e5);
  EXPECT_DOUBLE_EQ(c.frictionStepDeg, 2);
  EXPECT_TRUE(c.rollingDuringCompression);
  EXPECT_EQ(c.maxStepsPerStage, 100000u);
  EXPECT_DOUBLE_EQ(c.damping, 0.6);  // while consolidating; the test keeps numerics.damping (e.damping above)
  EXPECT_DOUBLE_EQ(consolidationDamping(s), 0.6);
  const CyclicTestOptions t = cyclicTestOptions(s, s.test.csa[1]);
  EXPECT_DOUBLE_EQ(t.csa, 0.001);
  EXPECT_DOUBLE_EQ(t.frequency, 0.1);
  EXPECT_DOUBLE_EQ(t.sigma0, 2e5);
  const SampleSpec g = sampleSpec(s);
  EXPECT_DOUBLE_EQ(g.cellEdge, 2.5e-3);
  EXPECT_DOUBLE_EQ(g.voidRatio, 0.604);
  EXPECT_DOUBLE_EQ(g.finesSize, 1e-4);
  EXPECT_EQ(s.test.csa, (std::vector<double>{0.0005, 0.001}));
  EXPECT_DOUBLE_EQ(s.sample.cellSize, 2.5e-3);
  EXPECT_DOUBLE_EQ(s.sample.dFines, 1e-4);
}

TEST(Campaign, InlinePsdAndPerSieveCov) {
  TempDir dir;
  const CampaignSpec s = load(dir, R"(schema: 1
material:
  name: two-size sand
  psd: [[0.1, 0], [0.2, 40], [0.4, 100]]
sample:
  cov: [0, [0.1, 0.05, 0], 0.02]
  realizations: 3e1
)");
  EXPECT_EQ(s.material.name, "two-size sand");
  EXPECT_EQ(s.material.source, "inline");
  EXPECT_EQ(s.material.sieveSize, (std::vector<double>{0.1e-3, 0.2e-3, 0.4e-3}));
  EXPECT_EQ(s.material.percentFiner, (std::vector<double>{0, 40, 100}));
  ASSERT_EQ(s.sample.cov.size(), 3u);
  EXPECT_EQ(s.sample.cov[1].perSieve, (std::vector<double>{0.1, 0.05, 0}));
  EXPECT_DOUBLE_EQ(s.sample.cov[1].seedKey(), 0.05);  // the mean over the sieves
  EXPECT_DOUBLE_EQ(s.sample.cov[1].at(0), 0.1);
  EXPECT_DOUBLE_EQ(s.sample.cov[2].at(1), 0.02);
  EXPECT_EQ(s.sample.realizations, 30);
  EXPECT_EQ(s.tests(), 3u * 30u * 3u);
}

TEST(Campaign, PathsAreRelativeToTheCampaignFolder) {
  TempDir dir;
  dir.write("jobs/sands/mine.yaml", "name: my sand\npsd:\n  - [0.1, 0]\n  - [0.3, 100]\nspecific_gravity: 2.7\n");
  const std::string path = dir.write("jobs/c.yaml",
                                     "schema: 1\nmaterial: {file: sands/mine.yaml}\n"
                                     "campaign: {name: c1, output: out/store.h5}\n");
  std::filesystem::create_directories(dir.path() / "jobs/out");
  const CampaignSpec s = loadCampaign(path);
  EXPECT_EQ(s.material.name, "my sand");
  EXPECT_EQ(s.material.source, dir.file("jobs/sands/mine.yaml"));
  EXPECT_DOUBLE_EQ(s.material.specificGravity, 2.7);
  EXPECT_EQ(s.name, "c1");
  EXPECT_EQ(s.storePath, dir.file("jobs/out/store.h5"));

  // --output is relative to the working directory, i.e. taken as given.
  const CampaignSpec o = loadCampaign(path, LoadOptions{dir.file("elsewhere.h5")});
  EXPECT_EQ(o.storePath, dir.file("elsewhere.h5"));
}

TEST(Campaign, ExamplesLoad) {
  const CampaignSpec q = loadCampaign(SGF_SOURCE_DIR "/jobs/examples/quick.yaml");
  EXPECT_EQ(q.name, "quick");
  EXPECT_EQ(q.sample.particles, 300);
  ASSERT_EQ(q.sample.cov.size(), 2u);
  EXPECT_EQ(q.sample.cov[1].value, 0.05);
  EXPECT_EQ(q.sample.realizations, 3);
  EXPECT_EQ(q.test.csa, (std::vector<double>{0.002, 0.004}));
  EXPECT_EQ(q.tests(), 12u);
  EXPECT_EQ(q.test.timeScaling, TimeScaling::Frequency);
  EXPECT_EQ(q.contact.lawName, "ottawa_f65_leap");  // the main job runs the calibrated law
  EXPECT_DOUBLE_EQ(q.contact.frictionDeg, 12.01);
  EXPECT_EQ(q.storePath, std::string(SGF_SOURCE_DIR) + "/jobs/examples/quick.h5");

  const CampaignSpec c = loadCampaign(SGF_SOURCE_DIR "/jobs/examples/consolidation.yaml");
  EXPECT_EQ(c.sample.particles, 1000);
  EXPECT_DOUBLE_EQ(c.consolidation.sigma0, 1e5);
  EXPECT_DOUBLE_EQ(c.consolidation.e0, 0.608);
  EXPECT_EQ(c.material.name, "Ottawa F65");
  EXPECT_TRUE(c.outputs.packings);
}

TEST(CostEstimate, CostMatchesMethodTable) {
  // core/README.md §2: σ0 = 100 kPa, ρ = 1e13, r_min = 0.04 mm, c = 0.5, f = 0.0083 Hz.
  TempDir dir;
  // The paper's own time scale, with the table's c in the test (its default is 0.7).
  const std::string paper = "test: {frequency_Hz: 0.0083, time_step_factor: 0.5}\n";
  const CampaignSpec pressure = load(dir, "schema: 1\n" + paper);
  const CostEstimate p = estimateCost(pressure);
  EXPECT_NEAR(p.minRadius, 0.04015e-3, 1e-9);
  EXPECT_NEAR(p.timeStep, 7.1e-3, 0.1e-3);
  EXPECT_NEAR(p.stepsPerCycle, 17000, 300);
  const CostEstimate byDefault = estimateCost(load(dir, "schema: 1\ntest: {frequency_Hz: 0.0083}\n"));
  EXPECT_NEAR(byDefault.timeStep / p.timeStep, 0.7 / 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(byDefault.consolidationSteps, kConsolidationSteps);  // the consolidation keeps c = 0.5

  const CampaignSpec at200 = load(dir, "schema: 1\nconsolidation: {sigma0_kPa: 200}\n" + paper);
  EXPECT_NEAR(estimateCost(at200).stepsPerCycle, 24000, 400);

  const CampaignSpec young = load(dir, "schema: 1\ncontact: {law: young, young_modulus_MPa: 200}\n" + paper);
  const CostEstimate y = estimateCost(young);
  EXPECT_NEAR(y.timeStep, 4.5e-3, 0.05e-3);
  EXPECT_NEAR(y.stepsPerCycle, 27000, 400);

  EXPECT_EQ(p.tests, 30u);
  // The calibrated law's cycles at 0.1, 0.2 and 0.4 %: 1 + 6·(0.2/c)^1.1 = 13.9, 7 and 3.8.
  EXPECT_NEAR(p.typicalCycles, (typicalCyclesAt(0.001) + 7 + typicalCyclesAt(0.004)) / 3, 1e-12);
  EXPECT_NEAR(typicalCyclesAt(0.001), 13.86, 0.01);
  EXPECT_NEAR(p.particleStepsTypical,
              10 * 3000 * p.stepsPerCycle * (typicalCyclesAt(0.001) + 7 + typicalCyclesAt(0.004)) + p.consolidationParticleSteps,
              1e-6 * p.particleStepsTypical);  // one loading for every CSA at the paper's frequency
  EXPECT_DOUBLE_EQ(p.consolidationParticleSteps, 10 * 3000 * kConsolidationSteps);
  EXPECT_DOUBLE_EQ(p.particleStepsUpper, 30 * 3000 * p.stepsPerCycle * 200 + p.consolidationParticleSteps);
  EXPECT_DOUBLE_EQ(p.coreSecondsTypical, p.particleStepsTypical / kParticleStepsPerCoreSecond);
  EXPECT_NEAR(p.d50, 0.199e-3, 0.002e-3);
  ASSERT_EQ(p.exampleSeeds.size(), 3u);
  EXPECT_EQ(p.exampleSeeds[0].first, "psd");
  EXPECT_EQ(p.exampleSeeds[0].second, streamSeed(1, "psd", 0.05, 0));
}

TEST(CostEstimate, TimeScalingHitsTheTargetAtTheLargestCsa) {
  TempDir dir;
  const CampaignSpec f =
      load(dir, "schema: 1\ntest: {time_scaling: frequency, target_inertial_number: 5.0e-4, scale_each_csa: false}\n");
  const CostEstimate pf = estimateCost(f);
  EXPECT_NEAR(pf.peakInertialNumber.back(), 5e-4, 1e-12);
  EXPECT_NEAR(pf.peakInertialNumber.front(), 5e-4 / 4, 1e-12);
  EXPECT_GT(pf.frequency, 0.0083);

  const CampaignSpec d =
      load(dir, "schema: 1\ntest: {time_scaling: density, target_inertial_number: 2.0e-4, scale_each_csa: false}\n");
  const CostEstimate pd = estimateCost(d);
  EXPECT_NEAR(pd.peakInertialNumber.back(), 2e-4, 1e-12);
  EXPECT_DOUBLE_EQ(pd.frequency, 0.0083);
  EXPECT_LT(pd.testDensity, 1e13);
}

TEST(CostEstimate, TheDefaultTimeScalingLoadsEachCsaToItsOwnInertialNumber) {
  // No target given: 2e-3 up to CSA 0.2 %, 1e-3 from 0.4 % (defaultTargetInertialNumber), so at 0.1 and
  // 0.2 % a cycle takes half the steps it took at 1e-3, and 0.4 % is as before.
  TempDir dir;
  const CostEstimate p = estimateCost(load(dir, "schema: 1\n"));
  ASSERT_EQ(p.peakInertialNumber.size(), 3u);
  EXPECT_NEAR(p.peakInertialNumber[0], 2e-3, 1e-15);
  EXPECT_NEAR(p.peakInertialNumber[1], 2e-3, 1e-15);
  EXPECT_NEAR(p.peakInertialNumber[2], 1e-3, 1e-15);
  const CostEstimate old = estimateCost(load(dir, "schema: 1\ntest: {target_inertial_number: 1.0e-3}\n"));
  EXPECT_NEAR(old.csaStepsPerCycle[0] / p.csaStepsPerCycle[0], 2, 1e-9);
  EXPECT_NEAR(old.csaStepsPerCycle[1] / p.csaStepsPerCycle[1], 2, 1e-9);
  EXPECT_DOUBLE_EQ(old.csaStepsPerCycle[2], p.csaStepsPerCycle[2]);
  // A limit the campaign gives caps the default target (the campaign stays quasi-static by its own rule).
  const CostEstimate capped = estimateCost(load(dir, "schema: 1\nnumerics: {inertial_limit: 1.0e-3}\n"));
  for (std::size_t c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(capped.csaStepsPerCycle[c], old.csaStepsPerCycle[c]);
}

TEST(CostEstimate, EachCsaScaledOnItsOwn) {
  // test.scale_each_csa: every CSA reaches the target, so f ∝ 1/CSA and the steps per cycle ∝ CSA.
  TempDir dir;
  const CampaignSpec e = load(dir, "schema: 1\ntest: {csa_percent: [0.4, 0.1, 0.05], time_scaling: frequency,\n"
                                   "  target_inertial_number: 1.0e-3, scale_each_csa: true}\n");
  const CostEstimate p = estimateCost(e);
  ASSERT_EQ(p.csaFrequency.size(), 3u);
  for (double i : p.peakInertialNumber) EXPECT_NEAR(i, 1e-3, 1e-15);
  EXPECT_NEAR(p.csaFrequency[1] / p.csaFrequency[0], 4, 1e-12);
  EXPECT_NEAR(p.csaStepsPerCycle[0] / p.csaStepsPerCycle[2], 8, 1e-9);
  EXPECT_NEAR(p.stepsPerCycle, (p.csaStepsPerCycle[0] + p.csaStepsPerCycle[1] + p.csaStepsPerCycle[2]) / 3, 1e-9);
  EXPECT_DOUBLE_EQ(p.frequency, p.csaFrequency[0]);  // the largest CSA's
  // With scale_each_csa: false, every CSA shares the largest one's loading.
  const CampaignSpec one =
      load(dir, "schema: 1\ntest: {csa_percent: [0.4, 0.1], time_scaling: frequency, scale_each_csa: false}\n");
  const CostEstimate q = estimateCost(one);
  EXPECT_DOUBLE_EQ(q.csaFrequency[0], q.csaFrequency[1]);
  EXPECT_NEAR(q.peakInertialNumber[1], 0.25e-3, 1e-15);
}

TEST(Campaign, ContactLawFileWithOverrides) {
  TempDir dir;
  const CampaignSpec t = load(dir, "schema: 1\ncontact: {file: paper_table1}\n");
  EXPECT_EQ(t.contact.lawName, "paper_table1");
  EXPECT_DOUBLE_EQ(t.contact.k, 2e7);
  EXPECT_DOUBLE_EQ(t.contact.frictionDeg, 15);
  EXPECT_TRUE(t.contact.overridden.empty());
  // A law file beside the campaign, and campaign keys over its values.
  dir.write("law.yaml", "name: mine\ncontact: {k_per_m: 7.0e7, friction_deg: 12, alpha_r: 1.5, eta_r: 0.2}\n");
  const CampaignSpec m = load(dir, "schema: 1\ncontact: {file: law.yaml, friction_deg: 14}\n");
  EXPECT_EQ(m.contact.lawName, "mine");
  EXPECT_DOUBLE_EQ(m.contact.k, 7e7);
  EXPECT_DOUBLE_EQ(m.contact.frictionDeg, 14);
  EXPECT_DOUBLE_EQ(m.contact.alphaR, 1.5);
  EXPECT_DOUBLE_EQ(m.contact.etaR, 0.2);
  EXPECT_DOUBLE_EQ(m.contact.shearRatio, 0.2);  // neither sets it: the default
  ASSERT_EQ(m.contact.overridden.size(), 1u);
  EXPECT_EQ(m.contact.overridden[0], "friction_deg");
  // A bad value in the law file names the law file and its key.
  dir.write("bad.yaml", "contact: {friction_deg: 95}\n");
  try {
    load(dir, "schema: 1\ncontact: {file: bad.yaml}\n");
    FAIL() << "accepted a friction of 95 degrees";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("bad.yaml:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("contact.friction_deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load(dir, "schema: 1\ncontact: {file: no_such_law}\n"), Error);
}

// Without consolidation.damping the consolidation damps as the test does; 1 (no motion at all) is refused
// naming the key and the accepted range.
TEST(Campaign, ConsolidationDampingDefaultsToTheTestsAndIsBounded) {
  TempDir dir;
  const CampaignSpec s = load(dir, "schema: 1\nnumerics: {damping: 0.3}\n");
  EXPECT_LT(consolidationOptions(s).damping, 0);  // the engine's own
  EXPECT_DOUBLE_EQ(consolidationDamping(s), 0.3);
  try {
    load(dir, "schema: 1\nconsolidation: {damping: 1}\n");
    FAIL() << "accepted a damping of 1";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("consolidation.damping"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 1)"), std::string::npos) << e.what();
  }
}

TEST(CostEstimate, CellPolicies) {
  TempDir dir;
  const CampaignSpec fixed = load(dir, "schema: 1\nsample: {cell_policy: fixed_cell, cell_size_mm: 4}\n");
  const CostEstimate pf = estimateCost(fixed);
  EXPECT_TRUE(pf.particlesEstimated);
  // core/README.md §1: "about 17,000 Ottawa F65 grains" in a 4 mm cell; the bin estimate is rough.
  EXPECT_GT(pf.particles, 5000);
  EXPECT_LT(pf.particles, 40000);
  const CampaignSpec both =
      load(dir, "schema: 1\nsample: {cell_policy: fixed_cell_and_count, cell_size_mm: 4, particles: 3000}\n");
  const CostEstimate pb = estimateCost(both);
  EXPECT_EQ(pb.particles, 3000);
  EXPECT_GT(pb.sizeScale, 1.2);                                     // fewer, larger grains fill the same cell
  EXPECT_NEAR(pb.sizeScale, std::cbrt(pf.particles / 3000), 1e-4);  // N was rounded
}

TEST(CampaignStore, SameCampaignIsAcceptedAndUntouched) {
  TempDir dir;
  const std::string text = "schema: 1\ncampaign: {name: s}\n";
  const CampaignSpec spec = load(dir, text);
  EXPECT_EQ(inspectStore(spec), StoreState::Absent);
  for (bool variable : {false, true}) {
    test::writeStore(spec.storePath, &spec.sourceText, variable);
    const std::string before = test::readText(spec.storePath);
    EXPECT_EQ(inspectStore(spec), StoreState::SameCampaign);
    EXPECT_EQ(test::readText(spec.storePath), before);
  }
  const std::string other = text + "# edited\n";
  test::writeStore(spec.storePath, &other);
  try {
    inspectStore(spec);
    FAIL() << "a store of another campaign was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("different campaign"), std::string::npos) << e.what();
  }
}

// io/campaign-reference.md's table is written by hand: it must list every key of the schema, and no other.
TEST(Campaign, ReferenceTableListsEveryKey) {
  const std::string readme = test::readText(SGF_SOURCE_DIR "/io/campaign-reference.md");
  const std::size_t begin = readme.find("<!-- campaign-reference -->");
  const std::size_t end = readme.find("<!-- /campaign-reference -->");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  std::set<std::string> documented;
  std::istringstream lines(readme.substr(begin, end - begin));
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    for (std::size_t a = cell.find('`'); a != std::string::npos; a = cell.find('`', cell.find('`', a + 1) + 1))
      documented.insert(cell.substr(a + 1, cell.find('`', a + 1) - a - 1));
  }
  const std::vector<std::string> keys = campaignKeyPaths();
  for (const std::string& key : keys) EXPECT_TRUE(documented.count(key)) << key << " is not in io/campaign-reference.md";
  for (const std::string& key : documented)
    EXPECT_NE(std::find(keys.begin(), keys.end(), key), keys.end()) << key << " is documented but not in the schema";
}

// The campaign types are one table: every type has its row in CampaignType order, its name reads back
// as it, and its own section is a key of the file (and of no other type's campaign).
TEST(CampaignTypes, EveryTypeHasItsRowAndItsSection) {
  const std::vector<CampaignType> all = {CampaignType::Sweep, CampaignType::Morris, CampaignType::Calibrate,
                                         CampaignType::Convergence};
  ASSERT_EQ(campaignTypes().size(), all.size());
  const std::vector<std::string> keys = campaignKeyPaths();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const CampaignTypeInfo& t = campaignTypes()[i];
    EXPECT_EQ(t.type, all[i]);
    EXPECT_EQ(&campaignTypeInfo(all[i]), &t);
    ASSERT_NE(campaignTypeNamed(t.name), nullptr) << t.name;
    EXPECT_EQ(campaignTypeNamed(t.name)->type, all[i]);
    EXPECT_STREQ(toString(all[i]), t.name);
    ASSERT_NE(t.samplesLine, nullptr);
    if (*t.section) {
      EXPECT_NE(t.read, nullptr) << t.name;
      const std::string prefix = std::string(t.section) + ".";
      EXPECT_TRUE(std::any_of(keys.begin(), keys.end(), [&](const std::string& k) { return k.rfind(prefix, 0) == 0; }))
          << t.section;
    }
  }
  EXPECT_EQ(campaignTypeNamed("moris"), nullptr);
  const std::set<std::string> names = {"sweep", "morris", "calibrate", "convergence"};
  for (const CampaignTypeInfo& t : campaignTypes()) EXPECT_TRUE(names.count(t.name)) << t.name;
}

// What a type counts comes from its row: a sweep has no points, a convergence study its settings ×
// seeds, a Morris design r·(p + 1) points.
TEST(CampaignTypes, RowsCountPointsAndSeeds) {
  TempDir dir;
  const CampaignSpec sweep = load(dir, "schema: 1\nmaterial: {file: ottawa_f65}\nsample: {cov: [0, 0.1], realizations: 3}\n");
  EXPECT_EQ(sweep.points(), 0u);
  EXPECT_TRUE(sweep.pointParameters().empty());
  EXPECT_EQ(sweep.samples(), 6u);
  const CampaignSpec c = load(dir, "schema: 1\ncampaign: {type: convergence}\nmaterial: {file: ottawa_f65}\n"
                                   "sample: {cov: [0], particles: 1000}\nconvergence:\n  seeds: 3\n  settings:\n"
                                   "    - {name: particles, values: [500, 1000, 2000]}\n");
  EXPECT_EQ(c.points(), 3u);  // the campaign's own 1000 is a rung
  EXPECT_EQ(c.seedsPerPoint(), 3u);
  EXPECT_EQ(c.samples(), 9u);
  ASSERT_EQ(c.pointParameters().size(), 1u);
  EXPECT_EQ(c.pointParameters()[0].name, "particles");
}

// A convergence study's cost is its rungs' own: a particle ladder costs what sweeps of each rung's
// particle count cost, not every rung at the campaign's count.
TEST(CampaignTypes, AParticleLadderCostsItsRungs) {
  TempDir dir;
  const std::string common = "schema: 1\nmaterial: {file: ottawa_f65}\ntest: {csa_percent: [0.1, 0.4]}\n";
  const CampaignSpec ladder = load(dir, common + "campaign: {type: convergence}\nsample: {cov: [0], particles: 3000}\n"
                                                 "convergence:\n  seeds: 4\n  settings:\n"
                                                 "    - {name: particles, values: [1000, 3000]}\n");
  const auto sweep = [&](int n) {
    return estimateCost(load(dir, common + "sample: {cov: [0], realizations: 4, particles: " + std::to_string(n) + "}\n"));
  };
  const CostEstimate l = estimateCost(ladder), a = sweep(1000), b = sweep(3000);
  EXPECT_NEAR(l.particleStepsTypical, a.particleStepsTypical + b.particleStepsTypical, 1e-9 * l.particleStepsTypical);
  EXPECT_NEAR(l.particleStepsUpper, a.particleStepsUpper + b.particleStepsUpper, 1e-9 * l.particleStepsUpper);
  EXPECT_NEAR(l.consolidationParticleSteps, a.consolidationParticleSteps + b.consolidationParticleSteps,
              1e-9 * l.consolidationParticleSteps);
  EXPECT_LT(l.particleStepsTypical, 0.7 * 2 * b.particleStepsTypical);  // not both rungs at 3000
  EXPECT_NEAR(l.coreSecondsTypical, a.coreSecondsTypical + b.coreSecondsTypical, 1e-9 * l.coreSecondsTypical);
}

// Large samples run slower per particle (their arrays leave the L2 cache): the rate follows the bench's
// table from 8000 particles on, and a rung of 100,000 costs its own size's rate.
TEST(CostEstimate, LargeSamplesCostTheirOwnSizesRate) {
  EXPECT_EQ(particleStepsPerCoreSecondAt(1000), kParticleStepsPerCoreSecond);
  EXPECT_EQ(particleStepsPerCoreSecondAt(8000), kParticleStepsPerCoreSecond);
  EXPECT_NEAR(particleStepsPerCoreSecondAt(27000), 0.80 * kParticleStepsPerCoreSecond, 1e-9 * kParticleStepsPerCoreSecond);
  EXPECT_NEAR(particleStepsPerCoreSecondAt(100000), 0.71 * kParticleStepsPerCoreSecond, 1e-9 * kParticleStepsPerCoreSecond);
  EXPECT_NEAR(particleStepsPerCoreSecondAt(1e6), 0.65 * kParticleStepsPerCoreSecond, 1e-9 * kParticleStepsPerCoreSecond);
  double last = kParticleStepsPerCoreSecond;
  for (double n = 8000; n < 2e5; n *= 1.1) {
    const double rate = particleStepsPerCoreSecondAt(n);
    EXPECT_LE(rate, last) << n;
    EXPECT_GE(rate, 0.65 * kParticleStepsPerCoreSecond) << n;
    last = rate;
  }
  // Between rows, log-linear: half-way in log N between 27,000 and 64,000 is half-way in rate.
  EXPECT_NEAR(particleStepsPerCoreSecondAt(std::sqrt(27000.0 * 64000.0)), 0.77 * kParticleStepsPerCoreSecond,
              1e-9 * kParticleStepsPerCoreSecond);

  TempDir dir;
  const CostEstimate big = estimateCost(load(dir, "schema: 1\nsample: {cov: [0], realizations: 2, particles: 100000}\n"));
  EXPECT_NEAR(big.coreSecondsTypical, big.particleStepsTypical / (0.71 * kParticleStepsPerCoreSecond),
              1e-9 * big.coreSecondsTypical);
}

// `check --rate`: the same particle-steps at another machine's rate, the size table still applied.
TEST(CostEstimate, PricedAtAGivenRateScalesTheCoreSecondsOnly) {
  TempDir dir;
  const CostEstimate reference = estimateCost(load(dir, "schema: 1\nsample: {cov: [0], realizations: 2, particles: 100000}\n"));
  CostEstimate faster = reference;
  priceAtRate(faster, 2.5e7);
  EXPECT_DOUBLE_EQ(faster.particleStepsTypical, reference.particleStepsTypical);
  EXPECT_DOUBLE_EQ(faster.particleStepsUpper, reference.particleStepsUpper);
  EXPECT_NEAR(faster.coreSecondsTypical, reference.coreSecondsTypical / 2.5, 1e-12 * reference.coreSecondsTypical);
  EXPECT_NEAR(faster.coreSecondsUpper, reference.coreSecondsUpper / 2.5, 1e-12 * reference.coreSecondsUpper);
  EXPECT_NEAR(faster.ratePerCore, 0.71 * 2.5e7, 1e-9 * faster.ratePerCore);  // 100,000 particles: 0.71 of the rate at 3000
  EXPECT_EQ(faster.givenRate, 2.5e7);
  EXPECT_EQ(reference.givenRate, 0);
}

TEST(Campaign, ReferenceExampleIsValid) {
  const std::string readme = test::readText(SGF_SOURCE_DIR "/io/campaign-reference.md");
  const std::size_t section = readme.find("<!-- campaign-reference -->");
  const std::size_t begin = readme.find("```yaml\n", section) + 8;
  const std::size_t end = readme.find("```", begin);
  ASSERT_LT(begin, end);
  TempDir dir;
  const CampaignSpec s = load(dir, readme.substr(begin, end - begin));
  EXPECT_EQ(s.name, "ottawa-200kPa");
  EXPECT_EQ(s.tests(), 3u * 50u * 3u);
}

TEST(YamlSchema, Suggestions) {
  const std::vector<std::string> keys = {"friction_deg", "sigma0_kPa", "e0", "frequency_Hz"};
  EXPECT_EQ(yaml::nearest("frction_deg", keys), "friction_deg");
  EXPECT_EQ(yaml::nearest("friciton_deg", keys), "friction_deg");  // a swap is one edit
  EXPECT_EQ(yaml::nearest("sigma0", keys), "sigma0_kPa");
  EXPECT_EQ(yaml::nearest("Frequency_hz", keys), "frequency_Hz");
  EXPECT_EQ(yaml::nearest("e1", keys), "e0");
  EXPECT_FALSE(yaml::nearest("colour", keys));
}

TEST(YamlSchema, RangesPrintThemselves) {
  EXPECT_EQ(yaml::Range::closed(0, 100, "%").text(), "a number in [0, 100] %");
  EXPECT_EQ((yaml::Range{0, 1, false, true, ""}).text(), "a number in [0, 1)");
  EXPECT_EQ(yaml::Range::positive().text(), "a number > 0");
  EXPECT_EQ(yaml::formatNumber(0.05), "0.05");
}

TEST(Campaign, ParseCampaignFromMemoryThrowsBadInput) {
  try {
    parseCampaign("mem.yaml", "schema: 1\nschema: 1\n");
    FAIL() << "a duplicate key was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_EQ(std::string(e.what()),
              "mem.yaml:2:1: schema: duplicate key (first at line 1, column 1); accepted: each key once per map");
  }
}

}  // namespace
}  // namespace sgf
