#pragma once
// Random samples of a (perturbed) PSD, core/README.md §1: grain sizes drawn so that the generated *mass*
// distribution follows the curve (or, as an option, the number distribution, as YADE's makeCloud does
// by default), a cell size from one of three policies, and a gas-like cloud placed largest first.
//
// Drawing by mass: the mass density per ln d is constant on each sieve interval (the log-linear
// reading of the curve), so the number density per ln d is ∝ d⁻³ there. An interval is chosen with
// probability ∝ ΔP_i·⟨d⁻³⟩_i, ⟨d⁻³⟩_i = (d_lo⁻³ − d_hi⁻³)/(3·ln(d_hi/d_lo)), and d inside it by the
// inverse CDF d = (d_lo⁻³ − U·(d_lo⁻³ − d_hi⁻³))^(−1/3). Drawing by number: interval ∝ ΔP_i, d
// log-uniform inside. An atom P_0 > 0 at the first sieve is drawn as d = d_0 with weight P_0·d_0⁻³
// (by mass) or P_0 (by number).
#include <cstddef>
#include <vector>

#include "ParticleSizeDistribution.h"
#include "PeriodicCell.h"
#include "RandomStream.h"

namespace sgf {

enum class CellPolicy {
  Particles,          // (a) N given; the cell follows from the true grain sizes
  FixedCell,          // (b) consolidated edge L given; grains are drawn until they fill L³/(1+e0)
  FixedCellAndCount,  // (c) L and N given; every size scaled by one factor s to fill L³/(1+e0)
};

enum class SizeBasis { Mass, Number };

const char* toString(CellPolicy policy);
const char* toString(SizeBasis basis);

struct SampleSpec {
  CellPolicy policy = CellPolicy::Particles;
  std::size_t particleCount = 3000;      // N (Particles, FixedCellAndCount): the paper's converged RVE
  double cellEdge = 4e-3;                // L [m] of the consolidated cube (FixedCell, FixedCellAndCount)
  double voidRatio = 0.608;              // e0 [-] of that cube: solid volume L³/(1+e0)
  double cloudSolidFraction = 0.30;      // φ_cloud [-] of the gas-like cloud's cube
  SizeBasis drawBy = SizeBasis::Mass;
  double finesSize = kDefaultFinesSize;  // d_fines [m]
  int placementAttempts = 5000;          // random tries per sphere before the cloud counts as jammed
  std::size_t maxParticles = 5'000'000;  // FixedCell stops with BadInput rather than exhaust memory
};

/// Grading of a set of grains, by mass (weights d³) or by number, from their empirical distribution.
struct GradingStatistics {
  std::vector<double> percentFiner;  // at the target's sieve sizes, grains with d ≤ d_i [%]
  double d10 = 0, d30 = 0, d50 = 0, d60 = 0;  // [m]: cumulative fraction over sorted diameters,
                                              // linearly interpolated between neighbouring grains
  double cu = 0;     // D60/D10 [-]
  double cc = 0;     // D30²/(D10·D60) [-]
  double fines = 0;  // percent with d ≤ d_fines [%]
};

GradingStatistics measureGrading(std::vector<double> diameters, const std::vector<double>& sieveSizes,
                                 SizeBasis by, double finesSize = kDefaultFinesSize);

struct Sample {
  CellPolicy policy = CellPolicy::Particles;
  SizeBasis drawBy = SizeBasis::Mass;
  double cloudEdge = 0;         // edge of the cloud's periodic cube [m], solid fraction φ_cloud
  double consolidatedEdge = 0;  // L [m] of FixedCell / FixedCellAndCount; 0 for Particles
  double scaleFactor = 1;       // s [-] applied to every drawn size (FixedCellAndCount), else 1
  std::size_t count = 0;        // N
  double solidVolume = 0;       // Σ 4/3·π·r³ [m³]
  std::vector<double> radius;   // [m], largest first
  std::vector<Vec3> position;   // [m], in [0, cloudEdge)³, aligned with radius
  // Of the drawn sizes before the scale factor (d/s): the shape of the grading, comparable with the
  // target sieve by sieve; the grains' own D_x are s·D_x (Cu and Cc do not depend on s).
  GradingStatistics byMass, byNumber;

  PeriodicCell cell() const { return PeriodicCell::cube(cloudEdge); }
};

class SampleGenerator {
public:
  /// Throws ErrorKind::BadInput for a spec out of range.
  SampleGenerator(ParticleSizeDistribution psd, SampleSpec spec);

  const ParticleSizeDistribution& psd() const { return psd_; }
  const SampleSpec& spec() const { return spec_; }

  /// One grain diameter [m] at the curve's true sizes; takes exactly two uniforms from rng.
  double drawDiameter(const RandomStream& rng) const;
  std::vector<double> drawDiameters(std::size_t n, const RandomStream& rng) const;

  /// Sizes from `radii` (stream::kRadii), positions from `placement` (stream::kPlacement). Throws
  /// ErrorKind::Physical, with the policy, N and φ_cloud, when the cloud cannot be placed.
  Sample generate(const RandomStream& radii, const RandomStream& placement) const;

private:
  ParticleSizeDistribution psd_;
  SampleSpec spec_;
  std::vector<double> cumulativeWeight_;  // per element: [0] the atom at d_0, [i] interval (d_{i-1}, d_i]
};

/// COV_t [-] of one COV's realizations (paper Table 3): the mean over sieves of the standard deviation
/// (n − 1) over the mean of the generated percent finer. Rows are realizations, columns the target's
/// sieves. Sieves whose target is 0 % or 100 % are left out (a reading, core/README.md §1: their COV is
/// undefined or zero), and so is a sieve whose generated mean is 0. BadInput with fewer than two rows.
double covT(const std::vector<std::vector<double>>& percentFiner, const ParticleSizeDistribution& target);
double covT(const std::vector<Sample>& samples, const ParticleSizeDistribution& target, SizeBasis by = SizeBasis::Mass);

}  // namespace sgf
