#pragma once
// Soil fatigue models (analysis/README.md §3 and §4).
//   Allotey–El Naggar degradation:  δ(D) = 1 + (δ_f − 1)·[1 − (1 − D)^θ]^(1/θ),  D = N/N_U ∈ [0, 1]
//   failure (fatigue) line:         CSR = S1 − k_s·log10(N_U)
namespace sgf {

/// δ(D) for D clamped to [0, 1]; θ > 0, δ_f ∈ (0, 1). δ(0) = 1, δ(1) = δ_f.
double alloteyElNaggarDelta(double damage, double theta, double deltaFailure);

/// N_U from the fatigue line at a cyclic stress ratio: 10^((S1 − CSR)/k_s).
double cyclesToFailure(double csr, double ks, double s1);

}  // namespace sgf
