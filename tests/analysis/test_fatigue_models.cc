// Known answers for the fatigue and degradation models (analysis/README.md §3–§4).
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>

#include "DegradationFit.h"
#include "DegradationModel.h"
#include "FatigueCurve.h"

namespace sgf {
namespace {

TEST(DegradationModel, LimitsAndShapes) {
  for (double theta : {0.3, 1.0, 3.0}) {
    EXPECT_DOUBLE_EQ(alloteyElNaggarDelta(0, theta, 0.05), 1.0);
    EXPECT_NEAR(alloteyElNaggarDelta(1, theta, 0.05), 0.05, 1e-15);
    EXPECT_NEAR(alloteyElNaggarDelta(2, theta, 0.05), 0.05, 1e-15);  // past failure: stays at δ_f
  }
  // θ = 1 is the straight line; θ < 1 is concave (above the chord: degrades late), θ > 1 convex (early).
  EXPECT_NEAR(alloteyElNaggarDelta(0.5, 1.0, 0.05), 0.525, 1e-12);
  EXPECT_NEAR(alloteyElNaggarDelta(0.5, 0.5, 0.05), 1 - 0.95 * std::pow(1 - std::sqrt(0.5), 2), 1e-12);
  EXPECT_GT(alloteyElNaggarDelta(0.5, 0.5, 0.05), 0.525);
  EXPECT_LT(alloteyElNaggarDelta(0.5, 2.0, 0.05), 0.525);
  EXPECT_NEAR(cyclesToFailure(0.849, 0.286, 1.049), std::pow(10.0, 0.2 / 0.286), 1e-12);
}

std::vector<double> syntheticDelta(double theta, double nu, int cycles, double noise, unsigned seed) {
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  std::vector<double> d;
  for (int n = 1; n <= cycles; ++n) {
    const double clean = n == 1 ? 1.0 : alloteyElNaggarDelta(n / nu, theta, 0.05);  // δ_1 ≡ 1 by definition
    d.push_back(clean + (n == 1 ? 0.0 : noise * gsl_ran_ugaussian(rng)));
  }
  gsl_rng_free(rng);
  return d;
}

TEST(DegradationFit, RecoversThetaFromExactCurves) {
  for (double theta : {0.5, 1.0, 2.0, 4.0}) {
    const double nu = 20;
    const ThetaFit fit = fitTheta(syntheticDelta(theta, nu, 24, 0.0, 1), nu);
    EXPECT_NEAR(fit.theta, theta, 1e-6 * theta) << theta;
    EXPECT_LT(fit.residual, 1e-9);
    EXPECT_TRUE(fit.identifiable);
    EXPECT_EQ(fit.points, 23);  // cycle 1 is the normalisation δ_1 ≡ 1, not data
  }
  // θ = 0.05 holds δ ≈ 1 until D ≈ 1, then drops: every θ ≲ 0.1 fits as well, and the fit says so,
  // unless cycles land close below N_U.
  const ThetaFit step = fitTheta(syntheticDelta(0.05, 20, 24, 0.0, 1), 20);
  EXPECT_LT(step.theta, 0.12);
  EXPECT_FALSE(step.identifiable);
  const ThetaFit resolved = fitTheta(syntheticDelta(0.05, 20.0001, 24, 0.0, 1), 20.0001);
  EXPECT_NEAR(resolved.theta, 0.05, 0.01);
}

TEST(DegradationFit, RecoversThetaWithNoiseAndFewCycles) {
  for (double theta : {0.5, 1.0, 2.0}) {
    const ThetaFit noisy = fitTheta(syntheticDelta(theta, 12, 15, 0.02, 7), 12);
    EXPECT_NEAR(std::log(noisy.theta), std::log(theta), 0.35) << theta;
    EXPECT_TRUE(noisy.identifiable);
    EXPECT_GT(noisy.residual, 0.005);
  }
  // A test that failed in 4 cycles (points at D = 0.57, 0.86, 1.14, 1.43) still gives θ exactly.
  const ThetaFit shortTest = fitTheta(syntheticDelta(2.0, 3.5, 5, 0.0, 3), 3.5);
  EXPECT_NEAR(shortTest.theta, 2.0, 1e-4);
  // Two cycles give one data point: no shape, not identifiable.
  EXPECT_FALSE(fitTheta({1.0, 0.04}, 1.9).identifiable);
}

TEST(FatigueCurve, ExactLineIsRecovered) {
  const std::vector<double> nu = {4.87, 14, 97};
  std::vector<double> csr;
  for (double n : nu) csr.push_back(1.049 - 0.286 * std::log10(n));
  const FatigueLine line = fitFatigueLine(nu, csr);
  EXPECT_NEAR(line.ks, 0.286, 1e-12);
  EXPECT_NEAR(line.s1, 1.049, 1e-12);
  EXPECT_NEAR(line.rSquared, 1.0, 1e-12);
  EXPECT_NEAR(line.ksHalfWidth, 0.0, 1e-9);
}

TEST(FatigueCurve, ConfidenceIntervalMatchesHandComputation) {
  // x = log10 N = 0, 1, 2, 3; y = 1, 0.7, 0.5, 0.1: slope −0.29, intercept 1.01.
  const std::vector<double> nu = {1, 10, 100, 1000}, csr = {1.0, 0.7, 0.5, 0.1};
  const FatigueLine line = fitFatigueLine(nu, csr);
  EXPECT_NEAR(line.ks, 0.29, 1e-12);
  EXPECT_NEAR(line.s1, 1.01, 1e-12);
  // Residuals −0.01, −0.02, 0.07, −0.04: SSE = 0.0070, s² = 0.0035, Sxx = 5, t(0.975, 2) = 4.302653.
  EXPECT_NEAR(line.ksHalfWidth, 4.302653 * std::sqrt(0.0035 / 5), 1e-5);
  EXPECT_EQ(line.points, 4);
}

}  // namespace
}  // namespace sgf
