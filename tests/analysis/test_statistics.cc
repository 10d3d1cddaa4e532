// Known answers for the analysis statistics (analysis/README.md §2): descriptive statistics worked out by hand,
// confidence intervals against t tables, the bootstrap against a binomial law, the log-normal MLE in
// closed form, Kaplan–Meier against the Freireich 6-MP data, normality tests against published values
// and scipy 1.10 (which wraps Royston's AS R94 Fortran in single precision, hence the tolerances),
// their size under H0 and power against the exponential, and the histogram bin rules.
#include <gtest/gtest.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>

#include "Error.h"
#include "Histogram.h"
#include "Normality.h"
#include "Statistics.h"

namespace sgf {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- descriptive statistics

TEST(Summary, HandComputedSample) {
  // x = 2 4 4 4 5 5 7 9: mean 5; deviations −3 −1 −1 −1 0 0 2 4;
  // Σd² = 32 → m2 = 4, s² = 32/7;  Σd³ = −27 −3 + 8 + 64 = 42 → m3 = 5.25;  Σd⁴ = 81 + 3 + 16 + 256 = 356 → m4 = 44.5.
  const Summary s = summarize({9, 4, 2, 5, 4, 7, 4, 5});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7), 1e-14);
  EXPECT_NEAR(s.cov, std::sqrt(32.0 / 7) / 5, 1e-14);
  EXPECT_NEAR(s.sem, std::sqrt(32.0 / 7) / std::sqrt(8.0), 1e-14);
  EXPECT_EQ(s.min, 2);
  EXPECT_EQ(s.max, 9);
  // Type 7: position p·(n−1) in the sorted sample 2 4 4 4 5 5 7 9 (0-based).
  EXPECT_DOUBLE_EQ(s.median, 4.5);  // position 3.5: (4 + 5)/2
  EXPECT_DOUBLE_EQ(s.q1, 4.0);      // position 1.75: 4 + 0.75·(4 − 4)
  EXPECT_DOUBLE_EQ(s.q3, 5.5);      // position 5.25: 5 + 0.25·(7 − 5)
  EXPECT_NEAR(s.skewness, 5.25 / 8, 1e-14);                                  // g1 = m3/m2^1.5 = 0.65625
  EXPECT_NEAR(s.skewnessAdjusted, 0.65625 * std::sqrt(56.0) / 6, 1e-14);     // G1 = 0.818488...
  EXPECT_NEAR(s.kurtosis, 44.5 / 16 - 3, 1e-14);                             // g2 = −0.21875
  EXPECT_NEAR(s.kurtosisAdjusted, (9 * -0.21875 + 6) * 7 / 30.0, 1e-14);     // G2 = 0.940625
}

TEST(Summary, MatchesScipyOnALongTailedSample) {
  // scipy.stats.skew / kurtosis (bias True and False), numpy mean / std(ddof=1) / percentile.
  const Summary s = summarize({23, 31, 18, 45, 27, 60, 38, 29, 21, 95, 33, 41, 26, 52, 19, 36, 74, 30, 24, 48});
  EXPECT_DOUBLE_EQ(s.mean, 38.5);
  EXPECT_NEAR(s.sd, 19.6509006088, 1e-9);
  EXPECT_DOUBLE_EQ(s.median, 32);
  EXPECT_DOUBLE_EQ(s.q1, 25.5);
  EXPECT_DOUBLE_EQ(s.q3, 45.75);
  EXPECT_NEAR(s.skewness, 1.45832887349, 1e-10);
  EXPECT_NEAR(s.skewnessAdjusted, 1.57933684634, 1e-10);
  EXPECT_NEAR(s.kurtosis, 1.68567106041, 1e-10);
  EXPECT_NEAR(s.kurtosisAdjusted, 2.57053187289, 1e-10);
}

TEST(Summary, DegenerateSamplesGiveNaNNotErrors) {
  const Summary empty = summarize({});
  EXPECT_EQ(empty.n, 0u);
  EXPECT_TRUE(std::isnan(empty.mean));
  const Summary one = summarize({3});
  EXPECT_EQ(one.mean, 3);
  EXPECT_EQ(one.median, 3);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(one.skewnessAdjusted));
  const Summary flat = summarize({2, 2, 2, 2, 2});
  EXPECT_EQ(flat.sd, 0);
  EXPECT_EQ(flat.cov, 0);
  EXPECT_TRUE(std::isnan(flat.skewness));
  EXPECT_TRUE(std::isnan(flat.kurtosisAdjusted));
  EXPECT_THROW(summarize({1, kNaN}), Error);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4);
}

