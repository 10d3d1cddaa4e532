#pragma once
// Damage equivalent load (analysis/seismic/README.md): the constant range that, repeated N_eq times, does the
// damage of the counted spectrum under a Wöhler slope m (Miner's rule):
//   DEL = (Σ n_i S_i^m / N_eq)^(1/m),   S_i = rainflow range, n_i = its count (1 or 0.5).
// Paper defaults: m = 4, N_eq = 2×10⁸.
#include <span>

#include "Rainflow.h"

namespace sgf {

struct DelOptions {
  double wohlerExponent = 4.0;      // m [-], > 0
  double equivalentCycles = 2.0e8;  // N_eq [-], > 0
};

/// DEL of counted cycles, in the units of the ranges. Zero for no cycles.
/// Throws sgf::Error(BadInput) when m ≤ 0 or N_eq ≤ 0.
double damageEquivalentLoad(std::span<const RainflowCycle> cycles, const DelOptions& options = {});

/// DEL of a series (rainflow() first), in the units of the series.
double damageEquivalentLoad(std::span<const double> series, const DelOptions& options = {});

}  // namespace sgf
