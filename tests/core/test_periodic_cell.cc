// The periodic cell and the neighbour list: images across faces, edges and corners of cubes and
// sheared cells, exact volume under traceless flow, and the Verlet list against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "Engine.h"
#include "Error.h"
#include "Scenes.h"

namespace sgf {
namespace {

constexpr double r = 1e-4;

// Two spheres whose contact exists only through the periodic boundary: one near the origin corner of
// the cell, the other near the image point H·n with n the given face/edge/corner direction.
void expectContactThrough(const Mat3& h, const Vec3i& n) {
  const PeriodicCell cell(h);
  Engine e(cell, test::settings(), test::law());
  const Vec3 a = h * Vec3(0.05, 0.05, 0.05);
  const double delta = 1e-7;
  const Vec3 dir = Vec3(-1, -1, 1).normalized();
  // b's image b + H·n sits next to a, at distance 2r − δ: b itself is far away across the cell.
  const Vec3 b = a + (2 * r - delta) * dir - h * n.cast<double>();
  e.addParticle(a, r, 1);
  e.addParticle(b, r, 2);
  e.prepare();
  ASSERT_EQ(e.contactCount(), 1u) << "shift " << n.transpose();
  const double kn = 0.5 * e.particles().stiffness[0];
  const Vec3 onA = e.particles().force[e.indexOf(1)];
  EXPECT_LT((onA + kn * delta * dir).norm(), 1e-9 * kn * delta) << "shift " << n.transpose();
  EXPECT_LT((e.particles().force[e.indexOf(2)] + onA).norm(), 1e-12 * kn * delta);
}

TEST(PeriodicCell, ContactsAcrossEveryFaceEdgeAndCornerOfACube) {
  const Mat3 h = 2e-3 * Mat3::Identity();
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) expectContactThrough(h, Vec3i(x, y, z));
}

TEST(PeriodicCell, ContactsAcrossEveryFaceEdgeAndCornerOfAShearedStretchedCell) {
  Mat3 h;
  h << 2.4e-3, 0.7e-3, -0.4e-3,  //
      0.1e-3, 1.8e-3, 0.5e-3,    //
      -0.2e-3, 0.3e-3, 2.9e-3;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) expectContactThrough(h, Vec3i(x, y, z));
}

TEST(PeriodicCell, TracelessFlowKeepsTheVolumeToRoundOff) {
  PeriodicCell cell(Mat3::Identity() * 4e-3);
  const double v0 = cell.volume();
  const double dt = 7e-3, omega = 2 * M_PI * 0.0083, csa = 0.004;
  for (int k = 0; k < 1000000; ++k) {  // about 60 cycles of the cyclic test
    const double rate = csa * (std::sin(omega * (k + 1) * dt) - std::sin(omega * k * dt)) / dt;
    Mat3 l = Mat3::Zero();
    l(2, 2) = -rate;
    l(0, 0) = l(1, 1) = 0.5 * rate;
    cell.deform(l, dt);
  }
  EXPECT_LT(std::abs(cell.volume() / v0 - 1), 1e-12);
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = 1e-3;
  shear(2, 2) = 2e-4;
  shear(1, 1) = -2e-4;
  PeriodicCell sheared(Mat3::Identity());
  for (int k = 0; k < 100000; ++k) sheared.deform(shear, 1.0);
  EXPECT_LT(std::abs(sheared.volume() - 1), 1e-10);
}

