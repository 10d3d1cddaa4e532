#pragma once
// The reference contact law: Cundall–Strack with rolling (and optional twisting) resistance,
// core/README.md §2. Sign conventions: n points from particle i to particle j; the force and moments
// computed here act on j, and their opposites on i. Forces in N, moments in N·m, stiffness in N/m
// (rolling and twisting stiffness in N·m/rad).
//
//   k_i = 2·k·σ0·r_i²  (pressure-scaled law, k in 1/m)    or    k_i = 2·E·r_i  (Young's-modulus law)
//   k_n = k_i·k_j/(k_i + k_j)  (series)                   or    2·k_i·k_j/(k_i + k_j)  (harmonic mean)
//   F_n = k_n·u_n,  u_n = r_i + r_j − |l| > 0            (repulsive only)
//   k_t = υ·k_n;   F_s ← rotate(F_s) − k_t·Δu_s;          |F_s| ≤ F_n·tan μ
//   k_r = α_r·k_t·r_i·r_j;   M_r ← rotate(M_r) − k_r·Δθ_r; |M_r| ≤ η_r·F_n·min(r_i, r_j)
//   k_tw = α_tw·k_t·r_i·r_j;  M_tw ← M_tw − k_tw·Δθ_tw;    |M_tw| ≤ η_tw·F_n·min(r_i, r_j)
//
// "rotate" carries a stored tangential vector into the current contact plane: the normal component is
// removed and the length kept, so a spinning pair neither creates nor destroys stored elastic energy.
#include <algorithm>
#include <cmath>

#include "PortableMath.h"
#include "Vec.h"

namespace sgf {

enum class StiffnessLaw { PressureScaled, Young };
enum class StiffnessCombination { Series, HarmonicMean };

struct ContactParams {
  StiffnessLaw law = StiffnessLaw::PressureScaled;
  double k = 2e7;             // [1/m] pressure-scaled stiffness coefficient
  double sigma0 = 1e5;        // [Pa] the confining pressure entering k_i
  double youngModulus = 2e8;  // [Pa] for the Young's-modulus law
  StiffnessCombination combination = StiffnessCombination::Series;
  double shearRatio = 0.2;    // υ = k_t / k_n
  double frictionDeg = 15;    // μ [degrees]
  bool rolling = true;
  double alphaR = 3;          // α_r, rolling stiffness coefficient
  double etaR = 0.1;          // η_r, rolling moment cap coefficient
  bool twisting = false;
  double alphaTw = 1;         // α_tw, twisting stiffness coefficient
  double etaTw = 0.1;         // η_tw, twisting moment cap coefficient
};

/// Per-particle spring k_i [N/m] of radius r [m].
inline double particleStiffness(const ContactParams& p, double r) {
  return p.law == StiffnessLaw::PressureScaled ? 2.0 * p.k * p.sigma0 * r * r : 2.0 * p.youngModulus * r;
}

/// Divisor of the critical time step for stiff rotational springs [-]. The translational estimate
/// r·sqrt(2rρ/k_i) follows the normal springs; a pair's relative rotation against its rolling (or
/// twisting, or for α = 1 its shear) spring has ω² = 2.5·υ·α·k_i/m instead of k_i/m, so those modes
/// become the limit once υ·α grows. Measured on undamped jammed packings with elastic rolling (caps
/// out of reach): the largest stable c falls as 1/sqrt(υ·α) above υ·α = 0.6 (0.85 at the default
/// υ = 0.2, α_r = 3; 0.6 at α_r = 6; below 0.3 at α_r = 30). Normalised to that default, so c keeps its
/// meaning (and the default law its Δt) while a stiffer rotational law gets a proportionally smaller Δt.
inline double rotationalTimeStepDivisor(const ContactParams& p) {
  double alpha = 1;
  if (p.rolling) alpha = std::max(alpha, p.alphaR);
  if (p.twisting) alpha = std::max(alpha, p.alphaTw);
  const double ratio = p.shearRatio * alpha / 0.6;
  return ratio <= 1 + 1e-9 ? 1.0 : std::sqrt(ratio);  // exactly 1 at the default (0.2·3 is not 0.6 in binary)
}

/// Carries a stored tangential vector into the plane normal to n, keeping its length.
inline void rotateIntoPlane(Vec3& t, const Vec3& n) {
  const double before = t.squaredNorm();
  if (before == 0) return;
  t -= t.dot(n) * n;
  const double after = t.squaredNorm();
  if (after > 0) t *= std::sqrt(before / after);
}

/// Per-step constants of the law, derived once from ContactParams.
struct CundallStrackConstants {
  double stiffnessFactor;  // 1 (series) or 2 (harmonic mean)
  double shearRatio, tanFriction, alphaR, etaR, alphaTw, etaTw;

  explicit CundallStrackConstants(const ContactParams& p)
      : stiffnessFactor(p.combination == StiffnessCombination::Series ? 1.0 : 2.0),
        shearRatio(p.shearRatio),
        tanFriction(portable::tan(p.frictionDeg * M_PI / 180.0)),
        alphaR(p.alphaR), etaR(p.etaR), alphaTw(p.alphaTw), etaTw(p.etaTw) {}

  double normalStiffness(double ki, double kj) const { return stiffnessFactor * ki * kj / (ki + kj); }
};

/// Caps the trial value `t` (= before − stiffness·step) of a stored vector at `cap` and returns the energy
/// the slip dissipated: the midpoint work −½(before + after)·step minus the change of stored energy
/// (|after|² − |before|²)/(2·stiffness). This is exactly zero while the spring sticks and stays exact
/// when the cap itself moves (a changing normal force), so the ledger closes at second order in Δt.
inline double slipVector(Vec3& t, const Vec3& before, const Vec3& step, double cap, double stiffness) {
  const double t2 = t.squaredNorm();
  if (t2 <= cap * cap) return 0;
  t *= cap / std::sqrt(t2);
  return -0.5 * (before + t).dot(step) - (cap * cap - before.squaredNorm()) / (2 * stiffness);
}

inline double slipScalar(double& t, double before, double step, double cap, double stiffness) {
  if (std::abs(t) <= cap) return 0;
  t = std::copysign(cap, t);
  return -0.5 * (before + t) * step - (cap * cap - before * before) / (2 * stiffness);
}

}  // namespace sgf
