#pragma once
// Automatic calibration of contact parameters against measured cycles to liquefaction (analysis/README.md §8):
// Nelder–Mead (GSL nmsimplex2) on the objective
//     F = Σ_j w_j (ln N_U,j − ln N*_j)²  +  Σ_j c_j ((CSR_j − CSR*_j)/CSR*_j)²
// over the free parameters, each mapped from its bounds [lo, hi] (optionally log-scaled) to an unbounded
// coordinate u by a logit, so every point tried lies inside the bounds.
//
// Built for an expensive objective evaluated on the MPI farm, where one point is a batch of DEM tests
// (one per target) and an interrupted calibration resumes by replay: the same deterministic GSL iteration is
// rerun from the start, and every point already evaluated is served from an EvaluationCache keyed by the
// bitwise parameter vector, so the evaluator is called only for points it has never seen. A run with budget
// B1 followed by a resumed run with budget B2 > B1 therefore gives exactly the history of one run with B2.
//
// Failures never reach GSL as NaN: a censored test counts as liquefying at its cap (CensoredPolicy::AsCap:
// the true N_U is larger, so this under-penalises when the cap exceeds the target; keep caps well above the
// targets) or as a failure (CensoredPolicy::Penalty); a failed test costs w_j × failurePenalty.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "TestOutcome.h"

namespace sgf {

struct CalibrationParameter {
  std::string name;
  double lo = 0, hi = 1;  // bounds of the physical value (its own unit); lo < hi, and lo > 0 when logScale
  double start = 0.5;     // starting value, strictly inside (lo, hi)
  bool logScale = false;  // bound transform on ln(value) (stiffness spanning a factor of several)

