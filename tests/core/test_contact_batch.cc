// The batched contact law (ContactBatch.h) against the one-pair law it replaced, bit for bit: sticking
// and sliding shear, rolling and twisting springs, fresh contacts (no history), a stored vector along
// the normal, on the x86-64 baseline and (where the CPU has it) on AVX2.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "ContactBatch.h"
#include "CundallStrack.h"

namespace sgf {
namespace {

struct PairInput {
  Vec3 branch, vi, vj, wi, wj, shear, rolling;
  double ri, rj, ki, kj, twisting;
};

struct PairOutput {
  Vec3 f, ti, tj, shear, rolling, twist;
  Mat3 moment = Mat3::Zero();
  double twisting = 0, friction = 0, rollingLoss = 0, twistingLoss = 0;
};

// The one-pair law as the engine's pair loop evaluated it before the batch (Eigen and CundallStrack.h).
PairOutput reference(const PairInput& in, const CundallStrackConstants& law, double dt, const Mat3& l) {
  PairOutput out;
  const double d2 = in.branch.squaredNorm();
  const double dist = std::sqrt(d2);
  const Vec3 nrm = in.branch / dist;
  const double overlap = in.ri + in.rj - dist;
  const double kn = law.normalStiffness(in.ki, in.kj);
  const double fn = kn * overlap;
  const double ai = in.ri - 0.5 * overlap, aj = in.rj - 0.5 * overlap;
  const Vec3 vc = in.vj - in.vi + l * in.branch - (aj * in.wj + ai * in.wi).cross(nrm);
  const Vec3 vt = vc - vc.dot(nrm) * nrm;
  const double kt = law.shearRatio * kn;
  Vec3 stored = in.shear;
  rotateIntoPlane(stored, nrm);
  const Vec3 slide = vt * dt;
  Vec3 fs = stored - kt * slide;
  out.friction = slipVector(fs, stored, slide, fn * law.tanFriction, kt);
  out.shear = fs;
  out.f = fn * nrm + fs;
  out.moment.noalias() += out.f * in.branch.transpose();
  const Vec3 tq = fs.cross(nrm);
  out.ti = ai * tq;
  out.tj = aj * tq;
  const Vec3 wr = in.wj - in.wi;
  const double capArm = fn * std::min(in.ri, in.rj);
  const double kr = law.alphaR * kt * in.ri * in.rj;
  Vec3 storedR = in.rolling;
  rotateIntoPlane(storedR, nrm);
  const Vec3 roll = (wr - wr.dot(nrm) * nrm) * dt;
  Vec3 mr = storedR - kr * roll;
  out.rollingLoss = slipVector(mr, storedR, roll, law.etaR * capArm, kr);
  out.rolling = mr;
  const double ktw = law.alphaTw * kt * in.ri * in.rj;
  const double twist = wr.dot(nrm) * dt;
  double mt = in.twisting - ktw * twist;
  out.twistingLoss = slipScalar(mt, in.twisting, twist, law.etaTw * capArm, ktw);
  out.twisting = mt;
  out.twist = mt * nrm;
  return out;
}

// The particle arrays of a batch: pair m joins particles 2m and 2m + 1, and the law reads their radii,
// springs, velocities and angular velocities from these arrays, as the engine's pair loop hands it its own.
struct ParticleArrays {
  std::vector<double> r, k, v, w;
  explicit ParticleArrays(int n) : r(2 * n), k(2 * n), v(6 * n), w(6 * n) {}
};

void load(ContactBatch& b, ParticleArrays& a, int m, const PairInput& in) {
  b.bx[m] = in.branch[0]; b.by[m] = in.branch[1]; b.bz[m] = in.branch[2]; b.d2[m] = in.branch.squaredNorm();
  b.ii[m] = 2 * m;
  b.jj[m] = 2 * m + 1;
  a.r[2 * m] = in.ri;
  a.r[2 * m + 1] = in.rj;
  a.k[2 * m] = in.ki;
  a.k[2 * m + 1] = in.kj;
  for (int d = 0; d < 3; ++d) {
    a.v[6 * m + d] = in.vi[d];
    a.v[6 * m + 3 + d] = in.vj[d];
    a.w[6 * m + d] = in.wi[d];
    a.w[6 * m + 3 + d] = in.wj[d];
  }
  b.r = a.r.data();
  b.k = a.k.data();
  b.v = a.v.data();
  b.w = a.w.data();
  b.sx[m] = in.shear[0]; b.sy[m] = in.shear[1]; b.sz[m] = in.shear[2];
  b.mx[m] = in.rolling[0]; b.my[m] = in.rolling[1]; b.mz[m] = in.rolling[2];
  b.mt[m] = in.twisting;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vec3& a, double x, double y, double z) { return same(a[0], x) && same(a[1], y) && same(a[2], z); }

// Pairs of Ottawa-sized grains near the state of a cyclic test, with stored histories from zero to
// several times their caps, so that about half of the springs slide.
std::vector<PairInput> randomPairs(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), size(0.5, 1.5);
  const auto vec = [&](double scale) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)) * scale; };
  std::vector<PairInput> pairs;
  for (int m = 0; m < n; ++m) {
    PairInput p;
    p.ri = 1e-4 * size(rng);
    p.rj = 1e-4 * size(rng);
    p.ki = 2 * 5.5e7 * 1e5 * p.ri * p.ri;
    p.kj = 2 * 5.5e7 * 1e5 * p.rj * p.rj;
    const Vec3 dir = vec(1).normalized();
    p.branch = dir * (p.ri + p.rj) * (1 - 1e-3 * size(rng));
    const double fn = p.ki * p.kj / (p.ki + p.kj) * 1e-3 * (p.ri + p.rj);
    p.vi = vec(1e-6);
    p.vj = vec(1e-6);
    p.wi = vec(1e-2);
    p.wj = vec(1e-2);
    p.shear = vec(fn * 0.4 * (m % 3));         // none, within the cap (mostly), beyond it
    p.rolling = vec(fn * 1e-4 * 0.3 * (m % 4));
    p.twisting = u(rng) * fn * 1e-5 * (m % 5);
    if (m % 7 == 6) p.shear = dir * fn * 0.1;  // along the normal: nothing left after the projection
    pairs.push_back(p);
  }
  return pairs;
}

