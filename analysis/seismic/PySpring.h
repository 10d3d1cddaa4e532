#pragma once
// Soil reaction springs of the embedded pile (analysis/seismic/README.md): the API sand p-y backbone and three
// spring laws built on it, each a force–displacement law of one node's spring (force P, stiffness K
// already integrated over the node's tributary length).
//
// API RP2A / RP2GEO sand (per unit length, depth z below the mudline, pile diameter D, γ′ effective):
//   p_us = (C1·z + C2·D)·γ′·z,  p_ud = C3·D·γ′·z,  p_u = min(p_us, p_ud)
//   C1 = tanβ·{Kp·tanα + K0·[tanφ·sinβ·(1/cosα + 1) − tanα]},  C2 = Kp − Ka,  C3 = Kp²·(Kp + K0·tanφ) − Ka
//   α = φ/2, β = 45° + φ/2, K0 = 0.4, Ka = tan²(45° − φ/2), Kp = 1/Ka
//   p(y) = A·p_u·tanh(k·z·y/(A·p_u)),  A = 0.9 (cyclic) or 3 − 0.8·z/D ≥ 0.9 (static)
//   k [N/m³]: the API/DNV chart for submerged sand as the quadratic fit
//       k = max(197.8·φ² − 10232·φ + 136820, 5400) kN/m³ (φ in degrees; 21.0 MN/m³ at 35°)
//
// Laws (force p [N] at deformation y [m], both of the undegraded spring; degradation scales p by δ):
//   Linear      p = K·y
//   ApiElastic  p = P·tanh(K·y/P), nonlinear elastic (no hysteresis: a reference, not for cycles)
//   PySimple1   an elastic spring K in series with a plastic element after Boulanger et al. (1999)
//               (the gap component left out, as for sand). The plastic element is rigid while the force
//               stays inside an elastic range of width 2·Cr·P that travels with the force (kinematic);
//               beyond it the force follows p = s·P − (s·P − p0)·[c·y50/(c·y50 + |yp − yp0|)]^n towards
//               s·P (s = ±1 the direction, p0 and yp0 force and plastic displacement where this plastic
//               branch began). y50 = atanh(0.5)·P/K is the API curve's half-capacity displacement, so
//               the initial stiffness is the API one; with the sand values c = 0.5, n = 2, Cr = 0.2 the
//               monotonic curve stays within about 5 % of the API tanh (tests/analysis/seismic).
// The state is path dependent: trial(y) evaluates from the committed state (so Newton iterations
// never change the history), commit() accepts it.
#include <cstdint>

namespace sgf {

struct ApiSandCoefficients {
  double c1 = 0, c2 = 0, c3 = 0;  // [-]
};

/// C1, C2, C3 of the API sand ultimate resistance for φ′ [°].
ApiSandCoefficients apiSandCoefficients(double frictionAngleDeg);
/// p_u [N/m] at depth z [m] below the mudline for a pile of diameter D [m] in sand of effective unit
/// weight γ′ [N/m³].
double apiSandUltimate(double frictionAngleDeg, double effectiveUnitWeight, double depth, double diameter);
/// A [-]: 0.9 (cyclic) or max(3 − 0.8·z/D, 0.9) (static).
double apiSandFactorA(bool cyclic, double depth, double diameter);
/// k [N/m³] of submerged sand from φ′ [°] (the quadratic fit above).
double apiSandSubgradeModulus(double frictionAngleDeg);
/// Vesić's (1961) Winkler modulus k_h = 0.65·(E_s·D⁴/(E_p·I_p))^(1/12)·E_s/(1 − ν²) [N/m²] of an
/// elastic soil (E_s = 2G(1 + ν)) for a beam of bending stiffness E_p·I_p: what G implies, to compare
/// with the API's k·z.
double vesicSubgradeModulus(double shearModulus, double poisson, double diameter, double bendingStiffness);

enum class SpringLaw : std::uint8_t { Linear, ApiElastic, PySimple1 };

struct PySpringParams {
  SpringLaw law = SpringLaw::PySimple1;
  double ultimate = 0;   // P [N], > 0 (unused by Linear)
  double stiffness = 0;  // K [N/m], > 0
  double c = 0.5, n = 2, cr = 0.2;  // PySimple1 plastic law [-]

  /// y50 = atanh(0.5)·P/K [m].
  double y50() const;
};

struct PySpringState {
  double y = 0;          // total deformation [m]
  double p = 0;          // force [N] (undegraded)
  double yp = 0;         // PySimple1: plastic deformation [m]
  double lo = 0, hi = 0; // PySimple1: elastic range of the plastic element [N]
  double p0 = 0, yp0 = 0;// PySimple1: start of the current plastic branch
  int branch = 0;        // PySimple1: +1, −1, or 0 before any yielding
};

class PySpring {
public:
  PySpring() = default;
  explicit PySpring(const PySpringParams& params);

  /// Evaluates force and tangent at deformation y [m] from the committed state.
  void trial(double y);
  void commit() { committed_ = trial_; }
  double force() const { return trial_.p; }        // [N] at the last trial
  double tangent() const { return tangent_; }      // dp/dy [N/m] at the last trial
  const PySpringState& committed() const { return committed_; }
  const PySpringParams& params() const { return params_; }

private:
  void plastic(double y, int s);

  PySpringParams params_;
  PySpringState committed_, trial_;
  double tangent_ = 0;
};

}  // namespace sgf
