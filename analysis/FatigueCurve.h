#pragma once
// The failure (fatigue) line CSR = S1 − k_s·log10(N_U) by least squares (analysis/README.md §3), with
// confidence intervals from the t distribution (GSL).
#include <vector>

namespace sgf {

struct FatigueLine {
  double ks = 0, s1 = 0;          // slope k_s (positive: CSR falls with N_U) and intercept S1
  double ksHalfWidth = 0, s1HalfWidth = 0;  // 95 % confidence half-widths (NaN with 2 points)
  double rSquared = 0;
  int points = 0;
};

/// Needs at least two distinct N_U; points with N_U ≤ 0 or non-finite values are ignored.
FatigueLine fitFatigueLine(const std::vector<double>& cyclesToFailure, const std::vector<double>& csr);

}  // namespace sgf