TEST(MeanConfidenceInterval, StudentT) {
  // n = 8, s = √(32/7); t_{0.975, 7} = 2.364624251 (t tables; scipy.stats.t.ppf(0.975, 7)).
  const Interval ci = meanConfidenceInterval({2, 4, 4, 4, 5, 5, 7, 9});
  const double half = 2.3646242510 * std::sqrt(32.0 / 7) / std::sqrt(8.0);
  EXPECT_DOUBLE_EQ(ci.estimate, 5);
  EXPECT_NEAR(ci.lo, 5 - half, 1e-9);
  EXPECT_NEAR(ci.hi, 5 + half, 1e-9);
  // 90 %: t_{0.95, 7} = 1.894578605.
  const Interval ci90 = meanConfidenceInterval({2, 4, 4, 4, 5, 5, 7, 9}, 0.90);
  EXPECT_NEAR(ci90.hi - 5, 1.894578605 * std::sqrt(32.0 / 7) / std::sqrt(8.0), 1e-8);
  EXPECT_TRUE(std::isnan(meanConfidenceInterval({1}).lo));
  EXPECT_THROW(meanConfidenceInterval({1, 2}, 1.5), Error);
}

TEST(PositiveMeanInterval, CoxLogNormalByHand) {
  // quick's report once printed the t interval −51.1–84.3 for N_U at n = 2. With y = ln x of {3, 12}:
  // ȳ = ln 6, s² = (ln 4)²/2, and Cox's interval exp(ȳ + s²/2 ± t_{0.975,1}·sqrt(s²/2 + s⁴/2)),
  // t_{0.975, 1} = 12.70620474, stays above zero whatever n.
  const std::vector<double> x = {3, 12};
  const double m = std::log(6.0), s2 = std::pow(std::log(4.0), 2) / 2;
  const double se = std::sqrt(s2 / 2 + s2 * s2 / 2);
  const Interval ci = positiveMeanInterval(x);
  EXPECT_DOUBLE_EQ(ci.estimate, 7.5);
  EXPECT_NEAR(ci.lo, std::exp(m + s2 / 2 - 12.70620474 * se), 1e-9 * ci.hi);
  EXPECT_NEAR(ci.hi, std::exp(m + s2 / 2 + 12.70620474 * se), 1e-6 * ci.hi);
  EXPECT_GT(ci.lo, 0);
  EXPECT_LT(meanConfidenceInterval(x).lo, 0);  // the t interval it replaces for positive values
  // A tight log-normal sample: Cox and t agree to first order.
  const std::vector<double> tight = {10, 10.2, 9.9, 10.1, 9.8, 10.0, 10.3, 9.7};
  const Interval a = positiveMeanInterval(tight), b = meanConfidenceInterval(tight);
  EXPECT_NEAR(a.lo, b.lo, 0.01);
  EXPECT_NEAR(a.hi, b.hi, 0.01);
  EXPECT_TRUE(std::isnan(positiveMeanInterval({1}).lo));
  EXPECT_TRUE(std::isnan(positiveMeanInterval({1, -1}).lo));
}

// ---------------------------------------------------------------- bootstrap

TEST(Bootstrap, MeanOfBernoulliSampleFollowsTheBinomial) {
  // 50 zeros and 50 ones: a resample's mean is Binomial(100, ½)/100, sd 0.05. Its 2.5 % and 97.5 %
  // quantiles are 40 and 60 (P(X ≤ 39) = 0.0176, P(X ≤ 40) = 0.0284, symmetric), so the percentile
  // interval is [0.40, 0.60] up to the Monte Carlo error of 4000 resamples.
  std::vector<double> x(100, 0.0);
  std::fill(x.begin() + 50, x.end(), 1.0);
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  const BootstrapInterval b = bootstrapInterval(x, mean, 4000, 0.95, 7);
  EXPECT_DOUBLE_EQ(b.estimate, 0.5);
  EXPECT_EQ(b.resamples, 4000);
  EXPECT_NEAR(b.lo, 0.40, 0.0101);
  EXPECT_NEAR(b.hi, 0.60, 0.0101);
  EXPECT_NEAR(b.standardError, 0.05, 0.003);  // sd of the sd estimate: 0.05/√8000 ≈ 0.0006
  // Deterministic in the seed, and the seed matters.
  const BootstrapInterval again = bootstrapInterval(x, mean, 4000, 0.95, 7);
  EXPECT_EQ(again.lo, b.lo);
  EXPECT_EQ(again.standardError, b.standardError);
  EXPECT_NE(bootstrapInterval(x, mean, 4000, 0.95, 8).standardError, b.standardError);
}