TEST(PeriodicCell, MatrixExponentialOfAGeneralMatrix) {
  Mat3 a;
  a << 0.1, 0.3, -0.2, 0.05, -0.4, 0.25, 0.6, 0.1, 0.3;
  // exp(A)·exp(−A) = I and det exp(A) = exp(tr A).
  EXPECT_LT((matrixExponential(a) * matrixExponential(-a) - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(matrixExponential(a).determinant(), std::exp(a.trace()), 1e-14);
  EXPECT_LT((matrixExponential(5 * a) - matrixExponential(a) * matrixExponential(4 * a)).norm(), 1e-12);
}

TEST(PeriodicCell, MatrixExponentialOfANonFiniteGradientIsNaNNotAHang) {
  Mat3 a = Mat3::Zero();
  a(0, 1) = std::numeric_limits<double>::infinity();  // not diagonal: the scaling-and-squaring branch
  EXPECT_TRUE(matrixExponential(a).array().isNaN().all());
  a(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(matrixExponential(a).array().isNaN().any());
  // Scaling by exact powers of two: a norm of 2^10·0.5 takes 10 squarings and gives e^{A} to round-off.
  Mat3 b = Mat3::Zero();
  b(0, 1) = 512;
  b(1, 0) = -512;  // a rotation by 512 rad
  const Mat3 r = matrixExponential(b);
  EXPECT_NEAR(r(0, 0), std::cos(512.0), 1e-9);
  EXPECT_NEAR(r(0, 1), std::sin(512.0), 1e-9);
}

// Every overlapping pair, by brute force over all pairs and images.
std::set<std::tuple<std::uint64_t, std::uint64_t>> bruteForceContacts(const Engine& e) {
  std::set<std::tuple<std::uint64_t, std::uint64_t>> out;
  const auto& p = e.particles();
  const Mat3& h = e.cell().h();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (int x = -2; x <= 2; ++x)
        for (int y = -2; y <= 2; ++y)
          for (int z = -2; z <= 2; ++z) {
            const Vec3 l = p.x[j] + h * Vec3(x, y, z) - p.x[i];
            if (l.norm() < p.radius[i] + p.radius[j]) out.emplace(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
          }
  return out;
}

std::set<std::tuple<std::uint64_t, std::uint64_t>> engineContacts(const Engine& e) {
  std::set<std::tuple<std::uint64_t, std::uint64_t>> out;
  const auto& list = e.contactList();
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::int32_t c = list.rowStart[i]; c < list.rowStart[i + 1]; ++c)
      if (list.active[c]) {
        const auto j = static_cast<std::size_t>(list.partner[c]);
        out.emplace(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
      }
  return out;
}

TEST(ContactList, FindsExactlyTheBruteForceContactsInShearedAndStretchedCellsThroughRebuilds) {
  Mat3 shape;
  shape << 1.0, 0.35, 0.1, 0.0, 0.8, -0.2, 0.05, 0.0, 1.4;
  Engine e = test::densePacking(600, shape, test::law());
  ASSERT_GT(e.coordinationNumber(), 3.0);
  // Shear and stretch at once, fast enough for many rebuilds, checked every few steps.
  Mat3 l;
  l << 0.3, 1.0, 0.0, 0.2, -0.5, 0.4, 0.0, -0.3, 0.2;
  l *= 5e-5 / e.timeStep();
  e.setVelocityGradient(l);
  const auto builds0 = e.contactList().builds;
  std::size_t checked = 0;
  for (int k = 0; k < 3000; ++k) {
    e.step();
    if (k % 100 == 0) {
      const auto brute = bruteForceContacts(e);
      ASSERT_EQ(engineContacts(e), brute) << "step " << k;
      EXPECT_EQ(e.contactCount(), brute.size());
      checked += brute.size();
    }
  }
  EXPECT_GT(e.contactList().builds - builds0, 10u);
  EXPECT_GT(checked, 1000u);
}

TEST(ContactList, AffineFlowWithoutContactsLeavesFluctuationsZero) {
  Engine e = test::cloud(200, 0.05, Mat3::Identity(), test::law(), test::settings());
  Mat3 l;
  l << 1e-4, 2e-4, 0, 0, -3e-4, 1e-4, -1e-4, 0, 2e-4;
  e.setVelocityGradient(l / e.timeStep() * 0.01);
  e.prepare();
  const std::vector<Vec3> s0 = e.particles().s;
  e.run(2000);
  ASSERT_EQ(e.contactCount(), 0u);
  for (std::size_t i = 0; i < e.particles().size(); ++i) {
    EXPECT_EQ(e.particles().v[i].norm(), 0.0);
    const Vec3 ds = e.particles().s[i] - s0[i];  // reduced coordinates only change by whole images
    EXPECT_EQ((ds - ds.array().round().matrix()).norm(), 0.0);
  }
}

TEST(ContactList, SmallCellsWithOneOrTwoBinsStillFindEveryContactAndImage) {
  // 60 particles: the cell is 1–2 contact ranges wide, so partners meet through wrapped bins, and one
  // pair can touch through two different images at once.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Engine e = test::densePacking(60, Mat3::Identity(), test::law(), seed);
    Mat3 l = Mat3::Zero();
    l(2, 2) = -3e-5 / e.timeStep();
    l(0, 0) = l(1, 1) = 1.5e-5 / e.timeStep();
    e.setVelocityGradient(l);
    for (int k = 0; k < 600; ++k) {
      e.step();
      if (k % 50 == 0) {
        std::size_t brute = 0;  // every overlapping (pair, image), counted by brute force
        const auto& p = e.particles();
        for (std::size_t i = 0; i < p.size(); ++i)
          for (std::size_t j = i + 1; j < p.size(); ++j)
            for (int x = -2; x <= 2; ++x)
              for (int y = -2; y <= 2; ++y)
                for (int z = -2; z <= 2; ++z)
                  if ((p.x[j] + e.cell().h() * Vec3(x, y, z) - p.x[i]).norm() < p.radius[i] + p.radius[j]) ++brute;
        ASSERT_EQ(e.contactCount(), brute) << "seed " << seed << " step " << k;
      }
    }
    EXPECT_LT(e.cell().width(0) / e.contactList().cutoffMax, 3.0);
  }
}

TEST(ContactList, RefusesACellTooSmallForItsParticles) {
  Engine e(PeriodicCell::cube(1.9e-4), test::settings(), test::law());
  e.addParticle(Vec3(0.5e-4, 0.5e-4, 0.5e-4), 1e-4, 1);
  e.addParticle(Vec3(1.5e-4, 1.5e-4, 1.5e-4), 0.3e-4, 2);
  try {
    e.prepare();
    FAIL() << "expected an error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("periodic cell too small"), std::string::npos);
  }
}

}  // namespace
}  // namespace sgf
