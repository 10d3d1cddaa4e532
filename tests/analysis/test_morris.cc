// Known answers for the Morris design and elementary-effects analysis (analysis/README.md §7): the structure of
// Morris's B* trajectories, Campolongo's distance and selection on hand-sized cases, exact indices of a
// linear model, and the closed-form μ* of Sobol's g-function.
#include <gtest/gtest.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "Error.h"
#include "MorrisAnalysis.h"
#include "MorrisDesign.h"
#include "RandomStream.h"

namespace sgf {
namespace {

// The paper's five contact parameters (analysis/README.md §7), stiffness on a log scale.
std::vector<MorrisParameter> paperParameters() {
  return {{"k", 1e7, 5e7, true}, {"mu_deg", 10, 35}, {"eta_r", 0, 0.4}, {"alpha_r", 0, 3}, {"nu", 0.15, 0.3}};
}

TEST(MorrisDesign, TrajectoriesFollowMorrisConstruction) {
  MorrisSettings s;
  s.trajectories = 50;
  s.levels = 6;
  s.seed = 7;
  const MorrisDesign d(paperParameters(), s);
  const int p = 5, l = 6;
  EXPECT_DOUBLE_EQ(d.delta(), 0.6);  // 6 / (2·5)
  ASSERT_EQ(d.points().size(), 50u * (p + 1));
  std::set<std::vector<int>> orders;
  int ups = 0, downs = 0;
  for (int t = 0; t < 50; ++t) {
    std::vector<int> changedCount(p, 0), order;
    for (int st = 0; st <= p; ++st) {
      const MorrisPoint& pt = d.point(t, st);
      EXPECT_EQ(pt.trajectory, t);
      EXPECT_EQ(pt.step, st);
      for (int j = 0; j < p; ++j) {
        // On the grid {0, 1/5, ..., 1}, inside the unit cube.
        ASSERT_GE(pt.level[j], 0);
        ASSERT_LE(pt.level[j], l - 1);
        EXPECT_EQ(pt.unit[j], pt.level[j] / 5.0);
        const MorrisParameter& par = d.parameters()[j];
        if (par.logScale) {
          EXPECT_NEAR(std::log(pt.value[j]), std::log(1e7) + pt.unit[j] * std::log(5.0), 1e-12);
        } else {
          EXPECT_NEAR(pt.value[j], par.lo + pt.unit[j] * (par.hi - par.lo), 1e-12 * (par.hi - par.lo));
        }
        if (pt.level[j] == 0) {
          EXPECT_EQ(pt.value[j], par.lo);
        }
        if (pt.level[j] == l - 1) {
          EXPECT_EQ(pt.value[j], par.hi);
        }
      }
      if (st == 0) {
        EXPECT_EQ(pt.changed, -1);
        EXPECT_EQ(pt.sign, 0);
        continue;
      }
      // Exactly one parameter moves, by ±Δ = ±3 grid steps, in the recorded direction.
      const MorrisPoint& prev = d.point(t, st - 1);
      int moved = 0;
      for (int j = 0; j < p; ++j)
        if (pt.level[j] != prev.level[j]) {
          ++moved;
          EXPECT_EQ(j, pt.changed);
          EXPECT_EQ(pt.level[j] - prev.level[j], 3 * pt.sign);
          EXPECT_NEAR(std::fabs(pt.unit[j] - prev.unit[j]), 0.6, 1e-15);
        }
      EXPECT_EQ(moved, 1);
      ++changedCount[pt.changed];
      order.push_back(pt.changed);
      (pt.sign > 0 ? ups : downs)++;
    }
    for (int j = 0; j < p; ++j) EXPECT_EQ(changedCount[j], 1);  // every parameter exactly once
    // Start x* on {0, 0.2, 0.4} (x* + Δ ≤ 1): the lower of a parameter's two levels.
    for (int j = 0; j < p; ++j) {
      const int a = d.point(t, 0).level[j], b = d.point(t, p).level[j];
      EXPECT_LE(std::min(a, b), 2);
      EXPECT_EQ(std::abs(a - b), 3);
    }
    orders.insert(order);
  }
  // Random directions and orders: both signs occur, and the orders are not all the same (120 possible).
  EXPECT_GT(ups, 50);
  EXPECT_GT(downs, 50);
  EXPECT_GT(orders.size(), 20u);
  EXPECT_NEAR(MorrisDesign(paperParameters(), {10, 4, 1}).delta(), 2.0 / 3.0, 1e-15);
}

TEST(MorrisDesign, DeterministicFromSeed) {
  MorrisSettings s;
  s.trajectories = 8;
  s.seed = 42;
  const MorrisDesign a(paperParameters(), s), b(paperParameters(), s);
  s.seed = 43;
  const MorrisDesign c(paperParameters(), s);
  bool differs = false;
  for (std::size_t i = 0; i < a.points().size(); ++i) {
    EXPECT_EQ(a.points()[i].level, b.points()[i].level);
    EXPECT_EQ(std::memcmp(a.points()[i].value.data(), b.points()[i].value.data(), 5 * sizeof(double)), 0);
    differs = differs || a.points()[i].level != c.points()[i].level;
  }
  EXPECT_TRUE(differs);
}

TEST(MorrisDesign, RejectsBadInput) {
  EXPECT_THROW(MorrisDesign({}, {}), Error);
  EXPECT_THROW(MorrisDesign(paperParameters(), {10, 5, 0}), Error);  // odd levels
  EXPECT_THROW(MorrisDesign({{"x", 1, 1}}, {}), Error);
  EXPECT_THROW(MorrisDesign({{"x", 0, 1, true}}, {}), Error);  // log scale needs lo > 0
  MorrisSettings s;
  s.trajectories = 10;
  s.selection = TrajectorySelection::Campolongo;
  s.candidates = 5;
  EXPECT_THROW(MorrisDesign(paperParameters(), s), Error);
}

TEST(Campolongo, DistanceByHand) {
  // One parameter: a = {0, 0.6}, b = {0.4, 1}: |0−0.4| + |0−1| + |0.6−0.4| + |0.6−1| = 2.
  EXPECT_NEAR(trajectoryDistance({{0}, {0.6}}, {{0.4}, {1.0}}), 2.0, 1e-15);
  // Two parameters, a trajectory with itself: ordered pairs of its 3 points, sides 0.6, 0.6 and 0.6·√2.
  const std::vector<std::vector<double>> a{{0, 0}, {0.6, 0}, {0.6, 0.6}};
  EXPECT_NEAR(trajectoryDistance(a, a), 2 * (0.6 + 0.6 + 0.6 * std::sqrt(2.0)), 1e-14);
}

TEST(Campolongo, SelectionOnALine) {
  // Six "trajectories" at positions x on a line, d = |x_a − x_b|. For k chosen, Σ_pairs d² = kΣx² − (Σx)²:
  // r = 2 takes the ends {0, 20} (400); r = 3 adds the point farthest from their middle 10 without repeating,
  // x = 1 (1 + 361 + 400 = 762, against 728 for x = 2 and 602 for x = 11); r = 4: {0, 1, 2, 20} gives
  // 4·405 − 23² = 1091 (against 1064 for {0, 1, 11, 20} and 1043 for {0, 1, 10, 20}).
  const std::vector<double> x{0, 1, 2, 10, 11, 20};
  std::vector<double> dist(36);
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) dist[a * 6 + b] = std::fabs(x[a] - x[b]);
  for (CampolongoMethod m : {CampolongoMethod::BruteForce, CampolongoMethod::Local, CampolongoMethod::Auto}) {
    EXPECT_EQ(selectTrajectories(dist, 2, m), (std::vector<int>{0, 5}));
    EXPECT_EQ(selectTrajectories(dist, 3, m), (std::vector<int>{0, 1, 5}));
    EXPECT_EQ(selectTrajectories(dist, 4, m), (std::vector<int>{0, 1, 2, 5}));
  }
  EXPECT_NEAR(trajectorySpread(dist, {0, 1, 5}), std::sqrt(762.0), 1e-12);
  EXPECT_NEAR(trajectorySpread(dist, {0, 1, 2, 5}), std::sqrt(1091.0), 1e-12);
}

TEST(Campolongo, OptimisedDesignsSpreadMore) {
  // Random keeps the first r of the same candidate stream, so the optimised spread can only be larger.
  MorrisSettings s;
  s.trajectories = 4;
  s.seed = 3;
  s.selection = TrajectorySelection::Campolongo;
  s.candidates = 14;  // C(14, 4) = 1001 subsets: exact
  s.method = CampolongoMethod::BruteForce;
  const MorrisDesign exact(paperParameters(), s);
  s.method = CampolongoMethod::Local;
  const MorrisDesign local(paperParameters(), s);
  s.selection = TrajectorySelection::Random;
  const MorrisDesign random(paperParameters(), s);
  EXPECT_GE(exact.spread(), local.spread() - 1e-12);
  EXPECT_GE(local.spread(), 0.97 * exact.spread());
  EXPECT_GT(exact.spread(), random.spread());
  EXPECT_EQ(random.selected(), (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(exact.selected().size(), 4u);

  // The paper's size, r = 50 of N = 500 (local method; C(500, 50) is out of reach).
  s.selection = TrajectorySelection::Campolongo;
  s.method = CampolongoMethod::Auto;
  s.trajectories = 50;
  s.candidates = 500;
  const MorrisDesign big(paperParameters(), s);
  s.selection = TrajectorySelection::Random;
  const MorrisDesign plain(paperParameters(), s);
  EXPECT_GT(big.spread(), 1.05 * plain.spread());
  EXPECT_EQ(big.points().size(), 300u);
  for (std::size_t k = 1; k < big.selected().size(); ++k) EXPECT_LT(big.selected()[k - 1], big.selected()[k]);
}

// y = Σ c_i x_i over the linear parameters plus c_k ln k: EE in unit-cube coordinates is the constant
// c_i (hi − lo) (and c_k ln(hi/lo) for log-scaled k), so μ = EE, μ* = |EE|, σ = 0 and a degenerate CI.
const double kC[5] = {2, -0.3, 5, 0.7, -4};
double linearModel(const std::vector<double>& v) {
  return kC[0] * std::log(v[0]) + kC[1] * v[1] + kC[2] * v[2] + kC[3] * v[3] + kC[4] * v[4];
}
const double kExactEE[5] = {2 * std::log(5.0), -0.3 * 25, 5 * 0.4, 0.7 * 3, -4 * 0.15};

TEST(MorrisAnalysis, LinearModelExact) {
  MorrisSettings s;
  s.trajectories = 30;
  s.seed = 11;
  const MorrisDesign d(paperParameters(), s);
  std::vector<std::vector<double>> y;
  for (const MorrisPoint& pt : d.points()) y.push_back({linearModel(pt.value), -3 * linearModel(pt.value)});
  const MorrisAnalysis a(d, y);
  ASSERT_EQ(a.outputCount(), 2);
  for (int j = 0; j < 5; ++j) {
    for (int k = 0; k < 2; ++k) {
      const double ee = (k == 0 ? 1 : -3) * kExactEE[j];
      const MorrisEffects& e = a.effects(k, j);
      const double tol = 1e-9 * std::fabs(ee);
      EXPECT_NEAR(e.mu, ee, tol);
      EXPECT_NEAR(e.muStar, std::fabs(ee), tol);
      EXPECT_NEAR(e.sigma, 0, tol);
      EXPECT_NEAR(e.muStarLow, std::fabs(ee), tol);
      EXPECT_NEAR(e.muStarHigh, std::fabs(ee), tol);
      EXPECT_NEAR(e.muStarConf, 0, tol);
      EXPECT_EQ(e.used, 30);
      EXPECT_EQ(e.lost, 0);
    }
  }
  // |EE| = 3.22, 7.5, 2, 2.1, 0.6: μ first, then k, α_r, η_r, υ.
  EXPECT_EQ(a.ranking(0), (std::vector<int>{1, 0, 3, 2, 4}));
  EXPECT_EQ(a.ranking(1), (std::vector<int>{1, 0, 3, 2, 4}));
}

TEST(MorrisAnalysis, MissingOutputsLoseTheirEffects) {
  MorrisSettings s;
  s.trajectories = 20;
  s.seed = 5;
  const MorrisDesign d(paperParameters(), s);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> y;
  for (const MorrisPoint& pt : d.points()) y.push_back({linearModel(pt.value), linearModel(pt.value), nan});
  // Output 0: trajectory 0 loses its base point (1 effect: step 1) and step 2 (2 effects: steps 2 and 3);
  // trajectory 3 loses its last point (1 effect: step 5). Output 1: complete. Output 2: nothing at all.
  y[0][0] = nan;
  y[2][0] = nan;
  y[3 * 6 + 5][0] = std::numeric_limits<double>::infinity();
  std::vector<int> lostExpected(5, 0);
  for (const MorrisPoint* pt : {&d.point(0, 1), &d.point(0, 2), &d.point(0, 3), &d.point(3, 5)})
    ++lostExpected[pt->changed];
  const MorrisAnalysis a(d, y);
  int lostTotal = 0;
  for (int j = 0; j < 5; ++j) {
    const MorrisEffects& e = a.effects(0, j);
    EXPECT_EQ(e.lost, lostExpected[j]) << j;
    EXPECT_EQ(e.used, 20 - lostExpected[j]);
    EXPECT_EQ(a.elementaryEffects(0, j).size(), static_cast<std::size_t>(e.used));
    EXPECT_NEAR(e.muStar, std::fabs(kExactEE[j]), 1e-9 * std::fabs(kExactEE[j]));
    lostTotal += e.lost;
    EXPECT_EQ(a.effects(1, j).lost, 0);
    EXPECT_EQ(a.effects(1, j).used, 20);
    EXPECT_EQ(a.effects(2, j).used, 0);
    EXPECT_EQ(a.effects(2, j).lost, 20);
    EXPECT_TRUE(std::isnan(a.effects(2, j).muStar));
  }
  EXPECT_EQ(lostTotal, 4);
  EXPECT_EQ(a.ranking(2), (std::vector<int>{0, 1, 2, 3, 4}));  // nothing known: index order
  EXPECT_THROW(MorrisAnalysis(d, std::vector<double>(5, 1.0)), Error);
}

// Sobol's g-function g(x) = Π (|4x_i − 2| + a_i)/(1 + a_i) on the unit cube. On Morris's grid every
// coordinate other than the one moved sits at any of the l levels with equal probability, independently, so
// E[g_j] = (E|4x−2| + a_j)/(1 + a_j), and the moved one changes |Δg_i| on average by m_l/(1 + a_i):
//   l = 4 (Δ = 2/3, starts 0, 1/3): |Δg_i| = (4/3)/(1+a_i) always, E|4x−2| = 4/3, so
//          μ*_i = 2/(1+a_i) · Π_{j≠i} (4/3 + a_j)/(1+a_j);
//   l = 6 (Δ = 0.6, starts 0, 0.2, 0.4): |Δ(|4x−2|)| = 1.6, 0, 1.6, E|4x−2| = 7.2/6 = 1.2, so
//          μ*_i = (16/9)/(1+a_i) · Π_{j≠i} (1.2 + a_j)/(1+a_j).
double gFunction(const std::vector<double>& u, const std::vector<double>& a) {
  double g = 1;
  for (std::size_t i = 0; i < u.size(); ++i) g *= (std::fabs(4 * u[i] - 2) + a[i]) / (1 + a[i]);
  return g;
}

TEST(MorrisAnalysis, SobolGFunction) {
  const std::vector<double> a{0, 1, 4.5, 9, 99, 99};
  std::vector<MorrisParameter> par;
  for (int i = 0; i < 6; ++i) par.push_back({"x" + std::to_string(i), 0, 1});
  for (int l : {4, 6}) {
    MorrisSettings s;
    s.trajectories = 1000;
    s.levels = l;
    s.seed = 2024;
    const MorrisDesign d(par, s);
    std::vector<double> y;
    for (const MorrisPoint& pt : d.points()) y.push_back(gFunction(pt.unit, a));
    MorrisAnalysisSettings as;
    as.resamples = 200;
    as.seed = 9;
    const MorrisAnalysis m(d, y, as);
    const double mean = l == 4 ? 4.0 / 3.0 : 1.2, jump = l == 4 ? 2.0 : 16.0 / 9.0;
    for (int i = 0; i < 6; ++i) {
      double exact = jump / (1 + a[i]);
      for (int j = 0; j < 6; ++j)
        if (j != i) exact *= (mean + a[j]) / (1 + a[j]);
      const MorrisEffects& e = m.effects(0, i);
      const double sdBoot = e.muStarConf / 1.959963984540054;
      EXPECT_NEAR(e.muStar, exact, 4 * sdBoot) << "l " << l << " x" << i;
      EXPECT_LT(e.muStarLow, e.muStar);
      EXPECT_GT(e.muStarHigh, e.muStar);
      // Percentile and normal-approximation intervals agree for a mean of 1000 effects.
      EXPECT_NEAR((e.muStarHigh - e.muStarLow) / 2, e.muStarConf, 0.25 * e.muStarConf);
      EXPECT_NEAR(e.mu, 0, 4 * e.sigma / std::sqrt(e.used));  // ups and downs cancel
    }
    const std::vector<int> rank = m.ranking(0);
    EXPECT_EQ(std::vector<int>(rank.begin(), rank.begin() + 4), (std::vector<int>{0, 1, 2, 3}));
    EXPECT_LT(m.effects(0, 4).muStar, 0.05 * m.effects(0, 0).muStar);
    EXPECT_LT(m.effects(0, 5).muStar, 0.05 * m.effects(0, 0).muStar);
  }
}

TEST(MorrisAnalysis, BootstrapDeterministicFromSeed) {
  const std::vector<double> a{0, 1, 4.5};
  std::vector<MorrisParameter> par{{"x0", 0, 1}, {"x1", 0, 1}, {"x2", 0, 1}};
  const MorrisDesign d(par, {40, 4, 1});
  std::vector<double> y;
  for (const MorrisPoint& pt : d.points()) y.push_back(gFunction(pt.unit, a));
  MorrisAnalysisSettings s;
  s.seed = 1;
  const MorrisAnalysis m1(d, y, s), m2(d, y, s);
  s.seed = 2;
  const MorrisAnalysis m3(d, y, s);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m1.effects(0, i).muStarConf, m2.effects(0, i).muStarConf);
    EXPECT_EQ(m1.effects(0, i).muStarLow, m2.effects(0, i).muStarLow);
    EXPECT_NE(m1.effects(0, i).muStarConf, m3.effects(0, i).muStarConf);
    EXPECT_EQ(m1.effects(0, i).muStar, m3.effects(0, i).muStar);  // the estimate itself has no randomness
  }
}

// The bootstrap of μ*, written out: B resamples of the |EE| drawn from the (output, parameter)'s own
// stream, each resample's μ* its plain sum over n; the interval the type-7 quantiles at (1 ∓ c)/2 of
// the replicates, the half-width z_{(1+c)/2} times their standard deviation. Bit for bit.
TEST(MorrisAnalysis, BootstrapIsThePlainMeanOfResamplesFromItsOwnStream) {
  const std::vector<double> a{0, 1, 4.5};
  std::vector<MorrisParameter> par{{"x0", 0, 1}, {"x1", 0, 1}, {"x2", 0, 1}};
  const MorrisDesign d(par, {12, 4, 3});
  std::vector<double> y;
  for (const MorrisPoint& pt : d.points()) y.push_back(gFunction(pt.unit, a));
  for (const double level : {0.95, 0.9, 0.683}) {
    MorrisAnalysisSettings s;
    s.seed = 0x9e3779b97f4a7c15ull;  // above 2^32: the stream folds it
    s.resamples = 300;
    s.confidenceLevel = level;
    const MorrisAnalysis m(d, y, s);
    for (int j = 0; j < 3; ++j) {
      std::vector<double> abs = m.elementaryEffects(0, j);
      ASSERT_GE(abs.size(), 2u);
      for (double& v : abs) v = std::fabs(v);
      const RandomStream rng(streamSeed(s.seed, stream::kMorrisBootstrap, 0.0, static_cast<std::uint64_t>(j)));
      const int n = static_cast<int>(abs.size());
      std::vector<double> boot(s.resamples);
      for (double& b : boot) {
        double sum = 0;
        for (int k = 0; k < n; ++k) sum += abs[gsl_rng_uniform_int(rng.get(), n)];
        b = sum / n;
      }
      const double z = gsl_cdf_ugaussian_Pinv(0.5 + level / 2);
      const double conf = z * gsl_stats_sd(boot.data(), 1, boot.size());
      std::sort(boot.begin(), boot.end());
      const double tail = (1 - level) / 2;
      const MorrisEffects& e = m.effects(0, j);
      EXPECT_EQ(e.muStarConf, conf) << level << " " << j;
      EXPECT_EQ(e.muStarLow, gsl_stats_quantile_from_sorted_data(boot.data(), 1, boot.size(), tail)) << level << " " << j;
      EXPECT_EQ(e.muStarHigh, gsl_stats_quantile_from_sorted_data(boot.data(), 1, boot.size(), 1 - tail)) << level;
      EXPECT_LT(e.muStarLow, e.muStarHigh);
    }
  }
}

}  // namespace
}  // namespace sgf
