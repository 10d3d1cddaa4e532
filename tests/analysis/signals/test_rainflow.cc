// Rainflow counting (ASTM E1049-85 three-point method) and the damage equivalent load.
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "DamageEquivalentLoad.h"
#include "Error.h"
#include "Rainflow.h"

namespace sgf {
namespace {

// ASTM E1049-85 §5.4.4 worked example (three-point method; the first and last points are reversals, the
// residue counts as half cycles): [range, count].
const std::vector<double> kAstmSeries{-2, 1, -3, 5, -1, 3, -4, 4, -2};
const std::vector<std::pair<double, double>> kAstmCycles{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};

void expectTable(const std::vector<RainflowCycle>& cycles, const std::vector<std::pair<double, double>>& table) {
  const std::vector<RainflowCycle> agg = aggregateByRange(cycles);
  ASSERT_EQ(agg.size(), table.size());
  for (std::size_t k = 0; k < table.size(); ++k) {
    EXPECT_EQ(agg[k].range, table[k].first) << "row " << k;
    EXPECT_EQ(agg[k].count, table[k].second) << "range " << table[k].first;
  }
}

std::vector<RainflowCycle> online(const std::vector<double>& series) {
  RainflowCounter counter;
  std::vector<RainflowCycle> out;
  for (double x : series)
    for (const RainflowCycle& c : counter.push(x)) out.push_back(c);
  for (const RainflowCycle& c : counter.residue()) out.push_back(c);
  return out;
}

TEST(Rainflow, AstmWorkedExample) {
  expectTable(rainflow(kAstmSeries), kAstmCycles);
  // By hand (ASTM §5.4.4): half 3 (−2,1), half 4 (1,−3), full 4 (−1,3), half 8 (−3,5), then the
  // residue 5,−4,4,−2: half 9, half 8, half 6. Total count 4.
  const std::vector<RainflowCycle> c = rainflow(kAstmSeries);
  ASSERT_EQ(c.size(), 7u);
  EXPECT_EQ(c[2].range, 4);
  EXPECT_EQ(c[2].count, 1.0);
  EXPECT_EQ(c[2].mean, 1.0);  // the full cycle between −1 and 3
  double total = 0;
  for (const RainflowCycle& x : c) total += x.count;
  EXPECT_EQ(total, 4.0);
}

TEST(Rainflow, AstmExamplePaddedWithZerosAddsAFullCycleOfRangeTwo) {
  std::vector<double> padded{0};
  padded.insert(padded.end(), kAstmSeries.begin(), kAstmSeries.end());
  padded.push_back(0);
  auto table = kAstmCycles;
  table.insert(table.begin(), {2, 1.0});
  expectTable(rainflow(padded), table);
}

TEST(Rainflow, OnlineReproducesTheAstmExample) { expectTable(online(kAstmSeries), kAstmCycles); }

TEST(Rainflow, ReversalsKeepEndsCollapsePlateausDropMonotonePoints) {
  EXPECT_EQ(extractReversals(std::vector<double>{0, 1, 1, 2, 2, 1, 0, 0, 3, 3}), (std::vector<double>{0, 2, 0, 3}));
  EXPECT_EQ(extractReversals(std::vector<double>{1, 1, 1}), (std::vector<double>{1}));
  EXPECT_EQ(extractReversals(std::vector<double>{5, 4, 3, 7}), (std::vector<double>{5, 3, 7}));
  EXPECT_TRUE(extractReversals(std::vector<double>{}).empty());
  EXPECT_TRUE(rainflow(std::vector<double>{}).empty());
  EXPECT_TRUE(rainflow(std::vector<double>{2, 2}).empty());
  // A monotone ramp is one half cycle of its whole range.
  const auto ramp = rainflow(std::vector<double>{0, 1, 2, 3});
  ASSERT_EQ(ramp.size(), 1u);
  EXPECT_EQ(ramp[0].range, 3);
  EXPECT_EQ(ramp[0].count, 0.5);
  EXPECT_EQ(ramp[0].mean, 1.5);
}

TEST(Rainflow, NonFiniteSampleIsANumericalError) {
  try {
    rainflow(std::vector<double>{0, NAN, 1});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Numerical);
  }
  RainflowCounter counter;
  EXPECT_THROW(counter.push(INFINITY), Error);
}

TEST(Rainflow, OnlineReportsACycleAsSoonAsItCloses) {
  // 0, 2, 1 then rising: the range (2, 1) closes once the rise from 1 reaches 1, i.e. at 2.5 here,
  // before the series' next reversal is known.
  RainflowCounter counter;
  EXPECT_TRUE(counter.push(0).empty());
  EXPECT_TRUE(counter.push(2).empty());
  EXPECT_TRUE(counter.push(1).empty());
  const auto closed = counter.push(2.5);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].range, 1);
  EXPECT_EQ(closed[0].mean, 1.5);
  EXPECT_EQ(closed[0].count, 1.0);
  EXPECT_TRUE(counter.push(3).empty());
  EXPECT_EQ(counter.countedCycles(), 1.0);
  const auto res = counter.residue();
  ASSERT_EQ(res.size(), 1u);
  EXPECT_EQ(res[0].range, 3);  // half cycle 0 → 3
  EXPECT_EQ(res[0].count, 0.5);
  EXPECT_EQ(counter.samples(), 5u);
  counter.reset();
  EXPECT_TRUE(counter.residue().empty());
}