TEST(Bootstrap, AgreesWithTheTIntervalForANormalSampleAndHandlesAnyStatistic) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 11);
  std::vector<double> x(200);
  for (double& v : x) v = 10 + 2 * gsl_ran_ugaussian(rng);
  gsl_rng_free(rng);
  const Interval t = meanConfidenceInterval(x);
  const BootstrapInterval b =
      bootstrapInterval(x, [](const std::vector<double>& v) { return summarize(v).mean; }, 3000, 0.95, 3);
  const double half = 0.5 * (t.hi - t.lo);  // ≈ 1.97·2/√200 ≈ 0.28
  EXPECT_NEAR(b.lo, t.lo, 0.1 * half);
  EXPECT_NEAR(b.hi, t.hi, 0.1 * half);
  // The COV of a constant sample is 0 in every resample.
  const BootstrapInterval c = bootstrapInterval({3, 3, 3}, [](const std::vector<double>& v) { return summarize(v).cov; });
  EXPECT_EQ(c.lo, 0);
  EXPECT_EQ(c.hi, 0);
  // Non-finite replicates are dropped: g1 of a resample with zero spread is NaN.
  const BootstrapInterval g = bootstrapInterval({1, 2, 3}, [](const std::vector<double>& v) { return summarize(v).skewness; }, 500);
  EXPECT_LT(g.resamples, 500);  // 3 of the 27 equally likely resamples are constant
  EXPECT_GT(g.resamples, 400);
  EXPECT_THROW(bootstrapInterval({}, [](const std::vector<double>&) { return 0.0; }), Error);
}

// ---------------------------------------------------------------- log-normal

TEST(LogNormal, ClosedFormOnLogValues) {
  // ln x = −1 0 1 2: μ = 0.5, σ² (divisor n) = (2.25 + 0.25 + 0.25 + 2.25)/4 = 1.25, divisor n−1: 5/3.
  const LogNormalFit f = fitLogNormal({std::exp(-1.0), 1.0, std::exp(1.0), std::exp(2.0)});
  EXPECT_NEAR(f.muLn, 0.5, 1e-14);
  EXPECT_NEAR(f.sigmaLn, std::sqrt(1.25), 1e-14);
  EXPECT_NEAR(f.sigmaLnUnbiased, std::sqrt(5.0 / 3), 1e-14);
  EXPECT_NEAR(f.median, std::exp(0.5), 1e-13);
  EXPECT_NEAR(f.mean, std::exp(0.5 + 0.625), 1e-13);
  EXPECT_NEAR(f.cov, std::sqrt(std::exp(1.25) - 1), 1e-13);
  EXPECT_THROW(fitLogNormal({1, 0, 2}), Error);
  EXPECT_THROW(fitLogNormal({1}), Error);
}

TEST(LogNormal, RecoversParametersOfALargeSample) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 5);
  std::vector<double> x(20000);
  for (double& v : x) v = gsl_ran_lognormal(rng, 3.0, 0.5);
  gsl_rng_free(rng);
  const LogNormalFit f = fitLogNormal(x);
  EXPECT_NEAR(f.muLn, 3.0, 4 * 0.5 / std::sqrt(20000.0));
  EXPECT_NEAR(f.sigmaLn, 0.5, 4 * 0.5 / std::sqrt(40000.0));
  EXPECT_NEAR(f.cov, std::sqrt(std::exp(0.25) - 1), 0.01);  // 0.5334
  EXPECT_NEAR(f.mean / summarize(x).mean, 1.0, 0.01);
}

