// The cyclic triaxial test: cycle bookkeeping and both liquefaction criteria on synthetic series, and the
// physics on small consolidated samples (time-scaled: f = 0.05 Hz, about 2,500 steps per cycle).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "Consolidation.h"
#include "CyclicTriaxialTest.h"
#include "Scenes.h"

namespace sgf {
namespace {

constexpr double kF = 0.05;  // [Hz] test frequency of the synthetic series and of the physics tests

// Feeds q(t) = qAmp(N)·sin(2πft) and p(t) = p(N) at 200 samples per cycle for `cycles` cycles.
template <class Amp, class Pressure>
CycleTracker synthetic(int cycles, Amp amp, Pressure pressure, double p0 = 1e5) {
  CycleTracker t(kF, p0, 0.05, 0.05);
  const int perCycle = 200;
  for (int k = 1; k <= cycles * perCycle; ++k) {
    const double time = k / (perCycle * kF);
    const int cycle = (k - 1) / perCycle + 1;
    t.add(time, amp(cycle) * std::sin(2 * M_PI * kF * time), pressure(time));
  }
  t.finish();
  return t;
}

TEST(CycleTracker, RecordsPeaksPerCycleAndInterpolatesNU) {
  // δ_N = 1 − 0.2·(N − 1): 1, 0.8, 0.6, 0.4, 0.2, 0.0 → δ_f = 0.05 between cycles 5 and 6 at 5.75.
  const auto t = synthetic(8, [](int n) { return 1e5 * std::max(0.0, 1 - 0.2 * (n - 1)); },
                           [](double) { return 1e5; });
  ASSERT_EQ(t.cycles().size(), 8u);
  EXPECT_NEAR(t.cycles()[0].qMax, 1e5, 1.0);
  EXPECT_NEAR(t.cycles()[0].qMin, -1e5, 1.0);
  EXPECT_NEAR(t.delta(1), 0.8, 1e-4);
  EXPECT_TRUE(t.byDegradation().met);
  EXPECT_NEAR(t.byDegradation().cycles, 5.75, 1e-3);
  EXPECT_FALSE(t.byPressure().met);  // censored ...
  EXPECT_NEAR(t.byPressure().cycles, 8.0, 1e-9);  // ... at the cycles run
}

TEST(CycleTracker, PressureCriterionMetMidCycle) {
  // p falls linearly to zero at t = 6.3 cycles: p ≤ 0.05·p0 from 0.95·6.3 = 5.985 cycles on.
  const auto t = synthetic(8, [](int) { return 5e4; }, [](double time) { return 1e5 * std::max(0.0, 1 - time * kF / 6.3); });
  EXPECT_TRUE(t.byPressure().met);
  EXPECT_NEAR(t.byPressure().cycles, 5.985, 1.0 / 200);
  EXPECT_FALSE(t.byDegradation().met);
  EXPECT_EQ(t.byDegradation().cycles, 8.0);
}

TEST(CycleTracker, PressureMetInCycleOneAndDegradationNeverInCycleOne) {
  const auto t = synthetic(3, [](int n) { return n == 1 ? 1e5 : 1e3; }, [](double) { return 1e3; });
  EXPECT_TRUE(t.byPressure().met);
  EXPECT_NEAR(t.byPressure().cycles, 1.0 / 200, 1e-9);  // the very first sample
  EXPECT_TRUE(t.byDegradation().met);                    // δ_2 = 0.01: between cycles 1 and 2
  EXPECT_NEAR(t.byDegradation().cycles, 1 + 0.95 / 0.99, 1e-3);
}

TEST(CycleTracker, DoubleAmplitudeStrainGivesNUWhereItIsFirstReached) {
  // ε_zz = 0.01·N·sin(2πft) in cycle N: after the peak of 0.03 in cycle 3, the double amplitude reaches
  // 5 % where ε_zz = −0.02, at 2.5 + asin(2/3)/2π = 2.6161 cycles; the test runs on to 6 cycles, and the
  // cycles after the crossing do not move N_U.
  CycleTracker t(kF, 1e5, 0.05, 0.05);
  t.trackStrain(0.05);
  const int perCycle = 200;
  for (int k = 1; k <= 6 * perCycle; ++k) {
    const double time = k / (perCycle * kF);
    const int cycle = (k - 1) / perCycle + 1;
    t.add(time, 5e4 * std::sin(2 * M_PI * kF * time), 1e5, 0.01 * cycle * std::sin(2 * M_PI * kF * time));
  }
  t.finish();
  EXPECT_TRUE(t.byStrain().met);
  EXPECT_NEAR(t.byStrain().cycles, 2.5 + std::asin(2.0 / 3) / (2 * M_PI), 1.0 / perCycle);
  // Never reached: censored at the cycles run.
  CycleTracker small(kF, 1e5, 0.05, 0.05);
  small.trackStrain(0.05);
  for (int k = 1; k <= 3 * perCycle; ++k) {
    const double time = k / (perCycle * kF);
    small.add(time, 5e4 * std::sin(2 * M_PI * kF * time), 1e5, 0.01 * std::sin(2 * M_PI * kF * time));
  }
  EXPECT_FALSE(small.byStrain().met);
  EXPECT_NEAR(small.byStrain().cycles, 3.0, 1e-12);
}

// A consolidated sample of 400 particles, shared by the physics tests below (prepared once).
const Engine& sample(double e0) {
  static std::map<double, Engine> cache;
  auto it = cache.find(e0);
  if (it == cache.end()) {
    ContactParams law = test::law(true, 15);
    Engine e = test::cloud(400, 0.3, Mat3::Identity(), law, test::settings(), 5);
    ConsolidationOptions o;
    o.targetVoidRatio = e0;
    consolidate(e, law, o);
    it = cache.emplace(e0, std::move(e)).first;
  }
  return it->second;
}

CyclicTestResult cyclic(double e0, double csa, int cap = 40, Engine* keep = nullptr) {
  Engine e = sample(e0);
  CyclicTestOptions o;
  o.csa = csa;
  o.frequency = kF;
  o.cycleCap = cap;
  CyclicTestResult r = runCyclicTest(e, o);
  if (keep) *keep = std::move(e);
  return r;
}

TEST(CyclicTest, StrainPathIsTheSineAndTheVolumeStaysConstant) {
  Engine e = sample(0.62);
  const double h0 = e.cell().h()(2, 2), x0 = e.cell().h()(0, 0);
  CyclicTestOptions o;
  o.csa = 0.004;
  o.frequency = kF;
  o.cycleCap = 2;
  const CyclicTestResult r = runCyclicTest(e, o);
  EXPECT_LE(r.volumeDrift, 1e-10);
  // Two whole cycles: the strain is back at zero; the log strain follows −CSA·sin(2πft) throughout.
  const double elapsed = r.steps * e.timeStep();  // the time step is constant through the test
  EXPECT_NEAR(std::log(e.cell().h()(2, 2) / h0), -o.csa * std::sin(2 * M_PI * kF * elapsed), 1e-12);
  EXPECT_NEAR(std::log(e.cell().h()(0, 0) / x0), 0.5 * o.csa * std::sin(2 * M_PI * kF * elapsed), 1e-12);
  EXPECT_EQ(r.cycles.size(), 2u);
  EXPECT_GT(r.cycles[0].qMax, 0.0);
  EXPECT_LT(r.cycles[0].qMin, 0.0);
}

TEST(CyclicTest, LooseSampleLiquefiesWithFallingPressure) {
  const CyclicTestResult r = cyclic(0.62, 0.002);
  ASSERT_TRUE(r.byDegradation.met) << r.stopReason;
  EXPECT_TRUE(r.byPressure.met);
  EXPECT_GT(r.csr, 0.1);
  for (std::size_t k = 1; k < r.cycles.size(); ++k) EXPECT_LT(r.cycles[k].pEnd, r.cycles[k - 1].pEnd + 0.01 * r.p0);
  EXPECT_LT(r.cycles.back().pEnd, 0.1 * r.p0);
}

TEST(CyclicTest, LargerAmplitudeLiquefiesSooner) {
  const CyclicTestResult small = cyclic(0.62, 0.002), large = cyclic(0.62, 0.004);
  ASSERT_TRUE(small.byDegradation.met && large.byDegradation.met);
  EXPECT_LT(large.byDegradation.cycles, small.byDegradation.cycles);
  EXPECT_GT(large.csr, small.csr);
}

TEST(CyclicTest, DenseSampleLiquefiesLaterThanLooseOne) {
  const CyclicTestResult loose = cyclic(0.64, 0.002), dense = cyclic(0.58, 0.002);
  ASSERT_TRUE(loose.byDegradation.met);
  const double denseCycles = dense.byDegradation.cycles;  // censored at the cap if never met: still later
  EXPECT_GT(denseCycles, loose.byDegradation.cycles);
}

TEST(CyclicTest, SameSampleSameResultBitForBit) {
  const CyclicTestResult a = cyclic(0.62, 0.004, 6), b = cyclic(0.62, 0.004, 6);
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  EXPECT_EQ(std::memcmp(a.cycles.data(), b.cycles.data(), a.cycles.size() * sizeof(CycleRecord)), 0);
  EXPECT_EQ(a.byDegradation.cycles, b.byDegradation.cycles);
}

}  // namespace
}  // namespace sgf

