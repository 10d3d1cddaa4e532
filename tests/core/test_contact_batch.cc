// The batched contact law (ContactBatch.h) against the one-pair law of CundallStrack.h, written
// independently here with Eigen: sticking and sliding shear, rolling and twisting springs, fresh contacts
// (no history), a stored vector along the normal, on the x86-64 baseline and (where the CPU has them) on
// AVX2 with FMA and on AVX-512. The batch fuses products and sums (std::fma), forms the normal with one
// reciprocal, the length left after a projection as |t|² − (t·n)², reads k_n and the slip compliances as per-candidate
// constants, combines a pair's torque terms and sums the stress moment and the dissipations in four
// lanes, so it agrees with the one-pair law to a few ulps of each
// quantity's scale (the largest term that enters it, times the rotation's amplification of its
// rounding), not bit for bit; the two instruction sets agree bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <limits>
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
  // The magnitudes of the largest terms that enter each output, the scale of its rounding error.
  double forceScale = 0, torqueScale = 0, shearScale = 0, rollingScale = 0, twistingScale = 0;
  double frictionScale = 0, rollingLossScale = 0, twistingLossScale = 0;
  Mat3 momentScale = Mat3::Zero();
  // True when a stored vector lies so close to the normal that its rotation into the plane amplifies
  // rounding beyond 1e6 (its direction is then rounding noise in either code): only the scales apply.
  bool illConditioned = false;
};

// rotateIntoPlane rescales the projection by sqrt(|t|²/|t_p|²), and with it the rounding of the
// projection: the factor by which an error of an ulp of |t| in t grows in the rotated vector.
double rotationAmplification(const Vec3& t, const Vec3& n) {
  const double before = t.squaredNorm();
  if (before == 0) return 1;
  const double after = (t - t.dot(n) * n).squaredNorm();
  // Nothing left after the projection: any residual of rounding in the other code grows to full length.
  return after > 0 ? std::max(1.0, std::sqrt(before / after)) : 1 / std::numeric_limits<double>::epsilon();
}

// The magnitude of the terms of a slip's loss −½(before + after)·step − (cap² − |before|²)/(2k).
double lossScale(double before, double after, double step, double cap, double stiffness) {
  return 0.5 * (before + after) * step + (cap * cap + before * before) / (2 * stiffness);
}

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
  const double amplifyShear = rotationAmplification(stored, nrm);
  rotateIntoPlane(stored, nrm);
  const Vec3 slide = vt * dt;
  Vec3 fs = stored - kt * slide;
  out.shearScale = amplifyShear * in.shear.norm() + (kt * slide).norm();  // the length before the rotation
  out.friction = slipVector(fs, stored, slide, fn * law.tanFriction, kt);
  out.frictionScale = lossScale(out.shearScale, out.shearScale, slide.norm(), fn * law.tanFriction, kt);
  out.shear = fs;
  out.f = fn * nrm + fs;
  out.forceScale = fn + out.shearScale;
  out.moment.noalias() += out.f * in.branch.transpose();
  out.momentScale = Vec3::Constant(out.forceScale) * in.branch.cwiseAbs().transpose();
  const Vec3 tq = fs.cross(nrm);
  out.ti = ai * tq;
  out.tj = aj * tq;
  const Vec3 wr = in.wj - in.wi;
  const double capArm = fn * std::min(in.ri, in.rj);
  const double kr = law.alphaR * kt * in.ri * in.rj;
  Vec3 storedR = in.rolling;
  const double amplifyRolling = rotationAmplification(storedR, nrm);
  rotateIntoPlane(storedR, nrm);
  const Vec3 roll = (wr - wr.dot(nrm) * nrm) * dt;
  Vec3 mr = storedR - kr * roll;
  out.rollingScale = amplifyRolling * in.rolling.norm() + (kr * roll).norm();
  out.illConditioned = std::max(amplifyShear, amplifyRolling) > 1e6;
  out.rollingLoss = slipVector(mr, storedR, roll, law.etaR * capArm, kr);
  out.rollingLossScale = lossScale(out.rollingScale, out.rollingScale, roll.norm(), law.etaR * capArm, kr);
  out.rolling = mr;
  const double ktw = law.alphaTw * kt * in.ri * in.rj;
  const double twist = wr.dot(nrm) * dt;
  double mt = in.twisting - ktw * twist;
  out.twistingScale = std::abs(in.twisting) + std::abs(ktw * twist);
  out.twistingLoss = slipScalar(mt, in.twisting, twist, law.etaTw * capArm, ktw);
  out.twistingLossScale = lossScale(std::abs(in.twisting), std::abs(mt), std::abs(twist), law.etaTw * capArm, ktw);
  out.twisting = mt;
  out.twist = mt * nrm;
  // The torques as the batch returns them: the shear force's arm, the rolling and the twisting moment.
  out.ti = out.ti - out.rolling - out.twist;
  out.tj = out.tj + out.rolling + out.twist;
  out.torqueScale = std::max(ai, aj) * out.shearScale + out.rollingScale + out.twistingScale;
  return out;
}