// ---------------------------------------------------------------- Kaplan–Meier

TEST(KaplanMeier, FreireichSixMPGroup) {
  // Freireich et al. (1963), 6-MP arm, weeks of remission, + censored:
  // 6 6 6 6+ 7 9+ 10 10+ 11+ 13 16 17+ 19+ 20+ 22 23 25+ 32+ 32+ 34+ 35+.
  // The textbook product-limit table: S(6) = 18/21 = 0.857, S(7) = ·16/17 = 0.807, S(10) = ·14/15 = 0.753,
  // S(13) = ·11/12 = 0.690, S(16) = ·10/11 = 0.627, S(22) = ·6/7 = 0.538, S(23) = ·5/6 = 0.448; median 23.
  const std::vector<double> t = {6, 6, 6, 6, 7, 9, 10, 10, 11, 13, 16, 17, 19, 20, 22, 23, 25, 32, 32, 34, 35};
  const std::vector<bool> c = {0, 0, 0, 1, 0, 1, 0, 1, 1, 0, 0, 1, 1, 1, 0, 0, 1, 1, 1, 1, 1};
  const KaplanMeier km = kaplanMeier(t, c);
  EXPECT_EQ(km.n, 21u);
  EXPECT_EQ(km.events, 9u);
  EXPECT_EQ(km.censored, 12u);
  const std::vector<double> times = {6, 7, 10, 13, 16, 22, 23};
  const std::vector<std::size_t> risk = {21, 17, 15, 12, 11, 7, 6}, deaths = {3, 1, 1, 1, 1, 1, 1};
  ASSERT_EQ(km.times, times);
  EXPECT_EQ(km.atRisk, risk);
  EXPECT_EQ(km.eventsAt, deaths);
  double s = 1;
  for (std::size_t j = 0; j < times.size(); ++j) {
    s *= 1 - double(deaths[j]) / double(risk[j]);
    EXPECT_NEAR(km.survival[j], s, 1e-14);
  }
  EXPECT_NEAR(km.survival[6], 0.448, 5e-4);
  EXPECT_TRUE(km.medianReached);
  EXPECT_EQ(km.median, 23);
  EXPECT_EQ(kaplanMeierQuantile(km, 0.25), 13);  // smallest t with S(t) ≤ 0.75: S(10) = 0.753, S(13) = 0.690
}

