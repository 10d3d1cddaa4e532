#include "SampleGenerator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "Error.h"
#include "PortableMath.h"
#include "RandomPacking.h"

namespace sgf {

namespace {

double cube(double x) { return x * x * x; }
double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * cube(r); }

double totalVolumeOfDiameters(const std::vector<double>& d) {
  double v = 0;
  for (const double x : d) v += sphereVolume(x / 2);
  return v;
}

// D_x of the empirical distribution: cumulative[k] is the fraction of grains 0..k (sorted ascending).
double empiricalSize(const std::vector<double>& sorted, const std::vector<double>& cumulative, double fraction) {
  if (fraction <= cumulative.front()) return sorted.front();
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), fraction) - cumulative.begin()),
      sorted.size() - 1);
  const double span = cumulative[k] - cumulative[k - 1];
  const double f = span > 0 ? (fraction - cumulative[k - 1]) / span : 1.0;
  return sorted[k - 1] + f * (sorted[k] - sorted[k - 1]);
}

}  // namespace

const char* toString(CellPolicy policy) {
  switch (policy) {
    case CellPolicy::Particles: return "particles";
    case CellPolicy::FixedCell: return "fixed cell";
    case CellPolicy::FixedCellAndCount: return "fixed cell and count";
  }
  return "?";
}

const char* toString(SizeBasis basis) { return basis == SizeBasis::Mass ? "mass" : "number"; }

GradingStatistics measureGrading(std::vector<double> diameters, const std::vector<double>& sieveSizes, SizeBasis by,
                                 double finesSize) {
  if (diameters.empty()) badInput("grading statistics need at least one grain");
  std::sort(diameters.begin(), diameters.end());
  std::vector<double> cumulative(diameters.size());
  double sum = 0;
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    sum += by == SizeBasis::Mass ? cube(diameters[k]) : 1.0;
    cumulative[k] = sum;
  }
  for (double& c : cumulative) c /= sum;
  cumulative.back() = 1;

  // Percent of grains with d ≤ size, the target's own convention at a sieve (P(d_i) includes d_i).
  const auto finer = [&](double size) {
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(diameters.begin(), diameters.end(), size) - diameters.begin());
    return k == 0 ? 0.0 : 100 * cumulative[k - 1];
  };
  GradingStatistics g;
  g.percentFiner.reserve(sieveSizes.size());
  for (const double s : sieveSizes) g.percentFiner.push_back(finer(s));
  g.d10 = empiricalSize(diameters, cumulative, 0.10);
  g.d30 = empiricalSize(diameters, cumulative, 0.30);
  g.d50 = empiricalSize(diameters, cumulative, 0.50);
  g.d60 = empiricalSize(diameters, cumulative, 0.60);
  g.cu = g.d60 / g.d10;
  g.cc = g.d30 * g.d30 / (g.d10 * g.d60);
  g.fines = finer(finesSize);
  return g;
}

SampleGenerator::SampleGenerator(ParticleSizeDistribution psd, SampleSpec spec)
    : psd_(std::move(psd)), spec_(spec) {
  const std::string what = std::string("sample (") + toString(spec_.policy) + " policy): ";
  const bool needsCount = spec_.policy != CellPolicy::FixedCell;
  const bool needsCell = spec_.policy != CellPolicy::Particles;
  if (needsCount && spec_.particleCount == 0) badInput(what + "the particle count must be at least 1");
  if (needsCell && !(std::isfinite(spec_.cellEdge) && spec_.cellEdge > 0))
    badInput(what + "the cell edge must be positive [m], got " + std::to_string(spec_.cellEdge));
  if (needsCell && !(std::isfinite(spec_.voidRatio) && spec_.voidRatio > 0))
    badInput(what + "the void ratio must be positive, got " + std::to_string(spec_.voidRatio));
  if (!(spec_.cloudSolidFraction > 0 && spec_.cloudSolidFraction < 1))
    badInput(what + "the cloud's solid fraction must be in (0, 1), got " + std::to_string(spec_.cloudSolidFraction));
  if (!(std::isfinite(spec_.finesSize) && spec_.finesSize > 0))
    badInput(what + "the fines size must be positive [m], got " + std::to_string(spec_.finesSize));
  if (spec_.placementAttempts < 1) badInput(what + "placement needs at least one attempt per sphere");

  const std::vector<double>& d = psd_.sizes();
  const std::vector<double>& p = psd_.percentFiner();
  cumulativeWeight_.resize(d.size());
  const bool byMass = spec_.drawBy == SizeBasis::Mass;
  double sum = byMass ? p[0] / cube(d[0]) : p[0];
  cumulativeWeight_[0] = sum;
  for (std::size_t i = 1; i < d.size(); ++i) {
    const double dp = p[i] - p[i - 1];
    sum += byMass ? dp * (1 / cube(d[i - 1]) - 1 / cube(d[i])) / (3 * portable::log(d[i] / d[i - 1])) : dp;
    cumulativeWeight_[i] = sum;
  }
}

double SampleGenerator::drawDiameter(const RandomStream& rng) const {
  const double u = rng.uniform() * cumulativeWeight_.back();
  const double v = rng.uniform();
  // Zero-weight intervals (flat stretches of the curve) have equal cumulative bounds and are never hit.
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(cumulativeWeight_.begin(), cumulativeWeight_.end(), u) -
                               cumulativeWeight_.begin()),
      cumulativeWeight_.size() - 1);
  const std::vector<double>& d = psd_.sizes();
  if (i == 0) return d[0];
  const double lo = d[i - 1], hi = d[i];
  if (spec_.drawBy == SizeBasis::Number) return lo * portable::exp(v * portable::log(hi / lo));
  const double a = 1 / cube(lo), b = 1 / cube(hi);
  return std::clamp(portable::cbrt(1 / (a - v * (a - b))), lo, hi);
}

