#pragma once
// Driver: consolidation of a gas-like cloud to σ0 and a target void ratio e0 (core/README.md §4).
//   1. isotropic compression to σ0 with the final stiffness and a high initial friction;
//   2. holding σ0, friction lowered step by step (tan μ × frictionFactor, or μ − frictionStepDeg) until e ≤ e0; the servo stops
//      the moment e crosses e0, so e0 is met to one step's strain instead of one friction step's jump;
//   3. the calibrated contact parameters swapped in without moving a particle, the volume held fixed
//      while the stress re-stabilises; if p then drifts from σ0 by more than the tolerance, an isotropic
//      re-servo to σ0 (which moves e by a few 1e-5 with these stiff contacts); both e and p are reported.
#include <cstdint>
#include <functional>
#include <string>

#include "CundallStrack.h"
#include "Engine.h"

namespace sgf {

struct ConsolidationOptions {
  double sigma0 = 1e5;                 // [Pa]
  double targetVoidRatio = 0.608;      // e0
  double initialFrictionDeg = 30;      // μ of step 1 [°]
  double frictionFactor = 0.7;         // tan μ multiplied by this at each reduction ...
  double frictionStepDeg = 0;          // ... or, when > 0, μ lowered by this many degrees
  double minFrictionDeg = 0.5;         // below this the next step is μ = 0
  bool rollingDuringCompression = false;  // the calibrated rolling resistance during steps 1–2 (else off)
  double pressureTolerance = 0.01;     // |σ_kk − σ0|/σ0 for equilibrium
  double unbalancedTolerance = 1e-3;   // unbalanced-force ratio for equilibrium
  double maxStrainPerStep = 1e-4;      // servo cap per step
  // λ of the local damping during steps 1–3 (< 0: the engine's own, which the test uses); the engine's
  // is restored at the end, so only the path to equilibrium changes, not the test.
  double damping = -1;
  std::uint64_t maxStepsPerStage = 2'000'000;
  // Polled every 100 steps in every stage: true throws Error(Interrupted) (the run drops the task
  // and a resume consolidates it again, bit-identically).
  std::function<bool()> stopRequested;
  // The plan's expectation of the whole consolidation's steps (0: no watch). Past 2, 4, 8 and 16 times
  // it `onSlow` gets a line on the state reached; past kNoProgressFactor times it (scaled up with
  // maxStepsPerStage above its default) the consolidation stops with Error(Numerical) naming the state
  // and the settings.
  std::uint64_t expectedSteps = 0;
  std::function<void(const std::string&)> onSlow;
  static constexpr std::uint64_t kNoProgressFactor = 32;
};

struct ConsolidationResult {
  double voidRatio = 0;             // e the test starts from
  double pressure = 0;              // p the test starts from [Pa]
  double coordination = 0;          // Z the test starts from [-]
  // The sample as it came: a generated cloud (made without contacts: p = Z = 0), or an imported packing
  // with zero contact history (p from the overlaps alone).
  double voidRatioBefore = 0, pressureBefore = 0, coordinationBefore = 0;
  bool asIs = false;                // an imported packing kept as it is (restabilise), not consolidated
  bool settled = true;              // restabilise: p settled before maxSteps
  double frictionAtTargetDeg = 0;   // μ at which e ≤ e0 was reached
  double voidRatioInitial = 0;      // e after step 1, at the initial friction
  double unbalanced = 0;
  int frictionSteps = 0;
  bool reServoed = false;
  std::uint64_t steps = 0;
  // Where the steps went: step 1 (compression at the initial friction), step 2 (the friction
  // reductions) and step 3 (the swap's settling and any re-servo); they sum to `steps`.
  std::uint64_t compressionSteps = 0, reductionSteps = 0, finalSteps = 0;
};

/// Runs the procedure on `engine` (a cloud, any contact law set) and leaves it with `calibrated`.
/// Throws ErrorKind::Physical naming e0 and the e reached when e0 is out of reach: denser than the
/// sample gets at zero friction, or looser than it is after step 1.
ConsolidationResult consolidate(Engine& engine, const ContactParams& calibrated, const ConsolidationOptions& options);

/// An imported packing kept as it is (consolidation.mode: as_is): the positions stay, contact history
/// starts at zero, the test law is set, and the volume is held (L = 0) while the stress re-stabilises,
/// until p changes by less than `pressureChange`·|p| over `window` steps, or for `maxSteps` steps
/// (exactly that many when pressureChange = 0).
struct RestabiliseOptions {
  std::uint64_t maxSteps = 100'000;
  double pressureChange = 0.002;    // 0.2 % ...
  std::uint64_t window = 1000;      // ... per 1000 steps
  std::function<bool()> stopRequested;  // polled every window: true throws Error(Interrupted)
};
ConsolidationResult restabilise(Engine& engine, const ContactParams& law, const RestabiliseOptions& options);

}  // namespace sgf
