// The regression tier: a cyclic test on the shipped packing tests/data/packing-500.txt
// (500 grains, kept as it is) with the fixed law of tests/data/regression-500.yaml, checked against
// reference values recorded once (g++ 12, x86-64, -O2 Release, 2026-12) within a stated tolerance.
//
// Not a bit-equality test: bit-equality holds for one binary on one instruction set (core/README.md §6), and
// another compiler, flag or CPU changes the round-off, from which the trajectory diverges slowly (a
// granular packing is chaotic). The tolerance is set from that divergence: perturbing every centre by
// a relative 1e-14 (round-off size) moved q_max by at most 0.05 % in cycle 1 and 1.2 kPa (about 1 % of
// q_max,1) in later cycles, and N_U by at most 0.06 cycles. The test allows about three times that:
//   |q_max,k − ref_k| ≤ 3 % of ref_1 in each of the first 5 cycles, |N_U − ref| ≤ 0.25 cycles,
//   p after the constant-volume re-stabilisation within 0.1 %.
// A change of the method (law, integrator, criteria) moves these by far more. To re-record after an
// intended change: `sgf-mc triaxial tests/data/regression-500.yaml --json` and copy N_U, qmax_per_cycle_Pa
// and after.p_Pa here, saying why in the commit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "Campaign.h"
#include "RealizationTask.h"

namespace sgf {
namespace {

constexpr double kRefNu = 4.944262266405095;
const std::vector<double> kRefQMax = {108600.7, 79047.1, 52930.2, 21492.1, 4481.9};  // [Pa], cycles 1–5
constexpr double kRefPressureAfter = 97141.93768644716;                             // [Pa]
constexpr double kRefVoidRatio = 0.6075104481764488;                                // of the file

TEST(RegressionPacking, CyclicTestOnTheShippedPackingMatchesTheReference) {
  const CampaignSpec spec = loadCampaign(SGF_SOURCE_DIR "/tests/data/regression-500.yaml");
  ASSERT_EQ(spec.sample.packings.size(), 1u);
  EXPECT_EQ(spec.sample.packings[0].particles, 500u);
  EXPECT_NEAR(spec.sample.packings[0].voidRatio, kRefVoidRatio, 1e-12);  // geometry only: exact up to round-off

  RealizationTask run(spec, TaskKey{0, 0, 0, {}});
  while (!run.advance(1u << 16)) {
  }
  const RealizationResult& r = run.result();
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  const ConsolidationResult& c = r.consolidation;
  EXPECT_TRUE(c.asIs);
  EXPECT_TRUE(c.settled);
  EXPECT_NEAR(c.voidRatioBefore, kRefVoidRatio, 1e-12);
  EXPECT_EQ(c.voidRatio, c.voidRatioBefore);  // constant volume
  EXPECT_NEAR(c.pressure, kRefPressureAfter, 1e-3 * kRefPressureAfter);
  EXPECT_GT(c.coordinationBefore, 4);

  ASSERT_EQ(r.tests.size(), 1u);
  const CyclicTestResult& t = r.tests[0].result;
  ASSERT_TRUE(r.tests[0].failure.empty()) << r.tests[0].failure;
  ASSERT_GE(t.cycles.size(), kRefQMax.size());
  for (std::size_t k = 0; k < kRefQMax.size(); ++k)
    EXPECT_NEAR(t.cycles[k].qMax, kRefQMax[k], 0.03 * kRefQMax[0]) << "cycle " << k + 1;
  EXPECT_TRUE(t.byDegradation.met);
  EXPECT_NEAR(t.byDegradation.cycles, kRefNu, 0.25);
}

}  // namespace
}  // namespace sgf