// The particle arrays of a batch: pair m joins particles 2m and 2m + 1, and the law reads their radii,
// springs, velocities and angular velocities from these arrays, as the engine's pair loop hands it its own.
struct ParticleArrays {
  std::vector<double> r, v, w, kn, shearCompliance, rotationCompliance;
  explicit ParticleArrays(int n)
      : r(2 * n), v(6 * n), w(6 * n), kn(n), shearCompliance(n), rotationCompliance(n) {}
};

// The pair constants as Engine::refreshPairConstants derives them, in slot m of the candidate arrays.
void load(ContactBatch& b, ParticleArrays& a, int m, const PairInput& in, const CundallStrackConstants& law) {
  b.bx[m] = in.branch[0]; b.by[m] = in.branch[1]; b.bz[m] = in.branch[2]; b.d2[m] = in.branch.squaredNorm();
  b.ii[m] = 2 * m;
  b.jj[m] = 2 * m + 1;
  b.cc[m] = m;
  a.r[2 * m] = in.ri;
  a.r[2 * m + 1] = in.rj;
  a.kn[m] = law.normalStiffness(in.ki, in.kj);
  a.shearCompliance[m] = 0.5 / (law.shearRatio * a.kn[m]);
  a.rotationCompliance[m] = a.shearCompliance[m] / (in.ri * in.rj);
  for (int d = 0; d < 3; ++d) {
    a.v[6 * m + d] = in.vi[d];
    a.v[6 * m + 3 + d] = in.vj[d];
    a.w[6 * m + d] = in.wi[d];
    a.w[6 * m + 3 + d] = in.wj[d];
  }
  b.r = a.r.data();
  b.kn = a.kn.data();
  b.shearCompliance = a.shearCompliance.data();
  b.rotationCompliance = a.rotationCompliance.data();
  b.v = a.v.data();
  b.w = a.w.data();
  b.sx[m] = in.shear[0]; b.sy[m] = in.shear[1]; b.sz[m] = in.shear[2];
  b.mx[m] = in.rolling[0]; b.my[m] = in.rolling[1]; b.mz[m] = in.rolling[2];
  b.mt[m] = in.twisting;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Within kUlps units in the last place of `scale`: the rounding of a few reordered operations on terms
// of that size. The largest deviation seen is recorded, to be printed.
constexpr double kUlps = 8;
double worstUlps = 0;
bool near(double a, double b, double scale) {
  const double ulps = std::abs(a - b) / (std::numeric_limits<double>::epsilon() * scale);
  worstUlps = std::max(worstUlps, scale > 0 ? ulps : (a == b ? 0.0 : INFINITY));
  return a == b || ulps <= kUlps;
}
bool near(const Vec3& a, double x, double y, double z, double scale) {
  return near(a[0], x, scale) && near(a[1], y, scale) && near(a[2], z, scale);
}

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
  b.sum<true, true>(n);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("arch=x86-64-v3"))) void avx2(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                          const Mat3& l) {
  b.evaluate<true, true>(n, law, dt, l);
  b.sum<true, true>(n);
}
__attribute__((target("arch=x86-64-v4"))) void avx512(ContactBatch& b, int n, const CundallStrackConstants& law,
                                                      double dt, const Mat3& l) {
  b.evaluate<true, true>(n, law, dt, l);
  b.sum<true, true>(n);
}
#endif

