// Particle size distributions: the Ottawa F65 index values of the reference file, the curve by number,
// table validation, and the paper's Eq. 3 perturbation with its repair.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "Error.h"
#include "ParticleSizeDistribution.h"
#include "RandomStream.h"

namespace sgf {
namespace {

// io/materials/ottawa_f65.yaml: sieve size [mm] -> mass percent finer.
ParticleSizeDistribution ottawaF65() {
  const std::vector<double> mm = {0.0803, 0.0901, 0.1007, 0.1116, 0.1220, 0.1323, 0.1416, 0.1519, 0.1617, 0.1706,
                                  0.1821, 0.1938, 0.2062, 0.2200, 0.2291, 0.2505, 0.2709, 0.3043, 0.3364, 0.3667};
  const std::vector<double> p = {0.0,  0.7,  1.5,  2.5,  3.9,  6.4,  9.6,  14.4, 20.3, 26.8,
                                 35.6, 45.9, 55.9, 65.6, 71.8, 83.1, 90.1, 97.0, 99.8, 100.0};
  std::vector<double> m;
  for (const double d : mm) m.push_back(d * 1e-3);
  return ParticleSizeDistribution(m, p);
}

// The reference file gives its derived values to three decimals: half a unit of the last digit.
TEST(Psd, OttawaF65IndexValuesMatchTheReferenceFile) {
  const ParticleSizeDistribution psd = ottawaF65();
  EXPECT_NEAR(psd.d10() * 1e3, 0.142, 0.0005);
  EXPECT_NEAR(psd.d30() * 1e3, 0.175, 0.0005);
  EXPECT_NEAR(psd.d50() * 1e3, 0.199, 0.0005);
  EXPECT_NEAR(psd.d60() * 1e3, 0.212, 0.0005);
  EXPECT_NEAR(psd.cu(), 1.49, 0.005);
  EXPECT_NEAR(psd.cc(), 1.01, 0.005);
  EXPECT_LT(psd.finesContent(), 0.5);
  EXPECT_EQ(psd.finesContent(), 0.0);  // 0.075 mm lies below the finest sieve
  EXPECT_EQ(psd.finesContent(psd.sizes()[1]), 0.7);
}

TEST(Psd, InterpolationIsLinearInLogSize) {
  const ParticleSizeDistribution psd = ottawaF65();
  const auto& d = psd.sizes();
  const auto& p = psd.percentFiner();
  for (std::size_t i = 1; i < d.size(); ++i) {
    const double mid = std::sqrt(d[i - 1] * d[i]);  // halfway in ln d
    EXPECT_NEAR(psd.percentFinerAt(mid), 0.5 * (p[i - 1] + p[i]), 1e-12) << "interval " << i;
    EXPECT_EQ(psd.percentFinerAt(d[i]), p[i]);
    if (p[i] > p[i - 1]) {
      EXPECT_NEAR(psd.sizeAtPercent(psd.percentFinerAt(mid)), mid, 1e-15);
    }
  }
  EXPECT_EQ(psd.percentFinerAt(0.5 * d.front()), 0.0);
  EXPECT_EQ(psd.percentFinerAt(2 * d.back()), 100.0);
  EXPECT_EQ(psd.sizeAtPercent(0), d.front());
  EXPECT_EQ(psd.sizeAtPercent(100), d.back());
  EXPECT_THROW(psd.sizeAtPercent(101), Error);
}

// d = 1, 2, 4 mm with 50 % of the mass in each interval: the number in an interval is
// ∝ ∫ d⁻³ dln d = (d_lo⁻³ − d_hi⁻³)/3, so the fine half holds (7/8)/(7/8 + 7/64) = 8/9 of the grains.
TEST(Psd, NumberCurveOfATwoIntervalTableByHand) {
  const ParticleSizeDistribution psd({1e-3, 2e-3, 4e-3}, {0, 50, 100});
  const ParticleSizeDistribution n = psd.numberBased();
  EXPECT_EQ(n.sizes(), psd.sizes());
  EXPECT_EQ(n.percentFiner()[0], 0.0);
  EXPECT_NEAR(n.percentFiner()[1], 800.0 / 9.0, 1e-12);
  EXPECT_EQ(n.percentFiner()[2], 100.0);
}

// core/README.md §1: the paper's Table 3 Cu values (1.61–1.97) match the curve read by number, about 1.76.
// This table gives Cu by number = 1.761 (the exact number curve between sieves: 1.766).
TEST(Psd, OttawaF65ByNumberHasCuNear176) {
  const ParticleSizeDistribution n = ottawaF65().numberBased();
  EXPECT_NEAR(n.cu(), 1.76, 0.02 * 1.76);
  EXPECT_NEAR(n.cu(), 1.761, 0.0005);
  EXPECT_LT(n.d10(), ottawaF65().d10());  // by number the fine grains dominate
  for (std::size_t i = 1; i < n.sieveCount(); ++i) EXPECT_GE(n.percentFiner()[i], ottawaF65().percentFiner()[i]);
}

void expectBadTable(const std::vector<double>& d, const std::vector<double>& p, const std::string& mentions) {
  try {
    ParticleSizeDistribution psd(d, p);
    ADD_FAILURE() << "no error for a table that should mention '" << mentions << "'";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(mentions), std::string::npos) << e.what();
  }
}

TEST(Psd, BadTablesThrowNamingTheSieve) {
  expectBadTable({1e-4, 2e-4, 2e-4, 3e-4}, {0, 20, 50, 100}, "sieve 3 (d = 0.2 mm)");   // repeated size
  expectBadTable({1e-4, 3e-4, 2e-4, 4e-4}, {0, 20, 50, 100}, "sieve 3 (d = 0.2 mm)");   // decreasing size
  expectBadTable({1e-4, 2e-4, 3e-4}, {-1, 50, 100}, "sieve 1 (d = 0.1 mm)");           // below 0 %
  expectBadTable({1e-4, 2e-4, 3e-4}, {0, 101, 100}, "sieve 2 (d = 0.2 mm)");           // above 100 %
  expectBadTable({1e-4, 2e-4, 3e-4, 4e-4}, {0, 60, 40, 100}, "sieve 3 (d = 0.3 mm)");  // decreasing percent
  expectBadTable({1e-4, 2e-4, 3e-4}, {0, 50, 90}, "sieve 3 (d = 0.3 mm)");             // does not end at 100
  expectBadTable({1e-4}, {100}, "at least 2 sieves");
  expectBadTable({1e-4, 2e-4}, {0, 50, 100}, "2 sieve sizes but 3 percents");
  expectBadTable({0, 2e-4}, {0, 100}, "sieve 1");                                      // size not positive
  expectBadTable({1e-4, 2e-4}, {NAN, 100}, "sieve 1");
}

TEST(PsdPerturbation, ZeroCovReproducesTheTargetBitForBit) {
  const ParticleSizeDistribution target = ottawaF65();
  for (std::uint64_t k = 0; k < 50; ++k) {
    const PerturbedPsd p = perturb(target, {0.0}, RandomStream(2024, stream::kPsd, 0.0, k));
    ASSERT_EQ(p.psd.sieveCount(), target.sieveCount());
    EXPECT_EQ(std::memcmp(p.psd.percentFiner().data(), target.percentFiner().data(),
                          target.sieveCount() * sizeof(double)),
              0);
    EXPECT_EQ(p.repairs.count(), 0u);
  }
}

// The psd stream takes one Gaussian per sieve whatever the COV, so the same w_i appear at every COV
// and the stream is left in the same state.
TEST(PsdPerturbation, DrawsDoNotDependOnTheCov) {
  const ParticleSizeDistribution target = ottawaF65();
  const RandomStream a(99), b(99);
  const PerturbedPsd pa = perturb(target, {0.0}, a);
  const PerturbedPsd pb = perturb(target, {0.1}, b);
  EXPECT_EQ(pa.w, pb.w);
  EXPECT_EQ(pa.w.size(), target.sieveCount());
  EXPECT_EQ(a.uniform(), b.uniform());
  for (std::size_t i = 0; i + 1 < target.sieveCount(); ++i)
    EXPECT_EQ(pb.raw[i], target.percentFiner()[i] * (1 + pb.w[i] * 0.1));
  EXPECT_EQ(pb.psd.percentFiner().back(), 100.0);
}

TEST(PsdPerturbation, PerSieveCovTouchesOnlyThoseSieves) {
  const ParticleSizeDistribution target = ottawaF65();
  std::vector<double> cov(target.sieveCount(), 0.0);
  cov[10] = 0.01;  // 35.6 % ± 0.36 %: far from its neighbours (26.8 %, 45.9 %), so never repaired
  const PerturbedPsd p = perturb(target, cov, RandomStream(5));
  for (std::size_t i = 0; i < target.sieveCount(); ++i) {
    if (i != 10) {
      EXPECT_EQ(p.psd.percentFiner()[i], target.percentFiner()[i]);
    }
  }
  EXPECT_EQ(p.psd.percentFiner()[10], 35.6 * (1 + p.w[10] * 0.01));
  EXPECT_NE(p.psd.percentFiner()[10], 35.6);
  EXPECT_THROW(perturb(target, {0.1, 0.1}, RandomStream(5)), Error);
  EXPECT_THROW(perturb(target, {-0.1}, RandomStream(5)), Error);
}

// With n independent Gaussian values, the sample standard deviation has relative standard error
// 1/sqrt(2(n − 1)) (1.1 % at n = 4000) and the mean σ/sqrt(n): 4 standard errors is the tolerance.
// Mid-curve sieves at COV 0.05 are repaired in well under 0.5 % of realizations; those are checked.
TEST(PsdPerturbation, SampleCovConvergesToTheRequestedCov) {
  const ParticleSizeDistribution target = ottawaF65();
  const double cov = 0.05;
  const std::size_t n = 4000, sieves = target.sieveCount();
  std::vector<double> sum(sieves, 0), sum2(sieves, 0);
  std::vector<std::size_t> repaired(sieves, 0);
  for (std::uint64_t k = 0; k < n; ++k) {
    const PerturbedPsd p = perturb(target, {cov}, RandomStream(11, stream::kPsd, cov, k));
    for (std::size_t i = 0; i < sieves; ++i) {
      sum[i] += p.psd.percentFiner()[i];
      sum2[i] += p.psd.percentFiner()[i] * p.psd.percentFiner()[i];
    }
    for (const auto* list : {&p.repairs.clampedBelow, &p.repairs.clampedAbove, &p.repairs.raised})
      for (const std::size_t i : *list) ++repaired[i];
  }
  const double relSe = 1 / std::sqrt(2.0 * (n - 1));
  int checked = 0;
  for (std::size_t i = 0; i < sieves; ++i) {
    const double t = target.percentFiner()[i];
    if (t < 20 || t > 80 || repaired[i] > n / 200) continue;
    const double mean = sum[i] / n;
    const double sd = std::sqrt((sum2[i] - n * mean * mean) / (n - 1));
    EXPECT_NEAR(sd / t, cov, 4 * relSe * cov) << "sieve " << i + 1 << " (" << t << " %)";
    EXPECT_NEAR(mean, t, 4 * cov * t / std::sqrt(double(n))) << "sieve " << i + 1;
    ++checked;
  }
  EXPECT_GE(checked, 4);  // 20.3, 26.8, 35.6, 45.9 (and 55.9) % finer
}

// At COV 0.1 the upper sieves are pushed past 100 % about half the time (99.8 %·(1 + w·0.1) > 100 for
// w > 0.02): clamping pulls their mean down. The record must agree with a recount of the raw values.
TEST(PsdPerturbation, RepairsAtCov01AreRecordedAndBiasTheUpperSieves) {
  const ParticleSizeDistribution target = ottawaF65();
  const double cov = 0.1;
  const std::size_t n = 4000, sieves = target.sieveCount();
  std::vector<double> sum(sieves, 0);
  std::vector<std::size_t> above(sieves, 0), below(sieves, 0), raised(sieves, 0);
  for (std::uint64_t k = 0; k < n; ++k) {
    const PerturbedPsd p = perturb(target, {cov}, RandomStream(13, stream::kPsd, cov, k));
    // Recount from the raw values, independently of perturb()'s own bookkeeping.
    std::vector<std::size_t> recountAbove, recountBelow, recountRaised;
    double runningMax = 0;
    for (std::size_t i = 0; i + 1 < sieves; ++i) {
      double v = p.raw[i];
      if (v > 100) recountAbove.push_back(i);
      if (v < 0) recountBelow.push_back(i);
      v = std::min(100.0, std::max(0.0, v));
      if (i > 0 && v < runningMax) recountRaised.push_back(i);
      runningMax = std::max(runningMax, v);
      EXPECT_EQ(p.psd.percentFiner()[i], runningMax);
    }
    EXPECT_EQ(p.repairs.clampedAbove, recountAbove);
    EXPECT_EQ(p.repairs.clampedBelow, recountBelow);
    EXPECT_EQ(p.repairs.raised, recountRaised);
    for (const std::size_t i : p.repairs.clampedAbove) ++above[i];
    for (const std::size_t i : p.repairs.clampedBelow) ++below[i];
    for (const std::size_t i : p.repairs.raised) ++raised[i];
    for (std::size_t i = 0; i < sieves; ++i) sum[i] += p.psd.percentFiner()[i];
  }
  std::printf("COV 0.1 over %zu realizations: sieve [mm], target [%%], mean bias [%%], clamped>100, raised\n", n);
  for (std::size_t i = 0; i < sieves; ++i)
    std::printf("  %.4f  %5.1f  %+7.3f  %4zu  %4zu\n", target.sizes()[i] * 1e3, target.percentFiner()[i],
                sum[i] / n - target.percentFiner()[i], above[i], raised[i]);
  // A standard error of the mean is at most 0.1·100/sqrt(4000) = 0.16 %: the bias must exceed 4 of them.
  const std::size_t top = sieves - 2;  // 0.3364 mm, 99.8 %
  const double bias = sum[top] / n - target.percentFiner()[top];
  EXPECT_LT(bias, -4 * 0.1 * 99.8 / std::sqrt(double(n)));
  EXPECT_GT(above[top], n / 3);
  EXPECT_GT(above[sieves - 3], n / 4);  // 97 %: w > 0.31, about 38 %
  for (std::size_t i = 0; i < sieves; ++i) EXPECT_EQ(below[i], 0u);  // 1 + 0.1·w < 0 needs w < −10
}

}  // namespace
}  // namespace sgf
