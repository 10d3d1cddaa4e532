#pragma once
// Driver: isotropic stress servo on the cell's diagonal strain rates (core/README.md §4, step 1).
// Each axis k is strained per step by ε_k = gain·(σ_kk − σ0)/K, capped at maxStrainPerStep, with K the
// packing's current stiffness (Engine::isotropicStiffness): a gas-like cloud is compressed at the cap,
// and near jamming the servo takes a fixed fraction of the remaining error per step whatever the stiffness.
#include <cstdint>
#include <functional>

#include "Engine.h"

namespace sgf {

struct CompressionOptions {
  double targetPressure = 1e5;       // σ0 [Pa]
  double maxStrainPerStep = 1e-4;    // cap of |L_kk|·Δt
  double gain = 0.02;                // fraction of the stress error closed per step, as a quasi-static plant
  double pressureTolerance = 0.01;   // |σ_kk − σ0|/σ0 on every axis
  double unbalancedTolerance = 1e-3; // unbalanced-force ratio
  std::uint64_t maxSteps = 2'000'000;
  std::uint64_t checkInterval = 100; // steps between stiffness updates and equilibrium checks
  double stopAtVoidRatio = 0;        // > 0: stop as soon as e ≤ this (friction reduction to a target e0)
  std::function<bool()> stopRequested;  // polled every checkInterval steps: true throws Error(Interrupted)
};

struct CompressionResult {
  std::uint64_t steps = 0;
  double pressure = 0;     // p [Pa]
  double voidRatio = 0;
  double unbalanced = 0;
  bool converged = false;
  bool reachedVoidRatio = false;  // stopped by stopAtVoidRatio
};

CompressionResult compressIsotropically(Engine& engine, const CompressionOptions& options);

}  // namespace sgf
