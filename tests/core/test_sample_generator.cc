// Sample generation: the drawn grading converges to the target as 1/sqrt(N) by mass (and by number
// for number-based drawing), the three cell policies fill what they promise, the cloud has no overlap
// through any periodic image, and the same seeds give the same sample bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "Error.h"
#include "SampleGenerator.h"

namespace sgf {
namespace {

ParticleSizeDistribution ottawaF65() {  // io/materials/ottawa_f65.yaml, sizes in mm
  const std::vector<double> mm = {0.0803, 0.0901, 0.1007, 0.1116, 0.1220, 0.1323, 0.1416, 0.1519, 0.1617, 0.1706,
                                  0.1821, 0.1938, 0.2062, 0.2200, 0.2291, 0.2505, 0.2709, 0.3043, 0.3364, 0.3667};
  const std::vector<double> p = {0.0,  0.7,  1.5,  2.5,  3.9,  6.4,  9.6,  14.4, 20.3, 26.8,
                                 35.6, 45.9, 55.9, 65.6, 71.8, 83.1, 90.1, 97.0, 99.8, 100.0};
  std::vector<double> m;
  for (const double d : mm) m.push_back(d * 1e-3);
  return ParticleSizeDistribution(m, p);
}

double maxDeviation(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

double sphereVolume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

TEST(SampleGrading, EmpiricalStatisticsOfThreeGrainsByHand) {
  // Number weights 1, 1, 1: cumulative 1/3, 2/3, 1. Mass weights 1, 8, 27: cumulative 1/36, 9/36, 1.
  const std::vector<double> d = {3, 1, 2};
  const GradingStatistics n = measureGrading(d, {1.5, 2, 3.5}, SizeBasis::Number, 1);
  EXPECT_NEAR(n.percentFiner[0], 100.0 / 3, 1e-12);
  EXPECT_NEAR(n.percentFiner[1], 200.0 / 3, 1e-12);
  EXPECT_EQ(n.percentFiner[2], 100.0);
  EXPECT_NEAR(n.d50, 1.5, 1e-15);               // halfway between 1/3 (d = 1) and 2/3 (d = 2)
  EXPECT_NEAR(n.fines, 100.0 / 3, 1e-12);        // d ≤ 1
  const GradingStatistics m = measureGrading(d, {1.5, 2, 3.5}, SizeBasis::Mass, 1);
  EXPECT_NEAR(m.percentFiner[1], 25.0, 1e-12);
  EXPECT_NEAR(m.d50, 2 + (0.5 - 0.25) / 0.75, 1e-15);
  EXPECT_NEAR(m.d10, 1 + (0.1 - 1.0 / 36) / (8.0 / 36), 1e-15);  // between d = 1 and d = 2
  EXPECT_NEAR(m.cu, m.d60 / m.d10, 1e-15);
  EXPECT_NEAR(m.fines, 100.0 / 36, 1e-12);
}

// Mean over seeds of the largest per-sieve deviation |P_generated − P_target| for growing N.
std::vector<double> convergence(SizeBasis by, const char* label) {
  const std::vector<std::size_t> counts = {500, 5000, 50000};
  const int seeds = 16;
  SampleSpec spec;
  spec.drawBy = by;
  const SampleGenerator gen(ottawaF65(), spec);
  const std::vector<double>& target = gen.psd().percentFiner();
  std::vector<double> mean;
  std::printf("%s: N, mean over %d seeds of the max deviation over sieves [%%], times sqrt(N)\n", label, seeds);
  for (const std::size_t n : counts) {
    double sum = 0;
    for (int s = 0; s < seeds; ++s) {
      const RandomStream rng(77, stream::kRadii, 0.0, static_cast<std::uint64_t>(s));
      const GradingStatistics g = measureGrading(gen.drawDiameters(n, rng), gen.psd().sizes(), by);
      sum += maxDeviation(g.percentFiner, target);
    }
    mean.push_back(sum / seeds);
    std::printf("  %6zu  %.4f  %.1f\n", n, mean.back(), mean.back() * std::sqrt(double(n)));
  }
  return mean;
}

// Sampling noise alone shrinks as 1/sqrt(N): slope −1/2 in log–log, a factor sqrt(10) = 3.16 per
// decade. The mean of 16 maxima scatters by about 10 %, so the fitted slope is good to about ±0.03 and
// each ratio to about ±15 %: the bounds below are some 4 of those. A bias floor would flatten the slope.
void expectSqrtConvergence(const std::vector<double>& mean) {
  const double slope = std::log(mean[2] / mean[0]) / std::log(100.0);  // least squares over 3 equal steps
  std::printf("  log-log slope %.3f\n", slope);
  EXPECT_NEAR(slope, -0.5, 0.12);
  for (std::size_t k = 1; k < mean.size(); ++k) {
    EXPECT_GT(mean[k - 1] / mean[k], 2.0) << "decade " << k;
    EXPECT_LT(mean[k - 1] / mean[k], 5.0) << "decade " << k;
  }
  EXPECT_LT(mean.back(), 1.0);  // 50 000 grains follow the curve to well within 1 %
}

TEST(SampleGenerator, MassDrawingConvergesToTheTargetAsOneOverSqrtN) {
  expectSqrtConvergence(convergence(SizeBasis::Mass, "mass drawing, by mass"));
}

TEST(SampleGenerator, NumberDrawingConvergesToTheCurveReadByNumber) {
  expectSqrtConvergence(convergence(SizeBasis::Number, "number drawing, by number"));
}

// The same drawn grains, counted instead of weighed, follow numberBased() at every sieve: the analytic
// integral of d⁻³ over each interval and the sampler's interval weights must agree.
TEST(SampleGenerator, MassDrawingByNumberFollowsTheNumberCurve) {
  const SampleGenerator gen(ottawaF65(), SampleSpec{});
  const std::vector<double> d = gen.drawDiameters(200000, RandomStream(3));
  const GradingStatistics g = measureGrading(d, gen.psd().sizes(), SizeBasis::Number);
  // Binomial standard error ≤ 50/sqrt(200000) = 0.11 %; 0.5 % is over 4 of them on every sieve.
  EXPECT_LT(maxDeviation(g.percentFiner, ottawaF65().numberBased().percentFiner()), 0.5);
  EXPECT_NEAR(g.cu, 1.76, 0.02 * 1.76);
  for (const double x : d) {
    ASSERT_GE(x, gen.psd().sizes().front());
    ASSERT_LE(x, gen.psd().sizes().back());
  }
}

// A first sieve passing 10 % holds 10 % of the mass exactly at d_0.
TEST(SampleGenerator, AnAtomAtTheFirstSieveGetsItsMass) {
  const ParticleSizeDistribution psd({1e-4, 2e-4}, {10, 100});
  const SampleGenerator gen(psd, SampleSpec{});
  const std::vector<double> d = gen.drawDiameters(100000, RandomStream(4));
  const GradingStatistics g = measureGrading(d, psd.sizes(), SizeBasis::Mass);
  EXPECT_NEAR(g.percentFiner[0], 10.0, 0.5);
  EXPECT_GT(std::count(d.begin(), d.end(), 1e-4), 1000);
}

// Every pair, every one of the 27 images (a sphere's own images included): no overlap.
void expectNoOverlap(const Sample& s) {
  const PeriodicCell cell = s.cell();
  for (std::size_t i = 0; i < s.count; ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(s.position[i][k], 0.0);
      ASSERT_LT(s.position[i][k], s.cloudEdge);
    }
    for (std::size_t j = i; j < s.count; ++j)
      for (int c = 0; c < 27; ++c) {
        if (i == j && c == PeriodicCell::shiftCode(0, 0, 0)) continue;
        const double gap = (s.position[j] + cell.shifts()[c] - s.position[i]).norm() - (s.radius[i] + s.radius[j]);
        ASSERT_GE(gap, -1e-12 * s.radius[i]) << "spheres " << i << ", " << j << " image " << c;
      }
  }
}

Sample make(const SampleSpec& spec, std::uint64_t seed = 1, std::uint64_t realization = 0) {
  const SampleGenerator gen(ottawaF65(), spec);
  return gen.generate(RandomStream(seed, stream::kRadii, 0.0, realization),
                      RandomStream(seed, stream::kPlacement, 0.0, realization));
}

TEST(SampleGenerator, ParticlesPolicyPlacesNGrainsAtTheCloudFraction) {
  SampleSpec spec;
  spec.particleCount = 400;
  const Sample s = make(spec);
  EXPECT_EQ(s.policy, CellPolicy::Particles);
  EXPECT_EQ(s.count, 400u);
  ASSERT_EQ(s.radius.size(), 400u);
  EXPECT_EQ(s.scaleFactor, 1.0);
  EXPECT_EQ(s.consolidatedEdge, 0.0);
  EXPECT_NEAR(s.solidVolume / std::pow(s.cloudEdge, 3), 0.30, 1e-12);
  EXPECT_TRUE(std::is_sorted(s.radius.begin(), s.radius.end(), std::greater<>()));
  EXPECT_NEAR(s.byMass.cu, 1.49, 0.15);  // 400 grains: a rough grading, near the target's
  expectNoOverlap(s);
}

TEST(SampleGenerator, FixedCellPolicyFillsTheCellWithTheFewestGrains) {
  SampleSpec spec;
  spec.policy = CellPolicy::FixedCell;
  spec.cellEdge = 1e-3;
  spec.voidRatio = 0.608;
  const double target = 1e-9 / 1.608;
  const Sample s = make(spec, 5);
  EXPECT_EQ(s.consolidatedEdge, 1e-3);
  EXPECT_EQ(s.scaleFactor, 1.0);
  EXPECT_GE(s.solidVolume, target);
  EXPECT_LT(s.solidVolume - sphereVolume(s.radius.front()), target);  // without the largest grain: short
  // The draw itself: the first N − 1 grains fall short, the N-th fills the cell.
  const SampleGenerator gen(ottawaF65(), spec);
  const std::vector<double> d = gen.drawDiameters(s.count, RandomStream(5, stream::kRadii, 0.0, 0));
  double v = 0;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) v += sphereVolume(d[k] / 2);
  EXPECT_LT(v, target);
  EXPECT_GE(v + sphereVolume(d.back() / 2), target);
  std::vector<double> r;
  for (const double x : d) r.push_back(x / 2);
  std::sort(r.begin(), r.end(), std::greater<>());
  EXPECT_EQ(r, s.radius);
  std::printf("fixed cell 1 mm at e0 0.608: N = %zu\n", s.count);
  expectNoOverlap(s);
}

TEST(SampleGenerator, FixedCellAndCountPolicyScalesToTheSolidVolume) {
  SampleSpec spec;
  spec.policy = CellPolicy::FixedCellAndCount;
  spec.cellEdge = 1e-3;
  spec.voidRatio = 0.608;
  spec.particleCount = 150;
  const double target = 1e-9 / 1.608;
  const Sample s = make(spec, 6);
  EXPECT_EQ(s.count, 150u);
  double v = 0;
  for (const double r : s.radius) v += sphereVolume(r);
  EXPECT_NEAR(v / target, 1.0, 1e-12);
  EXPECT_NEAR(s.solidVolume / target, 1.0, 1e-12);
  EXPECT_GT(s.scaleFactor, 1.0);  // about 240 true-size grains fill 1 mm at e0 0.608, so 150 must grow
  // The reported grading is of the drawn sizes d/s, the curve's own shape.
  const SampleGenerator gen(ottawaF65(), spec);
  const std::vector<double> d = gen.drawDiameters(150, RandomStream(6, stream::kRadii, 0.0, 0));
  const GradingStatistics g = measureGrading(d, gen.psd().sizes(), SizeBasis::Mass);
  EXPECT_EQ(g.percentFiner, s.byMass.percentFiner);
  EXPECT_NEAR(2 * s.radius.front(), s.scaleFactor * *std::max_element(d.begin(), d.end()), 1e-15);
  std::printf("fixed cell and count, 1 mm, N = 150: s = %.4f\n", s.scaleFactor);
  expectNoOverlap(s);
}

TEST(SampleGenerator, SameSeedsSameSampleOtherSeedsOther) {
  SampleSpec spec;
  spec.particleCount = 300;
  const Sample a = make(spec, 9, 2), b = make(spec, 9, 2), c = make(spec, 9, 3);
  ASSERT_EQ(a.count, b.count);
  EXPECT_EQ(a.cloudEdge, b.cloudEdge);
  EXPECT_EQ(a.radius, b.radius);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(a.position[i][k], b.position[i][k]);
  EXPECT_NE(a.radius, c.radius);
  EXPECT_NE(a.position[0], c.position[0]);
  // Same sizes, another placement stream: same radii, other positions.
  const SampleGenerator gen(ottawaF65(), spec);
  const Sample d = gen.generate(RandomStream(9, stream::kRadii, 0.0, 2), RandomStream(9, stream::kPlacement, 0.0, 7));
  EXPECT_EQ(d.radius, a.radius);
  EXPECT_NE(d.position[0], a.position[0]);
}

TEST(SampleGenerator, AnUnplaceableCloudFailsWithContext) {
  SampleSpec spec;
  spec.particleCount = 300;
  spec.cloudSolidFraction = 0.6;
  spec.placementAttempts = 200;
  try {
    make(spec);
    ADD_FAILURE() << "a cloud at solid fraction 0.6 was placed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Physical);
    const std::string what = e.what();
    EXPECT_NE(what.find("phi_cloud = 0.6"), std::string::npos) << what;
    EXPECT_NE(what.find("N = 300"), std::string::npos) << what;
    EXPECT_NE(what.find("jammed"), std::string::npos) << what;
  }
}

TEST(SampleGenerator, BadSpecsAreBadInput) {
  SampleSpec spec;
  spec.cloudSolidFraction = 0;
  EXPECT_THROW(SampleGenerator(ottawaF65(), spec), Error);
  spec = SampleSpec{};
  spec.policy = CellPolicy::FixedCell;
  spec.cellEdge = -1;
  EXPECT_THROW(SampleGenerator(ottawaF65(), spec), Error);
  spec = SampleSpec{};
  spec.particleCount = 0;
  EXPECT_THROW(SampleGenerator(ottawaF65(), spec), Error);
  spec = SampleSpec{};
  spec.policy = CellPolicy::FixedCell;
  spec.cellEdge = 1e-2;
  spec.maxParticles = 100;
  try {
    make(spec);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
}

// Sieves at 0 % and 100 % are left out: here only the 50 % sieve counts, with values 40 and 60.
TEST(SampleCovT, LeavesOutTheZeroAndHundredPercentSieves) {
  const ParticleSizeDistribution target({1e-4, 2e-4, 3e-4}, {0, 50, 100});
  const double sd = std::sqrt((100.0 + 100.0) / 1);  // deviations ±10, n − 1 = 1
  EXPECT_NEAR(covT({{0, 40, 100}, {3, 60, 100}}, target), sd / 50, 1e-15);
  EXPECT_THROW(covT({{0, 40, 100}}, target), Error);
  EXPECT_THROW(covT({{0, 40}, {0, 50}}, target), Error);
}

// COV_t of the generated grains exceeds COV_t of the perturbed curves they were drawn from (a finite N
// cannot follow its curve exactly), and both grow with the COV. At COV 0.1 the repaired curves
// themselves scatter less than 0.1 on the upper sieves (clamped at 100 %), so COV_t need not exceed COV.
TEST(SampleCovT, FiniteSamplesScatterMoreThanTheirCurves) {
  const ParticleSizeDistribution target = ottawaF65();
  const std::size_t realizations = 100;
  std::printf("COV, COV_t of the curves, COV_t by mass, COV_t by number (%zu realizations, N = 3000)\n", realizations);
  double previous = 0;
  for (const double cov : {0.0, 0.05, 0.1}) {
    std::vector<std::vector<double>> curves, mass, number;
    for (std::uint64_t k = 0; k < realizations; ++k) {
      const PerturbedPsd p = perturb(target, {cov}, RandomStream(21, stream::kPsd, cov, k));
      const SampleGenerator gen(p.psd, SampleSpec{});
      const std::vector<double> d = gen.drawDiameters(3000, RandomStream(21, stream::kRadii, cov, k));
      curves.push_back(p.psd.percentFiner());
      mass.push_back(measureGrading(d, target.sizes(), SizeBasis::Mass).percentFiner);
      number.push_back(measureGrading(d, target.sizes(), SizeBasis::Number).percentFiner);
    }
    const double c = cov > 0 ? covT(curves, target) : 0.0, t = covT(mass, target);
    std::printf("  %.2f  %.4f  %.4f  %.4f\n", cov, c, t, covT(number, target));
    EXPECT_GT(t, c);
    EXPECT_GT(t, previous);
    previous = t;
  }
}

}  // namespace
}  // namespace sgf
