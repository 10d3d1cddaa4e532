#pragma once
// The Cundall–Strack law (CundallStrack.h) evaluated for a batch of touching pairs at once, in
// structure-of-arrays form, so the compiler runs it over several pairs per instruction.
//
// Why: one contact is a chain of dependent square roots and divisions (distance, normal, the two
// rotations into the contact plane, the caps) a few hundred cycles long, and a contact's 600
// instructions overflow the out-of-order window, so the one-pair loop ran at the chain's latency.
// The chain is kept short: products and sums are fused (std::fma, one rounding), the normal takes one
// division, the length left after a projection comes from |t|² − (t·n)² rather than from the projected
// vector, and the pair's k_n and the compliances of its slip losses are per-candidate constants (the
// engine refreshes them after each list build), so a pair costs 5 divisions and 5 square roots.
// Every operation is explicit and the caps are selects of values computed either way, so each lane is
// the same IEEE arithmetic on any instruction set (the AVX-512 and AVX2 + FMA clones and the x86-64
// baseline, whose std::fma is libm's exact one): tests/core/test_contact_batch.cc checks them bit for
// bit, and each against the one-pair law of CundallStrack.h to a few ulps.
// The engine writes the geometry, the pair constants and the histories into the batch, points it at its
// particle arrays (the law reads radii and velocities from them by index: copying them into the batch
// cost more than the law's own arithmetic), calls evaluate(), and adds the outputs to the particles in
// candidate order, which fixes every sum.
#include <cmath>
#include <cstdint>

#include "CundallStrack.h"

namespace sgf {

struct ContactBatch {
  static constexpr int kSize = 64;
  // Inputs, per pair: the branch l = x_j + shift − x_i and |l|², the pair's constants (ContactList.h:
  // k_n, 1/(2·k_t) and 1/(2·k_t·r_i·r_j)), and the stored shear force and rolling and twisting moments.
  double bx[kSize], by[kSize], bz[kSize], d2[kSize];
  // The two particles of each pair, and the particle arrays the law reads their radii, velocities and
  // angular velocities from (x, y, z interleaved): read in place, not copied into the batch.
  std::int32_t ii[kSize], jj[kSize], cc[kSize];
  const double* kn = nullptr;
  const double* shearCompliance = nullptr;
  const double* rotationCompliance = nullptr;
  const double* r = nullptr;
  const double* v = nullptr;
  const double* w = nullptr;
  double sx[kSize], sy[kSize], sz[kSize];     // shear force in, then out
  double mx[kSize], my[kSize], mz[kSize];     // rolling moment in, then out
  double mt[kSize];                           // twisting moment in, then out
  // Outputs: the force on j; the torques on i and j, a_i·(F_s × n) − M and a_j·(F_s × n) + M with M the
  // rolling and twisting moments on j; dissipations.
  double fx[kSize], fy[kSize], fz[kSize];
  double tix[kSize], tiy[kSize], tiz[kSize], tjx[kSize], tjy[kSize], tjz[kSize];
  double friction[kSize], rollingLoss[kSize], twistingLoss[kSize];

  // The batch's sums (sum()): the stress moment Σ f ⊗ l (row-major) and the dissipations, each over four
  // fixed lanes (pair m in lane m mod 4) combined as (0 + 1) + (2 + 3): the same order on either
  // instruction set.
  double momentTotal[9], frictionTotal, rollingLossTotal;

