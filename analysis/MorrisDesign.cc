#include "MorrisDesign.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "Error.h"
#include "PortableMath.h"
#include "RandomStream.h"

namespace sgf {

namespace {

using Levels = std::vector<std::vector<int>>;  // (p+1) rows of p grid indices

// One trajectory by Morris's B* in grid-index units (Δ = l/2 grid steps), so that every point is exactly on
// the grid. Draws, in this order: x* (p values in {0, ..., l/2 − 1}, i.e. x* + Δ ≤ 1), the p signs of D*,
// then the permutation P* (gsl_ran_shuffle).
Levels randomTrajectory(gsl_rng* rng, int p, int l) {
  const int half = l / 2;
  Eigen::RowVectorXi xStar(p);
  for (int j = 0; j < p; ++j) xStar(j) = static_cast<int>(gsl_rng_uniform_int(rng, half));
  Eigen::VectorXi d(p);
  for (int j = 0; j < p; ++j) d(j) = gsl_rng_uniform_int(rng, 2) == 1 ? 1 : -1;
  std::vector<int> perm(p);
  std::iota(perm.begin(), perm.end(), 0);
  gsl_ran_shuffle(rng, perm.data(), perm.size(), sizeof(int));

  Eigen::MatrixXi b = Eigen::MatrixXi::Zero(p + 1, p);
  for (int k = 0; k <= p; ++k)
    for (int j = 0; j < k; ++j) b(k, j) = 1;
  const Eigen::MatrixXi j1 = Eigen::MatrixXi::Ones(p + 1, p);
  Eigen::MatrixXi permutation = Eigen::MatrixXi::Zero(p, p);
  for (int j = 0; j < p; ++j) permutation(perm[j], j) = 1;
  // (2B − J)·D* + J has entries 0 or 2: halved, it says which coordinates sit at x* + Δ.
  const Eigen::MatrixXi up = ((2 * b - j1) * d.asDiagonal() + j1) / 2;
  const Eigen::MatrixXi bStar = (Eigen::VectorXi::Ones(p + 1) * xStar + half * up) * permutation;

  Levels rows(p + 1, std::vector<int>(p));
  for (int k = 0; k <= p; ++k)
    for (int j = 0; j < p; ++j) rows[k][j] = bStar(k, j);
  return rows;
}

std::vector<std::vector<double>> toUnit(const Levels& levels, int l) {
  std::vector<std::vector<double>> u(levels.size());
  for (std::size_t k = 0; k < levels.size(); ++k)
    for (int v : levels[k]) u[k].push_back(static_cast<double>(v) / (l - 1));
  return u;
}

double combinations(int n, int r) {
  double c = 1;
  for (int k = 1; k <= r; ++k) c = c * (n - r + k) / k;
  return c;
}

int matrixSize(const std::vector<double>& distances) {
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(distances.size()))));
  if (static_cast<std::size_t>(n) * n != distances.size()) badInput("Morris: the distance matrix is not square");
  return n;
}

// Exact maximum of Σ over pairs of d² by depth-first enumeration of the r-subsets (lexicographic order,
// so ties keep the first subset).
struct BruteForce {
  const std::vector<double>& sq;
  int n, r;
  std::vector<int> current, best;
  double bestValue = -1;
  void run(int next, double value) {
    if (static_cast<int>(current.size()) == r) {
      if (value > bestValue) { bestValue = value; best = current; }
      return;
    }
    for (int j = next; j <= n - (r - static_cast<int>(current.size())); ++j) {
      double add = 0;
      for (int s : current) add += sq[static_cast<std::size_t>(s) * n + j];
      current.push_back(j);
      run(j + 1, value + add);
      current.pop_back();
    }
  }
};