TEST(KaplanMeier, WithoutCensoringIsTheEmpiricalDistribution) {
  const KaplanMeier even = kaplanMeier({4, 1, 3, 2}, {false, false, false, false});
  EXPECT_NEAR(even.survival[1], 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(even.median, 2.5);  // S = ½ on [2, 3): midpoint, the sample median
  EXPECT_DOUBLE_EQ(kaplanMeier({5, 1, 3}, {false, false, false}).median, 3);
}

TEST(KaplanMeier, CensoredAtTheCycleCap) {
  // N_U of 6 tests, cap 100 cycles: 3 liquefied (20, 40, 100 — at the cap itself), 3 censored at 100.
  // The event at 100 ties with the censorings and comes first: S(20) = 5/6, S(40) = 4/6, S(100) = 4/6·3/4 = ½.
  const KaplanMeier km = kaplanMeier({20, 100, 40, 100, 100, 100}, {false, true, false, true, false, true});
  EXPECT_EQ(km.events, 3u);
  EXPECT_EQ(km.censored, 3u);
  ASSERT_EQ(km.times.size(), 3u);
  EXPECT_EQ(km.atRisk[2], 4u);
  EXPECT_NEAR(km.survival[2], 0.5, 1e-15);
  EXPECT_EQ(km.median, 100);  // S = ½ from the last event on, no later event: the event time itself
  // Most tests censored: the median is not reached, the counts remain.
  const KaplanMeier most = kaplanMeier({20, 100, 100, 100}, {false, true, true, true});
  EXPECT_FALSE(most.medianReached);
  EXPECT_TRUE(std::isnan(most.median));
  EXPECT_EQ(most.censored, 3u);
  const KaplanMeier all = kaplanMeier({100, 100}, {true, true});
  EXPECT_EQ(all.events, 0u);
  EXPECT_TRUE(all.times.empty());
  EXPECT_FALSE(all.medianReached);
  EXPECT_THROW(kaplanMeier({1, 2}, {false}), Error);
}

// ---------------------------------------------------------------- normality tests

struct Reference {
  const char* name;
  std::vector<double> x;
  double w, pw, a2, pa, jb, pjb;
};

// W and p: scipy.stats.shapiro (Royston's swilk.f). A²: scipy.stats.anderson(x, 'norm').statistic;
// the AD p-value is D'Agostino & Stephens' formula evaluated by hand in Python at
// A*² = A²(1 + 0.75/n + 2.25/n²). JB and p: scipy.stats.jarque_bera.
// "weights11" is Shapiro & Wilk's (1965) example of men's weights, for which R's shapiro.test prints
// W = 0.78881, p-value = 0.006704.
const std::vector<Reference>& references() {
  static const std::vector<Reference> r = {
      {"weights11", {148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236},
       0.7888147831, 0.006703833118, 0.9467718796, 0.01045402401, 6.982848237, 0.03045746622},
      {"n4", {2.1, 3.4, 1.9, 5.6}, 0.8760317564, 0.3219645023, kNaN, kNaN, 0.5367078671, 0.7646371025},
      {"n5", {10, 12, 11, 15, 30}, 0.7441324592, 0.02623931877, kNaN, kNaN, 1.45254203, 0.4837093761},
      {"n6", {3.2, 1.1, 4.5, 2.2, 2.9, 3.0}, 0.9654176831, 0.8603597283, kNaN, kNaN, 0.06420358789, 0.968407999},
      {"n12", {12, 15, 9, 20, 35, 11, 14, 18, 13, 16, 22, 50},
       0.7718080878, 0.004558336921, 1.1118330513, 0.003994151845, 7.408266645, 0.02462154706},
      {"nu20", {23, 31, 18, 45, 27, 60, 38, 29, 21, 95, 33, 41, 26, 52, 19, 36, 74, 30, 24, 48},
       0.8524835706, 0.005867976695, 0.9531164819, 0.01272846727, 9.456982781, 0.008839796788},
  };
  return r;
}

TEST(ShapiroWilk, PublishedAndScipyValues) {
  for (const Reference& r : references()) {
    const NormalityTest t = shapiroWilk(r.x);
    EXPECT_TRUE(t.valid) << r.name;
    EXPECT_NEAR(t.statistic, r.w, 2e-6) << r.name;  // scipy's W is single precision
    EXPECT_NEAR(t.pValue, r.pw, 1e-5 + 1e-4 * r.pw) << r.name;
  }
  // Large-sample branch (n ≥ 12) on the exponential's quantiles −ln(1 − (i − ½)/100): scipy W = 0.8291037679,
  // p = 2.156020695e-09.
  std::vector<double> e;
  for (int i = 1; i <= 100; ++i) e.push_back(-std::log(1 - (i - 0.5) / 100));
  const NormalityTest t = shapiroWilk(e);
  EXPECT_NEAR(t.statistic, 0.8291037679, 2e-6);
  EXPECT_NEAR(t.pValue, 2.156020695e-09, 2e-3 * 2.156020695e-09);
  // Log values: scipy on ln(weights11) gives W = 0.8362087011, p = 0.02816569246.
  const NormalityReport rep = normalityOfRawAndLog(references()[0].x);
  EXPECT_TRUE(rep.logApplicable);
  EXPECT_NEAR(rep.log.shapiroWilk.statistic, 0.8362087011, 2e-6);
  EXPECT_NEAR(rep.log.shapiroWilk.pValue, 0.02816569246, 1e-5);
}

TEST(ShapiroWilk, ExactSmallSampleAndDegenerateCases) {
  // n = 3: a = (−√½, 0, √½). For 1 2 4: x̄ = 7/3, Σ(x − x̄)² = 14/3, (√½·(4 − 1))² = 4.5, W = 27/28;
  // p = (6/π)(asin √W − π/3) exactly (Shapiro & Wilk 1965).
  const NormalityTest t = shapiroWilk({1, 2, 4});
  EXPECT_NEAR(t.statistic, 27.0 / 28, 1e-14);
  EXPECT_NEAR(t.pValue, 6 / std::numbers::pi * (std::asin(std::sqrt(27.0 / 28)) - std::numbers::pi / 3), 1e-14);
  EXPECT_NEAR(shapiroWilk({1, 2, 3}).pValue, 1.0, 1e-12);  // equally spaced: W = 1
  EXPECT_NEAR(shapiroWilk({0, 0, 1}).pValue, 0.0, 1e-7);    // W = 3/4, the minimum
  EXPECT_FALSE(shapiroWilk({1, 2}).valid);
  EXPECT_FALSE(shapiroWilk({5, 5, 5, 5}).valid);
  EXPECT_TRUE(std::isnan(shapiroWilk({5, 5, 5, 5}).pValue));
}

std::vector<double> normalScores(int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = gsl_cdf_ugaussian_Pinv((i + 0.5) / n);
  return x;
}

TEST(ShapiroWilk, NormalQuantileSampleIsAlmostPerfect) {
  for (int n : {10, 50, 500, 5000}) {
    const NormalityTest t = shapiroWilk(normalScores(n));
    EXPECT_GT(t.statistic, n >= 50 ? 0.995 : 0.98) << n;
    EXPECT_GT(t.pValue, 0.9) << n;
    EXPECT_LE(t.statistic, 1.0);
  }
  EXPECT_FALSE(shapiroWilk(normalScores(5001)).valid);
}

TEST(AndersonDarling, ScipyStatisticAndDAgostinoStephensPValue) {
  for (const Reference& r : references()) {
    const NormalityTest t = andersonDarling(r.x);
    if (std::isnan(r.a2)) {
      EXPECT_FALSE(t.valid) << r.name;  // n < 8
      continue;
    }
    const double n = r.x.size();
    EXPECT_TRUE(t.valid) << r.name;
    EXPECT_NEAR(t.statistic, r.a2, 1e-9) << r.name;
    EXPECT_NEAR(t.adjustedStatistic, r.a2 * (1 + 0.75 / n + 2.25 / (n * n)), 1e-9) << r.name;
    EXPECT_NEAR(t.pValue, r.pa, 1e-9) << r.name;
  }
  const NormalityTest ideal = andersonDarling(normalScores(200));
  EXPECT_LT(ideal.adjustedStatistic, 0.05);
  EXPECT_GT(ideal.pValue, 0.99);
  EXPECT_FALSE(andersonDarling({1, 2, 3, 4, 5, 6, 7}).valid);  // n < 8
}

TEST(AndersonDarling, PValueAtPublishedCriticalValues) {
  // D'Agostino & Stephens (1986, Table 4.7), normal with estimated mean and variance: A*² = 0.631, 0.752,
  // 0.873, 1.035, 1.159 at the 10, 5, 2.5, 1 and 0.5 % levels. The p-value formula reproduces them.
  const double crit[] = {0.631, 0.752, 0.873, 1.035, 1.159}, level[] = {0.10, 0.05, 0.025, 0.01, 0.005};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(andersonDarlingPValue(crit[k]), level[k], 0.03 * level[k]) << crit[k];
  // The four pieces nearly join at 0.2, 0.34 and 0.6 (their published rounding leaves gaps of a few 1e-3).
  for (double a : {0.2, 0.34, 0.6})
    EXPECT_NEAR(andersonDarlingPValue(a - 1e-12), andersonDarlingPValue(a), 5e-3) << a;
  EXPECT_NEAR(andersonDarlingPValue(0.0), 1 - std::exp(-13.436), 1e-15);
  EXPECT_NEAR(andersonDarlingPValue(0.5), std::exp(0.9177 - 4.279 * 0.5 - 1.38 * 0.25), 1e-15);
  EXPECT_GE(andersonDarlingPValue(1e4), 0.0);
  EXPECT_LT(andersonDarlingPValue(1e4), 1e-150);
}

TEST(JarqueBera, ScipyValues) {
  for (const Reference& r : references()) {
    const NormalityTest t = jarqueBera(r.x);
    EXPECT_NEAR(t.statistic, r.jb, 1e-8 * (1 + r.jb)) << r.name;
    EXPECT_NEAR(t.pValue, r.pjb, 1e-9) << r.name;
    EXPECT_FALSE(t.note.empty());  // n < 100
  }
  // JB p = exp(−JB/2) for χ²(2): checks the hand formula JB = n/6·(g1² + g2²/4) too.
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  const double jb = 8.0 / 6 * (0.65625 * 0.65625 + 0.21875 * 0.21875 / 4);
  EXPECT_NEAR(jarqueBera(x).statistic, jb, 1e-13);
  EXPECT_NEAR(jarqueBera(x).pValue, std::exp(-jb / 2), 1e-13);
}

// Rejections at α = 0.05 among `samples` seeded samples of size n drawn by `draw`.
template <class Draw>
std::array<int, 3> rejections(int samples, int n, unsigned seed, Draw draw) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::array<int, 3> count{0, 0, 0};
  std::vector<double> x(n);
  for (int s = 0; s < samples; ++s) {
    for (double& v : x) v = draw(rng);
    const NormalityTests t = normalityTests(x);
    count[0] += t.shapiroWilk.pValue < 0.05;
    count[1] += t.andersonDarling.pValue < 0.05;
    count[2] += t.jarqueBera.pValue < 0.05;
  }
  gsl_rng_free(rng);
  return count;
}

