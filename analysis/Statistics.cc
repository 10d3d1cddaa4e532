#include "Statistics.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>

#include "Error.h"
#include "RandomStream.h"

namespace sgf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void requireFinite(const std::vector<double>& x, const char* who) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      badInput(std::string(who) + ": value " + std::to_string(i) + " is not finite (drop failed tests first)");
}

std::vector<double> sorted(const std::vector<double>& x) {
  std::vector<double> s = x;
  if (!s.empty()) gsl_sort(s.data(), 1, s.size());
  return s;
}

void requireLevel(double level, const char* who) {
  if (!(level > 0 && level < 1)) badInput(std::string(who) + ": confidence level must lie in (0, 1)");
}

}  // namespace

Summary summarize(const std::vector<double>& x) {
  requireFinite(x, "summarize");
  Summary s;
  s.n = x.size();
  const std::size_t n = s.n;
  if (n == 0) {
    s.mean = s.sd = s.cov = s.min = s.max = s.median = s.q1 = s.q3 = kNaN;
    s.skewness = s.skewnessAdjusted = s.kurtosis = s.kurtosisAdjusted = s.sem = kNaN;
    return s;
  }
  const std::vector<double> v = sorted(x);
  const double* d = v.data();
  s.mean = gsl_stats_mean(d, 1, n);
  s.min = v.front();
  s.max = v.back();
  s.median = gsl_stats_median_from_sorted_data(d, 1, n);
  s.q1 = gsl_stats_quantile_from_sorted_data(d, 1, n, 0.25);
  s.q3 = gsl_stats_quantile_from_sorted_data(d, 1, n, 0.75);
  s.sd = n >= 2 ? gsl_stats_sd_m(d, 1, n, s.mean) : kNaN;
  s.cov = s.mean != 0 ? s.sd / s.mean : kNaN;
  s.sem = n >= 2 ? s.sd / std::sqrt(static_cast<double>(n)) : kNaN;
  // GSL's skew/kurtosis normalise by the sd passed in; the population sd √m2 makes them g1 and g2.
  const double sdPop = std::sqrt(gsl_stats_variance_with_fixed_mean(d, 1, n, s.mean));
  const double nn = static_cast<double>(n);
  if (sdPop > 0) {
    s.skewness = gsl_stats_skew_m_sd(d, 1, n, s.mean, sdPop);
    s.kurtosis = gsl_stats_kurtosis_m_sd(d, 1, n, s.mean, sdPop);
  } else {
    s.skewness = s.kurtosis = kNaN;
  }
  s.skewnessAdjusted = n >= 3 ? s.skewness * std::sqrt(nn * (nn - 1)) / (nn - 2) : kNaN;
  s.kurtosisAdjusted = n >= 4 ? ((nn + 1) * s.kurtosis + 6) * (nn - 1) / ((nn - 2) * (nn - 3)) : kNaN;
  return s;
}

Interval positiveMeanInterval(const std::vector<double>& x, double level) {
  Interval ci = meanConfidenceInterval(x, level);
  const std::size_t n = x.size();
  const bool positive = std::all_of(x.begin(), x.end(), [](double v) { return v > 0; });
  if (n < 2 || !positive) {
    ci.lo = ci.hi = kNaN;
    return ci;
  }
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = std::log(x[i]);
  const double m = gsl_stats_mean(y.data(), 1, n), s2 = gsl_stats_variance_m(y.data(), 1, n, m);
  const double nn = static_cast<double>(n);
  const double se = std::sqrt(s2 / nn + s2 * s2 / (2 * (nn - 1)));
  const double t = gsl_cdf_tdist_Pinv(0.5 * (1 + level), nn - 1);
  ci.lo = std::exp(m + s2 / 2 - t * se);
  ci.hi = std::exp(m + s2 / 2 + t * se);
  return ci;
}

double quantile(const std::vector<double>& x, double p) {
  requireFinite(x, "quantile");
  if (!(p >= 0 && p <= 1)) badInput("quantile: probability must lie in [0, 1]");
  if (x.empty()) return kNaN;
  const std::vector<double> v = sorted(x);
  return gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), p);
}

Interval meanConfidenceInterval(const std::vector<double>& x, double level) {
  requireFinite(x, "meanConfidenceInterval");
  requireLevel(level, "meanConfidenceInterval");
  Interval ci;
  ci.level = level;
  const std::size_t n = x.size();
  ci.estimate = n > 0 ? gsl_stats_mean(x.data(), 1, n) : kNaN;
  if (n < 2) {
    ci.lo = ci.hi = kNaN;
    return ci;
  }
  const double sem = gsl_stats_sd_m(x.data(), 1, n, ci.estimate) / std::sqrt(static_cast<double>(n));
  const double t = gsl_cdf_tdist_Pinv(0.5 * (1 + level), static_cast<double>(n - 1));
  ci.lo = ci.estimate - t * sem;
  ci.hi = ci.estimate + t * sem;
  return ci;
}

