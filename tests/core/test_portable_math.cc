// core/PortableMath.h against x87 long double (64-bit significands: 11 bits beyond a double, so the
// error is measured to about 0.001 ulp), known answers, and the normal draw against GSL's own.
// That the functions give the same bits whichever libm variant glibc picks is checked on the whole
// program by tests/mc/libm_variants_test.sh; that the engine calls nothing else by
// core_imports_test.sh.
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "PortableMath.h"
#include "RandomStream.h"

namespace sgf {
namespace {

namespace pm = portable;

double ulpsFrom(double got, long double exact) {
  const double r = static_cast<double>(exact);
  if (r == 0) return got == 0 ? 0 : std::numeric_limits<double>::infinity();
  const double ulp = std::nextafter(std::fabs(r), std::numeric_limits<double>::infinity()) - std::fabs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact) / ulp);
}

struct Range {
  double lo, hi;
  bool logarithmic;  // draw log|x| uniformly and both signs
};

// Largest error over n arguments drawn in the range (a fixed seed: the same arguments every run).
template <class F, class Exact>
double worstUlps(F f, Exact exact, Range r, int n = 300000) {
  std::mt19937_64 gen(20261223);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    double x = r.lo + u(gen) * (r.hi - r.lo);
    if (r.logarithmic) {
      x = std::exp(std::log(r.lo) + u(gen) * (std::log(r.hi) - std::log(r.lo)));
      if (i % 2) x = -x;
    }
    worst = std::max(worst, ulpsFrom(f(x), exact(x)));
  }
  return worst;
}

TEST(PortableMath, SineAndCosineWithinOneUlpOverTheStrainPathsArguments) {
  // ω·t of a test reaches 2π × the cycle cap; the wide range exercises the second and third reduction.
  EXPECT_LT(worstUlps(pm::sin, [](double x) { return sinl(x); }, {-8, 8, false}), 1.0);
  EXPECT_LT(worstUlps(pm::sin, [](double x) { return sinl(x); }, {-5000, 5000, false}), 1.0);
  EXPECT_LT(worstUlps(pm::sin, [](double x) { return sinl(x); }, {1e-300, 1.6e6, true}), 1.0);
  EXPECT_LT(worstUlps(pm::cos, [](double x) { return cosl(x); }, {-5000, 5000, false}), 1.0);
  EXPECT_LT(worstUlps(pm::cos, [](double x) { return cosl(x); }, {1e-300, 1.6e6, true}), 1.0);
}

TEST(PortableMath, SineNearAMultipleOfHalfPiKeepsItsRelativeAccuracy) {
  // The cancellation that needs the second and third pieces of π/2: x the double nearest n·π/2.
  for (int n = 1; n < 200000; n += 997) {
    const double x = n * (M_PI / 2);
    EXPECT_LT(ulpsFrom(pm::sin(x), sinl(static_cast<long double>(x))), 1.0) << "n = " << n;
    EXPECT_LT(ulpsFrom(pm::cos(x), cosl(static_cast<long double>(x))), 1.0) << "n = " << n;
  }
}

TEST(PortableMath, TangentAndArctangentOverAFrictionAnglesRange) {
  EXPECT_LT(worstUlps(pm::tan, [](double x) { return tanl(x); }, {-1.5707, 1.5707, false}), 2.5);
  EXPECT_LT(worstUlps(pm::atan, [](double x) { return atanl(x); }, {-3, 3, false}), 1.0);
  EXPECT_LT(worstUlps(pm::atan, [](double x) { return atanl(x); }, {1e-300, 1e300, true}), 1.0);
}

TEST(PortableMath, ExpAndLogWithinOneUlpOverTheirWholeRange) {
  EXPECT_LT(worstUlps(pm::exp, [](double x) { return expl(x); }, {-745, 709.7, false}), 1.0);
  EXPECT_LT(worstUlps(pm::exp, [](double x) { return expl(x); }, {-1, 1, false}), 1.0);
  EXPECT_LT(worstUlps(pm::log, [](double x) { return logl(x); }, {0.5, 2, false}), 1.0);
  const auto logAbs = [](double x) { return pm::log(std::fabs(x)); };
  EXPECT_LT(worstUlps(logAbs, [](double x) { return logl(std::fabs(x)); }, {1e-320, 1e308, true}), 1.0);
  const auto cbrtAbs = [](double x) { return pm::cbrt(x); };
  EXPECT_LT(worstUlps(cbrtAbs, [](double x) { return cbrtl(x); }, {1e-320, 1e308, true}), 1.0);
}