std::vector<int> localOptimisation(const std::vector<double>& sq, const std::vector<double>& distances, int n, int r) {
  auto pairSum = [&](const std::vector<int>& set) {
    double s = 0;
    for (std::size_t a = 0; a < set.size(); ++a)
      for (std::size_t b = a + 1; b < set.size(); ++b) s += sq[static_cast<std::size_t>(set[a]) * n + set[b]];
    return s;
  };
  // Every row's other candidates by decreasing distance (ties: lower index first).
  std::vector<std::vector<int>> farthest(n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b)
      if (b != a) farthest[a].push_back(b);
    std::stable_sort(farthest[a].begin(), farthest[a].end(), [&](int x, int y) {
      return distances[static_cast<std::size_t>(a) * n + x] > distances[static_cast<std::size_t>(a) * n + y];
    });
  }
  std::vector<int> best;
  double bestValue = -1;
  for (int i = 1; i < r; ++i) {
    // Stage 1: a candidate together with its i farthest candidates.
    std::vector<int> set;
    double setValue = -1;
    for (int a = 0; a < n; ++a) {
      std::vector<int> s(farthest[a].begin(), farthest[a].begin() + i);
      s.push_back(a);
      const double v = pairSum(s);
      if (v > setValue) { setValue = v; set = s; }
    }
    // Stage 2: grow to r, one candidate at a time, each the largest increase of the spread.
    std::vector<char> in(n, 0);
    for (int s : set) in[s] = 1;
    while (static_cast<int>(set.size()) < r) {
      int pick = -1;
      double pickGain = -1;
      for (int j = 0; j < n; ++j) {
        if (in[j]) continue;
        double gain = 0;
        for (int s : set) gain += sq[static_cast<std::size_t>(s) * n + j];
        if (gain > pickGain) { pickGain = gain; pick = j; }
      }
      set.push_back(pick);
      in[pick] = 1;
      setValue += pickGain;
    }
    if (setValue > bestValue) { bestValue = setValue; best = set; }
  }
  std::sort(best.begin(), best.end());
  return best;
}

}  // namespace

double trajectoryDistance(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  double d = 0;
  for (const auto& x : a)
    for (const auto& y : b) {
      if (x.size() != y.size()) badInput("Morris: trajectories of different dimensions");
      double s = 0;
      for (std::size_t z = 0; z < x.size(); ++z) s += (x[z] - y[z]) * (x[z] - y[z]);
      d += std::sqrt(s);
    }
  return d;
}

double trajectorySpread(const std::vector<double>& distances, const std::vector<int>& chosen) {
  const int n = matrixSize(distances);
  double s = 0;
  for (std::size_t a = 0; a < chosen.size(); ++a)
    for (std::size_t b = a + 1; b < chosen.size(); ++b) {
      const double d = distances[static_cast<std::size_t>(chosen[a]) * n + chosen[b]];
      s += d * d;
    }
  return std::sqrt(s);
}

