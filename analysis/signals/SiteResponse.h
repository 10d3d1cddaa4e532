#pragma once
// Linear 1D site response (analysis/seismic/README.md): vertically propagating SH waves through horizontal
// visco-elastic layers (shear beam) over a rigid or elastic base, solved in the frequency domain as
// SHAKE does (Schnabel, Lysmer & Seed 1972; Kramer 1996 §7.2): complex modulus G* = G(1 + 2iζ),
// k* = ω/√(G*/ρ), per layer u(z) = A e^{ik*z} + B e^{−ik*z} (z down from the layer's top, time factor
// e^{iωt}), A = B at the free surface, continuity of displacement and stress at each interface.
// Input ("input motion"): the record is
//   Base::Rigid   — the motion of the rigid base itself (at the bottom of the last layer);
//   Base::Elastic — by default the OUTCROP motion of the elastic half-space (2A of the half-space,
//                   what a rock station records), or with Input::Within the motion at the top of the
//                   half-space (a downhole record).
// Outputs: acceleration, velocity and displacement at requested depths, each by the same transfer
// function applied to the input's acceleration, velocity and displacement (trapezoidal integrals of the
// drift-corrected input), so the three are consistent (v and u are the trapezoidal integrals of a at
// every depth, to round-off) and the displacement does not drift.
// The record is zero-padded (padding below) before the GSL mixed-radix real FFT, so the free vibration
// after the record decays before wrapping round: over an elastic base radiation damping makes 20 s
// ample; on a rigid base with ζ = 5 % the first mode still has e^{−ζω₁t} ≈ 1e-4 of its amplitude left.
// Defaults: one uniform 45 m layer, G = 140 MPa, ρ = 2000 kg/m³ (Vs = 264.6 m/s, f1 = Vs/4H = 1.47 Hz),
// ζ = 5 %, over an elastic half-space Vs = 760 m/s (B/C rock boundary), ρ = 2200 kg/m³, ζ = 1 %.
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "AccelerationRecord.h"

namespace sgf {

struct SoilLayer {
  double thickness = 45.0;       // [m], > 0 (ignored for the half-space)
  double shearModulus = 140e6;   // G [Pa], > 0 (small-strain / equivalent linear)
  double density = 2000.0;       // ρ [kg/m³], > 0
  double dampingRatio = 0.05;    // ζ [-], hysteretic, in [0, 0.5)

  double shearWaveSpeed() const;  // √(G/ρ) [m/s]
};

struct SoilColumn {
  enum class Base { Rigid, Elastic };
  enum class Input { Outcrop, Within };

  std::vector<SoilLayer> layers = std::vector<SoilLayer>(1);  // from the surface down (default: one layer)
  Base base = Base::Elastic;
  SoilLayer halfSpace{0.0, 760.0 * 760.0 * 2200.0, 2200.0, 0.01};  // used only with Base::Elastic
  Input input = Input::Outcrop;  // used only with Base::Elastic (a rigid base is always "within")
  double padding = 20.0;         // zero padding after the record [s], ≥ 0

  /// Sum of the layers' thicknesses [m] (the base's depth).
  double depth() const;
  /// Throws sgf::Error(BadInput) naming the first bad layer or field.
  void validate() const;
};

/// Motions at the requested depths: row i of each matrix is depth i, column k is time k·dt.
struct SiteMotion {
  double dt = 0;                 // [s], the record's
  std::vector<double> depths;    // [m] below the surface, as requested
  Eigen::MatrixXd accel;         // [m/s²]
  Eigen::MatrixXd velocity;      // [m/s]
  Eigen::MatrixXd displacement;  // [m]
  std::vector<double> input;     // the input acceleration as propagated (drift-corrected) [m/s²], same length
};

class SiteResponse {
public:
  /// Throws sgf::Error(BadInput) on an invalid column.
  explicit SiteResponse(SoilColumn column);

  /// u(depth)/u(input) at frequency f [Hz] for a depth [m] ≥ 0 below the surface. Depths below the
  /// last layer are inside the half-space (Base::Elastic only). Equals 1 at f = 0.
  /// Throws sgf::Error(BadInput) for a negative depth, or one below a rigid base.
  std::complex<double> transfer(double frequency, double depth) const;

  /// Propagates a record to the depths [m] (any order, repeats allowed). The ground is at rest before the
  /// record (one zero sample at t = −dt) and after it: the input is drift-corrected first (removeDrift,
  /// weight 1 on the record) so that its velocity and displacement are zero from the end of the record
  /// on; SiteMotion::input holds what was propagated. outputTail [s] ≥ 0 extends the output past the
  /// record's end into the free vibration (at most `padding`). Output length = record length +
  /// round(outputTail/dt), sample k at t = k·dt as in the record. Cost: one FFT per depth and quantity.
  /// Throws sgf::Error(BadInput) on a bad depth, an empty record, dt ≤ 0 or outputTail > padding.
  SiteMotion propagate(const AccelerationRecord& input, const std::vector<double>& depths,
                       double outputTail = 0.0) const;

  const SoilColumn& column() const { return column_; }

private:
  void checkDepth(double depth) const;
  // transfer() for several depths at one frequency (the layer recursion done once).
  void transfers(double frequency, const std::vector<double>& depths, std::vector<std::complex<double>>& h) const;

  SoilColumn column_;
  std::vector<double> tops_;  // depth of each layer's top [m]; tops_.back() + last thickness = base
};

}  // namespace sgf