TEST(Rainflow, OnlinePlusResidueEqualsOfflineOnRandomSeries) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20240610);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = trial < 5 ? static_cast<std::size_t>(trial) : 1 + gsl_rng_uniform_int(rng, 3000);
    std::vector<double> series(n);
    for (std::size_t k = 0; k < n; ++k) {
      switch (trial % 3) {
        case 0: series[k] = gsl_ran_gaussian(rng, 1.0); break;
        case 1: series[k] = static_cast<double>(gsl_rng_uniform_int(rng, 5));  break;  // plateaus, ties X = Y
        default: series[k] = (k ? series[k - 1] : 0.0) + gsl_ran_gaussian(rng, 1.0);  // random walk
      }
    }
    const std::vector<RainflowCycle> off = rainflow(series);
    const std::vector<RainflowCycle> on = online(series);
    ASSERT_EQ(on.size(), off.size()) << "trial " << trial;
    for (std::size_t k = 0; k < off.size(); ++k) {
      EXPECT_EQ(on[k].range, off[k].range);
      EXPECT_EQ(on[k].mean, off[k].mean);
      EXPECT_EQ(on[k].count, off[k].count);
    }
    // Rainflow conserves the reversals: the counts add up to half the number of ranges between them.
    double total = 0;
    for (const RainflowCycle& c : off) total += c.count;
    const std::size_t r = extractReversals(series).size();
    EXPECT_EQ(total, r > 0 ? 0.5 * static_cast<double>(r - 1) : 0.0);
  }
  gsl_rng_free(rng);
}

TEST(DamageEquivalentLoad, PureSineIsTwiceTheAmplitudeTimesTheCycleRatioToTheOneOverM) {
  const double amplitude = 1.5;
  const int perCycle = 64, cycles = 1000;
  std::vector<double> series;
  for (int j = 0; j <= perCycle * cycles; ++j)  // starts and ends on a peak
    series.push_back(amplitude * std::cos(2 * std::numbers::pi * (j % perCycle) / perCycle));
  const DelOptions paper;  // m = 4, N_eq = 2e8
  EXPECT_DOUBLE_EQ(damageEquivalentLoad(std::span<const double>(series), paper),
                   2 * amplitude * std::pow(cycles / 2e8, 1.0 / 4));
  const DelOptions other{3.0, 1e6};
  EXPECT_DOUBLE_EQ(damageEquivalentLoad(std::span<const double>(series), other),
                   2 * amplitude * std::pow(cycles / 1e6, 1.0 / 3));
}

TEST(DamageEquivalentLoad, AstmExampleByHand) {
  // Σ n S^4 = 0.5·3⁴ + 1.5·4⁴ + 0.5·6⁴ + 1·8⁴ + 0.5·9⁴ = 8449.
  const auto cycles = rainflow(kAstmSeries);
  EXPECT_DOUBLE_EQ(damageEquivalentLoad(std::span<const RainflowCycle>(cycles)), std::pow(8449 / 2e8, 0.25));
  EXPECT_EQ(damageEquivalentLoad(std::span<const RainflowCycle>()), 0.0);
  try {
    damageEquivalentLoad(std::span<const RainflowCycle>(cycles), DelOptions{0.0, 2e8});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
  EXPECT_THROW(damageEquivalentLoad(std::span<const RainflowCycle>(cycles), DelOptions{4.0, -1.0}), Error);
}

}  // namespace
}  // namespace sgf
