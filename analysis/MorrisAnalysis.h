#pragma once
// Morris indices from a design's outputs (analysis/README.md §7), as SALib's morris.analyze: per trajectory step
// the elementary effect EE = (y(step) − y(step−1)) / (sign·Δ), sign the direction the changed parameter
// moved, so EE estimates ∂y/∂u with u the unit-cube (normalised) coordinate: μ, μ* are in output units per
// unit of normalised range, i.e. per (hi − lo) of a linear parameter and per ln(hi/lo) of a log-scaled one.
//
// Outputs may be missing (NaN: a failed or censored evaluation the caller chose not to use). An effect needs
// both its points, so a missing point loses the one or two effects it belongs to; the counts of effects used
// and lost are reported for every parameter and output, never dropped silently.
#include <cstdint>
#include <vector>

namespace sgf {

class MorrisDesign;

struct MorrisEffects {
  double mu = 0;           // mean EE (signed), output unit per normalised range
  double muStar = 0;       // mean |EE|
  double sigma = 0;        // sample standard deviation of EE (n − 1, as SALib); NaN with fewer than 2 effects
  double muStarConf = 0;   // SALib's mu_star_conf: z_{(1+c)/2} × standard deviation of the bootstrap μ*
  double muStarLow = 0, muStarHigh = 0;  // percentile bootstrap interval of μ* at the confidence level
  int used = 0;            // effects with both points present
  int lost = 0;            // effects lost because one or both of their points have no output
};

struct MorrisAnalysisSettings {
  int resamples = 1000;          // bootstrap resamples B (SALib's num_resamples; SALib defaults to 100)
  double confidenceLevel = 0.95; // SALib's conf_level
  std::uint64_t seed = 0;        // bootstrap stream; each (output, parameter) has its own (stream kMorrisBootstrap)
};

class MorrisAnalysis {
public:
  /// outputs[point][k]: output k at design.points()[point]; every row has the same number of outputs (≥ 1).
  /// NaN or ±inf marks a missing output. Throws Error(BadInput) on a row count or width mismatch, B < 1, or a
  /// confidence level outside (0, 1).
  MorrisAnalysis(const MorrisDesign& design, const std::vector<std::vector<double>>& outputs,
                 MorrisAnalysisSettings settings = {});
  /// One output per point.
  MorrisAnalysis(const MorrisDesign& design, const std::vector<double>& output, MorrisAnalysisSettings settings = {});

  int outputCount() const { return outputs_; }
  int parameterCount() const { return parameters_; }
  const MorrisEffects& effects(int output, int parameter) const;
  /// The effects used for (output, parameter), trajectory by trajectory.
  const std::vector<double>& elementaryEffects(int output, int parameter) const;
  /// Parameter indices by decreasing μ* (parameters without any effect last; ties by index).
  std::vector<int> ranking(int output) const;

private:
  int outputs_ = 0, parameters_ = 0;
  std::vector<MorrisEffects> effects_;       // [output · p + parameter]
  std::vector<std::vector<double>> ee_;      // same layout
};

}  // namespace sgf