namespace sgf {
namespace {

TEST(CyclicTest, SavedMidTestAndResumedIsBitIdentical) {
  CyclicTestOptions o;
  o.csa = 0.004;
  o.frequency = kF;
  o.cycleCap = 5;
  Engine whole = sample(0.62);
  const CyclicTestResult reference = runCyclicTest(whole, o);

  Engine first = sample(0.62);
  CyclicTriaxialTest test(first, o);
  ASSERT_FALSE(test.advance(3 * reference.steps / 5));  // stop inside a cycle
  std::stringstream engineState, testState;
  first.save(engineState);
  test.save(testState);
  Engine resumedEngine = Engine::load(engineState);
  CyclicTriaxialTest resumed(resumedEngine, testState);
  while (!resumed.advance(1000)) {
  }
  const CyclicTestResult r = resumed.result();
  ASSERT_EQ(r.cycles.size(), reference.cycles.size());
  EXPECT_EQ(std::memcmp(r.cycles.data(), reference.cycles.data(), r.cycles.size() * sizeof(CycleRecord)), 0);
  EXPECT_EQ(r.byDegradation.cycles, reference.byDegradation.cycles);
  EXPECT_EQ(r.byPressure.cycles, reference.byPressure.cycles);
  EXPECT_EQ(r.steps, reference.steps);
  EXPECT_EQ(r.stopReason, reference.stopReason);
}

}  // namespace
}  // namespace sgf