  /// Position t ∈ [0, 1] of a value in the (linear or logarithmic) range, and the value at t, clamped
  /// to [lo, hi]; through core/PortableMath.h, so a point's law is the same on every CPU.
  double unitOf(double value) const;
  double valueAt(double t) const;
};

struct CalibrationTarget {
  std::string name;
  double cycles = 0;       // measured N_U (> 0)
  double weight = 1;       // w_j ≥ 0 on the squared log error
  double csr = 0;          // measured CSR, used only when csrWeight > 0 (then > 0)
  double csrWeight = 0;    // c_j ≥ 0 on the squared relative CSR error
};

/// One DEM test of one target at one parameter point (its outcome is liquefied, censored or failed).
struct TargetResult {
  TestOutcome outcome = TestOutcome::Failed;
  double cycles = 0;  // N_U when Liquefied; the cycle cap (a lower bound of N_U) when Censored; NaN or ≤ 0: as Failed
  double csr = 0;     // CSR = q_max,1/σ0 of the test (needed only by targets with csrWeight > 0; NaN if unknown)
};

/// Results of every target at one parameter point, in the order of the targets.
struct PointResult {
  std::vector<TargetResult> targets;
};

enum class CensoredPolicy {
  AsCap,    // N_U = cap in the log error (the smallest the true N_U can be)
  Penalty,  // like a failed test
};

struct SimplexSettings {
  int maxEvaluations = 100;      // budget: history entries (objective calls made by GSL) at most; ≥ n + 1
  double sizeTolerance = 1e-4;   // stop when GSL's simplex size (RMS vertex–centre distance, in u) falls below
  double initialStep = 0.2;      // initial simplex edge as a fraction of each normalised range (0, 1)
  double failurePenalty = 100;   // term of a failed test, per unit weight: as if off by a factor e^10
  CensoredPolicy censored = CensoredPolicy::AsCap;
};

/// One objective evaluation, in the order the optimiser asked for them.
struct CalibrationEvaluation {
  int index = 0;                    // 0, 1, ... (a store slot: never more than maxEvaluations)
  int firstIndex = 0;               // index of the first evaluation at the same point (== index when new)
  std::vector<double> parameters;   // physical values
  std::vector<double> transformed;  // the optimiser's unbounded coordinates u
  PointResult result;
  std::vector<double> terms;        // contribution of each target to the objective (log and CSR terms)
  double objective = 0;
};

/// Results by the exact parameter vector: two vectors match only if every double is bitwise equal.
class EvaluationCache {
public:
  const PointResult* find(const std::vector<double>& parameters) const;
  void insert(const std::vector<double>& parameters, const PointResult& result);  // keeps an existing entry
  void insert(const std::vector<CalibrationEvaluation>& history);                 // every entry of a history
  std::size_t size() const { return map_.size(); }

private:
  std::map<std::vector<std::uint64_t>, PointResult> map_;
};

enum class CalibrationStatus {
  Converged,        // simplex size below sizeTolerance
  BudgetExhausted,  // maxEvaluations reached (possibly in the middle of an iteration: that iteration is dropped)
  Stalled,          // GSL refused to go on (e.g. a non-finite value in a contraction; cannot happen with our penalties)
};

struct CalibrationResult {
  CalibrationStatus status = CalibrationStatus::BudgetExhausted;
  std::vector<CalibrationEvaluation> history;
  int best = -1;                      // history index of the lowest objective (first of equals)
  std::vector<double> bestParameters; // physical values at best
  double bestObjective = 0;
  int iterations = 0;                 // completed GSL iterations
  double simplexSize = 0;             // after the last completed iteration (u units)
  int evaluatorCalls = 0;             // calls of the evaluator in this run
  int evaluatorPoints = 0;            // points it evaluated (cache misses) in this run
};

/// Sets best, bestParameters and bestObjective from the history (the first of equal lowest objectives).
void selectBest(CalibrationResult& result);

class SimplexCalibration {
public:
  /// Evaluates a batch of physical parameter vectors and returns one PointResult per point, with one
  /// TargetResult per target. The first call of a run brings the whole initial simplex's misses (up to n + 1
  /// points); later calls bring one point each. May throw: the exception leaves run() after GSL is unwound.
  using Evaluator = std::function<std::vector<PointResult>(const std::vector<std::vector<double>>& points)>;
  /// Called for every history entry as it is made (also for cache hits), e.g. to write it to the store.
  using Observer = std::function<void(const CalibrationEvaluation&)>;

  /// Throws Error(BadInput) on empty parameters or targets, bad bounds or start, non-positive target cycles,
  /// negative weights, initialStep outside (0, 1), a budget below n + 1, or a non-positive tolerance.
  SimplexCalibration(std::vector<CalibrationParameter> parameters, std::vector<CalibrationTarget> targets,
                     SimplexSettings settings = {});

  /// Runs (or replays) the calibration from the start. `cache` supplies already-evaluated points and
  /// receives the new ones.
  CalibrationResult run(const Evaluator& evaluate, EvaluationCache& cache, const Observer& observe = {}) const;

  /// F at a point's results, with the per-target terms (log term + CSR term of each target); finite always.
  double objective(const PointResult& result, std::vector<double>* terms = nullptr) const;

  std::vector<double> toPhysical(const std::vector<double>& u) const;  // u → values inside [lo, hi]
  std::vector<double> toTransformed(const std::vector<double>& values) const;  // values in (lo, hi) → u
  /// The initial simplex GSL will ask for: u0, then u0 + s_i e_i (i = 0 ... n−1).
  std::vector<std::vector<double>> initialSimplex() const;

  const std::vector<CalibrationParameter>& parameters() const { return parameters_; }
  const std::vector<CalibrationTarget>& targets() const { return targets_; }
  const SimplexSettings& settings() const { return settings_; }

private:
  std::vector<CalibrationParameter> parameters_;
  std::vector<CalibrationTarget> targets_;
  SimplexSettings settings_;
  std::vector<double> start_, step_;  // u0 and the initial steps s_i in u
};

}  // namespace sgf
