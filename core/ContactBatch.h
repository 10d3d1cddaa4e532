#pragma once
// The Cundall–Strack law (CundallStrack.h) evaluated for a batch of touching pairs at once, in
// structure-of-arrays form, so the compiler runs it over several pairs per instruction.
//
// Why: one contact is a chain of dependent square roots and divisions (distance, normal, the two
// rotations into the contact plane, the caps) a few hundred cycles long, and a contact's 600
// instructions overflow the out-of-order window, so the one-pair loop ran at the chain's latency.
// Lane by lane this is the law of CundallStrack.h without contraction, in a different order in four
// places, each to take divisions or additions off the hot loop (tests/core/test_contact_batch.cc
// compares it pair by pair with the one-pair law within a few ulps of each quantity's terms, and the
// two instruction sets with each other bit for bit):
// - the normal is the branch times 1/|l| (one division instead of three);
// - the two slip losses share one division (1/(2·k_t·k_r));
// - a pair's torque on i and on j is summed here (shear arm, rolling and twisting moment), so the
//   engine adds one vector to each particle instead of two or three;
// - the stress moment Σ f ⊗ l and the dissipations are summed here over every batch, in four lanes
//   (pair m in lane m mod 4, the same on either instruction set), not one pair at a time by the engine.
// The engine writes the geometry and the histories into the batch, points it at its particle arrays
// (the law reads velocities and springs from them by index: copying them into the batch cost more than
// the law's own arithmetic), calls evaluate(), and adds the forces and torques to the particles in
// candidate order, which fixes every sum: a run is bit-identical on the same binary.
#include <cmath>
#include <cstdint>

#include "CundallStrack.h"

namespace sgf {

struct ContactBatch {
  static constexpr int kSize = 64;
  // Inputs, per pair: the branch l = x_j + shift − x_i and |l|², and the stored shear force and rolling
  // and twisting moments.
  double bx[kSize], by[kSize], bz[kSize], d2[kSize];
  // The two particles of each pair, and the particle arrays the law reads their radii, springs,
  // velocities and angular velocities from (x, y, z interleaved): read in place, not copied into the batch.
  std::int32_t ii[kSize], jj[kSize];
  const double* r = nullptr;
  const double* k = nullptr;
  const double* v = nullptr;
  const double* w = nullptr;
  double sx[kSize], sy[kSize], sz[kSize];     // shear force in, then out
  double mx[kSize], my[kSize], mz[kSize];     // rolling moment in, then out
  double mt[kSize];                           // twisting moment in, then out
  // Outputs: the force on j; the torque on i, a_i·(F_s × n) − M_r − M_tw·n, and on j,
  // a_j·(F_s × n) + M_r + M_tw·n.
  double fx[kSize], fy[kSize], fz[kSize];
  double tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  double friction[kSize], rollingLoss[kSize], twistingLoss[kSize];  // per pair, before they enter the sums
  // Running sums over every batch since clearSums(), four lanes each: the stress moment Σ f ⊗ l (f_a·l_b,
  // row-major a, b), the friction loss and the rolling plus twisting loss.
  double momentSum[9][4], frictionSum[4], rollingSum[4];

  void clearSums() {
    for (auto& row : momentSum)
      for (double& x : row) x = 0;
    for (int l = 0; l < 4; ++l) frictionSum[l] = rollingSum[l] = 0;
  }
  /// A sum's four lanes added in a fixed order.
  static double total(const double lanes[4]) { return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]); }

  template <bool Rolling, bool Twisting>
  void evaluate(int n, const CundallStrackConstants& law, double dt, const Mat3& gradient);
};

namespace batch {
// rotateIntoPlane, lane by lane, branch-free.
__attribute__((always_inline)) inline void rotateIntoPlane(double& x, double& y, double& z, double nx, double ny,
                                                           double nz) {
  const double before = x * x + y * y + z * z;
  const double along = x * nx + y * ny + z * nz;
  const double px = x - along * nx, py = y - along * ny, pz = z - along * nz;
  const double after = px * px + py * py + pz * pz;
  const double scale = std::sqrt(before / after);
  const bool keep = before == 0, rescale = after > 0;
  x = keep ? x : (rescale ? px * scale : px);
  y = keep ? y : (rescale ? py * scale : py);
  z = keep ? z : (rescale ? pz * scale : pz);
}

// slipVector, lane by lane: caps the trial (tx, ty, tz) = stored − stiffness·step and returns the loss,
// with 1/(2·stiffness) given.
__attribute__((always_inline)) inline double slipVector(double& tx, double& ty, double& tz, double sx, double sy,
                                                        double sz, double ux, double uy, double uz, double cap,
                                                        double halfCompliance) {
  const double t2 = tx * tx + ty * ty + tz * tz;
  const bool slips = !(t2 <= cap * cap);
  const double factor = cap / std::sqrt(t2);
  tx = slips ? tx * factor : tx;
  ty = slips ? ty * factor : ty;
  tz = slips ? tz * factor : tz;
  const double work = (sx + tx) * ux + (sy + ty) * uy + (sz + tz) * uz;
  const double stored2 = sx * sx + sy * sy + sz * sz;
  return slips ? -0.5 * work - (cap * cap - stored2) * halfCompliance : 0.0;
}
}  // namespace batch

