#include "MorrisAnalysis.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "Error.h"
#include "MorrisDesign.h"
#include "RandomStream.h"
#include "Statistics.h"

namespace sgf {

namespace {

std::vector<std::vector<double>> columns(const std::vector<double>& y) {
  std::vector<std::vector<double>> rows;
  rows.reserve(y.size());
  for (double v : y) rows.push_back({v});
  return rows;
}

}  // namespace

MorrisAnalysis::MorrisAnalysis(const MorrisDesign& design, const std::vector<double>& output,
                               MorrisAnalysisSettings settings)
    : MorrisAnalysis(design, columns(output), settings) {}

MorrisAnalysis::MorrisAnalysis(const MorrisDesign& design, const std::vector<std::vector<double>>& outputs,
                               MorrisAnalysisSettings settings) {
  const auto& points = design.points();
  if (outputs.size() != points.size())
    badInput("Morris analysis: " + std::to_string(outputs.size()) + " output rows for " +
             std::to_string(points.size()) + " design points");
  if (outputs.empty() || outputs.front().empty()) badInput("Morris analysis: no outputs");
  for (const auto& row : outputs)
    if (row.size() != outputs.front().size()) badInput("Morris analysis: output rows of different widths");
  if (settings.resamples < 1) badInput("Morris analysis: resamples must be ≥ 1");
  if (!(settings.confidenceLevel > 0 && settings.confidenceLevel < 1))
    badInput("Morris analysis: confidence level must lie in (0, 1)");

  outputs_ = static_cast<int>(outputs.front().size());
  parameters_ = design.parameterCount();
  effects_.assign(static_cast<std::size_t>(outputs_) * parameters_, {});
  ee_.assign(effects_.size(), {});
  const double delta = design.delta();
  const double z = gsl_cdf_ugaussian_Pinv(0.5 + settings.confidenceLevel / 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  for (int k = 0; k < outputs_; ++k) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const MorrisPoint& pt = points[i];
      if (pt.step == 0) continue;
      const std::size_t slot = static_cast<std::size_t>(k) * parameters_ + pt.changed;
      const double y1 = outputs[i][k], y0 = outputs[i - 1][k];
      if (!std::isfinite(y1) || !std::isfinite(y0)) {
        ++effects_[slot].lost;
        continue;
      }
      ee_[slot].push_back((y1 - y0) / (pt.sign * delta));
    }
    for (int j = 0; j < parameters_; ++j) {
      const std::size_t slot = static_cast<std::size_t>(k) * parameters_ + j;
      MorrisEffects& e = effects_[slot];
      const std::vector<double>& ee = ee_[slot];
      const int n = static_cast<int>(ee.size());
      e.used = n;
      if (n == 0) {
        e.mu = e.muStar = e.sigma = e.muStarConf = e.muStarLow = e.muStarHigh = nan;
        continue;
      }
      std::vector<double> abs(n);
      for (int m = 0; m < n; ++m) abs[m] = std::fabs(ee[m]);
      e.mu = gsl_stats_mean(ee.data(), 1, n);
      e.muStar = gsl_stats_mean(abs.data(), 1, n);
      e.sigma = n > 1 ? gsl_stats_sd(ee.data(), 1, n) : nan;

      // A resample's μ* is its plain sum over n, not GSL's running mean (which rounds differently), so
      // the replicates, and with them the interval, keep the values they have always had.
      const auto plainMean = [](const std::vector<double>& v) {
        return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
      };
      const RandomStream rng(streamSeed(settings.seed, stream::kMorrisBootstrap, static_cast<double>(k),
                                        static_cast<std::uint64_t>(j)));
      const BootstrapInterval boot = bootstrapInterval(abs, plainMean, settings.resamples, settings.confidenceLevel, rng);
      e.muStarConf = z * boot.standardError;
      e.muStarLow = boot.lo;
      e.muStarHigh = boot.hi;
    }
  }
}

const MorrisEffects& MorrisAnalysis::effects(int output, int parameter) const {
  if (output < 0 || output >= outputs_ || parameter < 0 || parameter >= parameters_)
    badInput("Morris analysis: no output " + std::to_string(output) + ", parameter " + std::to_string(parameter));
  return effects_[static_cast<std::size_t>(output) * parameters_ + parameter];
}

const std::vector<double>& MorrisAnalysis::elementaryEffects(int output, int parameter) const {
  effects(output, parameter);  // range check
  return ee_[static_cast<std::size_t>(output) * parameters_ + parameter];
}

std::vector<int> MorrisAnalysis::ranking(int output) const {
  std::vector<int> order(parameters_);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double ma = effects(output, a).muStar, mb = effects(output, b).muStar;
    if (std::isnan(ma)) return false;
    if (std::isnan(mb)) return true;
    return ma > mb;
  });
  return order;
}

}  // namespace sgf
