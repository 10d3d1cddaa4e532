#pragma once
// A planar Euler–Bernoulli beam along a vertical axis (analysis/seismic/README.md: tower and monopile as beam
// elements): nodes at increasing elevation z, element e joining nodes e and e+1 with a constant
// section (EI, mass per length, axial compression for the geometric stiffness), point masses with
// rotary inertia. Two DOFs per node, lateral displacement u [m] and rotation θ = du/dz [rad], ordered
// (u0, θ0, u1, θ1, …): the matrices are banded with half-bandwidth 3.
//
// Element matrices (length L, DOFs u1, θ1, u2, θ2), cubic Hermite shape functions:
//   K  = EI/L³ [12 6L −12 6L; 6L 4L² −6L 2L²; −12 −6L 12 −6L; 6L 2L² −6L 4L²]
//   M  = m′L/420 [156 22L 54 −13L; 22L 4L² 13L −3L²; 54 13L 156 −22L; −13L −3L² −22L 4L²]  (consistent)
//   Kg = N/(30L) [36 3L −36 3L; 3L 4L² −3L −L²; −36 −3L 36 −3L; 3L −L² −3L 4L²]  (subtracted: N > 0 compresses)
// A point mass m at a node whose centre of mass sits h above it, with rotary inertia J about the node,
// adds [m m·h; m·h J] to the node's (u, θ) block (J > m·h² keeps M positive definite).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "BandedMatrix.h"

namespace sgf {

struct BeamSection {
  double bendingStiffness = 0;  // EI [N·m²], > 0
  double massPerLength = 0;     // m′ [kg/m] (steel, outfitting and any added water), ≥ 0
  double axialCompression = 0;  // N [N], > 0 in compression (geometric stiffness)
};

struct PointMass {
  std::size_t node = 0;
  double mass = 0;           // [kg]
  double rotaryInertia = 0;  // J [kg·m²] about the node
  double offset = 0;         // h [m]: centre of mass above the node
};

struct ModalResult {
  std::vector<double> frequencies;  // [Hz], increasing
  std::vector<Eigen::VectorXd> shapes;  // full-length mode shapes (zeros at fixed DOFs), M-normalised
};

class BeamModel {
public:
  static constexpr std::size_t kHalfBandwidth = 3;
  static std::size_t uDof(std::size_t node) { return 2 * node; }
  static std::size_t thetaDof(std::size_t node) { return 2 * node + 1; }

  /// Nodes at elevations z [m], strictly increasing; sections.size() == z.size() − 1.
  BeamModel(std::vector<double> z, std::vector<BeamSection> sections);

  void addPointMass(const PointMass& m) { masses_.push_back(m); }

  std::size_t nodes() const { return z_.size(); }
  std::size_t elements() const { return sections_.size(); }
  std::size_t dofs() const { return 2 * z_.size(); }
  const std::vector<double>& z() const { return z_; }
  double length(std::size_t e) const { return z_[e + 1] - z_[e]; }
  const BeamSection& section(std::size_t e) const { return sections_[e]; }
  BeamSection& section(std::size_t e) { return sections_[e]; }
  const std::vector<PointMass>& pointMasses() const { return masses_; }

  /// Elastic bending stiffness; with `geometric`, minus the geometric stiffness of the axial loads.
  BandedMatrix stiffness(bool geometric = false) const;
  BandedMatrix geometricStiffness() const;
  BandedMatrix mass() const;
  /// Total mass of elements and point masses [kg].
  double totalMass() const;

  /// K·x element by element from chord differences (u1 − u2), which keeps the round-off of the large,
  /// nearly cancelling bending terms far below that of a banded product: `elastic` and/or minus the
  /// `geometric` part, as stiffness(geometric) would give.
  Eigen::VectorXd stiffnessTimes(const Eigen::VectorXd& x, bool elastic, bool geometric) const;

  /// ½·xᵀ·K·x element by element as a sum of squares, ½·EI/L·(12a² + b²) with a = (u1 − u2)/L +
  /// (θ1 + θ2)/2 and b = θ2 − θ1, minus (with `geometric`) ½·N·L/30·(36a² − 30a·s + 7.5s² + 2.5b²),
  /// s = θ1 + θ2 [J]: free of the cancellation a banded product suffers (energy checks).
  double strainEnergy(const Eigen::VectorXd& x, bool geometric) const;

  /// Internal bending moment EI·u″ [N·m] at every node: the mean of the adjacent elements' end
  /// values (one element at the ends). `x` has dofs() entries.
  void nodalMoments(const Eigen::VectorXd& x, std::vector<double>& out) const;

private:
  std::vector<double> z_;
  std::vector<BeamSection> sections_;
  std::vector<PointMass> masses_;
};

/// The `count` lowest modes of K·φ = ω²·M·φ with the DOFs in `fixed` removed (dense, GeneralizedSelf-
/// AdjointEigenSolver): fine for the few hundred DOFs of a turbine. Throws Error(Numerical) when K or M
/// is not positive definite on the free DOFs.
ModalResult modalAnalysis(const BandedMatrix& stiffness, const BandedMatrix& mass,
                          const std::vector<std::size_t>& fixed, std::size_t count);

/// Section properties of a circular hollow section of outer diameter D [m] and wall t [m].
double tubeArea(double diameter, double wall);            // [m²]
double tubeSecondMoment(double diameter, double wall);    // [m⁴]

}  // namespace sgf
