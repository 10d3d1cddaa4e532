// Two-sphere known answers for the Cundall–Strack law (core/README.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "Engine.h"
#include "Scenes.h"

namespace sgf {
namespace {

constexpr double r1 = 1e-4, r2 = 1.5e-4, edge = 4e-3;

// Two spheres overlapping by `overlap` along the unit direction `dir`, in the middle of a big cube.
Engine pair(const ContactParams& law, double overlap, const Vec3& dir, const EngineSettings& s = test::settings()) {
  Engine e(PeriodicCell::cube(edge), s, law);
  const Vec3 c(2e-3, 2e-3, 2e-3);
  e.addParticle(c, r1, 1);
  e.addParticle(c + dir.normalized() * (r1 + r2 - overlap), r2, 2);
  e.prepare();
  return e;
}

// Indices of the two spheres (prepare() may reorder particles; ids are stable).
std::size_t first(const Engine& e) { return e.indexOf(1); }
std::size_t second(const Engine& e) { return e.indexOf(2); }

double seriesStiffness(double ki, double kj) { return ki * kj / (ki + kj); }

TEST(ContactLaw, NormalForcePressureScaledSeries) {
  ContactParams law = test::law();
  const double delta = 2e-7;
  const Vec3 dir(1, 2, -0.5);
  Engine e = pair(law, delta, dir);
  const double k1 = 2 * law.k * law.sigma0 * r1 * r1, k2 = 2 * law.k * law.sigma0 * r2 * r2;
  const Vec3 expected = seriesStiffness(k1, k2) * delta * dir.normalized();
  EXPECT_EQ(e.contactCount(), 1u);
  EXPECT_LT((e.particles().force[second(e)] - expected).norm(), 1e-9 * expected.norm());
  EXPECT_LT((e.particles().force[first(e)] + expected).norm(), 1e-9 * expected.norm());
  EXPECT_NEAR(e.elasticEnergy(), 0.5 * seriesStiffness(k1, k2) * delta * delta, 1e-9 * e.elasticEnergy());
}

TEST(ContactLaw, NormalForceHarmonicMeanIsTwiceSeries) {
  ContactParams law = test::law();
  law.combination = StiffnessCombination::HarmonicMean;
  const double delta = 3e-7;
  Engine e = pair(law, delta, Vec3::UnitZ());
  const double k1 = 2 * law.k * law.sigma0 * r1 * r1, k2 = 2 * law.k * law.sigma0 * r2 * r2;
  EXPECT_NEAR(e.particles().force[second(e)].z(), 2 * seriesStiffness(k1, k2) * delta, 1e-9 * e.particles().force[second(e)].z());
}

TEST(ContactLaw, NormalForceYoungLawIsYadeKn) {
  ContactParams law = test::law();
  law.law = StiffnessLaw::Young;
  law.youngModulus = 2e8;
  const double delta = 1e-7;
  Engine e = pair(law, delta, Vec3::UnitX());
  // YADE's FrictPhys: k_n = 2·E1·R1·E2·R2 / (E1·R1 + E2·R2).
  const double kn = 2 * law.youngModulus * r1 * law.youngModulus * r2 / (law.youngModulus * (r1 + r2));
  EXPECT_NEAR(e.particles().force[second(e)].x(), kn * delta, 1e-9 * kn * delta);
}

TEST(ContactLaw, NoForceWithoutOverlap) {
  Engine e = pair(test::law(), -1e-7, Vec3::UnitX());
  EXPECT_EQ(e.contactCount(), 0u);
  EXPECT_EQ(e.particles().force[first(e)].norm(), 0.0);
}

// A frictionless head-on collision without damping: the kinetic energy after separation equals the one
// before, to the integrator's error, which falls at second order in Δt.
double collisionEnergyError(double dtFraction) {
  ContactParams law = test::law(false, 0);
  EngineSettings s = test::settings(2650, 0.0);
  Engine probe = pair(law, -1e-6, Vec3::UnitX(), s);
  const double m1 = probe.particles().mass[first(probe)], m2 = probe.particles().mass[second(probe)];
  const double kn = seriesStiffness(probe.particles().stiffness[0], probe.particles().stiffness[1]);
  const double contactTime = M_PI * std::sqrt(m1 * m2 / (m1 + m2) / kn);
  s.fixedTimeStep = contactTime * dtFraction;
  Engine e = pair(law, -1e-6, Vec3::UnitX(), s);
  const double speed = 1e-3;  // approach speed [m/s]: a 1 µm gap closes in 1 ms
  e.setVelocity(first(e), Vec3(speed, 0, 0));
  e.setVelocity(second(e), Vec3(-speed * m1 / m2, 0, 0));
  const double before = 0.5 * (m1 * speed * speed + m2 * std::pow(speed * m1 / m2, 2));
  bool touched = false;
  for (int k = 0; k < 10000000; ++k) {
    e.step();
    if (e.contactCount() > 0) touched = true;
    if (touched && e.contactCount() == 0) break;
  }
  EXPECT_TRUE(touched);
  for (int k = 0; k < 3; ++k) e.step();  // velocities are constant once apart
  return std::abs(e.kineticEnergy() - before) / before;
}

TEST(ContactLaw, ElasticCollisionConservesEnergyAtSecondOrder) {
  const double coarse = collisionEnergyError(1.0 / 50), fine = collisionEnergyError(1.0 / 100),
               finer = collisionEnergyError(1.0 / 200);
  RecordProperty("errors", std::to_string(coarse) + " " + std::to_string(fine) + " " + std::to_string(finer));
  EXPECT_LT(finer, 1e-3);
  // Second order: halving Δt divides the error by about four (the contact onset between steps adds scatter).
  EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine << " " << finer;
  EXPECT_GT(fine / finer, 3.0) << coarse << " " << fine << " " << finer;
  EXPECT_LT(collisionEnergyError(1.0 / 2000), 1e-6);
}

// Tangential loading by a simple shear of the cell, the spheres made so heavy that they follow the
// homogeneous flow: the relative displacement at the contact grows linearly in time.
TEST(ContactLaw, ShearForceGrowsThenSaturatesAtCoulombCap) {
  ContactParams law = test::law(false, 20);
  EngineSettings s = test::settings(1e30, 0.0);
  s.fixedTimeStep = 1e-3;
  const double delta = 2e-7;
  Engine e = pair(law, delta, Vec3::UnitX(), s);
  const double gammaDot = 1e-3;  // [1/s]
  Mat3 l = Mat3::Zero();
  l(1, 0) = gammaDot;  // v_y = γ̇·x: j slides along y relative to i
  e.setVelocityGradient(l);
  const auto& p = e.particles();
  const double kn = seriesStiffness(p.stiffness[0], p.stiffness[1]);
  const double kt = law.shearRatio * kn;
  const double cap = std::tan(20 * M_PI / 180) * kn * delta;
  const double arm = r1 + r2 - delta;
  bool sliding = false;
  for (int k = 1; k <= 4000; ++k) {
    e.step();
    const double fs = std::abs(p.force[second(e)].y());
    const double elastic = kt * gammaDot * arm * e.time();  // before the cap
    if (elastic < 0.98 * cap) {
      EXPECT_NEAR(fs, elastic, 0.01 * elastic + 1e-18) << "step " << k;
    } else if (elastic > 1.02 * cap) {
      sliding = true;
      const Vec3 fsVec = e.contactList().shearForce[0];
      const Vec3 branch = p.x[second(e)] - p.x[first(e)];
      const double fn = p.force[second(e)].dot(branch) / branch.norm();
      EXPECT_NEAR(fsVec.norm(), std::tan(20 * M_PI / 180) * fn, 1e-9 * cap) << "step " << k;
    }
  }
  EXPECT_TRUE(sliding);
  EXPECT_GT(e.ledger().frictionDissipation, 0.0);
}

TEST(ContactLaw, RollingMomentSaturatesAtCap) {
  ContactParams law = test::law(true, 89);  // friction high enough that only rolling yields
  EngineSettings s = test::settings(1e30, 0.0);
  s.fixedTimeStep = 1e-3;
  const double delta = 2e-7;
  Engine e = pair(law, delta, Vec3::UnitX(), s);
  const double spin = 1e-3;  // [rad/s] about z, perpendicular to the contact normal
  e.setVelocity(second(e), Vec3::Zero(), Vec3(0, 0, spin));
  const auto& p = e.particles();
  const double kn = seriesStiffness(p.stiffness[0], p.stiffness[1]);
  const double kr = law.alphaR * law.shearRatio * kn * r1 * r2;
  const double cap = law.etaR * kn * delta * std::min(r1, r2);
  bool yielded = false;
  for (int k = 1; k <= 20000; ++k) {
    e.step();
    const double mr = e.contactList().rollingMoment[0].norm();
    const double elastic = kr * spin * e.time();
    if (elastic < 0.95 * cap) {
      EXPECT_NEAR(mr, elastic, 0.02 * elastic + 1e-30) << "step " << k;
    }
    if (elastic > 1.05 * cap) {
      yielded = true;
      EXPECT_NEAR(mr, cap, 1e-6 * cap) << "step " << k;
    }
  }
  EXPECT_TRUE(yielded);
  EXPECT_GT(e.ledger().rollingDissipation, 0.0);
}

TEST(ContactLaw, TwistingMomentSaturatesAtCap) {
  ContactParams law = test::law(false, 89);
  law.twisting = true;
  EngineSettings s = test::settings(1e30, 0.0);
  s.fixedTimeStep = 1e-3;
  const double delta = 2e-7;
  Engine e = pair(law, delta, Vec3::UnitX(), s);
  e.setVelocity(second(e), Vec3::Zero(), Vec3(1e-3, 0, 0));  // spin about the normal
  const double kn = seriesStiffness(e.particles().stiffness[0], e.particles().stiffness[1]);
  const double cap = law.etaTw * kn * delta * std::min(r1, r2);
  e.run(40000);
  EXPECT_NEAR(std::abs(e.contactList().twistingMoment[0]), cap, 1e-6 * cap);
  EXPECT_NEAR(std::abs(e.particles().torque[second(e)].x()), cap, 1e-6 * cap);
}

TEST(ContactLaw, WithoutRollingTheLawKeepsNoRollingHistory) {
  Engine e = pair(test::law(false), 1e-7, Vec3::UnitX());
  EXPECT_TRUE(e.contactList().rollingMoment.empty());
  EXPECT_TRUE(e.contactList().twistingMoment.empty());
}

}  // namespace
}  // namespace sgf