TEST(NormalityTests, SizeUnderTheNullHypothesis) {
  // 2000 normal samples of n = 20 (the size of one COV level's ensemble): rejections ~ Binomial(2000, 0.05),
  // mean 100, sd 9.7; accept within ±3.1 sd. Jarque–Bera's χ² approximation is conservative at this n
  // (about 2 %: scipy gives 0.022 over 4000 samples), so only its upper side is bounded.
  const auto c = rejections(2000, 20, 2024, [](gsl_rng* r) { return 3 + 0.7 * gsl_ran_ugaussian(r); });
  std::printf("rejections of 2000 normal samples (n = 20) at 5 %%: SW %d, AD %d, JB %d\n", c[0], c[1], c[2]);
  EXPECT_GE(c[0], 70);
  EXPECT_LE(c[0], 130);
  EXPECT_GE(c[1], 70);
  EXPECT_LE(c[1], 130);
  EXPECT_LE(c[2], 100);
  EXPECT_GE(c[2], 20);
  // The p-value is uniform under H0 for SW: its mean over the samples is ½ within a few 1/√(12·2000).
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 99);
  double meanP = 0;
  std::vector<double> x(15);
  for (int s = 0; s < 2000; ++s) {
    for (double& v : x) v = gsl_ran_ugaussian(rng);
    meanP += shapiroWilk(x).pValue / 2000;
  }
  gsl_rng_free(rng);
  std::printf("mean Shapiro-Wilk p over 2000 normal samples (n = 15): %.4f\n", meanP);
  EXPECT_NEAR(meanP, 0.5, 4 / std::sqrt(12.0 * 2000));
}

