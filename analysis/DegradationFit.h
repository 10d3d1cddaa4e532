#pragma once
// Fit of the Allotey–El Naggar shape θ to a test's per-cycle degradation δ_N (analysis/README.md §4), and the
// Idriss alternative δ = N^(−t). Points past N_U (D > 1) are kept: the model holds δ = δ_f there.
#include <vector>

namespace sgf {

struct ThetaFit {
  double theta = 0;          // best θ
  double residual = 0;       // root-mean-square misfit of δ
  double logThetaStdError = 0;  // standard error of ln θ from the curvature of the misfit
  int points = 0;            // cycles used: all but the first
  bool identifiable = false; // enough points and a misfit that actually curves around the optimum
};

/// δ_N for N = 1, 2, ... and the test's N_U, with D = N/N_U. δ_1 ≡ 1 is the normalisation of δ and is
/// left out (the model gives δ(1/N_U) < 1, so keeping it would bias θ). θ is searched over [0.01, 100] on a log grid
/// refined by Brent's method (GSL); fewer than 3 points, or a standard error of ln θ above 1 (θ known to
/// no better than a factor e), mark the fit as not identifiable.
ThetaFit fitTheta(const std::vector<double>& delta, double cyclesToFailure, double deltaFailure = 0.05);

/// Idriss: least squares of ln δ = −t·ln N over the cycles before failure; returns t.
double fitIdrissExponent(const std::vector<double>& delta);

}  // namespace sgf