TEST(PortableMath, KnownAnswers) {
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  constexpr double inf = std::numeric_limits<double>::infinity();
  // The correctly rounded values of e, ln 2, π/4 and π/2 (exp, log and atan round most arguments correctly,
  // not all: these four they do).
  EXPECT_EQ(bits(pm::exp(1.0)), 0x4005bf0a8b145769u);
  EXPECT_EQ(bits(pm::log(2.0)), 0x3fe62e42fefa39efu);
  EXPECT_EQ(bits(pm::atan(1.0)), 0x3fe921fb54442d18u);
  EXPECT_EQ(bits(pm::atan(inf)), 0x3ff921fb54442d18u);
  EXPECT_EQ(pm::exp(0.0), 1.0);
  EXPECT_EQ(pm::log(1.0), 0.0);
  EXPECT_EQ(pm::sin(0.0), 0.0);
  EXPECT_TRUE(std::signbit(pm::sin(-0.0)));
  EXPECT_EQ(pm::cos(0.0), 1.0);
  EXPECT_EQ(pm::cbrt(27.0), 3.0);
  EXPECT_EQ(pm::cbrt(-8.0), -2.0);
  EXPECT_EQ(pm::sin(M_PI), 1.2246467991473532e-16);  // sin of the double nearest π is π minus it
  EXPECT_EQ(pm::exp(710.0), inf);
  EXPECT_EQ(pm::exp(-746.0), 0.0);
  EXPECT_EQ(pm::exp(-745.0), std::numeric_limits<double>::denorm_min());  // e^-745 = 4.9e-324
  EXPECT_EQ(pm::log(0.0), -inf);
  EXPECT_EQ(pm::log(inf), inf);
  EXPECT_NEAR(pm::log(std::numeric_limits<double>::denorm_min()), -744.4400719213812, 1e-13);
  EXPECT_TRUE(std::isnan(pm::log(-1.0)));
  EXPECT_TRUE(std::isnan(pm::sin(inf)));
  EXPECT_TRUE(std::isnan(pm::exp(std::nan(""))));
}

TEST(PortableMath, ExpOfALogGivesTheRatioBackToWithinTheLogsError) {
  // The PSD's log-linear interpolation is d₁·exp(f·log(d₂/d₁)): at f = 1 it must give d₂ back, to the ulp
  // of log x (which exp turns into x·ulp(log x), several ulps of x) plus an ulp of exp's own.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(1.0 / 8, 8);
  const auto ulp = [](double v) { return std::nextafter(std::fabs(v), 1e300) - std::fabs(v); };
  for (int i = 0; i < 100000; ++i) {
    const double x = u(gen);
    const double bound = x * ulp(std::log(x)) / ulp(x) + 1;
    ASSERT_LE(ulpsFrom(pm::exp(pm::log(x)), x), bound) << x;
  }
}

TEST(PortableMath, NormalDrawTakesGslsUniformsAndGivesGslsValues) {
  // The same two uniforms per try as gsl_ran_ugaussian, so the streams stay aligned draw after draw; the
  // values differ at most in the last bits of the log.
  RandomStream ours(12345);
  gsl_rng* gsl = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(gsl, 12345);  // RandomStream folds its 64-bit seed to seed ^ (seed >> 32): 12345 stays 12345
  int identical = 0;
  double sum = 0, sumSq = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double a = ours.standardNormal(), b = gsl_ran_ugaussian(gsl);
    ASSERT_LE(std::fabs(a - b), 1e-15 * std::fabs(b) + 1e-300) << "draw " << i;  // a few ulps
    identical += a == b;
    sum += a;
    sumSq += a * a;
  }
  gsl_rng_free(gsl);
  EXPECT_GT(identical, n * 9 / 10);
  EXPECT_NEAR(sum / n, 0.0, 4 * std::sqrt(1.0 / n));
  EXPECT_NEAR(sumSq / n, 1.0, 4 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace sgf