  template <bool Rolling, bool Twisting>
  void evaluate(int n, const CundallStrackConstants& law, double dt, const Mat3& gradient);
  template <bool Rolling, bool Twisting>
  void sum(int n);
};

namespace batch {
// Four doubles as one value: GCC's vector extension, so every clone keeps the four lanes in one
// register (or two) and adds lane to lane, as the sums below are written. (Written as four scalar
// accumulators, the AVX-512 clone spread them over scalar additions: a fifth of the law's time.)
// (Passed by reference only: by value, a 32-byte vector changes the ABI without AVX.)
typedef double Lanes __attribute__((vector_size(4 * sizeof(double))));
__attribute__((always_inline)) inline void loadLanes(Lanes& v, const double* a) { __builtin_memcpy(&v, a, sizeof v); }
__attribute__((always_inline)) inline double combine(const Lanes& lane) {
  return (lane[0] + lane[1]) + (lane[2] + lane[3]);
}
__attribute__((always_inline)) inline double laneSum(const double* a, int n) {
  Lanes lane = {0, 0, 0, 0};
  int m = 0;
  for (Lanes v; m + 4 <= n; m += 4) {
    loadLanes(v, a + m);
    lane += v;
  }
  for (int l = 0; m < n; ++m, ++l) lane[l] += a[m];
  return combine(lane);
}
// Σ a·b over the batch, in the lanes of laneSum, each product rounded before it is added.
__attribute__((always_inline)) inline double laneSumOfProducts(const double* a, const double* b, int n) {
  Lanes lane = {0, 0, 0, 0};
  int m = 0;
  for (Lanes u, v; m + 4 <= n; m += 4) {
    loadLanes(u, a + m);
    loadLanes(v, b + m);
    lane += u * v;
  }
  for (int l = 0; m < n; ++m, ++l) lane[l] += a[m] * b[m];
  return combine(lane);
}
}  // namespace batch

template <bool Rolling, bool Twisting>
__attribute__((always_inline)) inline void ContactBatch::sum(int n) {
  const double* f[3] = {fx, fy, fz};
  const double* l[3] = {bx, by, bz};
  for (int e = 0; e < 9; ++e) momentTotal[e] = batch::laneSumOfProducts(f[e / 3], l[e % 3], n);
  frictionTotal = batch::laneSum(friction, n);
  rollingLossTotal = 0;
  if constexpr (Rolling) rollingLossTotal += batch::laneSum(rollingLoss, n);
  if constexpr (Twisting) rollingLossTotal += batch::laneSum(twistingLoss, n);
}

namespace batch {
// a·b + c rounded once: one instruction in the AVX-512 and AVX2 + FMA clones, libm's exact fma on the
// baseline, so all give the same bits.
__attribute__((always_inline)) inline double mulAdd(double a, double b, double c) { return std::fma(a, b, c); }
// a·b, summed as ((a_x·b_x + a_y·b_y) + a_z·b_z) with one rounding per FMA.
__attribute__((always_inline)) inline double dot(double ax, double ay, double az, double bx, double by, double bz) {
  return mulAdd(az, bz, mulAdd(ay, by, ax * bx));
}
// a·d − b·c with one product rounded (a component of a cross product).
__attribute__((always_inline)) inline double cross(double a, double d, double b, double c) {
  return mulAdd(a, d, -(b * c));
}

// rotateIntoPlane, lane by lane, branch-free.
__attribute__((always_inline)) inline void rotateIntoPlane(double& x, double& y, double& z, double nx, double ny,
                                                           double nz) {
  const double before = dot(x, y, z, x, y, z);
  const double along = dot(x, y, z, nx, ny, nz);
  const double px = mulAdd(-along, nx, x), py = mulAdd(-along, ny, y), pz = mulAdd(-along, nz, z);
  const double after = mulAdd(-along, along, before);  // |t − (t·n)n|² for a unit n, off the projection's chain
  const double scale = std::sqrt(before / after);
  const bool keep = before == 0, rescale = after > 0;
  x = keep ? x : (rescale ? px * scale : px);
  y = keep ? y : (rescale ? py * scale : py);
  z = keep ? z : (rescale ? pz * scale : pz);
}

// slipVector, lane by lane: caps the trial (tx, ty, tz) = stored − stiffness·step and returns the loss;
// halfCompliance is 1/(2·stiffness).
__attribute__((always_inline)) inline double slipVector(double& tx, double& ty, double& tz, double sx, double sy,
                                                        double sz, double ux, double uy, double uz, double cap,
                                                        double halfCompliance) {
  const double t2 = dot(tx, ty, tz, tx, ty, tz);
  const bool slips = !(t2 <= cap * cap);
  const double factor = cap / std::sqrt(t2);
  tx = slips ? tx * factor : tx;
  ty = slips ? ty * factor : ty;
  tz = slips ? tz * factor : tz;
  const double work = dot(sx + tx, sy + ty, sz + tz, ux, uy, uz);
  const double stored2 = dot(sx, sy, sz, sx, sy, sz);
  return slips ? mulAdd(-0.5, work, -(mulAdd(cap, cap, -stored2) * halfCompliance)) : 0.0;
}
}  // namespace batch

template <bool Rolling, bool Twisting>
__attribute__((always_inline)) inline void ContactBatch::evaluate(int n, const CundallStrackConstants& law, double dt, const Mat3& gradient) {
  using batch::cross, batch::dot, batch::mulAdd;
  const double ups = law.shearRatio, tanF = law.tanFriction;
  const double alphaR = law.alphaR, etaR = law.etaR, alphaTw = law.alphaTw, etaTw = law.etaTw;
  const double perAlphaR = 1 / alphaR, perAlphaTw = 1 / alphaTw;
  double g[9];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g[3 * a + b] = gradient(a, b);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#endif
  for (int m = 0; m < n; ++m) {
    const std::int32_t i = ii[m], j = jj[m], c = cc[m];
    const double ri_ = r[i], rj_ = r[j];
    const double vix_ = v[3 * i], viy_ = v[3 * i + 1], viz_ = v[3 * i + 2];
    const double vjx_ = v[3 * j], vjy_ = v[3 * j + 1], vjz_ = v[3 * j + 2];
    const double wix_ = w[3 * i], wiy_ = w[3 * i + 1], wiz_ = w[3 * i + 2];
    const double wjx_ = w[3 * j], wjy_ = w[3 * j + 1], wjz_ = w[3 * j + 2];
    const double dist = std::sqrt(d2[m]);
    const double inverse = 1 / dist;
    const double nx = bx[m] * inverse, ny = by[m] * inverse, nz = bz[m] * inverse;
    const double reach = ri_ + rj_;
    const double overlap = reach - dist;
    const double fn = kn[c] * overlap;
    const double ai = mulAdd(-0.5, overlap, ri_), aj = mulAdd(-0.5, overlap, rj_);

    // Relative velocity of j's material point against i's at the contact point.
    const double ax = mulAdd(aj, wjx_, ai * wix_), ay = mulAdd(aj, wjy_, ai * wiy_), az = mulAdd(aj, wjz_, ai * wiz_);
    // L·l, the flow's share.
    const double lbx = dot(g[0], g[1], g[2], bx[m], by[m], bz[m]);
    const double lby = dot(g[3], g[4], g[5], bx[m], by[m], bz[m]);
    const double lbz = dot(g[6], g[7], g[8], bx[m], by[m], bz[m]);
    const double vcx = vjx_ - vix_ + lbx - cross(ay, nz, az, ny);
    const double vcy = vjy_ - viy_ + lby - cross(az, nx, ax, nz);
    const double vcz = vjz_ - viz_ + lbz - cross(ax, ny, ay, nx);
    const double vn = dot(vcx, vcy, vcz, nx, ny, nz);
    const double vtx = mulAdd(-vn, nx, vcx), vty = mulAdd(-vn, ny, vcy), vtz = mulAdd(-vn, nz, vcz);
    const double kt = ups * kn[c];

    double stx = sx[m], sty = sy[m], stz = sz[m];
    batch::rotateIntoPlane(stx, sty, stz, nx, ny, nz);
    const double slx = vtx * dt, sly = vty * dt, slz = vtz * dt;
    double fsx = mulAdd(-kt, slx, stx), fsy = mulAdd(-kt, sly, sty), fsz = mulAdd(-kt, slz, stz);
    friction[m] = batch::slipVector(fsx, fsy, fsz, stx, sty, stz, slx, sly, slz, fn * tanF, shearCompliance[c]);
    sx[m] = fsx;
    sy[m] = fsy;
    sz[m] = fsz;
    fx[m] = mulAdd(fn, nx, fsx);
    fy[m] = mulAdd(fn, ny, fsy);
    fz[m] = mulAdd(fn, nz, fsz);
    // F_s × n = −n × F_s: the shear force's moment about each centre per unit arm.
    const double qx = cross(fsy, nz, fsz, ny), qy = cross(fsz, nx, fsx, nz), qz = cross(fsx, ny, fsy, nx);
    // The pair's whole torque on each particle: the shear force's, minus (on i) and plus (on j) the
    // rolling and twisting moments.
    double tix_ = ai * qx, tiy_ = ai * qy, tiz_ = ai * qz;
    double tjx_ = aj * qx, tjy_ = aj * qy, tjz_ = aj * qz;

    if constexpr (Rolling || Twisting) {
      const double wrx = wjx_ - wix_, wry = wjy_ - wiy_, wrz = wjz_ - wiz_;
      const double rmin = rj_ < ri_ ? rj_ : ri_;  // std::min(ri, rj)
      const double capArm = fn * rmin;
      if constexpr (Rolling) {
        const double kr = alphaR * kt * ri_ * rj_;
        double stx2 = mx[m], sty2 = my[m], stz2 = mz[m];
        batch::rotateIntoPlane(stx2, sty2, stz2, nx, ny, nz);
        const double wn = dot(wrx, wry, wrz, nx, ny, nz);
        const double rox = mulAdd(-wn, nx, wrx) * dt, roy = mulAdd(-wn, ny, wry) * dt, roz = mulAdd(-wn, nz, wrz) * dt;
        double mrx = mulAdd(-kr, rox, stx2), mry = mulAdd(-kr, roy, sty2), mrz = mulAdd(-kr, roz, stz2);
        rollingLoss[m] = batch::slipVector(mrx, mry, mrz, stx2, sty2, stz2, rox, roy, roz, etaR * capArm, rotationCompliance[c] * perAlphaR);
        mx[m] = mrx;
        my[m] = mry;
        mz[m] = mrz;
        tix_ -= mrx; tiy_ -= mry; tiz_ -= mrz;
        tjx_ += mrx; tjy_ += mry; tjz_ += mrz;
      }
      if constexpr (Twisting) {
        const double ktw = alphaTw * kt * ri_ * rj_;
        const double twist = dot(wrx, wry, wrz, nx, ny, nz) * dt;
        const double before = mt[m];
        double t = mulAdd(-ktw, twist, before);
        const double cap = etaTw * capArm;
        const bool slips = !(std::abs(t) <= cap);
        t = slips ? std::copysign(cap, t) : t;
        twistingLoss[m] = slips ? mulAdd(-0.5 * (before + t), twist, -(mulAdd(cap, cap, -(before * before)) * (rotationCompliance[c] * perAlphaTw))) : 0.0;
        mt[m] = t;
        const double twx = t * nx, twy = t * ny, twz = t * nz;
        tix_ -= twx; tiy_ -= twy; tiz_ -= twz;
        tjx_ += twx; tjy_ += twy; tjz_ += twz;
      }
    }
    tix[m] = tix_;
    tiy[m] = tiy_;
    tiz[m] = tiz_;
    tjx[m] = tjx_;
    tjy[m] = tjy_;
    tjz[m] = tjz_;
  }
}

}  // namespace sgf