template <bool Rolling, bool Twisting>
__attribute__((always_inline)) inline void ContactBatch::evaluate(int n, const CundallStrackConstants& law, double dt, const Mat3& gradient) {
  const double sf = law.stiffnessFactor, ups = law.shearRatio, tanF = law.tanFriction;
  const double alphaR = law.alphaR, etaR = law.etaR, alphaTw = law.alphaTw, etaTw = law.etaTw;
  double g[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g[3 * a + b] = gradient(a, b);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#endif
  for (int m = 0; m < n; ++m) {
    const std::int32_t i = ii[m], j = jj[m];
    const double ri_ = r[i], rj_ = r[j], ki_ = k[i], kj_ = k[j];
    const double vix_ = v[3 * i], viy_ = v[3 * i + 1], viz_ = v[3 * i + 2];
    const double vjx_ = v[3 * j], vjy_ = v[3 * j + 1], vjz_ = v[3 * j + 2];
    const double wix_ = w[3 * i], wiy_ = w[3 * i + 1], wiz_ = w[3 * i + 2];
    const double wjx_ = w[3 * j], wjy_ = w[3 * j + 1], wjz_ = w[3 * j + 2];
    const double dist = std::sqrt(d2[m]);
    const double inverse = 1 / dist;
    const double nx = bx[m] * inverse, ny = by[m] * inverse, nz = bz[m] * inverse;
    const double reach = ri_ + rj_;
    const double overlap = reach - dist;
    const double kn = sf * ki_ * kj_ / (ki_ + kj_);
    const double fn = kn * overlap;
    const double ai = ri_ - 0.5 * overlap, aj = rj_ - 0.5 * overlap;

    // Relative velocity of j's material point against i's at the contact point.
    const double ax = aj * wjx_ + ai * wix_, ay = aj * wjy_ + ai * wiy_, az = aj * wjz_ + ai * wiz_;
    // L·l, the flow's share, summed as Eigen's matrix-vector product sums it.
    const double lbx = g[0] * bx[m] + g[1] * by[m] + g[2] * bz[m];
    const double lby = g[3] * bx[m] + g[4] * by[m] + g[5] * bz[m];
    const double lbz = g[6] * bx[m] + g[7] * by[m] + g[8] * bz[m];
    const double vcx = vjx_ - vix_ + lbx - (ay * nz - az * ny);
    const double vcy = vjy_ - viy_ + lby - (az * nx - ax * nz);
    const double vcz = vjz_ - viz_ + lbz - (ax * ny - ay * nx);
    const double vn = vcx * nx + vcy * ny + vcz * nz;
    const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
    const double kt = ups * kn;

    // The rolling spring first, then the shear spring, so that little of either is live at once.
    double halfComplianceT;  // 1/(2·k_t)
    if constexpr (Rolling || Twisting) {
      const double wrx = wjx_ - wix_, wry = wjy_ - wiy_, wrz = wjz_ - wiz_;
      const double rmin = rj_ < ri_ ? rj_ : ri_;  // std::min(ri, rj)
      const double capArm = fn * rmin;
      if constexpr (Rolling) {
        const double kr = alphaR * kt * ri_ * rj_;
        // 1/(2·k_t) and 1/(2·k_r) from one division (a spring of zero stiffness never slides).
        const double ktSafe = kt > 0 ? kt : 1.0, krSafe = kr > 0 ? kr : 1.0;
        const double halves = 1 / (2 * ktSafe * krSafe);
        halfComplianceT = krSafe * halves;
        double stx2 = mx[m], sty2 = my[m], stz2 = mz[m];
        batch::rotateIntoPlane(stx2, sty2, stz2, nx, ny, nz);
        const double wn = wrx * nx + wry * ny + wrz * nz;
        const double rox = (wrx - wn * nx) * dt, roy = (wry - wn * ny) * dt, roz = (wrz - wn * nz) * dt;
        double mrx = stx2 - kr * rox, mry = sty2 - kr * roy, mrz = stz2 - kr * roz;
        rollingLoss[m] =
            batch::slipVector(mrx, mry, mrz, stx2, sty2, stz2, rox, roy, roz, etaR * capArm, ktSafe * halves);
        mx[m] = mrx;
        my[m] = mry;
        mz[m] = mrz;
      } else {
        halfComplianceT = 1 / (2 * kt);
      }
      if constexpr (Twisting) {
        const double ktw = alphaTw * kt * ri_ * rj_;
        const double twist = (wrx * nx + wry * ny + wrz * nz) * dt;
        const double before = mt[m];
        double t = before - ktw * twist;
        const double cap = etaTw * capArm;
        const bool slips = !(std::abs(t) <= cap);
        t = slips ? std::copysign(cap, t) : t;
        twistingLoss[m] = slips ? -0.5 * (before + t) * twist - (cap * cap - before * before) / (2 * ktw) : 0.0;
        mt[m] = t;
      }
    } else {
      halfComplianceT = 1 / (2 * kt);
    }

    double stx = sx[m], sty = sy[m], stz = sz[m];
    batch::rotateIntoPlane(stx, sty, stz, nx, ny, nz);
    const double slx = vtx * dt, sly = vty * dt, slz = vtz * dt;
    double fsx = stx - kt * slx, fsy = sty - kt * sly, fsz = stz - kt * slz;
    friction[m] = batch::slipVector(fsx, fsy, fsz, stx, sty, stz, slx, sly, slz, fn * tanF, halfComplianceT);
    sx[m] = fsx;
    sy[m] = fsy;
    sz[m] = fsz;
    fx[m] = fn * nx + fsx;
    fy[m] = fn * ny + fsy;
    fz[m] = fn * nz + fsz;
    // F_s × n = −n × F_s: the shear force's moment about each centre per unit arm; then the rolling and
    // twisting moments (on j, their opposites on i).
    const double qx = fsy * nz - fsz * ny, qy = fsz * nx - fsx * nz, qz = fsx * ny - fsy * nx;
    double tx = ai * qx, ty = ai * qy, tz = ai * qz, ux = aj * qx, uy = aj * qy, uz = aj * qz;
    if constexpr (Rolling) {
      tx -= mx[m]; ty -= my[m]; tz -= mz[m];
      ux += mx[m]; uy += my[m]; uz += mz[m];
    }
    if constexpr (Twisting) {
      const double twx = mt[m] * nx, twy = mt[m] * ny, twz = mt[m] * nz;
      tx -= twx; ty -= twy; tz -= twz;
      ux += twx; uy += twy; uz += twz;
    }
    tix[m] = tx;
    tiy[m] = ty;
    tiz[m] = tz;
    tjx[m] = ux;
    tjy[m] = uy;
    tjz[m] = uz;
  }

  // The sums, over whole groups of four: the tail of a batch is padded with zeros (x + 0 is x).
  const int padded = (n + 3) & ~3;
  for (int m = n; m < padded; ++m) {
    fx[m] = fy[m] = fz[m] = bx[m] = by[m] = bz[m] = friction[m] = 0;
    if constexpr (Rolling) rollingLoss[m] = 0;
    if constexpr (Twisting) twistingLoss[m] = 0;
  }
  double ms[9][4], fs[4], rs[4];
  for (int e = 0; e < 9; ++e)
    for (int l = 0; l < 4; ++l) ms[e][l] = momentSum[e][l];
  for (int l = 0; l < 4; ++l) fs[l] = frictionSum[l], rs[l] = rollingSum[l];
  for (int m = 0; m < padded; m += 4)
    for (int l = 0; l < 4; ++l) {
      const double f[3] = {fx[m + l], fy[m + l], fz[m + l]}, b[3] = {bx[m + l], by[m + l], bz[m + l]};
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) ms[3 * a + c][l] += f[a] * b[c];
      fs[l] += friction[m + l];
      if constexpr (Rolling) rs[l] += rollingLoss[m + l];
      if constexpr (Twisting) rs[l] += twistingLoss[m + l];
    }
  for (int e = 0; e < 9; ++e)
    for (int l = 0; l < 4; ++l) momentSum[e][l] = ms[e][l];
  for (int l = 0; l < 4; ++l) frictionSum[l] = fs[l], rollingSum[l] = rs[l];
}

}  // namespace sgf
