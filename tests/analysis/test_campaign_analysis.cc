// The analysis stage on synthetic stores with known answers: N_U drawn log-normal with known
// parameters per CSA, every realization on an exact fatigue line of its own (k_s, S1), δ_N curves of a
// known θ, and censored, failed and pending tests mixed in. The analysis must give the parameters
// back, keep censored and failed tests out of the statistics, and write what it promises.
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "AnalysisReport.h"
#include "AnalysisStore.h"
#include "Campaign.h"
#include "CampaignAnalysis.h"
#include "DegradationModel.h"
#include "Error.h"
#include "FarmTestSupport.h"
#include "TaskList.h"
#include "Store.h"

namespace sgf {
namespace {

constexpr double kCsa[3] = {0.001, 0.002, 0.004};
constexpr double kMuLn[3] = {std::log(80.0), std::log(12.0), std::log(4.0)};
constexpr double kSigmaLn = 0.3;
constexpr int kCap = 100;
constexpr double kTheta = 0.7;

std::string campaignText() {
  return "schema: 1\n"
         "campaign: {name: synthetic, seed: 3}\n"
         "sample: {cov: [0, 0.05], realizations: [60, 4], particles: 100}\n"
         "consolidation: {sigma0_kPa: 100, e0: 0.608}\n"
         "test: {csa_percent: [0.1, 0.2, 0.4], max_cycles: " + std::to_string(kCap) + "}\n";
}

// A test whose δ follows the model with θ exactly (δ_1 = 1), q_max,1 = CSR·σ0.
TestRecord syntheticTest(double csa, double nu, double csr, int cap) {
  TestRecord t;
  t.amplitude = csa;
  CyclicTestResult& x = t.result;
  x.csa = csa;
  x.csr = csr;
  x.p0 = 1e5;
  x.voidRatio = 0.608;
  const bool liquefied = nu <= cap;
  const int cycles = liquefied ? static_cast<int>(std::ceil(nu)) + 1 : cap;
  for (int n = 1; n <= std::min(cycles, cap); ++n) {
    const double delta = n == 1 ? 1.0 : alloteyElNaggarDelta(n / nu, kTheta, 0.05);
    CycleRecord c;
    c.qMax = delta * csr * 1e5;
    c.qMin = -c.qMax;
    c.pAtQMax = c.pAtQMin = c.pEnd = 1e5 * delta;
    c.strainMax = csa;
    c.strainMin = -csa;
    x.cycles.push_back(c);
    x.delta.push_back(delta);
  }
  x.byDegradation = {liquefied, liquefied ? nu : double(cap)};
  x.byPressure = {false, double(x.cycles.size())};
  x.stopReason = liquefied ? "after first criterion" : "cycle cap";
  return t;
}

struct Truth {
  std::vector<std::vector<double>> nu;  // [task][csa], unclipped draws
  std::vector<double> ks, s1;
};

struct SyntheticStore {
  test::TempDir dir;
  std::string store = dir.file("synthetic.h5");
  CampaignSpec spec = parseCampaign(dir.file("synthetic.yaml"), campaignText(), LoadOptions{store});
  TaskList plan = makeTaskList(spec);
  Truth truth;