TEST(NormalityTests, PowerAgainstTheExponentialAndLogNormality) {
  // n = 50 exponential samples: SW and AD reject nearly always (published power ≈ 1 at n = 50).
  const auto c = rejections(300, 50, 7, [](gsl_rng* r) { return gsl_ran_exponential(r, 1.0); });
  std::printf("rejections of 300 exponential samples (n = 50) at 5 %%: SW %d, AD %d, JB %d\n", c[0], c[1], c[2]);
  EXPECT_GE(c[0], 0.97 * 300);
  EXPECT_GE(c[1], 0.95 * 300);
  EXPECT_GE(c[2], 0.80 * 300);
  // A log-normal sample: normality of x rejected, of ln x not.
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 3);
  std::vector<double> x(200);
  for (double& v : x) v = gsl_ran_lognormal(rng, 2.0, 0.8);
  gsl_rng_free(rng);
  const NormalityReport r = normalityOfRawAndLog(x);
  EXPECT_LT(r.raw.shapiroWilk.pValue, 1e-6);
  EXPECT_LT(r.raw.andersonDarling.pValue, 1e-6);
  EXPECT_LT(r.raw.jarqueBera.pValue, 1e-6);
  EXPECT_GT(r.log.shapiroWilk.pValue, 0.01);
  EXPECT_GT(r.log.andersonDarling.pValue, 0.01);
  EXPECT_GT(r.log.jarqueBera.pValue, 0.01);
  // ln x undefined for a sample with a zero: the log tests are invalid, the raw ones are not.
  const NormalityReport z = normalityOfRawAndLog({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_FALSE(z.logApplicable);
  EXPECT_TRUE(z.raw.andersonDarling.valid);
  EXPECT_FALSE(z.log.shapiroWilk.valid);
  EXPECT_FALSE(z.log.jarqueBera.note.empty());
}

// ---------------------------------------------------------------- histograms

TEST(Histogram, SturgesForSmallSamples) {
  // n = 10 < 30: Sturges ⌈log2 10⌉ + 1 = 5 bins on [0, 9], width 1.8: 0 1 | 2 3 | 4 5 | 6 7 | 8 9 (last closed).
  std::vector<double> x(10);
  std::iota(x.begin(), x.end(), 0.0);
  const Histogram h = histogram(x);
  EXPECT_EQ(h.rule, BinRule::Sturges);
  ASSERT_EQ(h.bins(), 5u);
  EXPECT_DOUBLE_EQ(h.edges.front(), 0);
  EXPECT_DOUBLE_EQ(h.edges.back(), 9);
  EXPECT_NEAR(h.width(2), 1.8, 1e-14);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(h.counts[k], 2) << k;
    EXPECT_NEAR(h.density[k], 2 / (10 * 1.8), 1e-14);
  }
  EXPECT_NEAR(h.centers()[0], 0.9, 1e-14);
  EXPECT_EQ(h.outside, 0u);
}