namespace sgf {
namespace {

CyclicTestResult stressControlled(double csr, int cycles) {
  Engine e = sample(0.62);
  CyclicTestOptions o;
  o.control = CyclicControl::Stress;
  o.csr = csr;
  o.frequency = kF;
  o.cycleCap = cycles;
  return runCyclicTest(e, o);
}

TEST(CyclicTest, StressControlFollowsTheTargetAndHigherCsrBuildsPorePressureFaster) {
  const CyclicTestResult low = stressControlled(0.3, 5), high = stressControlled(0.6, 5);
  ASSERT_EQ(low.cycles.size(), 5u);
  ASSERT_FALSE(high.cycles.empty());
  for (const auto* r : {&low, &high}) {
    const double target = (r == &low ? 0.3 : 0.6) * 1e5;
    EXPECT_NEAR(r->cycles[0].qMax, target, 0.02 * target);
    EXPECT_NEAR(r->cycles[0].qMin, -target, 0.03 * target);
    EXPECT_LE(r->volumeDrift, 1e-10);
    EXPECT_LT(r->cycles.back().pEnd, r->p0);
  }
  EXPECT_LT(high.cycles.back().pEnd, low.cycles.back().pEnd);
  EXPECT_GT(high.csa, low.csa);  // a stiffer response is asked for less strain
  EXPECT_NEAR(high.csr, 0.6, 0.012);
}

}  // namespace
}  // namespace sgf
