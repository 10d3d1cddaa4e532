// Known answers for the monopile model and its time histories (analysis/seismic): the IEA 15 MW first
// fore-aft frequency (report: 0.17 Hz, WISDEM 0.18 Hz) on a fixed base, and on the p-y springs; Newmark
// average acceleration conserving the energy of an undamped linear system; δ ≡ 1 reproducing the
// non-degrading run bit for bit; springs at δ_f = 5 % converging and equal to a model whose springs are
// 5 % as stiff and strong from the start.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "GroundMotion.h"
#include "MonopileModel.h"
#include "SeismicConfig.h"
#include "SeismicSimulation.h"
#include "SyntheticGroundMotion.h"

namespace sgf {
namespace {

TurbineSpec iea() { return loadTurbineFile(SGF_TURBINE_FILE); }

SeismicSystem ieaSystem(Foundation f, SoilSpec soil = {}, StructureSpec st = {}) {
  st.foundation = f;
  return SeismicSystem(buildMonopileModel(iea(), soil, st), st);
}

TEST(Iea15mw, FirstForeAftFrequencyOnAFixedBase) {
  const SeismicSystem fixed = ieaSystem(Foundation::Fixed);
  const double f1 = fixed.modes().frequencies[0];
  std::printf("IEA 15 MW fixed at the mudline: f1 = %.4f Hz, f2 = %.4f Hz\n", f1, fixed.modes().frequencies[1]);
  EXPECT_GE(f1, 0.16);
  EXPECT_LE(f1, 0.19);
  // The model's steel above the mudline: the tower scaled to its 860 t, plus the pile from −30 to 15 m,
  // 1.07·ρ·π·(D·∫t − ∫t²) with t = 55.3 mm up to −25 m, then linear to 41.1 mm: 578.8 t by hand.
  EXPECT_NEAR(fixed.model().steelMass / 1e3, 860 + 578.8, 0.5);
}

TEST(Iea15mw, FirstForeAftFrequencyOnPySprings) {
  const SeismicSystem fixed = ieaSystem(Foundation::Fixed), springs = ieaSystem(Foundation::Springs);
  const double f1 = springs.modes().frequencies[0];
  std::printf("IEA 15 MW on API p-y springs (initial stiffness): f1 = %.4f Hz, f2 = %.4f Hz (fixed %.4f Hz)\n", f1,
              springs.modes().frequencies[1], fixed.modes().frequencies[0]);
  EXPECT_LT(f1, fixed.modes().frequencies[0]);  // a flexible foundation only lowers it
  EXPECT_GT(f1, 0.14);
  EXPECT_LT(f1, 0.19);
  // Rayleigh damping: ζ exactly at the two chosen modes.
  const RayleighDamping& r = springs.rayleigh();
  for (int i = 0; i < 2; ++i) {
    const double w = 2 * std::numbers::pi * r.frequencies[i];
    EXPECT_NEAR(r.a0 / (2 * w) + r.a1 * w / 2, 0.014, 1e-12);
  }
}

// Undamped, linear springs, no ground motion, released from the first mode's shape: the energy
// ½vᵀMv + ½uᵀ(K + K_s)u stays constant (the trapezoidal rule conserves quadratic invariants).
TEST(Newmark, ConservesEnergyOfAnUndampedLinearSystem) {
  SoilSpec soil;
  soil.spring = PySpringModel::Linear;
  soil.radiationDamping = false;
  StructureSpec st;
  st.dampingRatio = 0;
  const SeismicSystem sys = ieaSystem(Foundation::Springs, soil, st);
  const std::size_t n = sys.model().beam.dofs();
  SupportMotion still;
  still.dt = 0.05;  // 30 s: 4.4 periods of mode 1, 26 of mode 2
  still.displacement = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sys.channelDepths().size()), 601);
  still.velocity = still.displacement;
  DegradationParams none;
  SeismicSimulationOptions opt;
  // Energy is conserved up to the equilibrium residual Newton leaves (ΔE = h/4·(v_n + v_n+1)ᵀ(r_n + r_n+1)):
  // iterate to 1e-12 of the force scale, a few iterations of the banded solve per step.
  opt.newmark.tolerance = 1e-12;
  SeismicSimulation run(sys, still, none, opt);
  Eigen::VectorXd u0 = 0.5 * sys.modes().shapes[0] / sys.modes().shapes[0].cwiseAbs().maxCoeff();  // 0.5 m at the top
  Eigen::VectorXd u1 = 0.2 * sys.modes().shapes[1] / sys.modes().shapes[1].cwiseAbs().maxCoeff();
  run.setInitialState(u0 + u1, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n)));
  // Strain energy element by element (a sum of squares: no cancellation), springs, kinetic energy.
  const auto energy = [&] {
    const Eigen::VectorXd& u = run.displacement();
    const Eigen::VectorXd& v = run.velocity();
    double springs = 0;
    for (const auto& s : sys.supports()) springs += 0.5 * s.spring.stiffness * u[static_cast<Eigen::Index>(s.dof)] * u[static_cast<Eigen::Index>(s.dof)];
    return 0.5 * v.dot(sys.mass().multiply(v)) + sys.model().beam.strainEnergy(u, sys.gravity()) + springs;
  };
  const double e0 = energy();
  double worst = 0;
  while (!run.advance(10)) worst = std::max(worst, std::abs(energy() - e0) / e0);
  std::printf("energy drift over %zu steps: %.3g (relative)\n", run.sample(), worst);
  EXPECT_LT(worst, 1e-10);
}

