// The stability matrix (tests/core/stability.md): every case runs the whole method on a small sample (cloud →
// consolidation to σ0 and e0 → a few strain-controlled cycles) at one extreme setting, and either
// completes with finite results and a closed energy ledger (|imbalance| ≤ 1 % of the energy that flowed)
// or stops with an sgf::Error naming what went wrong and the setting to change. Every loop is bounded by
// steps. Each case prints one row of the stable-region table (tests/core/stability.md).
//
// The known answers besides the ledger: Δt = c·min r·sqrt(2rρ/k_i)/D (D the rotational divisor), so
// Δt ∝ 1/sqrt(k), ∝ sqrt(ρ), ∝ 1/sqrt(α_r) above υ·α_r = 0.6; a stiffness change books exactly the change
// of stored energy; I = CSA·2πf·d·sqrt(ρ/p0); an undamped elastic system conserves energy.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Consolidation.h"
#include "CyclicTriaxialTest.h"
#include "Error.h"
#include "ParticleSizeDistribution.h"
#include "SampleGenerator.h"
#include "Scenes.h"

namespace sgf {
namespace {

constexpr int kParticles = 200;
constexpr double kTargetInertial = 8e-4;  // every case's loading, unless the case is about loading
constexpr std::uint64_t kTestStepBudget = 400'000;  // a case that needs more has hung

// ---- the energy that flowed, and finite checks -----------------------------------------------------

double energyScale(const Engine& e) {
  const EnergyLedger& g = e.ledger();
  return g.initial + std::abs(g.boundaryWork) + std::abs(g.parameterJumps) + g.frictionDissipation +
         g.rollingDissipation + g.dampingDissipation;
}

double relativeImbalance(const Engine& e) { return std::abs(e.energyImbalance()) / energyScale(e); }

bool finite(double x) { return std::isfinite(x); }

// Every number a run reports, and the engine's own state.
std::vector<std::string> nonFinite(const Engine& e, const ConsolidationResult* c, const CyclicTestResult* t) {
  std::vector<std::string> bad;
  const auto check = [&](const std::string& what, double x) {
    if (!finite(x)) bad.push_back(what + " = " + std::to_string(x));
  };
  check("stress", e.stress().sum());
  check("void ratio", e.voidRatio());
  check("elastic energy", e.elasticEnergy());
  check("kinetic energy", e.kineticEnergy());
  check("energy imbalance", e.energyImbalance());
  check("time step", e.timeStep());
  for (std::size_t i = 0; i < e.particles().size(); ++i) {
    const Particles& p = e.particles();
    if (!p.x[i].allFinite() || !p.v[i].allFinite() || !p.omega[i].allFinite() || !p.force[i].allFinite())
      bad.push_back("particle " + std::to_string(p.id[i]));
  }
  if (c) {
    check("consolidation e", c->voidRatio);
    check("consolidation p", c->pressure);
    check("consolidation e after step 1", c->voidRatioInitial);
    check("consolidation unbalanced", c->unbalanced);
    check("consolidation friction", c->frictionAtTargetDeg);
  }
  if (t) {
    for (std::size_t k = 0; k < t->cycles.size(); ++k) {
      const CycleRecord& r = t->cycles[k];
      for (double x : {r.qMax, r.qMin, r.pAtQMax, r.pAtQMin, r.pEnd, r.strainMax, r.strainMin})
        check("cycle " + std::to_string(k + 1), x);
    }
    for (std::size_t k = 0; k < t->delta.size(); ++k) check("delta " + std::to_string(k + 1), t->delta[k]);
    for (double x : {t->byDegradation.cycles, t->byPressure.cycles, t->byStrain.cycles, t->csr, t->csa, t->p0,
                     t->voidRatio, t->inertialNumber, t->inertialNumberMax, t->volumeDrift, t->wallSeconds})
      check("test result", x);
  }
  return bad;
}

// ---- one case ----------------------------------------------------------------------------------------

struct Case {
  std::string name;
  ContactParams law = test::law(true, 15);   // the calibrated law: rolling α_r = 3, μ = 15°
  EngineSettings settings = test::settings();  // ρ = 1e13, damping 0.2, c = 0.5
  double sigma0 = 1e5;
  double e0 = 0.62;
  double csa = 0.002;
  std::optional<double> frequency;  // [Hz]; else from kTargetInertial at the consolidated p0
  int cycles = 2;
  std::function<Engine()> sample;   // a cloud; default: test::cloud of kParticles
  std::uint64_t consolidationSteps = 300'000;
};

Case named(std::string name) {
  Case c;
  c.name = std::move(name);
  return c;
}

struct Outcome {
  bool completed = false;
  std::string error;
  ErrorKind kind = ErrorKind::Runtime;
  double imbalanceConsolidation = 0, imbalance = 0;  // |imbalance| / energy scale
  double wall = 0, timeStep = 0, frequency = 0, overlap = 0;
  std::uint64_t steps = 0;
  ConsolidationResult consolidation;
  CyclicTestResult test;
  std::vector<std::string> nonFinite;
};

void printRow(const Case& c, const Outcome& o) {
  std::string outcome = o.completed ? "completes" : "stops: " + o.error.substr(0, 90) + (o.error.size() > 90 ? "…" : "");
  if (o.completed && !o.test.warnings.empty()) outcome += " (warns: inertial number)";
  std::printf("| %s | %s | %.1e | %.1e | %.2g %% | %s | %.3g s | %llu | %.2f |\n", c.name.c_str(), outcome.c_str(),
              o.imbalanceConsolidation, o.imbalance, 100 * o.overlap,
              o.completed ? (std::to_string(o.test.cycles.size()) + " cycles, CSR " + std::to_string(o.test.csr).substr(0, 5) +
                             ", e " + std::to_string(o.consolidation.voidRatio).substr(0, 5))
                                .c_str()
                          : "—",
              o.timeStep, static_cast<unsigned long long>(o.steps), o.wall);
}

Outcome run(const Case& c) {
  Outcome o;
  const auto wall0 = std::chrono::steady_clock::now();
  ContactParams law = c.law;
  law.sigma0 = c.sigma0;
  Engine e = c.sample ? c.sample() : test::cloud(kParticles, 0.3, Mat3::Identity(), law, c.settings, 5);
  try {
    e.resetLedger();
    ConsolidationOptions co;
    co.sigma0 = c.sigma0;
    co.targetVoidRatio = c.e0;
    co.maxStepsPerStage = c.consolidationSteps;
    o.consolidation = consolidate(e, law, co);
    o.imbalanceConsolidation = relativeImbalance(e);
    o.overlap = e.meanRelativeOverlap();
    e.resetLedger();  // the test's own ledger

    CyclicTestOptions to;
    to.csa = c.csa;
    to.sigma0 = c.sigma0;
    to.cycleCap = c.cycles;
    o.frequency = to.frequency = c.frequency ? *c.frequency
                                             : kTargetInertial / (2 * M_PI * c.csa * 2 * e.meanRadius() *
                                                                  std::sqrt(e.settings().density / e.meanStress()));
    CyclicTriaxialTest test(e, to);
    const bool done = test.advance(kTestStepBudget);
    o.test = test.result();
    if (!done) throw Error(ErrorKind::Runtime, "the test did not end within the step budget");
    o.imbalance = relativeImbalance(e);
    o.completed = true;
  } catch (const Error& err) {
    o.error = err.what();
    o.kind = err.kind();
  }
  if (!o.completed) o.overlap = e.meanRelativeOverlap();
  o.timeStep = e.timeStep();
  o.steps = e.stepCount();
  o.nonFinite = nonFinite(e, o.completed ? &o.consolidation : nullptr, o.completed ? &o.test : nullptr);
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  printRow(c, o);
  return o;
}

void expectCompletedAndClosed(const Outcome& o) {
  EXPECT_TRUE(o.completed) << o.error;
  EXPECT_TRUE(o.nonFinite.empty()) << o.nonFinite.front();
  EXPECT_LE(o.imbalanceConsolidation, 0.01);
  EXPECT_LE(o.imbalance, 0.01);
  EXPECT_FALSE(o.test.cycles.empty());
}

void expectDiagnosed(const Outcome& o, ErrorKind kind, const std::vector<std::string>& words) {
  ASSERT_FALSE(o.completed) << "expected an error";
  EXPECT_EQ(o.kind, kind) << o.error;
  for (const std::string& w : words) EXPECT_NE(o.error.find(w), std::string::npos) << "'" << w << "' in: " << o.error;
  EXPECT_TRUE(o.nonFinite.empty()) << o.nonFinite.front();
}

// ---- the matrix -----------------------------------------------------------------------------------

TEST(Stability, Baseline) { expectCompletedAndClosed(run(named("baseline (k 2e7, μ 15°, α_r 3, σ0 100 kPa, e0 0.62, CSA 0.2 %)"))); }

TEST(Stability, StiffnessTimes100) {
  Case c = named("stiffness ×100 (k 2e9), e0 0.66");
  c.law.k = 2e9;
  c.e0 = 0.66;  // fewer friction steps: this consolidation takes 15–30× the baseline's steps
  c.consolidationSteps = 1'000'000;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  // Δt ∝ 1/sqrt(k): the baseline's Δt over 10.
  const Engine probe = test::cloud(kParticles, 0.3, Mat3::Identity(), test::law(), test::settings(), 5);
  EXPECT_NEAR(o.timeStep, probe.timeStep() / 10, 1e-12 * o.timeStep);
}

TEST(Stability, StiffnessOver100StopsNamingTheOverlap) {
  Case c = named("stiffness ÷100 (k 2e5), e0 0.62");
  c.law.k = 2e5;
  const Outcome o = run(c);
  // Overlaps of ~13 % of the radius at σ0 make e (overlaps ignored) fall to ≈ 0.32 at 30° already.
  expectDiagnosed(o, ErrorKind::Physical, {"e0 = 0.62", "overlap", "contact.k_per_m", "raise"});
}

TEST(Stability, StiffnessOver100AtAReachableE0CompletesButOverlapsAreLarge) {
  Case c = named("stiffness ÷100 (k 2e5), e0 0.30");
  c.law.k = 2e5;
  c.e0 = 0.30;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  // Numerically sound, physically not: overlap ≈ 3/(k·r) of the radius (f ≈ 3σ0r² per contact).
  EXPECT_GT(o.overlap, 0.05);
}

TEST(Stability, FrictionZero) {
  Case c = named("friction 0°");
  c.law.frictionDeg = 0;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  // At μ = 0 the packing at e0 is below jamming: the re-servo to σ0 compacts it.
  EXPECT_TRUE(o.consolidation.reServoed);
  EXPECT_LT(o.consolidation.voidRatio, 0.6);
}

TEST(Stability, Friction60) {
  Case c = named("friction 60°");
  c.law.frictionDeg = 60;
  expectCompletedAndClosed(run(c));
}

TEST(Stability, RollingOff) {
  Case c = named("rolling off");
  c.law.rolling = false;
  expectCompletedAndClosed(run(c));
}

TEST(Stability, RollingStiffness10) {
  Case c = named("α_r = 10");
  c.law.alphaR = 10;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  // Δt shrinks by sqrt(υ·α_r/0.6) = sqrt(10/3) against the default law's.
  const Engine probe = test::cloud(kParticles, 0.3, Mat3::Identity(), test::law(), test::settings(), 5);
  EXPECT_NEAR(o.timeStep, probe.timeStep() / std::sqrt(10.0 / 3.0), 1e-12 * o.timeStep);
}

// A PSD spanning 0.1–1 mm drawn by number (log-uniform): r_max/r_min ≈ 10 in the sample itself.
TEST(Stability, SizeRatio1To10) {
  Case c = named("size ratio 1:10 (0.1–1 mm, by number)");
  double ratio = 0;
  c.sample = [&] {
    const ParticleSizeDistribution psd({0.1e-3, 1e-3}, {0, 100});
    SampleSpec spec;
    spec.particleCount = kParticles;
    spec.drawBy = SizeBasis::Number;
    const Sample s = SampleGenerator(psd, spec).generate(RandomStream(21), RandomStream(22));
    ratio = s.radius.front() / s.radius.back();
    ContactParams law = c.law;
    Engine e(s.cell(), c.settings, law);
    for (std::size_t i = 0; i < s.count; ++i) e.addParticle(s.position[i], s.radius[i], i);
    return e;
  };
  const Outcome o = run(c);
  EXPECT_GT(ratio, 8.0);
  expectCompletedAndClosed(o);
}

// Ottawa F65 (io/materials/ottawa_f65.yaml, every other sieve) perturbed at COV = 0.3, drawn by mass.
TEST(Stability, Cov03) {
  Case c = named("COV = 0.3 (Ottawa F65, by mass)");
  std::size_t repairs = 0;
  c.sample = [&] {
    const ParticleSizeDistribution ottawa({0.0803e-3, 0.1007e-3, 0.1220e-3, 0.1416e-3, 0.1617e-3, 0.1821e-3, 0.2062e-3,
                                           0.2291e-3, 0.2709e-3, 0.3364e-3, 0.3667e-3},
                                          {0.0, 1.5, 3.9, 9.6, 20.3, 35.6, 55.9, 71.8, 90.1, 99.8, 100.0});
    const PerturbedPsd p = perturb(ottawa, {0.3}, RandomStream(31));
    repairs = p.repairs.count();
    SampleSpec spec;
    spec.particleCount = kParticles;
    const Sample s = SampleGenerator(p.psd, spec).generate(RandomStream(32), RandomStream(33));
    Engine e(s.cell(), c.settings, c.law);
    for (std::size_t i = 0; i < s.count; ++i) e.addParticle(s.position[i], s.radius[i], i);
    return e;
  };
  const Outcome o = run(c);
  EXPECT_GT(repairs, 0u);  // COV 0.3 always needs the clamp / running-maximum repair somewhere
  expectCompletedAndClosed(o);
}

TEST(Stability, CsaOnePercentWarnsAboutTheInertialNumber) {
  // The baseline's frequency at five times its amplitude: I = 5 × 8e-4 = 4e-3 > the 1e-3 limit.
  const Outcome base = run(named("(baseline, for the frequency)"));
  ASSERT_TRUE(base.completed);
  Case c = named("CSA 1 % at the baseline's f");
  c.csa = 0.01;
  c.frequency = base.frequency;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  ASSERT_EQ(o.test.warnings.size(), 1u);
  EXPECT_NE(o.test.warnings[0].find("inertial number"), std::string::npos);
  EXPECT_NE(o.test.warnings[0].find("lower the frequency or the density scaling"), std::string::npos);
  EXPECT_NEAR(o.test.inertialNumber, 5 * kTargetInertial, 0.02 * kTargetInertial);  // same p0 and d as the baseline
}

TEST(Stability, CsaOneHundredthPercent) {
  Case c = named("CSA 0.01 %");
  c.csa = 1e-4;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  EXPECT_LT(o.test.csr, 0.2);  // an almost elastic response
}

TEST(Stability, Sigma0TenKilopascal) {
  Case c = named("σ0 = 10 kPa");
  c.sigma0 = 1e4;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  EXPECT_NEAR(o.consolidation.pressure, 1e4, 0.01 * 1e4);
}

TEST(Stability, Sigma0TenMegapascal) {
  Case c = named("σ0 = 10 MPa");
  c.sigma0 = 1e7;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  EXPECT_NEAR(o.consolidation.pressure, 1e7, 0.01 * 1e7);
}

TEST(Stability, E0NearTheDensestReachable) {
  // This cloud reaches e ≈ 0.53 at zero friction (e0 = 0.40 fails: test_consolidation).
  Case c = named("e0 = 0.54 (densest reachable ≈ 0.53)");
  c.e0 = 0.54;
  const Outcome o = run(c);
  expectCompletedAndClosed(o);
  EXPECT_LT(o.consolidation.frictionAtTargetDeg, 3.0);
}

TEST(Stability, E0NearTheLoosestReachable) {
  // Step 1 at 30° leaves this cloud at e ≈ 0.697 (e0 = 0.70 fails naming both void ratios).
  Case c = named("e0 = 0.69 (loosest reachable ≈ 0.697)");
  c.e0 = 0.69;
  expectCompletedAndClosed(run(c));
}

// The loosest void ratio a 200-particle sample reaches at σ0 with 30° friction follows its trajectory
// (0.70–0.72 over the engine's last three builds), so the target lies beyond any of them: e0 = 0.85 is
// a solid fraction of 0.54, below random loose packing.
TEST(Stability, E0LooserThanReachableStopsNamingBothVoidRatios) {
  Case c = named("e0 = 0.85 (looser than reachable)");
  c.e0 = 0.85;
  const Outcome o = run(c);
  expectDiagnosed(o, ErrorKind::Physical, {"e0 = 0.85", "already at σ0", "raise the initial friction"});
  // The void ratio it names is the loosest this sample reached, below the target.
  const std::size_t at = o.error.find(": e = ");
  ASSERT_NE(at, std::string::npos) << o.error;
  const double reached = std::stod(o.error.substr(at + 6));
  EXPECT_GT(reached, 0.62);
  EXPECT_LT(reached, 0.85);
}

}  // namespace
}  // namespace sgf