ContactParams testLaw() {
  ContactParams law;
  law.frictionDeg = 12;
  law.alphaR = 3.24;
  law.etaR = 0.16;
  law.twisting = true;
  law.alphaTw = 1.3;
  law.etaTw = 0.05;
  return law;
}

using Evaluate = void (*)(ContactBatch&, int, const CundallStrackConstants&, double, const Mat3&);

void baseline(ContactBatch& b, int n, const CundallStrackConstants& law, double dt, const Mat3& l) {
  b.evaluate<true, true>(n, law, dt, l);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("avx2"))) void avx2(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                          const Mat3& l) {
  b.evaluate<true, true>(n, law, dt, l);
}
#endif

void expectBitIdentical(Evaluate evaluate) {
  const CundallStrackConstants law(testLaw());
  const double dt = 4e-3;
  Mat3 l;  // a constant-volume triaxial rate with a little shear
  l << 0.6e-3, 0.1e-3, 0, 0, 0.6e-3, -0.2e-3, 0.05e-3, 0, -1.2e-3;
  const std::vector<PairInput> pairs = randomPairs(1000, 17);
  int slid = 0, rolled = 0, twisted = 0, fresh = 0;
  for (std::size_t start = 0, batch = 0; start < pairs.size(); ++batch) {
    // Batches of several fills (and a partial last one), so no lane remainder is special.
    const int n = static_cast<int>(std::min<std::size_t>(ContactBatch::kSize - batch % 5, pairs.size() - start));
    ContactBatch b;
    ParticleArrays arrays(n);
    for (int m = 0; m < n; ++m) load(b, arrays, m, pairs[start + m]);
    evaluate(b, n, law, dt, l);
    for (int m = 0; m < n; ++m) {
      const PairOutput r = reference(pairs[start + m], law, dt, l);
      SCOPED_TRACE("pair " + std::to_string(start + m));
      EXPECT_TRUE(same(r.f, b.fx[m], b.fy[m], b.fz[m]));
      EXPECT_TRUE(same(r.ti, b.tix[m], b.tiy[m], b.tiz[m]));
      EXPECT_TRUE(same(r.tj, b.tjx[m], b.tjy[m], b.tjz[m]));
      EXPECT_TRUE(same(r.shear, b.sx[m], b.sy[m], b.sz[m]));
      EXPECT_TRUE(same(r.rolling, b.mx[m], b.my[m], b.mz[m]));
      EXPECT_TRUE(same(r.twist, b.twx[m], b.twy[m], b.twz[m]));
      EXPECT_TRUE(same(r.twisting, b.mt[m]));
      EXPECT_TRUE(same(r.friction, b.friction[m]));
      EXPECT_TRUE(same(r.rollingLoss, b.rollingLoss[m]));
      EXPECT_TRUE(same(r.twistingLoss, b.twistingLoss[m]));
      for (int e = 0; e < 9; ++e) EXPECT_TRUE(same(r.moment(e / 3, e % 3), b.moment[e][m]));
      slid += r.friction != 0;
      rolled += r.rollingLoss != 0;
      twisted += r.twistingLoss != 0;
      fresh += pairs[start + m].shear.squaredNorm() == 0;
    }
    start += static_cast<std::size_t>(n);
  }
  // The cases the selects choose between all occurred.
  EXPECT_GT(slid, 100);
  EXPECT_GT(rolled, 100);
  EXPECT_GT(twisted, 100);
  EXPECT_GT(fresh, 100);
  EXPECT_LT(slid, 900);
}

TEST(ContactBatch, BitIdenticalToTheOnePairLawOnTheBaseline) { expectBitIdentical(baseline); }

TEST(ContactBatch, BitIdenticalToTheOnePairLawOnAvx2) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2";
  expectBitIdentical(avx2);
#else
  GTEST_SKIP() << "AVX2 clones are built by GCC on x86-64 only";
#endif
}

}  // namespace
}  // namespace sgf
