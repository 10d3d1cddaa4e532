// Love–Weber stress against the analytic value of a simple-cubic lattice, and frame invariance.
#include <gtest/gtest.h>

#include <cmath>

#include "Engine.h"
#include "Scenes.h"

namespace sgf {
namespace {

constexpr double r = 1e-4, delta = 3e-7;
constexpr int m = 5;  // m³ spheres

Engine lattice(const Mat3& rotation) {
  const double a = 2 * r - delta;  // lattice spacing: every neighbour overlaps by δ
  Engine e(PeriodicCell(rotation * (m * a) * Mat3::Identity()), test::settings(), test::law());
  std::uint64_t id = 0;
  for (int x = 0; x < m; ++x)
    for (int y = 0; y < m; ++y)
      for (int z = 0; z < m; ++z) e.addParticle(rotation * (a * Vec3(x + 0.5, y + 0.5, z + 0.5)), r, id++);
  e.prepare();
  return e;
}

TEST(Stress, SimpleCubicLatticeEqualsAnalyticValue) {
  Engine e = lattice(Mat3::Identity());
  const double a = 2 * r - delta;
  const double kn = 0.5 * e.particles().stiffness[0];
  // Per particle three contacts (one per axis), force k_n·δ along a branch of length a: σ_xx = k_n·δ/a².
  const double expected = kn * delta / (a * a);
  EXPECT_EQ(e.contactCount(), 3u * m * m * m);
  EXPECT_DOUBLE_EQ(e.coordinationNumber(), 6.0);
  const Mat3 s = e.stress();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s(i, i), expected, 1e-12 * expected);
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_NEAR(s(i, j), 0.0, 1e-12 * expected);
      }
  }
  EXPECT_NEAR(e.meanStress(), expected, 1e-12 * expected);
  EXPECT_NEAR(e.deviatorStress(), 0.0, 1e-12 * expected);
  for (const Vec3& f : e.particles().force) EXPECT_LT(f.norm(), 1e-12 * kn * delta);  // in equilibrium
  EXPECT_NEAR(e.fabric().anisotropy, 0.0, 1e-12);
  EXPECT_NEAR(e.fabric().tensor(0, 0), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.unbalancedForceRatio(), 0.0, 1e-9);
  const double solid = m * m * m * 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(e.voidRatio(), (std::pow(m * a, 3) - solid) / solid, 1e-12);
}

TEST(Stress, RotatingTheWholeSceneRotatesTheStress) {
  const Mat3 rot = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  Engine plain = test::densePacking(300, Mat3::Identity(), test::law(), 3);
  // The same packing in a rotated frame.
  Engine turned(PeriodicCell(rot * plain.cell().h()), test::settings(), test::law());
  for (std::size_t i = 0; i < plain.particles().size(); ++i)
    turned.addParticle(rot * plain.particles().x[i], plain.particles().radius[i], plain.particles().id[i]);
  Engine fresh(PeriodicCell(plain.cell().h()), test::settings(), test::law());
  for (std::size_t i = 0; i < plain.particles().size(); ++i)
    fresh.addParticle(plain.particles().x[i], plain.particles().radius[i], plain.particles().id[i]);
  fresh.prepare();
  turned.prepare();
  const Mat3 expected = rot * fresh.stress() * rot.transpose();
  EXPECT_LT((turned.stress() - expected).norm(), 1e-9 * fresh.stress().norm());
  EXPECT_EQ(turned.contactCount(), fresh.contactCount());
  // p and the contact count are invariants.
  EXPECT_NEAR(turned.meanStress(), fresh.meanStress(), 1e-9 * fresh.meanStress());
  EXPECT_NEAR(turned.fabric().anisotropy, fresh.fabric().anisotropy, 1e-9);
}

}  // namespace
}  // namespace sgf