namespace {

BootstrapInterval bootstrapWith(const std::vector<double>& x, const SampleStatistic& statistic, int resamples,
                                double level, gsl_rng* rng) {
  BootstrapInterval out;
  out.level = level;
  out.estimate = statistic(x);
  const std::size_t n = x.size();
  std::vector<double> resample(n), replicates;
  replicates.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t i = 0; i < n; ++i) resample[i] = x[gsl_rng_uniform_int(rng, n)];
    const double r = statistic(resample);
    if (std::isfinite(r)) replicates.push_back(r);
  }
  out.resamples = static_cast<int>(replicates.size());
  if (replicates.empty()) {
    out.lo = out.hi = out.standardError = kNaN;
    return out;
  }
  gsl_sort(replicates.data(), 1, replicates.size());
  const double* r = replicates.data();
  const std::size_t m = replicates.size();
  out.lo = gsl_stats_quantile_from_sorted_data(r, 1, m, 0.5 * (1 - level));
  out.hi = gsl_stats_quantile_from_sorted_data(r, 1, m, 0.5 * (1 + level));
  out.standardError = m >= 2 ? gsl_stats_sd(r, 1, m) : kNaN;
  return out;
}

void requireBootstrap(const std::vector<double>& x, int resamples, double level) {
  requireFinite(x, "bootstrapInterval");
  requireLevel(level, "bootstrapInterval");
  if (x.empty()) badInput("bootstrapInterval: empty sample");
  if (resamples < 1) badInput("bootstrapInterval: the number of resamples must be at least 1");
}

}  // namespace

BootstrapInterval bootstrapInterval(const std::vector<double>& x, const SampleStatistic& statistic,
                                    int resamples, double level, std::uint64_t seed) {
  requireBootstrap(x, resamples, level);
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  // gsl_rng_set takes an unsigned long (64 bits on the platforms we build for).
  gsl_rng_set(rng.get(), static_cast<unsigned long>(seed));
  return bootstrapWith(x, statistic, resamples, level, rng.get());
}

BootstrapInterval bootstrapInterval(const std::vector<double>& x, const SampleStatistic& statistic, int resamples,
                                    double level, const RandomStream& rng) {
  requireBootstrap(x, resamples, level);
  return bootstrapWith(x, statistic, resamples, level, rng.get());
}

LogNormalFit fitLogNormal(const std::vector<double>& x) {
  requireFinite(x, "fitLogNormal");
  if (x.size() < 2) badInput("fitLogNormal: needs at least 2 values");
  std::vector<double> lx(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0)) badInput("fitLogNormal: value " + std::to_string(i) + " is not positive");
    lx[i] = std::log(x[i]);
  }
  LogNormalFit f;
  f.n = x.size();
  f.muLn = gsl_stats_mean(lx.data(), 1, lx.size());
  const double var = gsl_stats_variance_with_fixed_mean(lx.data(), 1, lx.size(), f.muLn);  // divisor n
  f.sigmaLn = std::sqrt(var);
  f.sigmaLnUnbiased = gsl_stats_sd_m(lx.data(), 1, lx.size(), f.muLn);
  f.mean = std::exp(f.muLn + 0.5 * var);
  f.median = std::exp(f.muLn);
  f.cov = std::sqrt(std::expm1(var));
  return f;
}

KaplanMeier kaplanMeier(const std::vector<double>& values, const std::vector<bool>& censored) {
  requireFinite(values, "kaplanMeier");
  if (censored.size() != values.size())
    badInput("kaplanMeier: " + std::to_string(values.size()) + " values but " +
             std::to_string(censored.size()) + " censoring flags");
  KaplanMeier km;
  km.n = values.size();
  std::vector<std::size_t> order(km.n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Increasing value; at a tie the events (censored = false) first.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (values[a] != values[b]) return values[a] < values[b];
    return !censored[a] && censored[b];
  });
  double s = 1;
  std::size_t atRisk = km.n;
  for (std::size_t k = 0; k < km.n;) {
    const double t = values[order[k]];
    std::size_t d = 0, c = 0;
    for (; k < km.n && values[order[k]] == t; ++k) (censored[order[k]] ? c : d) += 1;
    if (d > 0) {
      s *= 1 - static_cast<double>(d) / static_cast<double>(atRisk);
      km.times.push_back(t);
      km.survival.push_back(s);
      km.atRisk.push_back(atRisk);
      km.eventsAt.push_back(d);
    }
    km.events += d;
    km.censored += c;
    atRisk -= d + c;
  }
  km.median = kaplanMeierQuantile(km, 0.5);
  km.medianReached = std::isfinite(km.median);
  return km;
}

double kaplanMeierQuantile(const KaplanMeier& km, double p) {
  if (!(p > 0 && p < 1)) badInput("kaplanMeierQuantile: probability must lie in (0, 1)");
  const double target = 1 - p;
  constexpr double tol = 1e-12;
  for (std::size_t j = 0; j < km.times.size(); ++j) {
    if (std::abs(km.survival[j] - target) <= tol)
      return j + 1 < km.times.size() ? 0.5 * (km.times[j] + km.times[j + 1]) : km.times[j];
    if (km.survival[j] < target) return km.times[j];
  }
  return kNaN;
}

}  // namespace sgf