  SyntheticStore() {
    createStore(store, storeCreateInfo(spec, plan));
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    StoreWriter w(store, StoreAccess::Serial);
    for (const TaskEntry& task : plan.tasks) {
      const std::size_t t = task.key.index;
      RealizationResult r;
      r.covIndex = task.key.covIndex;
      r.realization = task.key.realization;
      r.cov = task.cov;
      r.particles = 100;
      r.targetPercentFiner = spec.material.percentFiner;
      r.byMass.percentFiner = r.byNumber.percentFiner = spec.material.percentFiner;
      r.byMass.percentFiner[5] *= 1 + 0.01 * static_cast<double>(t % 3);  // a little spread for COV_t
      r.byMass.cu = 1.5;
      r.consolidation.voidRatio = 0.608;
      // Each realization: N_U per CSA log-normal; CSR on the realization's own exact line.
      const double ks = 0.25 + 0.1 * gsl_rng_uniform(rng), s1 = 1.0 + 0.1 * gsl_rng_uniform(rng);
      truth.ks.push_back(ks);
      truth.s1.push_back(s1);
      truth.nu.emplace_back();
      for (int c = 0; c < 3; ++c) {
        const double nu = std::exp(kMuLn[c] + kSigmaLn * gsl_ran_ugaussian(rng));
        truth.nu.back().push_back(nu);
        r.tests.push_back(syntheticTest(kCsa[c], nu, s1 - ks * std::log10(nu), kCap));
      }
      TaskStatus status = TaskStatus::Done;
      std::string reason = "done";
      if (r.covIndex == 1 && r.realization == 3) {  // one failed test and one failed and one pending task
        r.tests[2].failure = "non-finite force at step 12";
      }
      if (r.covIndex == 1 && r.realization == 2) {
        status = TaskStatus::Failed;
        reason = "target void ratio out of reach";
        r.failure = reason;
        r.tests.clear();
      }
      if (r.covIndex == 1 && r.realization == 1) continue;  // pending: never written
      w.writeTask(t, r, status, reason, NuCriterion::Degradation);
    }
    w.close();
    gsl_rng_free(rng);
  }
};

TEST(CampaignAnalysis, GivesBackTheLogNormalParametersAndTheExactFatigueLines) {
  SyntheticStore s;
  const CampaignAnalysis a = analyzeCampaign(StoreReader(s.store));
  EXPECT_EQ(a.tasks, 64u);
  EXPECT_EQ(a.tasksDone, 62u);
  EXPECT_EQ(a.tasksFailed, 1u);
  EXPECT_EQ(a.tasksPending, 1u);
  ASSERT_EQ(a.nu.size(), 6u);
  for (int c = 0; c < 3; ++c) {
    const NuCell& n = a.nu[c];  // COV 0: 60 realizations
    // The liquefied ones are exactly the draws within the cap; the rest are censored at it.
    std::vector<double> liquefied;
    int censored = 0;
    for (std::size_t t = 0; t < 60; ++t) {
      const double nu = s.truth.nu[t][c];
      if (nu <= kCap)
        liquefied.push_back(nu);
      else
        ++censored;
    }
    EXPECT_EQ(n.liquefied, static_cast<int>(liquefied.size()));
    EXPECT_EQ(n.censored, censored);
    if (c == 0) {
      EXPECT_GT(censored, 5) << "the 0.1 % cell is meant to exercise censoring";
      // Censoring only above the median: the Kaplan–Meier median is the median of the true values.
      std::vector<double> all;
      for (std::size_t t = 0; t < 60; ++t) all.push_back(s.truth.nu[t][c]);
      EXPECT_NEAR(n.km.median, quantile(all, 0.5), 1e-9);
      EXPECT_LT(n.nu.summary.mean, summarize(all).mean) << "the liquefied-only mean is biased low, as reported";
    }
    double mean = 0;
    for (double x : liquefied) mean += x;
    mean /= static_cast<double>(liquefied.size());
    EXPECT_NEAR(n.nu.summary.mean, mean, 1e-9 * mean) << "the mean is over the liquefied tests only";
    if (censored == 0) {
      // μ_ln within 3 standard errors of the truth, σ_ln within 3 of its own (≈ σ/√(2n)).
      EXPECT_NEAR(n.nu.logNormal.muLn, kMuLn[c], 3 * kSigmaLn / std::sqrt(60.0));
      EXPECT_NEAR(n.nu.logNormal.sigmaLnUnbiased, kSigmaLn, 3 * kSigmaLn / std::sqrt(120.0));
      // Log-normal data: the log values pass Shapiro–Wilk at 1 % (seeded data, fixed answer).
      EXPECT_GT(n.nu.normality.log.shapiroWilk.pValue, 0.01);
    }
  }
  // Every realization lies on its own line exactly: the ensemble gives (k_s, S1) back.
  int exact = 0;
  for (const EnsembleMember& m : a.ensemble) {
    const std::size_t t = taskIndex(s.spec, m.cov == 0 ? 0 : 1, m.realization);
    int liquefied = 0;
    for (int c = 0; c < 3; ++c) liquefied += s.truth.nu[t][c] <= kCap && !(t == 63 && c == 2);
    if (liquefied < 2) {
      EXPECT_TRUE(std::isnan(m.ks));
      continue;
    }
    EXPECT_NEAR(m.ks, s.truth.ks[t], 1e-9);
    EXPECT_NEAR(m.s1, s.truth.s1[t], 1e-9);
    ++exact;
  }
  EXPECT_GT(exact, 55);
  // θ of exact model curves.
  for (const ThetaCell& c : a.theta) {
    if (c.theta.summary.n == 0) continue;
    EXPECT_NEAR(c.theta.summary.mean, kTheta, 2e-3) << "COV " << c.cov << " CSA " << c.csa;
    EXPECT_LT(c.residualMean, 1e-3);
  }
}

TEST(CampaignAnalysis, FailedAndPendingWorkIsCountedNeverMixedIn) {
  SyntheticStore s;
  const CampaignAnalysis a = analyzeCampaign(StoreReader(s.store));
  const NuCell& big = a.nu[1 * 3 + 2];  // COV 0.05, CSA 0.4 %: realizations 0 and 3 written, 3's test failed
  EXPECT_EQ(big.tests, 2);
  EXPECT_EQ(big.failed, 1);
  EXPECT_EQ(big.liquefied + big.censored, 1);
  EXPECT_EQ(a.samples[1].samples, 2);
  EXPECT_EQ(a.samples[1].failed, 1);
  EXPECT_EQ(a.samples[1].pending, 1);
  for (const AnalyzedTest& t : a.tests) EXPECT_NE(t.task, taskIndex(s.spec, 1, 2));  // the failed realization
  // Every statistic is finite or NaN, never a number made of a failure.
  for (const NuCell& n : a.nu)
    for (double v : n.nu.values) EXPECT_TRUE(std::isfinite(v) && v <= kCap);
}

TEST(CampaignAnalysis, TablesRoundTripThroughTheStoreAndTheReportIsComplete) {
  SyntheticStore s;
  const CampaignAnalysis a = analyzeCampaign(StoreReader(s.store));
  const std::vector<ResultTable> tables = analysisTables(a);
  const AnalysisWrite w = writeAnalysis(s.store, tables, "test");
  EXPECT_FALSE(w.sideFile);
  const std::vector<ResultTable> back = readAnalysis(s.store);
  ASSERT_EQ(back.size(), tables.size());
  for (const ResultTable& t : tables) {
    const auto it = std::find_if(back.begin(), back.end(), [&](const ResultTable& b) { return b.name == t.name; });
    ASSERT_NE(it, back.end()) << t.name;
    EXPECT_EQ(it->columns, t.columns);
    EXPECT_EQ(it->units, t.units);
    ASSERT_EQ(it->rows.size(), t.rows.size());
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t c = 0; c < t.columns.size(); ++c)
        EXPECT_TRUE(std::isnan(t.rows[r][c]) ? std::isnan(it->rows[r][c]) : it->rows[r][c] == t.rows[r][c]);
  }
  // The raw results are untouched by the analysis, and a second analysis replaces the first.
  writeAnalysis(s.store, tables, "test");
  EXPECT_EQ(readAnalysis(s.store).size(), tables.size());
  EXPECT_EQ(StoreReader(s.store).realizations().size(), 64u);

