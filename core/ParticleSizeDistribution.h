#pragma once
// Particle size distributions as sieve tables (core/README.md §1): sizes d_i [m] and cumulative mass percent
// finer P_i [%]. Between sieves P is linear in ln d (the mass density per ln d is constant there), the
// usual reading of a grading curve on log paper; P = 0 below the first sieve and 100 above the last.
// A first sieve with P_0 > 0 holds that much mass exactly at d_0 (a perturbed curve may have one).
#include <cstddef>
#include <vector>

#include "RandomStream.h"

namespace sgf {

/// Sieve size below which a grain counts as fines (0.075 mm, ASTM No. 200) [m].
inline constexpr double kDefaultFinesSize = 0.075e-3;

class ParticleSizeDistribution {
public:
  /// sizes [m], strictly increasing; percentFiner [%], non-decreasing within [0, 100], the last 100.
  /// Throws ErrorKind::BadInput naming the offending sieve.
  ParticleSizeDistribution(std::vector<double> sizes, std::vector<double> percentFiner);

  const std::vector<double>& sizes() const { return sizes_; }                // d_i [m]
  const std::vector<double>& percentFiner() const { return percentFiner_; }  // P_i [%]
  std::size_t sieveCount() const { return sizes_.size(); }

  /// P(d) [%] of a size d [m].
  double percentFinerAt(double d) const;
  /// D_x [m]: the smallest size with P(D_x) ≥ x, x in [0, 100] [%] (BadInput outside).
  double sizeAtPercent(double x) const;
  double d10() const { return sizeAtPercent(10); }  // [m]
  double d30() const { return sizeAtPercent(30); }  // [m]
  double d50() const { return sizeAtPercent(50); }  // [m]
  double d60() const { return sizeAtPercent(60); }  // [m]
  double cu() const { return d60() / d10(); }                    // coefficient of uniformity [-]
  double cc() const { return d30() * d30() / (d10() * d60()); }  // coefficient of curvature [-]
  /// Percent finer than dFines [m]: the fines content [%].
  double finesContent(double dFines = kDefaultFinesSize) const { return percentFinerAt(dFines); }

  /// The percent finer *by number* [%] on the same sieves, of this curve read as a mass curve: the
  /// number density per ln d is the mass density per ln d over d³, integrated exactly over each
  /// log-linear interval (an atom at d_0 counts P_0/d_0³). Between sieves the returned table is again
  /// read log-linearly, which is not exactly the number curve there (Ottawa F65: Cu 1.761 vs 1.766).
  ParticleSizeDistribution numberBased() const;

private:
  std::vector<double> sizes_, percentFiner_;
};

/// The fixes the perturbation needed, per kind, with the sieve indices (fine to coarse) they hit.
/// A sieve may appear in both a clamp and a raise (clamped to 0, then raised to the running maximum).
struct PsdRepairs {
  std::vector<std::size_t> clampedBelow;  // perturbed P_i < 0, set to 0
  std::vector<std::size_t> clampedAbove;  // perturbed P_i > 100, set to 100
  std::vector<std::size_t> raised;        // below a finer sieve's value, raised to the running maximum
  std::size_t count() const { return clampedBelow.size() + clampedAbove.size() + raised.size(); }
};

struct PerturbedPsd {
  ParticleSizeDistribution psd;  // the repaired curve, on the target's sieves
  std::vector<double> w;         // the standard normal draws w_i [-], one per sieve (the coarsest's unused)
  std::vector<double> raw;       // P_i^target·(1 + w_i·COV_i) before repair [%]; the coarsest is pinned
  PsdRepairs repairs;            // at 100 and never counted as a repair
};

/// One realization of paper Eq. 3, P_i = P_i^target·(1 + w_i·COV_i), w_i ~ N(0, 1) independent per sieve,
/// followed by the repair of core/README.md §1: clamp to [0, 100], running maximum from fine to coarse, the
/// coarsest sieve kept at 100 %. `cov` [-] is one value for all sieves or one per sieve, each ≥ 0.
/// Exactly one Gaussian draw per sieve is taken from `rng` (stream::kPsd) whatever the COV, so a COV
/// of 0 reproduces the target bit for bit and the draws never shift another stream.
PerturbedPsd perturb(const ParticleSizeDistribution& target, const std::vector<double>& cov,
                     const RandomStream& rng);

}  // namespace sgf