struct Scene {
  CundallStrackConstants law{testLaw()};
  double dt = 4e-3;
  Mat3 l;  // a constant-volume triaxial rate with a little shear
  std::vector<PairInput> pairs = randomPairs(1000, 17);
  Scene() { l << 0.6e-3, 0.1e-3, 0, 0, 0.6e-3, -0.2e-3, 0.05e-3, 0, -1.2e-3; }
  // Batches of several fills (and a partial last one), so no lane remainder is special.
  static int batchSize(std::size_t batch, std::size_t left) {
    return static_cast<int>(std::min<std::size_t>(ContactBatch::kSize - batch % 5, left));
  }
};

void expectTheOnePairLaw(Evaluate evaluate) {
  const Scene scene;
  const auto& pairs = scene.pairs;
  int slid = 0, rolled = 0, twisted = 0, fresh = 0, noisy = 0;
  worstUlps = 0;
  for (std::size_t start = 0, batch = 0; start < pairs.size(); ++batch) {
    const int n = Scene::batchSize(batch, pairs.size() - start);
    ContactBatch b;
    ParticleArrays arrays(n);
    for (int m = 0; m < n; ++m) load(b, arrays, m, pairs[start + m], scene.law);
    evaluate(b, n, scene.law, scene.dt, scene.l);
    Mat3 moment = Mat3::Zero(), momentScale = Mat3::Zero();
    double friction = 0, frictionScale = 0, rollingLoss = 0, rollingLossScale = 0;
    for (int m = 0; m < n; ++m) {
      const PairOutput r = reference(pairs[start + m], scene.law, scene.dt, scene.l);
      SCOPED_TRACE("pair " + std::to_string(start + m));
      EXPECT_TRUE(near(r.f, b.fx[m], b.fy[m], b.fz[m], r.forceScale));
      EXPECT_TRUE(near(r.ti, b.tix[m], b.tiy[m], b.tiz[m], r.torqueScale));
      EXPECT_TRUE(near(r.tj, b.tjx[m], b.tjy[m], b.tjz[m], r.torqueScale));
      EXPECT_TRUE(near(r.shear, b.sx[m], b.sy[m], b.sz[m], r.shearScale));
      EXPECT_TRUE(near(r.rolling, b.mx[m], b.my[m], b.mz[m], r.rollingScale));
      EXPECT_TRUE(near(r.twisting, b.mt[m], r.twistingScale));
      EXPECT_TRUE(near(r.friction, b.friction[m], r.frictionScale));
      EXPECT_TRUE(near(r.rollingLoss, b.rollingLoss[m], r.rollingLossScale));
      EXPECT_TRUE(near(r.twistingLoss, b.twistingLoss[m], r.twistingLossScale));
      // A sticking spring dissipates exactly nothing in both (unless its stored vector's direction is
      // rounding noise, which may decide whether it slides).
      if (!r.illConditioned) {
        EXPECT_EQ(r.friction == 0, b.friction[m] == 0);
        EXPECT_EQ(r.rollingLoss == 0, b.rollingLoss[m] == 0);
        EXPECT_EQ(r.twistingLoss == 0, b.twistingLoss[m] == 0);
      }
      for (const double x : {b.fx[m], b.fy[m], b.fz[m], b.tix[m], b.tjx[m], b.sx[m], b.mx[m], b.friction[m]})
        EXPECT_TRUE(std::isfinite(x));
      noisy += r.illConditioned;
      moment += r.moment;
      momentScale += r.momentScale;
      friction += r.friction;
      frictionScale += r.frictionScale;
      rollingLoss += r.rollingLoss + r.twistingLoss;
      rollingLossScale += r.rollingLossScale + r.twistingLossScale;
      slid += r.friction != 0;
      rolled += r.rollingLoss != 0;
      twisted += r.twistingLoss != 0;
      fresh += pairs[start + m].shear.squaredNorm() == 0;
    }
    // The batch's sums against the pairs' terms added one by one.
    for (int e = 0; e < 9; ++e)
      EXPECT_TRUE(near(moment(e / 3, e % 3), b.momentTotal[e], momentScale(e / 3, e % 3)));
    EXPECT_TRUE(near(friction, b.frictionTotal, frictionScale));
    EXPECT_TRUE(near(rollingLoss, b.rollingLossTotal, rollingLossScale));
    start += static_cast<std::size_t>(n);
  }
  std::printf("largest deviation from the one-pair law: %.2f ulps of the quantity's scale\n", worstUlps);
  // The cases the selects choose between all occurred.
  EXPECT_GT(slid, 100);
  EXPECT_GT(rolled, 100);
  EXPECT_GT(twisted, 100);
  EXPECT_GT(fresh, 100);
  EXPECT_LT(slid, 900);
  // Only the shear stored along the normal (every seventh pair) is noise; the rest is compared in ulps.
  EXPECT_GT(noisy, 100);
  EXPECT_LT(noisy, 160);
}