std::vector<int> selectTrajectories(const std::vector<double>& distances, int r, CampolongoMethod method) {
  const int n = matrixSize(distances);
  if (r < 1 || r > n) badInput("Morris: cannot choose " + std::to_string(r) + " of " + std::to_string(n) + " trajectories");
  if (r == 1) return {0};  // every single trajectory has spread 0
  if (r == n) {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  std::vector<double> sq(distances.size());
  for (std::size_t k = 0; k < sq.size(); ++k) sq[k] = distances[k] * distances[k];
  const double subsets = combinations(n, r);
  if (method == CampolongoMethod::Auto)
    method = subsets <= kBruteForceLimit ? CampolongoMethod::BruteForce : CampolongoMethod::Local;
  if (method == CampolongoMethod::BruteForce) {
    if (subsets > 1e9)
      badInput("Morris: brute-force selection of " + std::to_string(r) + " of " + std::to_string(n) +
               " trajectories examines too many subsets; use the local method");
    BruteForce bf{sq, n, r, {}, {}, -1};
    bf.run(0, 0.0);
    return bf.best;
  }
  return localOptimisation(sq, distances, n, r);
}

MorrisDesign::MorrisDesign(std::vector<MorrisParameter> parameters, MorrisSettings settings)
    : parameters_(std::move(parameters)), settings_(settings) {
  const int p = parameterCount(), r = settings_.trajectories, l = settings_.levels;
  if (p < 1) badInput("Morris: no parameters");
  if (r < 1) badInput("Morris: trajectories must be ≥ 1, got " + std::to_string(r));
  if (l < 2 || l % 2 != 0) badInput("Morris: levels must be even and ≥ 2, got " + std::to_string(l));
  for (const MorrisParameter& par : parameters_) {
    if (!std::isfinite(par.lo) || !std::isfinite(par.hi) || !(par.lo < par.hi))
      badInput("Morris: parameter '" + par.name + "' needs finite lo < hi");
    if (par.logScale && !(par.lo > 0)) badInput("Morris: log-scaled parameter '" + par.name + "' needs lo > 0");
  }
  int n = r;
  if (settings_.selection == TrajectorySelection::Campolongo) {
    n = settings_.candidates > 0 ? settings_.candidates : 10 * r;
    if (n < r) badInput("Morris: " + std::to_string(n) + " candidates cannot give " + std::to_string(r) + " trajectories");
  }

  RandomStream rng(streamSeed(settings_.seed, stream::kMorrisDesign, 0.0, 0));
  std::vector<Levels> candidates;
  candidates.reserve(n);
  for (int c = 0; c < n; ++c) candidates.push_back(randomTrajectory(rng.get(), p, l));
  std::vector<std::vector<std::vector<double>>> unit;
  unit.reserve(n);
  for (const Levels& c : candidates) unit.push_back(toUnit(c, l));

  if (settings_.selection == TrajectorySelection::Campolongo) {
    std::vector<double> dist(static_cast<std::size_t>(n) * n, 0.0);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        dist[static_cast<std::size_t>(a) * n + b] = dist[static_cast<std::size_t>(b) * n + a] =
            trajectoryDistance(unit[a], unit[b]);
    selected_ = selectTrajectories(dist, r, settings_.method);
  } else {
    selected_.resize(r);
    std::iota(selected_.begin(), selected_.end(), 0);
  }
  std::vector<double> kept(static_cast<std::size_t>(r) * r, 0.0);
  for (int a = 0; a < r; ++a)
    for (int b = a + 1; b < r; ++b)
      kept[static_cast<std::size_t>(a) * r + b] = kept[static_cast<std::size_t>(b) * r + a] =
          trajectoryDistance(unit[selected_[a]], unit[selected_[b]]);
  std::vector<int> all(r);
  std::iota(all.begin(), all.end(), 0);
  spread_ = trajectorySpread(kept, all);

  points_.reserve(static_cast<std::size_t>(r) * (p + 1));
  for (int t = 0; t < r; ++t) {
    const Levels& c = candidates[selected_[t]];
    for (int s = 0; s <= p; ++s) {
      MorrisPoint pt;
      pt.trajectory = t;
      pt.step = s;
      pt.level = c[s];
      for (int j = 0; j < p; ++j) {
        pt.unit.push_back(unit[selected_[t]][s][j]);
        pt.value.push_back(scale(j, pt.unit.back()));
        if (s > 0 && c[s][j] != c[s - 1][j]) {
          pt.changed = j;
          pt.sign = c[s][j] > c[s - 1][j] ? 1 : -1;
        }
      }
      points_.push_back(std::move(pt));
    }
  }
}

double MorrisDesign::delta() const {
  return settings_.levels / (2.0 * (settings_.levels - 1));
}

const MorrisPoint& MorrisDesign::point(int trajectory, int step) const {
  return points_.at(static_cast<std::size_t>(trajectory) * (parameterCount() + 1) + step);
}

double MorrisDesign::scale(int i, double u) const {
  const MorrisParameter& par = parameters_.at(i);
  if (u <= 0) return par.lo;  // the ends of the range exactly, whatever the rounding of the scale
  if (u >= 1) return par.hi;
  const double v = par.logScale ? portable::exp(portable::log(par.lo) + u * (portable::log(par.hi) - portable::log(par.lo)))
                                : par.lo + u * (par.hi - par.lo);
  return std::clamp(v, par.lo, par.hi);
}

}  // namespace sgf
