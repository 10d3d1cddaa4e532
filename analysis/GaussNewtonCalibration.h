#pragma once
// A derivative-free Gauss–Newton calibration (calibrate.method: gauss_newton) for the same objective as
// SimplexCalibration,
//     F = Σ_j r_j²,  r = (√w_j (ln N_U,j − ln N*_j),  √c_j (CSR_j − CSR*_j)/CSR*_j),
// which is a sum of squares of a few smooth residuals: a least-squares structure Nelder–Mead ignores.
// Here a linear model of the residual vector in the normalised coordinates z ∈ [0, 1]ⁿ (each parameter's
// range, linear or logarithmic) is built from n + 1 points (the start and one step along each axis, one
// batch), and each iteration takes the Levenberg–Marquardt step of that model inside a trust radius,
// evaluates one point, and updates the model by Broyden's rank-one formula. A step that does not lower F
// halves the radius; two such steps in a row rebuild the model by finite differences at the best point,
// with steps of the current radius (one batch). The run ends when the radius falls below `minRadius`
// (converged) or the evaluation budget is spent.
//
// Why: the targets are few (three CSAs, with or without CSR) and each evaluation costs DEM hours, so the
// number of points matters more than anything else. On the residual model a step goes straight to the
// predicted least-squares point; Nelder–Mead needs about n + 1 points before it has even moved along every
// axis, and its shrink steps on a noisy objective spend n points at a time.
//
// Like SimplexCalibration: deterministic (a resumed run replays the same requests from the cache), every
// point inside the bounds, failures and censored tests handled by the same objective.
#include "SimplexCalibration.h"

namespace sgf {

struct GaussNewtonSettings {
  int maxEvaluations = 40;       // budget: history entries at most; ≥ n + 1
  double initialRadius = 0.15;   // first trust radius and finite-difference step, in normalised units
  double maxRadius = 0.5;
  double minRadius = 0.01;       // converged below this radius
  double failurePenalty = 100;   // as SimplexSettings
  CensoredPolicy censored = CensoredPolicy::AsCap;
};

class GaussNewtonCalibration {
public:
  using Evaluator = SimplexCalibration::Evaluator;
  using Observer = SimplexCalibration::Observer;

  /// Throws Error(BadInput) on the same inputs as SimplexCalibration, or radii outside 0 < min ≤ initial ≤
  /// max < 1.
  GaussNewtonCalibration(std::vector<CalibrationParameter> parameters, std::vector<CalibrationTarget> targets,
                         GaussNewtonSettings settings = {});

  /// Runs (or replays) the calibration from the start. `transformed` in the history holds z; `simplexSize`
  /// of the result holds the final trust radius and `iterations` the model steps taken.
  CalibrationResult run(const Evaluator& evaluate, EvaluationCache& cache, const Observer& observe = {}) const;

  /// The residual vector whose squares sum to the objective: per target, the log term (if weighted), then
  /// the CSR term (if weighted).
  std::vector<double> residuals(const PointResult& result) const;
  double objective(const PointResult& result, std::vector<double>* terms = nullptr) const {
    return base_.objective(result, terms);
  }

  std::vector<double> toPhysical(const std::vector<double>& z) const;  // z ∈ [0, 1]ⁿ → values in [lo, hi]
  std::vector<double> toNormalised(const std::vector<double>& values) const;
  const GaussNewtonSettings& settings() const { return settings_; }

private:
  SimplexCalibration base_;  // validation and the objective's one definition
  GaussNewtonSettings settings_;
};

}  // namespace sgf
