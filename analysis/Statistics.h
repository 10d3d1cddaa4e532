#pragma once
// Descriptive statistics of a Monte Carlo sample (analysis/README.md §2: mean, COV, range, skewness, kurtosis,
// log-normal fits of N_U and θ), confidence intervals (t distribution, percentile bootstrap), and a
// Kaplan–Meier estimate for samples with right-censored values (tests that reached the cycle cap
// without liquefying: their N_U is only known to exceed the cap, so averaging the cap in would bias
// every statistic low). Numerics come from GSL (gsl_statistics, gsl_sort, gsl_cdf, gsl_rng).
//
// Conventions shared by every function here:
//  - quantiles (median, quartiles, bootstrap percentiles) are GSL's linear interpolation between order
//    statistics at position p·(n−1) (Hyndman–Fan type 7, the default of R and numpy);
//  - a statistic that is undefined for the sample (too few values, zero spread) is NaN, never an error;
//  - a non-finite input value is an error (BadInput): callers drop failed or censored tests first.
// Values keep the unit of the input (cycles for N_U, dimensionless for θ, k_s, S1).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace sgf {

class RandomStream;

struct Summary {
  std::size_t n = 0;
  double mean = 0;
  double sd = 0;                // sample standard deviation, divisor n − 1 (NaN for n < 2)
  double cov = 0;               // coefficient of variation sd / mean (NaN when mean = 0)
  double min = 0, max = 0;
  double median = 0, q1 = 0, q3 = 0;  // type-7 quantiles at 0.5, 0.25, 0.75
  double skewness = 0;          // moment skewness g1 = m3 / m2^(3/2) (m_k: central moments, divisor n)
  double skewnessAdjusted = 0;  // adjusted Fisher–Pearson G1 = g1·√(n(n−1))/(n−2) (NaN for n < 3)
  double kurtosis = 0;          // excess kurtosis g2 = m4 / m2² − 3
  double kurtosisAdjusted = 0;  // G2 = ((n+1)·g2 + 6)·(n−1)/((n−2)(n−3)) (NaN for n < 4)
  double sem = 0;               // standard error of the mean sd/√n
};

/// Everything above; an empty sample gives n = 0 and NaN elsewhere. g1, g2 are NaN when all values
/// are equal.
Summary summarize(const std::vector<double>& x);

/// Type-7 quantile of x at probability p ∈ [0, 1] (x need not be sorted). NaN for an empty sample.
double quantile(const std::vector<double>& x, double p);

struct Interval {
  double estimate = 0;  // the point estimate the interval is about
  double lo = 0, hi = 0;
  double level = 0.95;  // two-sided confidence level
};

/// x̄ ± t_{(1+level)/2, n−1}·sd/√n. NaN bounds for n < 2.
Interval meanConfidenceInterval(const std::vector<double>& x, double level = 0.95);

/// The interval of the mean of a positive quantity (N_U, θ) under a log-normal model, Cox's method:
/// with y = ln x, exp(ȳ + s²/2 ± t_{(1+level)/2, n−1}·sqrt(s²/n + s⁴/(2(n−1)))). It never reaches below zero,
/// where a t interval of a skewed positive sample does at small n. The estimate is the sample mean. NaN
/// bounds for n < 2 or any x ≤ 0 (then use meanConfidenceInterval).
Interval positiveMeanInterval(const std::vector<double>& x, double level = 0.95);

/// Any statistic of a sample, e.g. [](const std::vector<double>& v) { return summarize(v).cov; }.
using SampleStatistic = std::function<double(const std::vector<double>&)>;

struct BootstrapInterval {
  double estimate = 0;       // the statistic on the original sample
  double lo = 0, hi = 0;     // percentile interval: type-7 quantiles (1∓level)/2 of the replicates
  double standardError = 0;  // standard deviation (n − 1) of the replicates
  double level = 0.95;
  int resamples = 0;         // replicates that gave a finite value (non-finite ones are dropped)
};

/// Percentile bootstrap: B resamples of size n drawn with replacement by a GSL mt19937 generator
/// seeded with `seed`, so the interval is a deterministic function of (x, statistic, B, level, seed).
/// An empty sample or B < 1 is BadInput.
BootstrapInterval bootstrapInterval(const std::vector<double>& x, const SampleStatistic& statistic,
                                    int resamples = 2000, double level = 0.95, std::uint64_t seed = 1);
/// The same drawing from a generator the caller seeded (a named stream of core/RandomStream.h).
BootstrapInterval bootstrapInterval(const std::vector<double>& x, const SampleStatistic& statistic, int resamples,
                                    double level, const RandomStream& rng);

struct LogNormalFit {
  std::size_t n = 0;
  double muLn = 0;             // maximum-likelihood μ of ln x: the mean of ln x
  double sigmaLn = 0;          // maximum-likelihood σ of ln x: divisor n
  double sigmaLnUnbiased = 0;  // the same with divisor n − 1 (the usual sample sd of ln x)
  double mean = 0;             // implied by the MLE: exp(μ + σ²/2)
  double median = 0;           // exp(μ)
  double cov = 0;              // √(exp(σ²) − 1), independent of μ
};

/// Needs n ≥ 2 and every x > 0 (BadInput otherwise).
LogNormalFit fitLogNormal(const std::vector<double>& x);

/// Kaplan–Meier (product-limit) estimate for right-censored values, e.g. N_U of tests of which some
/// reached the cycle cap unliquefied (censored = true: the true value exceeds the one given).
/// At a time where events and censorings tie, the events come first (the usual convention), so a
/// test censored at the cap still counts as at risk for a liquefaction at the cap.
struct KaplanMeier {
  std::size_t n = 0, events = 0, censored = 0;
  // One entry per distinct event (uncensored) value, increasing: the value, the number at risk just
  // before it, the events at it, and the survival S(t) = P(value > t) just after it.
  std::vector<double> times, survival;
  std::vector<std::size_t> atRisk, eventsAt;
  double median = 0;           // kaplanMeierQuantile(*this, 0.5); NaN when S never falls to 0.5
  bool medianReached = false;  // false: more than half the sample survives (is censored) beyond the last event
};

/// `censored` has the size of `values`. Non-finite values are BadInput.
KaplanMeier kaplanMeier(const std::vector<double>& values, const std::vector<bool>& censored);

/// The p-quantile of the estimated distribution, p ∈ (0, 1): the smallest event time t with
/// S(t) ≤ 1 − p; where S equals 1 − p exactly on an interval (to 1e-12), the midpoint between that
/// event time and the next one (as R's survfit does; the event time itself when no event follows), so
/// that without censoring the KM median is the ordinary sample median. NaN when S stays above 1 − p
/// (not reached because of censoring).
double kaplanMeierQuantile(const KaplanMeier& km, double p);

}  // namespace sgf