  // A store a run holds (its run lock; the MPI-IO driver itself locks nothing) gets a side file.
  {
    const StoreRunLock running(s.store);
    EXPECT_TRUE(storeHeldByRun(s.store));
    EXPECT_THROW(StoreRunLock second(s.store, 0), Error) << "one run per store";
    const AnalysisWrite side = writeAnalysis(s.store, tables, "test");
    EXPECT_TRUE(side.sideFile);
    EXPECT_EQ(side.path, s.store + ".analysis.h5");
    EXPECT_EQ(readAnalysis(side.path).size(), tables.size());
  }
  EXPECT_FALSE(storeHeldByRun(s.store));

  // A read-only store gets a side file instead, and stays as it was.
  std::filesystem::permissions(s.store, std::filesystem::perms::owner_read | std::filesystem::perms::group_read);
  if (::geteuid() != 0) {  // root writes read-only files anyway
    const AnalysisWrite side = writeAnalysis(s.store, tables, "test");
    EXPECT_TRUE(side.sideFile);
    EXPECT_EQ(readAnalysis(side.path).size(), tables.size());
  }

  const std::string dir = s.dir.file("report");
  const ReportFiles files = writeReport(a, dir);
  for (const char* f : {"report.md", "ensemble.csv", "nu_by_cov_csa.csv", "theta_by_cov_csa.csv",
                        "samples_by_cov.csv", "fatigue_by_cov.csv", "tests.csv"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / f)) << f;
  std::ifstream e(std::filesystem::path(dir) / "ensemble.csv");
  std::string header;
  std::getline(e, header);
  EXPECT_EQ(header, "cov,realization,ks,s1,delta_f,theta_csa0.1,theta_csa0.2,theta_csa0.4,nu_csa0.1,nu_csa0.2,nu_csa0.4");
  const std::string text = reportText(a);
  EXPECT_NE(text.find("Table 4"), std::string::npos);
  EXPECT_NE(text.find("1 failed"), std::string::npos);
  EXPECT_NE(text.find("1 pending"), std::string::npos);
}

}  // namespace
}  // namespace sgf