TEST(ContactBatch, MatchesTheOnePairLawOnTheBaseline) { expectTheOnePairLaw(baseline); }

TEST(ContactBatch, MatchesTheOnePairLawOnAvx2) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v3")) GTEST_SKIP() << "this CPU has no AVX2";
  expectTheOnePairLaw(avx2);
#else
  GTEST_SKIP() << "AVX2 clones are built by GCC on x86-64 only";
#endif
}

TEST(ContactBatch, MatchesTheOnePairLawOnAvx512) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v4")) GTEST_SKIP() << "this CPU has no AVX-512";
  expectTheOnePairLaw(avx512);
#else
  GTEST_SKIP() << "AVX-512 clones are built by GCC on x86-64 only";
#endif
}

// Every field and sum of the batch evaluated by `other` against the baseline's, bit for bit.
void expectTheBaselineBits(Evaluate other) {
  const Scene scene;
  std::size_t compared = 0;
  for (std::size_t start = 0, batch = 0; start < scene.pairs.size(); ++batch) {
    const int n = Scene::batchSize(batch, scene.pairs.size() - start);
    ContactBatch a, b;
    ParticleArrays arraysA(n), arraysB(n);
    for (int m = 0; m < n; ++m) {
      load(a, arraysA, m, scene.pairs[start + m], scene.law);
      load(b, arraysB, m, scene.pairs[start + m], scene.law);
    }
    baseline(a, n, scene.law, scene.dt, scene.l);
    other(b, n, scene.law, scene.dt, scene.l);
    for (int m = 0; m < n; ++m) {
      for (const auto field : {&ContactBatch::fx, &ContactBatch::fy, &ContactBatch::fz, &ContactBatch::tix,
                               &ContactBatch::tiy, &ContactBatch::tiz, &ContactBatch::tjx, &ContactBatch::tjy,
                               &ContactBatch::tjz, &ContactBatch::sx, &ContactBatch::sy, &ContactBatch::sz,
                               &ContactBatch::mx, &ContactBatch::my, &ContactBatch::mz, &ContactBatch::mt,
                               &ContactBatch::friction, &ContactBatch::rollingLoss, &ContactBatch::twistingLoss})
        EXPECT_TRUE(same((a.*field)[m], (b.*field)[m])) << "pair " << start + m;
      ++compared;
    }
    for (int e = 0; e < 9; ++e) EXPECT_TRUE(same(a.momentTotal[e], b.momentTotal[e]));
    EXPECT_TRUE(same(a.frictionTotal, b.frictionTotal));
    EXPECT_TRUE(same(a.rollingLossTotal, b.rollingLossTotal));
    start += static_cast<std::size_t>(n);
  }
  EXPECT_EQ(compared, scene.pairs.size());
}

// The engine picks a clone by the CPU it runs on: every clone must give the baseline's bits.
TEST(ContactBatch, Avx2GivesTheBaselineBits) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v3")) GTEST_SKIP() << "this CPU has no AVX2";
  expectTheBaselineBits(avx2);
#else
  GTEST_SKIP() << "AVX2 clones are built by GCC on x86-64 only";
#endif
}

TEST(ContactBatch, Avx512GivesTheBaselineBits) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v4")) GTEST_SKIP() << "this CPU has no AVX-512";
  expectTheBaselineBits(avx512);
#else
  GTEST_SKIP() << "AVX-512 clones are built by GCC on x86-64 only";
#endif
}

}  // namespace
}  // namespace sgf
