#pragma once
// Morris elementary-effects design (analysis/README.md §7; Morris 1991, Campolongo et al. 2007), following
// SALib's conventions so that a design and its indices can be compared with SALib's: l levels on the
// unit cube {0, 1/(l−1), ..., 1}, jump Δ = l/(2(l−1)), start points x* on the grid with x* + Δ ≤ 1,
// random ±Δ directions and a random order of the parameters, through Morris's
//     B* = (J·x* + (Δ/2)·((2B − J)·D* + J))·P*
// (B strictly lower-triangular ones, J ones, D* random diagonal ±1, P* random permutation). Each
// trajectory has p+1 points and changes every parameter exactly once. Optionally the r trajectories are
// chosen among N random candidates to maximise Campolongo's spread. Deterministic from a 64-bit seed.
//
// The design is pure numbers: the farm (mc/) turns its points into DEM tasks, and MorrisAnalysis turns
// the outputs back into μ, μ*, σ.
#include <cstdint>
#include <string>
#include <vector>

namespace sgf {

struct MorrisParameter {
  std::string name;
  double lo = 0, hi = 1;  // range of the physical value, in the parameter's own unit; lo < hi
  bool logScale = false;  // levels equally spaced in ln(value) (needs lo > 0)
};

enum class TrajectorySelection {
  Random,      // the first r random trajectories (Morris 1991)
  Campolongo,  // r of N random candidates maximising the spread D (Campolongo et al. 2007)
};

enum class CampolongoMethod {
  Auto,        // BruteForce when C(N, r) ≤ kBruteForceLimit, else Local
  BruteForce,  // every r-subset of the N candidates: the exact maximum (combinatorial)
  Local,       // Ruano et al. (2012) local optimisation, as SALib's "local" strategy: near-optimal, O(N² log N + N·r³)
};

inline constexpr double kBruteForceLimit = 200000;  // subsets examined at most by CampolongoMethod::Auto

struct MorrisSettings {
  int trajectories = 50;  // r
  int levels = 6;         // l: even, ≥ 2 (odd l puts x* + Δ off the grid; SALib only warns)
  std::uint64_t seed = 0;
  TrajectorySelection selection = TrajectorySelection::Random;
  int candidates = 0;     // N for Campolongo (≥ r); 0 means 10·r
  CampolongoMethod method = CampolongoMethod::Auto;
};

struct MorrisPoint {
  int trajectory = 0;          // 0 ... r−1
  int step = 0;                // 0 ... p (0 is the trajectory's base point)
  int changed = -1;            // parameter changed from step−1 to step; −1 at step 0
  int sign = 0;                // +1 when it went up by Δ, −1 down, 0 at step 0
  std::vector<int> level;      // grid index 0 ... l−1 per parameter
  std::vector<double> unit;    // unit-cube coordinate level/(l−1) per parameter
  std::vector<double> value;   // physical value per parameter (in MorrisParameter's unit)
};

/// Campolongo's distance between two trajectories of unit-cube points (each (p+1) rows of p values):
/// the sum over every pair of points (one from each) of their Euclidean distance.
double trajectoryDistance(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b);

/// Campolongo's spread of a set of trajectories, D = sqrt(Σ over pairs of d²), from the N×N distance matrix
/// (row-major, N = sqrt(distances.size())).
double trajectorySpread(const std::vector<double>& distances, const std::vector<int>& chosen);

/// The r of N trajectories maximising trajectorySpread, sorted by index. Local (Ruano et al. 2012): for each
/// i = 1 ... r−1, start from the candidate whose i farthest candidates give the largest spread together with
/// it, then add one candidate at a time, each the one that increases the spread most; keep the best of the
/// r−1 sets. Ties go to the lower index. BruteForce beyond 1e9 subsets is refused (BadInput).
std::vector<int> selectTrajectories(const std::vector<double>& distances, int r, CampolongoMethod method);

class MorrisDesign {
public:
  /// Throws Error(BadInput) for p < 1, r < 1, odd or < 2 levels, lo ≥ hi, non-finite bounds, a log scale
  /// with lo ≤ 0, or N < r.
  MorrisDesign(std::vector<MorrisParameter> parameters, MorrisSettings settings);

  int parameterCount() const { return static_cast<int>(parameters_.size()); }
  int trajectoryCount() const { return settings_.trajectories; }
  int levels() const { return settings_.levels; }
  double delta() const;  // Δ = l/(2(l−1)) in unit-cube coordinates
  const std::vector<MorrisParameter>& parameters() const { return parameters_; }
  const MorrisSettings& settings() const { return settings_; }

  /// r(p+1) points, trajectory by trajectory, step by step: point(t, s) = points()[t·(p+1) + s].
  const std::vector<MorrisPoint>& points() const { return points_; }
  const MorrisPoint& point(int trajectory, int step) const;

  /// The candidates kept (indices into the N generated, increasing); 0 ... r−1 for Random selection.
  const std::vector<int>& selected() const { return selected_; }
  /// Campolongo's spread D of the kept trajectories (computed for either selection).
  double spread() const { return spread_; }

  /// Physical value of parameter i at unit-cube coordinate u ∈ [0, 1] (linear or log scale).
  double scale(int i, double u) const;

private:
  std::vector<MorrisParameter> parameters_;
  MorrisSettings settings_;
  std::vector<MorrisPoint> points_;
  std::vector<int> selected_;
  double spread_ = 0;
};

}  // namespace sgf
