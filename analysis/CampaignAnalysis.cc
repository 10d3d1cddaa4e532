#include "CampaignAnalysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "DegradationModel.h"
#include "Error.h"
#include "NumberText.h"
#include "ParticleSizeDistribution.h"
#include "SampleGenerator.h"
#include "Store.h"
#include "StoppingRule.h"

namespace sgf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

CellStatistics statisticsOf(std::vector<double> values) {
  CellStatistics c;
  c.values = std::move(values);
  c.summary = summarize(c.values);
  const bool positive = std::all_of(c.values.begin(), c.values.end(), [](double x) { return x > 0; });
  // N_U and θ are positive and skewed: their interval comes from the log-normal model, never below zero.
  c.meanInterval = positive ? positiveMeanInterval(c.values) : meanConfidenceInterval(c.values);
  c.normality = normalityOfRawAndLog(c.values);
  if (c.values.size() >= 2 && positive) c.logNormal = fitLogNormal(c.values);
  return c;
}

double meanOf(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

CampaignAnalysis analyzeCampaign(const StoreReader& store, const AnalysisOptions& options) {
  CampaignAnalysis a;
  a.options = options;
  const StoreInfo& info = store.info();
  a.campaignName = info.campaignName;
  a.nuCriterion = info.nuCriterion;
  a.cov = store.numeric("/plan/cov");
  a.csa = store.numeric("/plan/csa");
  const NuCriterion criterion = nuCriterionNamed(info.nuCriterion);
  const std::vector<TaskStatus> status = store.statuses();
  const std::vector<RealizationResult> results = store.realizations();
  a.tasks = status.size();
  const std::size_t L = a.cov.size(), C = a.csa.size();

  // sample.target_standard_error: the realizations past a level's stop are left out, as the farm left
  // them unrun (analysis/StoppingRule.h), so the result does not depend on what happened to finish.
  std::vector<std::size_t> stopAt(L, kNoStop);
  if (options.targetStandardError > 0) {
    std::vector<std::vector<std::optional<std::vector<double>>>> nu(L);
    for (std::size_t t = 0; t < results.size(); ++t) {
      const RealizationResult& r = results[t];
      auto& level = nu.at(r.covIndex);
      if (level.size() <= static_cast<std::size_t>(r.realization)) level.resize(static_cast<std::size_t>(r.realization) + 1);
      if (status[t] == TaskStatus::Pending) continue;
      level[static_cast<std::size_t>(r.realization)] =
          status[t] == TaskStatus::Failed ? std::vector<double>{} : liquefiedNu(r, criterion);
    }
    for (std::size_t l = 0; l < L; ++l)
      stopAt[l] = realizationsNeeded(nu[l], options.targetStandardError, options.minRealizations);
  }
  std::vector<bool> beyond(results.size(), false);
  for (std::size_t t = 0; t < results.size(); ++t)
    beyond[t] = static_cast<std::size_t>(results[t].realization) >= stopAt.at(results[t].covIndex);

  // Every test, with its θ fit.
  std::vector<double> p0s;
  for (std::size_t t = 0; t < results.size(); ++t) {
    if (beyond[t])
      ++a.tasksNotNeeded;
    else if (status[t] == TaskStatus::Done)
      ++a.tasksDone;
    else if (status[t] == TaskStatus::Failed)
      ++a.tasksFailed;
    else
      ++a.tasksPending;
    if (status[t] != TaskStatus::Done || beyond[t]) continue;
    const RealizationResult& r = results[t];
    for (std::size_t c = 0; c < r.tests.size() && c < C; ++c) {
      const TestRecord& rec = r.tests[c];
      const CyclicTestResult& x = rec.result;
      AnalyzedTest test;
      test.task = t;
      test.covIndex = r.covIndex;
      test.csaIndex = c;
      test.realization = r.realization;
      test.cov = a.cov[r.covIndex];
      test.csa = a.csa[c];
      test.csr = x.csr;
      test.cyclesRun = static_cast<int>(x.cycles.size());
      test.delta = x.delta;
      test.nuPressure = x.byPressure.met ? x.byPressure.cycles : kNaN;
      test.idrissT = kNaN;
      const TestNu nu = testNu(rec, criterion);
      test.outcome = nu.outcome;
      test.nu = nu.cycles;
      if (test.outcome != TestOutcome::Failed && x.p0 > 0) p0s.push_back(x.p0);
      if (test.outcome == TestOutcome::Liquefied && test.delta.size() >= 3) {
        test.thetaFitted = true;
        test.theta = fitTheta(test.delta, test.nu, options.deltaFailure);
        if (options.idriss) test.idrissT = fitIdrissExponent(test.delta);
      }
      a.tests.push_back(std::move(test));
    }
  }
  a.sigma0 = meanOf(p0s);

  // Table 3: the samples of each COV level.
  const std::vector<double> sieves = store.numeric("/plan/sieve_size");
  const std::vector<double> target = store.numeric("/plan/target_percent_finer");
  const ParticleSizeDistribution psd(sieves, target);
  for (std::size_t l = 0; l < L; ++l) {
    SampleCell s;
    s.covIndex = l;
    s.cov = a.cov[l];
    std::vector<std::vector<double>> curves, curvesNumber, targets;
    std::vector<double> cu, cuNumber, fines, particles, d50, e, mu;
    for (std::size_t t = 0; t < results.size(); ++t) {
      if (results[t].covIndex != l) continue;
      if (beyond[t]) {
        ++s.notNeeded;
        continue;
      }
      if (status[t] == TaskStatus::Failed) ++s.failed;
      if (status[t] == TaskStatus::Pending) ++s.pending;
      if (status[t] != TaskStatus::Done) continue;
      const RealizationResult& r = results[t];
      ++s.samples;
      curves.push_back(r.byMass.percentFiner);
      curvesNumber.push_back(r.byNumber.percentFiner);
      targets.push_back(r.targetPercentFiner);
      cu.push_back(r.byMass.cu);
      cuNumber.push_back(r.byNumber.cu);
      fines.push_back(r.byMass.fines);
      particles.push_back(static_cast<double>(r.particles));
      d50.push_back(r.byMass.d50 * r.scaleFactor);
      e.push_back(r.consolidation.voidRatio);
      mu.push_back(r.consolidation.frictionAtTargetDeg);
    }
    const bool two = curves.size() >= 2;
    s.stoppedAt = stopAt[l];
    s.covT = two ? sgf::covT(curves, psd) : kNaN;
    s.covTNumber = two ? sgf::covT(curvesNumber, psd) : kNaN;
    s.covTTarget = two ? sgf::covT(targets, psd) : kNaN;
    auto range = [](const std::vector<double>& v, double& lo, double& hi) {
      lo = v.empty() ? kNaN : *std::min_element(v.begin(), v.end());
      hi = v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
    };
    range(cu, s.cuMin, s.cuMax);
    range(cuNumber, s.cuNumberMin, s.cuNumberMax);
    range(fines, s.finesMin, s.finesMax);
    s.particlesMean = meanOf(particles);
    s.d50Mean = meanOf(d50);
    s.voidRatioMean = meanOf(e);
    s.frictionAtTargetMean = meanOf(mu);
    a.samples.push_back(s);
  }

  // Tables 4 and 5: N_U and θ per (COV, CSA).
  for (std::size_t l = 0; l < L; ++l) {
    for (std::size_t c = 0; c < C; ++c) {
      NuCell n;
      ThetaCell th;
      n.covIndex = th.covIndex = l;
      n.csaIndex = th.csaIndex = c;
      n.cov = th.cov = a.cov[l];
      n.covT = a.samples[l].covT;
      n.csa = th.csa = a.csa[c];
      std::vector<double> nus, csrs, kmValues, thetas, residuals, idriss;
      double csrLiquefied = 0;
      std::vector<bool> kmCensored;
      for (const AnalyzedTest& t : a.tests) {
        if (t.covIndex != l || t.csaIndex != c) continue;
        ++n.tests;
        if (t.outcome == TestOutcome::Failed || t.outcome == TestOutcome::Pending) {
          ++n.failed;
          continue;
        }
        csrs.push_back(t.csr);
        kmValues.push_back(t.nu);
        kmCensored.push_back(t.outcome == TestOutcome::Censored);
        if (t.outcome == TestOutcome::Censored) {
          ++n.censored;
          n.censoredCap = std::max(n.censoredCap, t.nu);
          continue;
        }
        ++n.liquefied;
        nus.push_back(t.nu);
        csrLiquefied += t.csr;
        ++th.liquefied;
        if (!t.thetaFitted) {
          ++th.tooFewCycles;
          continue;
        }
        ++th.fitted;
        if (!t.theta.identifiable) {
          ++th.notIdentifiable;
          continue;
        }
        thetas.push_back(t.theta.theta);
        residuals.push_back(t.theta.residual);
        if (options.idriss && std::isfinite(t.idrissT)) idriss.push_back(t.idrissT);
      }
      n.csrLiquefiedMean = n.liquefied ? csrLiquefied / n.liquefied : kNaN;
      n.nu = statisticsOf(nus);
      n.csr = statisticsOf(csrs);
      if (!kmValues.empty()) n.km = kaplanMeier(kmValues, kmCensored);
      th.theta = statisticsOf(thetas);
      th.residualMean = meanOf(residuals);
      th.idrissT = statisticsOf(idriss);
      a.nu.push_back(std::move(n));
      a.theta.push_back(std::move(th));
    }
  }

  // Fatigue lines per COV level, and the ensemble rows.
  for (std::size_t l = 0; l < L; ++l) {
    FatigueCell f;
    f.covIndex = l;
    f.cov = a.cov[l];
    std::vector<double> meanNu, meanCsr, allNu, allCsr;
    for (std::size_t c = 0; c < C; ++c) {
      const NuCell& n = a.nu[l * C + c];
      if (n.nu.summary.n == 0) continue;
      // N_U and CSR of the same (liquefied) tests: a censored test's CSR belongs to no N_U.
      meanNu.push_back(n.nu.summary.mean);
      meanCsr.push_back(n.csrLiquefiedMean);
    }
    for (const AnalyzedTest& t : a.tests)
      if (t.covIndex == l && t.outcome == TestOutcome::Liquefied) {
        allNu.push_back(t.nu);
        allCsr.push_back(t.csr);
      }
    f.onMeans = fitFatigueLine(meanNu, meanCsr);
    f.pooled = fitFatigueLine(allNu, allCsr);
    std::vector<double> ks, s1;
    for (std::size_t t = 0; t < results.size(); ++t) {
      if (status[t] != TaskStatus::Done || beyond[t] || results[t].covIndex != l) continue;
      EnsembleMember m;
      m.cov = a.cov[l];
      m.realization = results[t].realization;
      m.deltaFailure = options.deltaFailure;
      m.theta.assign(C, kNaN);
      m.nu.assign(C, kNaN);
      std::vector<double> x, y;
      for (const AnalyzedTest& test : a.tests) {
        if (test.task != t || test.outcome != TestOutcome::Liquefied) continue;
        m.nu[test.csaIndex] = test.nu;
        if (test.thetaFitted && test.theta.identifiable) m.theta[test.csaIndex] = test.theta.theta;
        x.push_back(test.nu);
        y.push_back(test.csr);
      }
      const FatigueLine line = fitFatigueLine(x, y);
      if (line.points >= 2) {
        m.ks = line.ks;
        m.s1 = line.s1;
        ks.push_back(line.ks);
        s1.push_back(line.s1);
        ++f.realizationsFitted;
      } else {
        m.ks = m.s1 = kNaN;
        ++f.realizationsUnfitted;
      }
      a.ensemble.push_back(std::move(m));
    }
    f.ks = statisticsOf(ks);
    f.s1 = statisticsOf(s1);
    a.fatigue.push_back(std::move(f));
  }
  return a;
}

namespace {

double pValue(const NormalityTest& t) { return t.valid ? t.pValue : kNaN; }

std::string percentName(double csa) { return significant(100 * csa, 6); }

void addStatisticsColumns(ResultTable& t, const std::string& prefix, const std::string& unit) {
  for (const char* s : {"mean", "cov", "min", "max", "median", "ci_lo", "ci_hi"})
    t.addColumn(prefix + "_" + s, std::string(s) == "cov" ? "-" : unit);
  t.addColumn(prefix + "_skewness", "-");
  t.addColumn(prefix + "_kurtosis", "-");
  t.addColumn(prefix + "_sw_p", "-");
  t.addColumn(prefix + "_ad_p", "-");
  t.addColumn(prefix + "_sw_p_log", "-");
  t.addColumn(prefix + "_ad_p_log", "-");
  t.addColumn(prefix + "_lognormal_mu", "ln(" + unit + ")");
  t.addColumn(prefix + "_lognormal_sigma", "-");
}

void appendStatistics(std::vector<double>& row, const CellStatistics& c) {
  const Summary& s = c.summary;
  const bool any = s.n > 0;
  row.insert(row.end(), {any ? s.mean : kNaN, any ? s.cov : kNaN, any ? s.min : kNaN, any ? s.max : kNaN,
                         any ? s.median : kNaN, c.meanInterval.lo, c.meanInterval.hi, any ? s.skewness : kNaN,
                         any ? s.kurtosis : kNaN, pValue(c.normality.raw.shapiroWilk),
                         pValue(c.normality.raw.andersonDarling),
                         c.normality.logApplicable ? pValue(c.normality.log.shapiroWilk) : kNaN,
                         c.normality.logApplicable ? pValue(c.normality.log.andersonDarling) : kNaN,
                         c.logNormal.n ? c.logNormal.muLn : kNaN, c.logNormal.n ? c.logNormal.sigmaLnUnbiased : kNaN});
}

}  // namespace

std::vector<ResultTable> analysisTables(const CampaignAnalysis& a) {
  std::vector<ResultTable> out;
  {
    ResultTable t{"samples_by_cov", "one row per COV level: the generated samples (the paper's Table 3)", {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
             {"cov", "-"}, {"cov_t", "-"}, {"cov_t_number", "-"}, {"cov_t_target", "-"}, {"samples", "-"},
             {"failed", "-"}, {"pending", "-"}, {"cu_min", "-"}, {"cu_max", "-"}, {"cu_number_min", "-"},
             {"cu_number_max", "-"}, {"fines_min", "%"}, {"fines_max", "%"}, {"particles_mean", "-"},
             {"d50_mean", "m"}, {"void_ratio_mean", "-"}, {"friction_at_target_mean", "deg"}})
      t.addColumn(c, u);
    for (const SampleCell& s : a.samples)
      t.rows.push_back({s.cov, s.covT, s.covTNumber, s.covTTarget, double(s.samples), double(s.failed),
                        double(s.pending), s.cuMin, s.cuMax, s.cuNumberMin, s.cuNumberMax,
                        s.finesMin, s.finesMax, s.particlesMean, s.d50Mean, s.voidRatioMean, s.frictionAtTargetMean});
    out.push_back(std::move(t));
  }
  {
    ResultTable t{"nu_by_cov_csa",
                  "one row per (COV level, CSA): N_U over the liquefied tests (the paper's Table 4); censored tests "
                  "counted apart and only in the Kaplan-Meier median",
                  {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{{"cov", "-"}, {"cov_t", "-"},
                                                                        {"csa_percent", "%"}, {"tests", "-"},
                                                                        {"liquefied", "-"}, {"censored", "-"},
                                                                        {"failed", "-"}, {"censored_at", "cycles"}})
      t.addColumn(c, u);
    addStatisticsColumns(t, "nu", "cycles");
    t.addColumn("nu_km_median", "cycles");
    t.addColumn("csr_mean", "-");
    t.addColumn("csr_cov", "-");
    for (const NuCell& n : a.nu) {
      std::vector<double> row{n.cov, n.covT, 100 * n.csa, double(n.tests), double(n.liquefied), double(n.censored),
                              double(n.failed), n.censored ? n.censoredCap : kNaN};
      appendStatistics(row, n.nu);
      row.push_back(n.km.n ? n.km.median : kNaN);
      row.push_back(n.csr.summary.n ? n.csr.summary.mean : kNaN);
      row.push_back(n.csr.summary.n ? n.csr.summary.cov : kNaN);
      t.rows.push_back(std::move(row));
    }
    out.push_back(std::move(t));
  }
  {
    ResultTable t{"theta_by_cov_csa",
                  "one row per (COV level, CSA): the Allotey-El Naggar shape theta fitted to each liquefied test's "
                  "delta_N (the paper's Table 5), identifiable fits only",
                  {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
             {"cov", "-"}, {"csa_percent", "%"}, {"liquefied", "-"}, {"fitted", "-"}, {"not_identifiable", "-"},
             {"too_few_cycles", "-"}})
      t.addColumn(c, u);
    addStatisticsColumns(t, "theta", "-");
    t.addColumn("residual_mean", "-");
    t.addColumn("idriss_t_mean", "-");
    for (const ThetaCell& c : a.theta) {
      std::vector<double> row{c.cov, 100 * c.csa, double(c.liquefied), double(c.fitted), double(c.notIdentifiable),
                              double(c.tooFewCycles)};
      appendStatistics(row, c.theta);
      row.push_back(c.residualMean);
      row.push_back(c.idrissT.summary.n ? c.idrissT.summary.mean : kNaN);
      t.rows.push_back(std::move(row));
    }
    out.push_back(std::move(t));
  }
  {
    ResultTable t{"fatigue_by_cov",
                  "one row per COV level: CSR = S1 - k_s log10(N_U) on the CSAs' means (95 % half-widths), pooled over "
                  "the liquefied tests, and the per-realization ensemble",
                  {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
             {"cov", "-"}, {"ks_means", "-"}, {"ks_means_half_width", "-"}, {"s1_means", "-"},
             {"s1_means_half_width", "-"}, {"r2_means", "-"}, {"points_means", "-"}, {"ks_pooled", "-"},
             {"ks_pooled_half_width", "-"}, {"s1_pooled", "-"}, {"s1_pooled_half_width", "-"},
             {"points_pooled", "-"}, {"realizations_fitted", "-"}, {"realizations_unfitted", "-"}})
      t.addColumn(c, u);
    addStatisticsColumns(t, "ks", "-");
    addStatisticsColumns(t, "s1", "-");
    for (const FatigueCell& f : a.fatigue) {
      auto line = [](const FatigueLine& l, bool withR2) {
        const bool ok = l.points >= 2;
        std::vector<double> v{ok ? l.ks : kNaN, ok ? l.ksHalfWidth : kNaN, ok ? l.s1 : kNaN, ok ? l.s1HalfWidth : kNaN};
        if (withR2) v.push_back(ok ? l.rSquared : kNaN);
        v.push_back(l.points);
        return v;
      };
      std::vector<double> row{f.cov};
      for (double v : line(f.onMeans, true)) row.push_back(v);
      for (double v : line(f.pooled, false)) row.push_back(v);
      row.push_back(f.realizationsFitted);
      row.push_back(f.realizationsUnfitted);
      appendStatistics(row, f.ks);
      appendStatistics(row, f.s1);
      t.rows.push_back(std::move(row));
    }
    out.push_back(std::move(t));
  }
  {
    ResultTable t{"tests",
                  "one row per test of a done realization; state 1 liquefied, 2 censored, 3 failed; nu is the cycles "
                  "run when censored",
                  {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
             {"task", "-"}, {"cov", "-"}, {"realization", "-"}, {"csa_percent", "%"}, {"state", "-"},
             {"nu", "cycles"}, {"nu_p", "cycles"}, {"csr", "-"}, {"cycles_run", "-"}, {"theta", "-"},
             {"theta_residual", "-"}, {"theta_log_se", "-"}, {"theta_identifiable", "-"}, {"idriss_t", "-"}})
      t.addColumn(c, u);
    for (const AnalyzedTest& x : a.tests)
      t.rows.push_back({double(x.task), x.cov, double(x.realization), 100 * x.csa, double(int(x.outcome)), x.nu,
                        x.nuPressure, x.csr, double(x.cyclesRun), x.thetaFitted ? x.theta.theta : kNaN,
                        x.thetaFitted ? x.theta.residual : kNaN, x.thetaFitted ? x.theta.logThetaStdError : kNaN,
                        x.thetaFitted ? double(x.theta.identifiable) : kNaN, x.idrissT});
    out.push_back(std::move(t));
  }
  {
    ResultTable t{"ensemble",
                  "one row per done realization: its fatigue line and, per CSA, theta and N_U (NaN: censored, failed "
                  "or not identifiable), for downstream Monte Carlo",
                  {}, {}, {}};
    for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
             {"cov", "-"}, {"realization", "-"}, {"ks", "-"}, {"s1", "-"}, {"delta_f", "-"}})
      t.addColumn(c, u);
    for (double csa : a.csa) t.addColumn("theta_csa" + percentName(csa), "-");
    for (double csa : a.csa) t.addColumn("nu_csa" + percentName(csa), "cycles");
    for (const EnsembleMember& m : a.ensemble) {
      std::vector<double> row{m.cov, double(m.realization), m.ks, m.s1, m.deltaFailure};
      row.insert(row.end(), m.theta.begin(), m.theta.end());
      row.insert(row.end(), m.nu.begin(), m.nu.end());
      t.rows.push_back(std::move(row));
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::string ensembleCsv(const CampaignAnalysis& a) {
  for (const ResultTable& t : analysisTables(a))
    if (t.name == "ensemble") return toCsv(t);
  return {};
}

}  // namespace sgf