// ---- loading faster than quasi-static, and changes during a run ---------------------------------------

namespace sgf {
namespace {

// The baseline consolidated once for the cases below (they copy it).
const Engine& consolidatedBaseline() {
  static std::optional<Engine> cached;
  if (!cached) {
    Engine e = test::cloud(kParticles, 0.3, Mat3::Identity(), test::law(true, 15), test::settings(), 5);
    ConsolidationOptions o;
    o.targetVoidRatio = 0.62;
    o.maxStepsPerStage = 300'000;
    consolidate(e, test::law(true, 15), o);
    cached.emplace(std::move(e));
  }
  return *cached;
}

double baselineFrequency(const Engine& e, double csa = 0.002) {
  return kTargetInertial / (2 * M_PI * csa * 2 * e.meanRadius() * std::sqrt(e.settings().density / e.meanStress()));
}

TEST(Stability, DensityScaledToInertialNumberAboveATenthWarnsOrRefuses) {
  const Engine& base = consolidatedBaseline();
  const double f = baselineFrequency(base);
  const double density = base.settings().density * std::pow(0.15 / kTargetInertial, 2);  // I = 0.15
  CyclicTestOptions o;
  o.csa = 0.002;
  o.frequency = f;
  o.cycleCap = 2;

  {  // numerics.inertial_action: fail → refused before the first step
    Engine e = base;
    e.setDensity(density);
    o.refuseAboveInertialLimit = true;
    const std::uint64_t steps = e.stepCount();
    try {
      CyclicTriaxialTest test(e, o);
      FAIL() << "expected a refusal";
    } catch (const Error& err) {
      EXPECT_EQ(err.kind(), ErrorKind::BadInput);
      const std::string what = err.what();
      EXPECT_NE(what.find("inertial number 0.15"), std::string::npos) << what;
      EXPECT_NE(what.find("lower the frequency or the density scaling"), std::string::npos) << what;
    }
    EXPECT_EQ(e.stepCount(), steps);
  }
  {  // warn (the default) → runs, says so, and stays finite and closed
    Engine e = base;
    const double dt = e.timeStep();
    e.resetLedger();
    e.setDensity(density);
    EXPECT_NEAR(e.timeStep(), dt * 0.15 / kTargetInertial, 1e-9 * e.timeStep());  // Δt ∝ sqrt(ρ)
    o.refuseAboveInertialLimit = false;
    CyclicTriaxialTest test(e, o);
    ASSERT_TRUE(test.advance(kTestStepBudget));
    const CyclicTestResult r = test.result();
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("inertial number 0.15"), std::string::npos) << r.warnings[0];
    EXPECT_NEAR(r.inertialNumber, 0.15, 1e-9);
    const std::vector<std::string> bad = nonFinite(e, nullptr, &r);
    EXPECT_TRUE(bad.empty()) << bad.front();
    std::printf("| ρ × %.3g (I = 0.15) | completes, warns (refuses with inertial_action: fail) | — | %.1e | %zu cycles, "
                "%llu steps | %.3g s | | |\n",
                density / base.settings().density, relativeImbalance(e), r.cycles.size(),
                static_cast<unsigned long long>(r.steps), e.timeStep());
    EXPECT_LE(relativeImbalance(e), 0.01);
  }
}

TEST(Stability, StiffnessChangeMidTestMovesTheTimeStepAndBooksTheJump) {
  Engine e = consolidatedBaseline();
  e.resetLedger();
  CyclicTestOptions o;
  o.csa = 0.002;
  o.frequency = baselineFrequency(e);
  o.cycleCap = 2;
  CyclicTriaxialTest test(e, o);
  const double dt = e.timeStep();
  const auto perCycle = static_cast<std::uint64_t>(1 / (o.frequency * dt));
  ASSERT_FALSE(test.advance(perCycle * 6 / 10));  // mid-cycle, away from zero strain

  const double before = e.elasticEnergy(), jumps = e.ledger().parameterJumps;
  ContactParams stiffer = e.contactParams();
  stiffer.k *= 4;
  e.setContactParams(stiffer);
  EXPECT_NEAR(e.timeStep(), dt / 2, 1e-12 * dt);  // Δt ∝ 1/sqrt(k)
  EXPECT_NEAR(e.ledger().parameterJumps - jumps, e.elasticEnergy() - before, 1e-9 * before);
  EXPECT_GT(e.elasticEnergy(), 2 * before);  // normal springs ×4 at the same overlaps

  ASSERT_TRUE(test.advance(kTestStepBudget));
  const CyclicTestResult r = test.result();
  EXPECT_EQ(r.cycles.size(), 2u);
  const std::vector<std::string> bad = nonFinite(e, nullptr, &r);
  EXPECT_TRUE(bad.empty()) << bad.front();
  EXPECT_LE(relativeImbalance(e), 0.01);
  std::printf("| stiffness ×4 mid-cycle | completes; Δt halves, jump %.3g J booked | — | %.1e | 2 cycles | %.3g s | | |\n",
              e.ledger().parameterJumps - jumps, relativeImbalance(e), e.timeStep());
}

TEST(Stability, TimeStepFollowsRadiiDensityAndTheRotationalLaw) {
  Engine e = test::cloud(20, 0.1, Mat3::Identity(), test::law(), test::settings(1e13), 3);
  const auto formula = [](double r, double rho, const ContactParams& law) {
    return 0.5 * r * std::sqrt(2 * r * rho / particleStiffness(law, r)) / rotationalTimeStepDivisor(law);
  };
  double rMin = INFINITY;
  for (double r : e.particles().radius) rMin = std::min(rMin, r);
  EXPECT_NEAR(e.timeStep(), formula(rMin, 1e13, test::law()), 1e-12 * e.timeStep());
  // A smaller sphere lowers it at once (addParticle folds it in).
  e.addParticle(Vec3(1e-9, 1e-9, 1e-9), rMin / 4, 99);
  EXPECT_NEAR(e.timeStep(), formula(rMin / 4, 1e13, test::law()), 1e-12 * e.timeStep());
  // A stiffer rotational law: υ·α_r = 0.2·30 = 6, ten times the default's 0.6.
  ContactParams stiffRolling = test::law();
  stiffRolling.alphaR = 30;
  e.setContactParams(stiffRolling);
  EXPECT_NEAR(e.timeStep(), formula(rMin / 4, 1e13, test::law()) / std::sqrt(10.0), 1e-12 * e.timeStep());
  e.setDensity(4e13);
  EXPECT_NEAR(e.timeStep(), 2 * formula(rMin / 4, 1e13, test::law()) / std::sqrt(10.0), 1e-12 * e.timeStep());
  EXPECT_EQ(rotationalTimeStepDivisor(test::law()), 1.0);  // the default law keeps c's plain meaning
  EXPECT_EQ(rotationalTimeStepDivisor(test::law(false)), 1.0);
}

}  // namespace
}  // namespace sgf

