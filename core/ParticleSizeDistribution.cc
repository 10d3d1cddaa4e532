#include "ParticleSizeDistribution.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "Error.h"
#include "PortableMath.h"

namespace sgf {

namespace {

std::string sieveName(std::size_t i, double d) {
  std::ostringstream os;
  os << "sieve " << i + 1 << " (d = " << d * 1e3 << " mm)";
  return os.str();
}

}  // namespace

ParticleSizeDistribution::ParticleSizeDistribution(std::vector<double> sizes, std::vector<double> percentFiner)
    : sizes_(std::move(sizes)), percentFiner_(std::move(percentFiner)) {
  const std::string what = "particle size distribution: ";
  if (sizes_.size() != percentFiner_.size())
    badInput(what + std::to_string(sizes_.size()) + " sieve sizes but " + std::to_string(percentFiner_.size()) +
             " percents finer");
  if (sizes_.size() < 2)
    badInput(what + "needs at least 2 sieves, got " + std::to_string(sizes_.size()));
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    const double d = sizes_[i], p = percentFiner_[i];
    if (!std::isfinite(d) || !(d > 0)) badInput(what + sieveName(i, d) + ": the size must be positive and finite [m]");
    if (i > 0 && !(d > sizes_[i - 1]))
      badInput(what + sieveName(i, d) + ": sizes must increase strictly, but the previous sieve is " +
               sieveName(i - 1, sizes_[i - 1]));
    if (!std::isfinite(p) || p < 0 || p > 100)
      badInput(what + sieveName(i, d) + ": percent finer " + std::to_string(p) + " is outside [0, 100]");
    if (i > 0 && p < percentFiner_[i - 1])
      badInput(what + sieveName(i, d) + ": percent finer " + std::to_string(p) + " is below the " +
               std::to_string(percentFiner_[i - 1]) + " of the finer " + sieveName(i - 1, sizes_[i - 1]));
  }
  if (percentFiner_.back() != 100)
    badInput(what + "the last " + sieveName(sizes_.size() - 1, sizes_.back()) + " must pass 100 %, it passes " +
             std::to_string(percentFiner_.back()) + " %");
}

double ParticleSizeDistribution::percentFinerAt(double d) const {
  if (d < sizes_.front()) return 0;
  if (d >= sizes_.back()) return 100;
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(sizes_.begin(), sizes_.end(), d) - sizes_.begin());
  const double f = portable::log(d / sizes_[i - 1]) / portable::log(sizes_[i] / sizes_[i - 1]);
  return percentFiner_[i - 1] + f * (percentFiner_[i] - percentFiner_[i - 1]);
}

double ParticleSizeDistribution::sizeAtPercent(double x) const {
  if (!(x >= 0 && x <= 100)) badInput("particle size distribution: D_x needs x in [0, 100] %, got " + std::to_string(x));
  if (x <= percentFiner_.front()) return sizes_.front();
  // The first sieve reaching x; flat stretches below it are skipped, so D_x is the smallest such size.
  const std::size_t i = static_cast<std::size_t>(
      std::lower_bound(percentFiner_.begin(), percentFiner_.end(), x) - percentFiner_.begin());
  const double f = (x - percentFiner_[i - 1]) / (percentFiner_[i] - percentFiner_[i - 1]);
  return sizes_[i - 1] * portable::exp(f * portable::log(sizes_[i] / sizes_[i - 1]));
}

ParticleSizeDistribution ParticleSizeDistribution::numberBased() const {
  // Mass density per ln d on interval i is m_i = ΔP_i / Δln d; its number ∝ m_i·∫ d⁻³ dln d.
  std::vector<double> cumulative(sizes_.size());
  cumulative[0] = percentFiner_[0] / (sizes_[0] * sizes_[0] * sizes_[0]);
  for (std::size_t i = 1; i < sizes_.size(); ++i) {
    const double lo = sizes_[i - 1], hi = sizes_[i];
    const double m = (percentFiner_[i] - percentFiner_[i - 1]) / portable::log(hi / lo);
    cumulative[i] = cumulative[i - 1] + m * (1 / (lo * lo * lo) - 1 / (hi * hi * hi)) / 3;
  }
  const double total = cumulative.back();
  for (double& c : cumulative) c = 100 * c / total;
  cumulative.back() = 100;  // exactly, whatever the division rounded to
  return ParticleSizeDistribution(sizes_, std::move(cumulative));
}

PerturbedPsd perturb(const ParticleSizeDistribution& target, const std::vector<double>& cov, const RandomStream& rng) {
  const std::size_t n = target.sieveCount();
  if (cov.size() != 1 && cov.size() != n)
    badInput("PSD perturbation: COV needs one value or one per sieve (" + std::to_string(n) + "), got " +
             std::to_string(cov.size()));
  for (std::size_t i = 0; i < cov.size(); ++i)
    if (!std::isfinite(cov[i]) || cov[i] < 0)
      badInput("PSD perturbation: COV " + std::to_string(cov[i]) + (cov.size() > 1 ? " of sieve " + std::to_string(i + 1) : "") +
               " must be finite and >= 0");

  std::vector<double> w(n), raw(n), p(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = rng.standardNormal();
  PsdRepairs repairs;
  const std::vector<double>& base = target.percentFiner();
  double runningMax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = cov.size() == 1 ? cov[0] : cov[i];
    raw[i] = base[i] * (1 + w[i] * c);
    if (i + 1 == n) {
      raw[i] = 100;  // a grading curve ends at 100 % by definition: pinned, not repaired
      p[i] = 100;
      break;
    }
    double v = raw[i];
    if (v < 0) {
      v = 0;
      repairs.clampedBelow.push_back(i);
    } else if (v > 100) {
      v = 100;
      repairs.clampedAbove.push_back(i);
    }
    if (i > 0 && v < runningMax) {
      v = runningMax;
      repairs.raised.push_back(i);
    }
    runningMax = v;
    p[i] = v;
  }
  return PerturbedPsd{ParticleSizeDistribution(target.sizes(), std::move(p)), std::move(w), std::move(raw),
                      std::move(repairs)};
}

}  // namespace sgf
