// The integrator's loops (core/Integrator.h) compiled for the x86-64 baseline, AVX2 + FMA and AVX-512, as
// the engine's clones are: the engine picks one by the CPU, so each must give the baseline's bits, the
// damping work's four lanes included. n = 3003 components spans several 256-component blocks and leaves a
// tail of 3 after the last group of four. Also the update's known answers: without damping it is
// v + Δt·f/m rounded once and does no work; with it, the work is −Σ F_d·(v + v')/2.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "Integrator.h"

namespace sgf {
namespace {

struct Components {
  std::vector<double> v, f, invM;
  explicit Components(std::size_t n, unsigned seed) : v(n), f(n), invM(n) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t k = 0; k < n; ++k) {
      v[k] = 1e-3 * u(gen);
      f[k] = 2e-2 * u(gen);
      invM[k] = 1e4 * (1.5 + u(gen));
      if (k % 97 == 0) v[k] = 0;  // the sign of the damping from the half-step velocity alone
    }
  }
};

struct Positions {
  std::vector<double> s, x, disp2, v, s0;
  explicit Positions(std::size_t particles, unsigned seed)
      : s(3 * particles), x(3 * particles), disp2(particles), v(3 * particles), s0(3 * particles) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t k = 0; k < s.size(); ++k) {
      s[k] = u(gen);
      s0[k] = s[k] + 1e-4 * (u(gen) - 0.5);
      v[k] = 1e-3 * (u(gen) - 0.5);
    }
  }
};

using Damped = double (*)(double*, const double*, const double*, std::size_t, double, double);
using Advance = void (*)(double*, double*, double*, const double*, const double*, std::size_t, const double*,
                         const double*, double);

double dampedBaseline(double* v, const double* f, const double* m, std::size_t n, double lambda, double dt) {
  return integrate::dampedUpdate(v, f, m, n, lambda, dt);
}
void advanceBaseline(double* s, double* x, double* d, const double* v, const double* s0, std::size_t n,
                     const double* h, const double* g, double dt) {
  integrate::advanceDiagonal(s, x, d, v, s0, n, h, g, dt);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("arch=x86-64-v3"))) double dampedAvx2(double* v, const double* f, const double* m,
                                                           std::size_t n, double lambda, double dt) {
  return integrate::dampedUpdate(v, f, m, n, lambda, dt);
}
__attribute__((target("arch=x86-64-v4"))) double dampedAvx512(double* v, const double* f, const double* m,
                                                             std::size_t n, double lambda, double dt) {
  return integrate::dampedUpdate(v, f, m, n, lambda, dt);
}
__attribute__((target("arch=x86-64-v3"))) void advanceAvx2(double* s, double* x, double* d, const double* v,
                                                          const double* s0, std::size_t n, const double* h,
                                                          const double* g, double dt) {
  integrate::advanceDiagonal(s, x, d, v, s0, n, h, g, dt);
}
__attribute__((target("arch=x86-64-v4"))) void advanceAvx512(double* s, double* x, double* d, const double* v,
                                                            const double* s0, std::size_t n, const double* h,
                                                            const double* g, double dt) {
  integrate::advanceDiagonal(s, x, d, v, s0, n, h, g, dt);
}
#endif

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

constexpr std::size_t kComponents = 3003;
constexpr double kLambda = 0.7, kDt = 2e-6;

void expectTheBaselineBits(Damped damped, Advance advance) {
  for (const std::size_t n : {kComponents, std::size_t{4}, std::size_t{7}, std::size_t{256}, std::size_t{257}}) {
    Components a(n, 11), b(n, 11);
    const double workA = dampedBaseline(a.v.data(), a.f.data(), a.invM.data(), n, kLambda, kDt);
    const double workB = damped(b.v.data(), b.f.data(), b.invM.data(), n, kLambda, kDt);
    EXPECT_TRUE(sameBits(a.v, b.v)) << n << " components";
    EXPECT_EQ(std::bit_cast<std::uint64_t>(workA), std::bit_cast<std::uint64_t>(workB)) << n << " components";
  }
  const double h[3] = {2.1e-3, 2.0e-3, 1.9e-3}, g[3] = {1 / h[0], 1 / h[1], 1 / h[2]};
  for (const std::size_t particles : {std::size_t{1001}, std::size_t{1}, std::size_t{5}}) {
    Positions a(particles, 5), b(particles, 5);
    advanceBaseline(a.s.data(), a.x.data(), a.disp2.data(), a.v.data(), a.s0.data(), particles, h, g, kDt);
    advance(b.s.data(), b.x.data(), b.disp2.data(), b.v.data(), b.s0.data(), particles, h, g, kDt);
    EXPECT_TRUE(sameBits(a.s, b.s)) << particles << " particles";
    EXPECT_TRUE(sameBits(a.x, b.x)) << particles << " particles";
    EXPECT_TRUE(sameBits(a.disp2, b.disp2)) << particles << " particles";
  }
}

TEST(IntegratorClones, Avx2GivesTheBaselineBits) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v3")) GTEST_SKIP() << "this CPU has no AVX2";
  expectTheBaselineBits(dampedAvx2, advanceAvx2);
#else
  GTEST_SKIP() << "AVX2 clones are built by GCC on x86-64 only";
#endif
}

TEST(IntegratorClones, Avx512GivesTheBaselineBits) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (!__builtin_cpu_supports("x86-64-v4")) GTEST_SKIP() << "this CPU has no AVX-512";
  expectTheBaselineBits(dampedAvx512, advanceAvx512);
#else
  GTEST_SKIP() << "AVX-512 clones are built by GCC on x86-64 only";
#endif
}

TEST(IntegratorClones, UndampedUpdateIsOneFusedStepAndDoesNoWork) {
  Components c(kComponents, 3);
  const std::vector<double> v0 = c.v;
  const double work = dampedBaseline(c.v.data(), c.f.data(), c.invM.data(), kComponents, 0.0, kDt);
  EXPECT_EQ(work, 0.0);
  for (std::size_t k = 0; k < kComponents; ++k)
    ASSERT_EQ(c.v[k], std::fma(kDt * c.f[k], c.invM[k], v0[k])) << "component " << k;
}

TEST(IntegratorClones, DampingWorkIsMinusTheForceTimesTheMeanVelocity) {
  Components c(kComponents, 4);
  const std::vector<double> v0 = c.v;
  const double work = dampedBaseline(c.v.data(), c.f.data(), c.invM.data(), kComponents, kLambda, kDt);
  long double expected = 0;
  for (std::size_t k = 0; k < kComponents; ++k) {
    const double half = std::fma(0.5 * kDt * c.f[k], c.invM[k], v0[k]);  // as the engine rounds it
    const double fd = -std::copysign(kLambda * std::abs(c.f[k]), half);
    expected -= static_cast<long double>(fd) * (v0[k] + c.v[k]) * 0.5L * kDt;
    // v' = v + Δt·(f + F_d)/m: the damping force opposes the half-step velocity, at λ·|f|.
    ASSERT_NEAR(c.v[k], v0[k] + kDt * (c.f[k] + fd) * c.invM[k], 1e-15 * (std::abs(v0[k]) + std::abs(c.v[k]))) << k;
  }
  EXPECT_NEAR(work, static_cast<double>(expected), 1e-12 * std::abs(static_cast<double>(expected)));
  EXPECT_GT(work, 0);  // the damping dissipates (a term may not, where the mean velocity changes sign)
}

}  // namespace
}  // namespace sgf