// A short synthetic record (8 s of Kanai–Tajimi at 0.25 g), uniform at every spring.
SupportMotion shortMotion(const SeismicSystem& sys) {
  SyntheticMotionSpec spec = SyntheticMotionSpec::preset("short");
  spec.totalDuration = 8, spec.riseTime = 1, spec.strongEnd = 5, spec.dt = 0.01;
  return uniformSupportMotion(sys.channelDepths().size(), synthesizeGroundMotion(spec, 7));
}

TEST(Degradation, DeltaIdenticallyOneReproducesTheNonDegradingRun) {
  const SeismicSystem sys = ieaSystem(Foundation::Springs);
  const SupportMotion motion = shortMotion(sys);
  DegradationParams off;
  off.ks = 0.29, off.s1 = 1.05, off.theta = 1.3;
  DegradationParams unit = off;
  unit.enabled = true;
  unit.deltaF = 1.0;  // δ(D) = 1 + 0·shape = 1 exactly
  SeismicSimulation a(sys, motion, off), b(sys, motion, unit);
  while (!a.advance(1000)) {
  }
  while (!b.advance(1000)) {
  }
  const SeismicSimulationResult ra = a.result(), rb = b.result();
  ASSERT_EQ(ra.peakHistory.size(), rb.peakHistory.size());
  for (std::size_t k = 0; k < ra.peakHistory.size(); ++k) ASSERT_EQ(ra.peakHistory[k], rb.peakHistory[k]) << k;
  for (std::size_t j = 0; j < ra.envelope.size(); ++j) ASSERT_EQ(ra.envelope[j], rb.envelope[j]);
  EXPECT_EQ(ra.del, rb.del);
  EXPECT_EQ(ra.springDamage, rb.springDamage);
  EXPECT_GT(ra.maxDamage, 0);  // the springs were loaded enough to count damage
  EXPECT_EQ(ra.minDelta, 1.0);
  // With a real δ_f the same record degrades the springs and changes the response.
  DegradationParams on = unit;
  on.deltaF = 0.05;
  SeismicSimulation c(sys, motion, on);
  while (!c.advance(1000)) {
  }
  const SeismicSimulationResult rc = c.result();
  std::printf("non-degrading peak %.4g N m at z = %.1f m, DEL %.4g; degrading peak %.4g, min delta %.3f, max D %.3f\n",
              ra.peakMoment, ra.peakElevation, ra.del, rc.peakMoment, rc.minDelta, rc.maxDamage);
  EXPECT_LT(rc.minDelta, 1.0);
  EXPECT_NE(rc.peakMoment, ra.peakMoment);
}

// Every spring at δ = δ_f = 0.05 from the start (D = 1): the run converges, and it matches a model whose
// springs have 5 % of the stiffness and capacity outright (PySimple1 is exactly homogeneous in (P, K)).
TEST(Degradation, SpringsAtFivePercentStillConverge) {
  // Structural damping off in both models so that they are the same system (Rayleigh coefficients
  // would otherwise follow each model's own modes); the radiation dashpots are the same in both.
  StructureSpec st;
  st.dampingRatio = 0;
  const SeismicSystem sys = ieaSystem(Foundation::Springs, SoilSpec{}, st);
  const SupportMotion motion = shortMotion(sys);
  DegradationParams failed;
  failed.enabled = true;
  failed.deltaF = 0.05;
  failed.initialDamage = 1.0;
  failed.csrThreshold = 1e9;  // no further damage: δ stays 0.05
  SeismicSimulation run(sys, motion, failed);
  while (!run.advance(1000)) {
  }
  const SeismicSimulationResult r = run.result();
  EXPECT_NEAR(r.minDelta, 0.05, 1e-15);
  EXPECT_TRUE(std::isfinite(r.peakMoment));

  MonopileModel weak = buildMonopileModel(iea(), SoilSpec{}, st);
  for (SoilSpringSite& s : weak.springs) s.spring.ultimate *= 0.05, s.spring.stiffness *= 0.05;
  const SeismicSystem weakSys(weak, st);
  SeismicSimulation w(weakSys, motion, DegradationParams{});
  while (!w.advance(1000)) {
  }
  const SeismicSimulationResult rw = w.result();
  std::printf("springs at 5 %%: peak %.6g N m at z = %.1f m (model with 5 %% springs: %.6g N m at z = %.1f m), "
              "%zu substepped samples, %zu Newton iterations for %zu steps\n",
              r.peakMoment, r.peakElevation, rw.peakMoment, rw.peakElevation, r.substeppedSamples, r.iterations, r.steps);
  EXPECT_NEAR(r.peakMoment / rw.peakMoment, 1.0, 1e-6);
  EXPECT_EQ(r.peakElevation, rw.peakElevation);
}

}  // namespace
}  // namespace sgf