std::vector<double> SampleGenerator::drawDiameters(std::size_t n, const RandomStream& rng) const {
  std::vector<double> d(n);
  for (double& x : d) x = drawDiameter(rng);
  return d;
}

Sample SampleGenerator::generate(const RandomStream& radii, const RandomStream& placement) const {
  Sample s;
  s.policy = spec_.policy;
  s.drawBy = spec_.drawBy;
  std::vector<double> drawn;
  const double targetSolid = cube(spec_.cellEdge) / (1 + spec_.voidRatio);
  switch (spec_.policy) {
    case CellPolicy::Particles:
      drawn = drawDiameters(spec_.particleCount, radii);
      break;
    case CellPolicy::FixedCell: {
      s.consolidatedEdge = spec_.cellEdge;
      double v = 0;
      while (v < targetSolid) {
        if (drawn.size() == spec_.maxParticles) {
          std::ostringstream os;
          os << "sample (fixed cell policy): a " << spec_.cellEdge << " m cell at e0 = " << spec_.voidRatio
             << " needs more than " << spec_.maxParticles << " grains of this PSD; use a smaller cell";
          badInput(os.str());
        }
        drawn.push_back(drawDiameter(radii));
        v += sphereVolume(drawn.back() / 2);  // the very sum reported as solidVolume below
      }
      break;
    }
    case CellPolicy::FixedCellAndCount:
      s.consolidatedEdge = spec_.cellEdge;
      drawn = drawDiameters(spec_.particleCount, radii);
      break;
  }

  std::vector<double> r(drawn.size());
  if (spec_.policy == CellPolicy::FixedCellAndCount) {
    // A second pass takes out the rounding of the first cube root, so Σ V matches to round-off.
    double scale = portable::cbrt(targetSolid / totalVolumeOfDiameters(drawn));
    std::vector<double> scaled(drawn.size());
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t k = 0; k < drawn.size(); ++k) scaled[k] = scale * drawn[k];
      if (pass == 0) scale *= portable::cbrt(targetSolid / totalVolumeOfDiameters(scaled));
    }
    s.scaleFactor = scale;
    for (std::size_t k = 0; k < drawn.size(); ++k) r[k] = scaled[k] / 2;
  } else {
    for (std::size_t k = 0; k < drawn.size(); ++k) r[k] = drawn[k] / 2;
  }

  double solid = 0;
  for (const double x : r) solid += sphereVolume(x);
  const double edge = portable::cbrt(solid / spec_.cloudSolidFraction);
  const double rMax = *std::max_element(r.begin(), r.end());
  const std::size_t n = r.size();
  const auto context = [&] {
    std::ostringstream os;
    os << "sample (" << toString(spec_.policy) << " policy, N = " << n << ", phi_cloud = "
       << spec_.cloudSolidFraction << ", cloud cube " << edge << " m): ";
    return os.str();
  };
  if (!(edge > 2 * rMax))
    throw Error(ErrorKind::Physical, context() + "the largest grain (radius " + std::to_string(rMax) +
                                         " m) would touch its own periodic image; lower phi_cloud or add grains");
  Cloud cloud;
  try {
    cloud = placeRandomCloud(std::move(r), PeriodicCell::cube(edge), placement, spec_.placementAttempts);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Physical) throw;
    throw Error(ErrorKind::Physical, context() + e.what() + " (or lower phi_cloud)");
  }
  s.cloudEdge = edge;
  s.count = cloud.radius.size();
  s.solidVolume = solid;
  s.radius = std::move(cloud.radius);
  s.position = std::move(cloud.position);
  s.byMass = measureGrading(drawn, psd_.sizes(), SizeBasis::Mass, spec_.finesSize);
  s.byNumber = measureGrading(std::move(drawn), psd_.sizes(), SizeBasis::Number, spec_.finesSize);
  return s;
}

double covT(const std::vector<std::vector<double>>& percentFiner, const ParticleSizeDistribution& target) {
  const std::size_t n = percentFiner.size(), sieves = target.sieveCount();
  if (n < 2) badInput("COV_t needs at least two realizations, got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    if (percentFiner[k].size() != sieves)
      badInput("COV_t: realization " + std::to_string(k) + " has " + std::to_string(percentFiner[k].size()) +
               " sieves, the target " + std::to_string(sieves));
  double sum = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < sieves; ++i) {
    const double t = target.percentFiner()[i];
    if (t <= 0 || t >= 100) continue;
    double mean = 0;
    for (const auto& row : percentFiner) mean += row[i];
    mean /= static_cast<double>(n);
    if (mean == 0) continue;
    double ss = 0;
    for (const auto& row : percentFiner) ss += (row[i] - mean) * (row[i] - mean);
    sum += std::sqrt(ss / static_cast<double>(n - 1)) / mean;
    ++used;
  }
  if (used == 0) badInput("COV_t: no sieve of the target lies strictly between 0 % and 100 %");
  return sum / static_cast<double>(used);
}

double covT(const std::vector<Sample>& samples, const ParticleSizeDistribution& target, SizeBasis by) {
  std::vector<std::vector<double>> rows;
  rows.reserve(samples.size());
  for (const Sample& s : samples) rows.push_back(by == SizeBasis::Mass ? s.byMass.percentFiner : s.byNumber.percentFiner);
  return covT(rows, target);
}

}  // namespace sgf