// ---- undamped energy conservation (the integrator itself) --------------------------------------------

namespace sgf {
namespace {

// A frictionless jammed packing (compressed at μ = 0 to 100 kPa), rebuilt with the given law and c,
// undamped, given small random velocities (translational and rotational) worth `kick` of its elastic energy.
Engine undampedPacking(const ContactParams& law, double c, double kick, unsigned seed = 3) {
  static std::optional<Engine> jammed;
  if (!jammed) {
    Engine e = test::cloud(150, 0.3, Mat3::Identity(), test::law(false, 0), test::settings(), 7);
    CompressionOptions o;
    o.unbalancedTolerance = 1e-3;
    o.maxSteps = 400'000;
    compressIsotropically(e, o);
    jammed.emplace(std::move(e));
  }
  EngineSettings s = jammed->settings();
  s.timeStepFactor = c;
  s.damping = 0;
  Engine f(jammed->cell(), s, law);
  const Particles& p = jammed->particles();
  for (std::size_t i = 0; i < p.size(); ++i) f.addParticle(p.x[i], p.radius[i], p.id[i]);
  f.prepare();
  RandomStream rng(seed);
  std::vector<Vec3> v(p.size()), w(p.size());
  double kinetic = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    v[i] = Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5);
    w[i] = Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5) / f.particles().radius[i];
    kinetic += 0.5 * (f.particles().mass[i] * v[i].squaredNorm() + f.particles().inertia[i] * w[i].squaredNorm());
  }
  const double scale = std::sqrt(kick * f.elasticEnergy() / kinetic);
  for (std::size_t i = 0; i < p.size(); ++i) f.setVelocity(i, v[i] * scale, w[i] * scale);
  f.resetLedger();
  return f;
}