TEST(Histogram, FreedmanDiaconisForLargerSamples) {
  // x_i = i/999, i = 0..999: type-7 quartiles 0.25 and 0.75 exactly, IQR = ½, h = 2·½/1000^(1/3) = 0.1,
  // 10 bins of 100 values each (i ∈ [99.9k, 99.9(k+1)) holds exactly 100 integers).
  std::vector<double> x(1000);
  for (int i = 0; i < 1000; ++i) x[i] = i / 999.0;
  const Histogram h = histogram(x);
  EXPECT_EQ(h.rule, BinRule::FreedmanDiaconis);
  ASSERT_EQ(h.bins(), 10u);
  for (std::size_t k = 0; k < 10; ++k) EXPECT_EQ(h.counts[k], 100) << k;
  double integral = 0;
  for (std::size_t k = 0; k < h.bins(); ++k) integral += h.density[k] * h.width(k);
  EXPECT_NEAR(integral, 1, 1e-12);
  // An outlier stretches the range: the FD count is capped.
  x.push_back(1e9);
  EXPECT_EQ(histogram(x).bins(), 200u);
}

TEST(Histogram, FallbacksExplicitBinsAndRanges) {
  // IQR = 0 with n = 42 ≥ 30: Sturges, ⌈log2 42⌉ + 1 = 7 bins.
  std::vector<double> tied(40, 1.0);
  tied.push_back(2);
  tied.push_back(3);
  const Histogram t = histogram(tied);
  EXPECT_EQ(t.rule, BinRule::Sturges);
  EXPECT_EQ(t.bins(), 7u);
  EXPECT_EQ(t.counts.front(), 40);
  EXPECT_EQ(t.counts.back(), 1);
  // All equal: one bin of width 1 around the value.
  const Histogram one = histogram({4, 4, 4});
  ASSERT_EQ(one.bins(), 1u);
  EXPECT_EQ(one.edges, (std::vector<double>{3.5, 4.5}));
  EXPECT_EQ(one.counts[0], 3);
  // Explicit bins and range: values outside are counted apart; density over the values inside.
  HistogramOptions o;
  o.rule = BinRule::Explicit;
  o.bins = 4;
  o.lo = 0;
  o.hi = 8;
  const Histogram e = histogram({-1, 0, 1, 2.5, 3, 7.9, 8, 9}, o);
  EXPECT_EQ(e.counts, (std::vector<double>{2, 2, 0, 2}));
  EXPECT_EQ(e.outside, 2u);
  EXPECT_NEAR(e.density[0], 2 / (6 * 2.0), 1e-15);
  EXPECT_EQ(binRuleName(e.rule), "explicit");
  o.bins = 0;
  EXPECT_THROW(histogram({1, 2}, o), Error);
  EXPECT_THROW(histogram({}), Error);
}

}  // namespace
}  // namespace sgf
