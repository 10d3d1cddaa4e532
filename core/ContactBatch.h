#pragma once
// The Cundall–Strack law (CundallStrack.h) evaluated for a batch of touching pairs at once, in
// structure-of-arrays form, so the compiler runs it over several pairs per instruction.
//
// Why: one contact is a chain of dependent square roots and divisions (distance, normal, the two
// rotations into the contact plane, the caps) a few hundred cycles long, and a contact's 600
// instructions overflow the out-of-order window, so the one-pair loop ran at the chain's latency.
// Lane by lane this is the same IEEE arithmetic as the scalar law, in the same order (no contraction,
// no reassociation; the caps are selects of values computed either way), so the trajectory is
// bit-identical to the scalar loop it replaced (tests/core/test_contact_batch.cc checks it pair by pair).
// The engine writes the geometry and the histories into the batch, points it at its particle arrays
// (the law reads velocities and springs from them by index: copying them into the batch cost more than
// the law's own arithmetic), calls evaluate(), and adds the outputs to the particles in candidate order,
// which fixes every sum.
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
  // Outputs: the force on j, a_i·(F_s × n) and a_j·(F_s × n), the twisting moment vector, dissipations.
  double fx[kSize], fy[kSize], fz[kSize];
  double tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  double twx[kSize], twy[kSize], twz[kSize];
  double friction[kSize], rollingLoss[kSize], twistingLoss[kSize];
  double moment[9][kSize];  // f_a·l_b, the pair's term of the stress moment Σ f ⊗ l (row-major a, b)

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

// slipVector, lane by lane: caps the trial (tx, ty, tz) = stored − stiffness·step and returns the loss.
__attribute__((always_inline)) inline double slipVector(double& tx, double& ty, double& tz, double sx, double sy,
                                                        double sz, double ux, double uy, double uz, double cap,
                                                        double stiffness) {
  const double t2 = tx * tx + ty * ty + tz * tz;
  const bool slips = !(t2 <= cap * cap);
  const double factor = cap / std::sqrt(t2);
  tx = slips ? tx * factor : tx;
  ty = slips ? ty * factor : ty;
  tz = slips ? tz * factor : tz;
  const double work = (sx + tx) * ux + (sy + ty) * uy + (sz + tz) * uz;
  const double stored2 = sx * sx + sy * sy + sz * sz;
  return slips ? -0.5 * work - (cap * cap - stored2) / (2 * stiffness) : 0.0;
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
    const double nx = bx[m] / dist, ny = by[m] / dist, nz = bz[m] / dist;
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

    double stx = sx[m], sty = sy[m], stz = sz[m];
    batch::rotateIntoPlane(stx, sty, stz, nx, ny, nz);
    const double slx = vtx * dt, sly = vty * dt, slz = vtz * dt;
    double fsx = stx - kt * slx, fsy = sty - kt * sly, fsz = stz - kt * slz;
    friction[m] = batch::slipVector(fsx, fsy, fsz, stx, sty, stz, slx, sly, slz, fn * tanF, kt);
    sx[m] = fsx;
    sy[m] = fsy;
    sz[m] = fsz;
    fx[m] = fn * nx + fsx;
    fy[m] = fn * ny + fsy;
    fz[m] = fn * nz + fsz;
    moment[0][m] = fx[m] * bx[m]; moment[1][m] = fx[m] * by[m]; moment[2][m] = fx[m] * bz[m];
    moment[3][m] = fy[m] * bx[m]; moment[4][m] = fy[m] * by[m]; moment[5][m] = fy[m] * bz[m];
    moment[6][m] = fz[m] * bx[m]; moment[7][m] = fz[m] * by[m]; moment[8][m] = fz[m] * bz[m];
    // F_s × n = −n × F_s: the shear force's moment about each centre per unit arm.
    const double qx = fsy * nz - fsz * ny, qy = fsz * nx - fsx * nz, qz = fsx * ny - fsy * nx;
    tix[m] = ai * qx;
    tiy[m] = ai * qy;
    tiz[m] = ai * qz;
    tjx[m] = aj * qx;
    tjy[m] = aj * qy;
    tjz[m] = aj * qz;

    if constexpr (Rolling || Twisting) {
      const double wrx = wjx_ - wix_, wry = wjy_ - wiy_, wrz = wjz_ - wiz_;
      const double rmin = rj_ < ri_ ? rj_ : ri_;  // std::min(ri, rj)
      const double capArm = fn * rmin;
      if constexpr (Rolling) {
        const double kr = alphaR * kt * ri_ * rj_;
        double stx2 = mx[m], sty2 = my[m], stz2 = mz[m];
        batch::rotateIntoPlane(stx2, sty2, stz2, nx, ny, nz);
        const double wn = wrx * nx + wry * ny + wrz * nz;
        const double rox = (wrx - wn * nx) * dt, roy = (wry - wn * ny) * dt, roz = (wrz - wn * nz) * dt;
        double mrx = stx2 - kr * rox, mry = sty2 - kr * roy, mrz = stz2 - kr * roz;
        rollingLoss[m] = batch::slipVector(mrx, mry, mrz, stx2, sty2, stz2, rox, roy, roz, etaR * capArm, kr);
        mx[m] = mrx;
        my[m] = mry;
        mz[m] = mrz;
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
        twx[m] = t * nx;
        twy[m] = t * ny;
        twz[m] = t * nz;
      }
    }
  }
}

}  // namespace sgf