TEST(Stability, UndampedFrictionlessJammedPackingConservesEnergy) {
  Engine e = undampedPacking(test::law(false, 0), 0.5, 0.01);
  const double e0 = e.ledger().initial;
  e.run(60'000);
  EXPECT_LT(std::abs(e.energyImbalance()), 1e-3 * e0);
  EXPECT_LT(std::abs(e.elasticEnergy() + e.kineticEnergy() - e0), 1e-3 * e0);  // nothing dissipates
  std::printf("| undamped, μ 0, jammed, c 0.5, 60k steps | completes | — | %.1e | | %.3g s | 60000 | |\n",
              std::abs(e.energyImbalance()) / e0, e.timeStep());
}

// Elastic rolling (caps out of reach) at α_r = 10: the rotational modes are 1.8× stiffer than the default
// law's. With Δt from the normal springs alone this gained 400 % in 20,000 steps at c = 0.5 and blew up
// at c = 0.8; with the rotational divisor it conserves energy like the default law.
TEST(Stability, UndampedElasticRollingAtAlpha10ConservesEnergy) {
  for (const double c : {0.5, 0.8}) {
    ContactParams law = test::law(true, 15);
    law.alphaR = 10;
    law.etaR = 10;
    Engine e = undampedPacking(law, c, 0.01);
    const double e0 = e.ledger().initial;
    e.run(20'000);
    EXPECT_LT(std::abs(e.energyImbalance()), 1e-3 * e0) << "c = " << c;
    std::printf("| undamped, elastic rolling α_r 10, c %.1f, 20k steps | completes | — | %.1e | | %.3g s | 20000 | |\n", c,
                std::abs(e.energyImbalance()) / e0, e.timeStep());
  }
}

// Far beyond the stable c the run stops within a few steps with the reason and the setting.
TEST(Stability, TooLargeATimeStepFactorStopsNamingTheStepAndTheSetting) {
  Engine e = undampedPacking(test::law(true, 15), 2.5, 0.01);
  try {
    e.run(20'000);
    FAIL() << "expected a blow-up";
  } catch (const Error& err) {
    EXPECT_EQ(err.kind(), ErrorKind::Numerical);
    const std::string what = err.what();
    EXPECT_NE(what.find("blew up at step"), std::string::npos) << what;
    EXPECT_NE(what.find("time step"), std::string::npos) << what;
    EXPECT_NE(what.find("step_factor (now 2.5)"), std::string::npos) << what;
    std::printf("| c = 2.5 | stops: %s | | | | | %llu | |\n", what.substr(0, 60).c_str(),
                static_cast<unsigned long long>(e.stepCount()));
  }
  const std::vector<std::string> bad = nonFinite(e, nullptr, nullptr);
  // The step that blew up is reported, not continued: the state may be huge, but it is finite.
  EXPECT_TRUE(bad.empty()) << bad.front();
}

// Session 1's observation: undamped and frictionless, a packing shaken loose (kinetic = elastic energy)
// turns collisional, and at c = 0.5 it slowly gains energy. The mechanism is leap-frog's error at the
// onset and end of a contact, which depends on where between two steps they fall. The collision map is
// area-preserving, so over a uniform phase the mean relative energy change equals its mean square
// (the drift of a random-phase Hamiltonian map is half the derivative of its variance): always a gain,
// of order (ωΔt)⁴. Head-on collisions of two spheres, radius ratios 1–3 (to average out the resonances
// of a contact that lasts a whole number of steps), 100 phases each:
struct CollisionErrors {
  double mean = 0, meanSquare = 0;
};
CollisionErrors collisionErrors(double c) {
  CollisionErrors out;
  EngineSettings s = test::settings(1e13, 0.0);
  s.timeStepFactor = c;
  const double r1 = 5e-5, speed = 1e-6;
  const int ratios = 100, phases = 100;
  for (int a = 0; a < ratios; ++a) {
    const double r2 = r1 * (1 + 2.0 * a / ratios);
    for (int b = 0; b < phases; ++b) {
      const Vec3 c0(1e-3, 1e-3, 1e-3);
      Engine probe(PeriodicCell::cube(2e-3), s, test::law(false, 0));
      probe.addParticle(c0, r1, 1);
      probe.addParticle(c0 + Vec3(1e-3, 0, 0), r2, 2);
      const double gap = speed * probe.timeStep() * (3 + (b + 0.5) / phases);  // contact starts at phase b
      Engine e(PeriodicCell::cube(2e-3), s, test::law(false, 0));
      e.addParticle(c0, r1, 1);
      e.addParticle(c0 + Vec3(r1 + r2 + gap, 0, 0), r2, 2);
      e.prepare();
      const std::size_t i = e.indexOf(1), j = e.indexOf(2);
      const double mi = e.particles().mass[i], mj = e.particles().mass[j];
      const double vi = speed * mj / (mi + mj), vj = speed * mi / (mi + mj);
      e.setVelocity(i, Vec3(vi, 0, 0));
      e.setVelocity(j, Vec3(-vj, 0, 0));
      const double before = 0.5 * (mi * vi * vi + mj * vj * vj);
      bool touched = false;
      for (int k = 0; k < 10'000; ++k) {
        e.step();
        if (e.contactCount() > 0) touched = true;
        if (touched && e.contactCount() == 0) break;
      }
      EXPECT_TRUE(touched && e.contactCount() == 0);
      e.step();
      const double d = e.kineticEnergy() / before - 1;
      out.mean += d / (ratios * phases);
      out.meanSquare += d * d / (ratios * phases);
    }
  }
  return out;
}

TEST(Stability, PhaseAveragedCollisionErrorIsAGainEqualToItsMeanSquare) {
  const CollisionErrors coarse = collisionErrors(0.5), fine = collisionErrors(0.25);
  for (const CollisionErrors* x : {&coarse, &fine}) {
    EXPECT_GT(x->mean, 0.0);
    EXPECT_NEAR(x->mean / x->meanSquare, 1.0, 0.1);
  }
  EXPECT_GT(coarse.mean / fine.mean, 8.0);  // (ωΔt)⁴ = 16 asymptotically
  std::printf("| two-sphere collisions, phase-averaged | gain <δ> %.2e at c 0.5, %.2e at c 0.25; <δ>/<δ²> %.3f, %.3f | | | | | | |\n",
              coarse.mean, fine.mean, coarse.mean / coarse.meanSquare, fine.mean / fine.meanSquare);
}

// In a packing that collisions keep phase-random, the gain adds up: a few % per 10⁵ steps at c = 0.5,
// below 1 % at c = 0.25 over the same simulated time.
// The gain of one 150-particle trajectory is noisy (at c = 0.5 it reaches 1.2–5 % in 40,000 steps,
// depending on the initial velocities, and the ledger check stops some), so the test averages three
// trajectories over a shorter time.
TEST(Stability, UndampedCollisionalPackingHeatsAtHalfCAndNotAtAQuarter) {
  double gain[2] = {0, 0};
  const double factors[2] = {0.5, 0.25};
  const unsigned seeds[3] = {3, 4, 5};
  for (int k = 0; k < 2; ++k)
    for (const unsigned seed : seeds) {
      Engine e = undampedPacking(test::law(false, 0), factors[k], 1.0, seed);
      const std::uint64_t steps = k == 0 ? 16'000 : 32'000;  // the same simulated time
      e.run(steps / 4);  // past the shaking loose, into the collisional state
      e.resetLedger();
      const double e0 = e.ledger().initial;
      e.run(steps);
      const double g = -e.energyImbalance() / e0;
      gain[k] += g / 3;
      std::printf("| undamped, μ 0, collisional, c %.2f, %llu steps, velocities %u | completes | — | %.1e (gain) | | %.3g s | %llu | |\n",
                  factors[k], static_cast<unsigned long long>(steps), seed, g, e.timeStep(),
                  static_cast<unsigned long long>(e.stepCount()));
    }
  EXPECT_GT(gain[0], 0.0);
  EXPECT_GT(gain[0], 4 * std::abs(gain[1]));
  EXPECT_LT(std::abs(gain[1]), 0.01);
}

}  // namespace
}  // namespace sgf

namespace sgf {
namespace {

// The same collisional packing at c = 0.7 heats faster (∝ c⁴ per unit time): the ledger check stops it
// once the gain passes 5 % of the energy that flowed, naming the step and the setting.
TEST(Stability, UndampedCollisionalHeatingStopsWhenTheLedgerDrifts) {
  Engine e = undampedPacking(test::law(false, 0), 0.7, 1.0);
  try {
    e.run(200'000);
    FAIL() << "expected the ledger check to stop the run";
  } catch (const Error& err) {
    EXPECT_EQ(err.kind(), ErrorKind::Numerical);
    const std::string what = err.what();
    EXPECT_NE(what.find("energy ledger off by"), std::string::npos) << what;
    EXPECT_NE(what.find("gained"), std::string::npos) << what;
    EXPECT_NE(what.find("at step " + std::to_string(e.stepCount())), std::string::npos) << what;
    EXPECT_NE(what.find("step_factor (now 0.7)"), std::string::npos) << what;
    EXPECT_NE(what.find("add damping"), std::string::npos) << what;
    EXPECT_GT(-e.energyImbalance(), 0.05 * e.ledger().initial);
    std::printf("| undamped, μ 0, collisional, c 0.7 | stops: %s | | | | %.3g s | %llu | |\n", what.substr(0, 60).c_str(),
                e.timeStep(), static_cast<unsigned long long>(e.stepCount()));
  }
  const std::vector<std::string> bad = nonFinite(e, nullptr, nullptr);
  EXPECT_TRUE(bad.empty()) << bad.front();
}

}  // namespace
}  // namespace sgf
