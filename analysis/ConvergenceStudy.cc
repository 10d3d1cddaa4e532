#include "ConvergenceStudy.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "DegradationFit.h"
#include "Error.h"
#include "Gnuplot.h"
#include "NumberText.h"
#include "Statistics.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PointData {
  std::vector<double> nu, csr, theta, wall, cost;
  std::vector<double> nuOf, csrOf, thetaOf;  // per sample (seed index), NaN where there is none
  std::vector<std::vector<double>> delta;
  int tests = 0, liquefied = 0, censored = 0, failed = 0;
};

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::vector<double> meanCurve(const std::vector<std::vector<double>>& curves) {
  if (curves.empty()) return {};
  std::size_t n = curves.front().size();
  for (const auto& c : curves) n = std::min(n, c.size());
  std::vector<double> m(n, 0);
  for (const auto& c : curves)
    for (std::size_t k = 0; k < n; ++k) m[k] += c[k] / static_cast<double>(curves.size());
  return m;
}

// Welch's 95 % interval of mean(a) − mean(b).
std::pair<double, double> welch(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return {kNaN, kNaN};
  const Summary sa = summarize(a), sb = summarize(b);
  const double va = sa.sd * sa.sd / static_cast<double>(a.size()), vb = sb.sd * sb.sd / static_cast<double>(b.size());
  const double se = std::sqrt(va + vb);
  if (!(se > 0)) return {sa.mean - sb.mean, sa.mean - sb.mean};
  const double df = (va + vb) * (va + vb) /
                    (va * va / static_cast<double>(a.size() - 1) + vb * vb / static_cast<double>(b.size() - 1));
  const double t = gsl_cdf_tdist_Pinv(0.975, df);
  const double d = sa.mean - sb.mean;
  return {d - t * se, d + t * se};
}

// Sample by sample: the mean of a_s − b_s over the samples s where both are finite, relative to the
// mean of b over those samples, with its 95 % t interval (NaN below 2 pairs); the count in `pairs`.
struct Paired {
  double bias = kNaN, lo = kNaN, hi = kNaN;
  int pairs = 0;
};

Paired paired(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d, ref;
  for (std::size_t s = 0; s < a.size() && s < b.size(); ++s)
    if (std::isfinite(a[s]) && std::isfinite(b[s])) {
      d.push_back(a[s] - b[s]);
      ref.push_back(b[s]);
    }
  Paired p;
  p.pairs = static_cast<int>(d.size());
  if (d.empty()) return p;
  const double scale = mean(ref);
  const Summary sd = summarize(d);
  p.bias = sd.mean / scale;
  if (d.size() < 2) return p;
  const double half = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(d.size() - 1)) * sd.sd /
                      std::sqrt(static_cast<double>(d.size()));
  p.lo = (sd.mean - half) / scale;
  p.hi = (sd.mean + half) / scale;
  return p;
}

std::string num(double x, int digits = 3) { return significantOrDash(x, digits); }

std::string pct(double x) { return std::isfinite(x) ? num(100 * x, 2) + " %" : "–"; }

std::string range(const std::string& lo, const std::string& hi) { return lo == "–" || hi == "–" ? "–" : lo + " – " + hi; }

}  // namespace

ConvergenceAnalysis analyzeConvergence(const StoreReader& store, const CampaignSpec& spec) {
  if (spec.type != CampaignType::Convergence) throw Error(ErrorKind::BadInput, "not a convergence campaign's store");
  const ConvergenceSpec& c = spec.convergence;
  const std::size_t S = spec.seedsPerPoint(), C = spec.test.csa.size(), P = c.points.size();
  const std::vector<TaskStatus> status = store.statuses();
  const std::vector<RealizationResult> rows = store.realizations();
  const std::vector<double> wall = store.wallSeconds();
  ConvergenceAnalysis a;
  a.csa = spec.test.csa;
  // Everything per (point, CSA).
  PointData empty;
  empty.nuOf.assign(S, kNaN);
  empty.csrOf.assign(S, kNaN);
  empty.thetaOf.assign(S, kNaN);
  std::vector<std::vector<PointData>> data(P, std::vector<PointData>(C, empty));
  for (std::size_t i = 0; i < P; ++i)
    for (std::size_t s = 0; s < S; ++s) {
      const std::size_t t = i * S + s;
      if (status[t] != TaskStatus::Done) continue;
      for (std::size_t k = 0; k < C; ++k) {
        PointData& d = data[i][k];
        d.wall.push_back(wall[t]);
        d.cost.push_back(static_cast<double>(rows[t].particles) * static_cast<double>(rows[t].steps));
        ++d.tests;
        if (k >= rows[t].tests.size()) {
          ++d.failed;
          continue;
        }
        const TestRecord& rec = rows[t].tests[k];
        const TestNu n = testNu(rec, spec.test.nuCriterion);
        if (n.outcome == TestOutcome::Failed || n.outcome == TestOutcome::Pending) {
          ++d.failed;
          continue;
        }
        d.csr.push_back(rec.result.csr);
        d.csrOf[s] = rec.result.csr;
        if (n.outcome == TestOutcome::Censored) {
          ++d.censored;
          continue;
        }
        ++d.liquefied;
        const double nu = n.cycles;
        d.nu.push_back(nu);
        d.nuOf[s] = nu;
        d.delta.push_back(rec.result.delta);
        if (rec.result.delta.size() >= 3) {
          const ThetaFit f = fitTheta(rec.result.delta, nu, spec.test.deltaF);
          if (f.identifiable) {
            d.theta.push_back(f.theta);
            d.thetaOf[s] = f.theta;
          }
        }
      }
    }
  const std::vector<double>& own = c.points.front();
  auto pointOf = [&](std::size_t ladder, double value) {
    std::vector<double> p = own;
    p[ladder] = value;
    return static_cast<std::size_t>(std::find(c.points.begin(), c.points.end(), p) - c.points.begin());
  };
  for (std::size_t k = 0; k < C; ++k) {
    const std::size_t first = a.rows.size();
    for (std::size_t l = 0; l < c.ladders.size(); ++l) {
      const ConvergenceLadder& ladder = c.ladders[l];
      const PointData& ref = data[pointOf(l, ladder.reference)][k];
      const Interval refCi = meanConfidenceInterval(ref.nu);
      const std::vector<double> refCurve = meanCurve(ref.delta);
      for (double v : ladder.values) {
        const PointData& d = data[pointOf(l, v)][k];
        ConvergenceRow r;
        r.setting = ladder.name;
        r.value = v;
        r.csa = spec.test.csa[k];
        r.reference = v == ladder.reference;
        r.own = v == own[l];
        r.tests = d.tests;
        r.liquefied = d.liquefied;
        r.censored = d.censored;
        r.failed = d.failed;
        r.wallSeconds = mean(d.wall);
        r.particleSteps = mean(d.cost);
        const Interval ci = meanConfidenceInterval(d.nu);
        r.nuMean = mean(d.nu);
        r.nuLo = ci.lo;
        r.nuHi = ci.hi;
        // The biases are paired, sample by sample over the samples both settings have: the same samples
        // run at every setting, so their scatter cancels (and a partial store compares like with like).
        const double refMean = mean(ref.nu);
        const Paired nu = paired(d.nuOf, ref.nuOf);
        r.nuBias = nu.bias;
        r.pairs = nu.pairs;
        r.nuPairedLo = nu.lo;
        r.nuPairedHi = nu.hi;
        const auto [lo, hi] = welch(d.nu, ref.nu);
        r.nuBiasLo = lo / refMean;
        r.nuBiasHi = hi / refMean;
        r.insideReferenceInterval = r.nuMean >= refCi.lo && r.nuMean <= refCi.hi;
        if (d.censored > 0 || ref.censored > 0) {
          // Censored tests are the long ones: a mean without them is biased low, so no bias is claimed.
          r.nuBias = r.nuBiasLo = r.nuBiasHi = r.nuPairedLo = r.nuPairedHi = kNaN;
          r.insideReferenceInterval = false;
        }
        const Paired csr = paired(d.csrOf, ref.csrOf), theta = paired(d.thetaOf, ref.thetaOf);
        r.csrBias = csr.bias;
        r.csrPairedLo = csr.lo;
        r.csrPairedHi = csr.hi;
        r.thetaBias = theta.bias;
        r.thetaPairedLo = theta.lo;
        r.thetaPairedHi = theta.hi;
        const Summary refSummary = summarize(ref.nu);
        const double refSe = refSummary.n > 1 ? refSummary.sd / std::sqrt(static_cast<double>(refSummary.n)) / refMean : kNaN;
        r.tolerance = std::isfinite(refSe) ? std::max(0.05, refSe) : 0.05;
        r.acceptable = std::abs(r.nuBias) <= r.tolerance && std::abs(r.csrBias) <= r.tolerance &&
                       std::abs(r.thetaBias) <= r.tolerance;  // false for a NaN bias
        const std::vector<double> curve = meanCurve(d.delta);
        const std::size_t n = std::min(curve.size(), refCurve.size());
        double sq = 0;
        for (std::size_t q = 0; q < n; ++q) sq += (curve[q] - refCurve[q]) * (curve[q] - refCurve[q]);
        r.deltaRms = n ? std::sqrt(sq / static_cast<double>(n)) : kNaN;
        a.rows.push_back(r);
      }
    }
    // Pareto front over (wall time, |bias|) of this CSA's settings; a reference's bias is 0 by
    // definition, not measured, so references take no part.
    for (std::size_t i = first; i < a.rows.size(); ++i) {
      ConvergenceRow& r = a.rows[i];
      if (!std::isfinite(r.nuBias) || r.reference) continue;
      r.pareto = true;
      for (std::size_t j = first; j < a.rows.size(); ++j) {
        const ConvergenceRow& o = a.rows[j];
        if (j == i || !std::isfinite(o.nuBias) || o.reference) continue;
        const bool noWorse = o.wallSeconds <= r.wallSeconds && std::abs(o.nuBias) <= std::abs(r.nuBias);
        const bool better = o.wallSeconds < r.wallSeconds || std::abs(o.nuBias) < std::abs(r.nuBias);
        if (noWorse && better) r.pareto = false;
      }
    }
    // The Monte Carlo error at the campaign's own setting.
    const PointData& base = data[0][k];
    MonteCarloError m;
    const Summary s = summarize(base.nu);
    m.cov = s.n > 1 ? s.cov : kNaN;
    for (std::size_t n = 2; n <= base.nu.size(); ++n) {
      m.realizations.push_back(static_cast<int>(n));
      m.standardError.push_back(s.sd / std::sqrt(static_cast<double>(n)));
      m.relative.push_back(s.sd / std::sqrt(static_cast<double>(n)) / s.mean);
    }
    if (base.nu.size() >= 2) {
      const BootstrapInterval b = bootstrapInterval(base.nu, [](const std::vector<double>& v) { return mean(v); }, 2000,
                                                    0.95, spec.seed);
      m.bootstrapLo = b.lo;
      m.bootstrapHi = b.hi;
    } else {
      m.bootstrapLo = m.bootstrapHi = kNaN;
    }
    m.realizationsFor5Percent = std::isfinite(m.cov) ? (m.cov / 0.05) * (m.cov / 0.05) : kNaN;
    a.monteCarlo.push_back(m);
  }
  return a;
}

ResultTable convergenceTable(const ConvergenceAnalysis& a) {
  ResultTable t{"convergence",
                "one row per (setting value, CSA): wall time per realization and the ensemble mean's error against "
                "the ladder's most accurate value; setting index into kConvergenceSettingNames",
                {}, {}, {}};
  for (auto [c, u] : std::vector<std::pair<const char*, const char*>>{
           {"setting", "-"}, {"value", "-"}, {"csa_percent", "%"}, {"reference", "-"}, {"own", "-"},
           {"tests", "-"}, {"liquefied", "-"}, {"censored", "-"}, {"failed", "-"}, {"wall_s", "s"},
           {"particle_steps", "-"}, {"nu_mean", "cycles"}, {"nu_ci_lo", "cycles"}, {"nu_ci_hi", "cycles"},
           {"nu_bias", "-"}, {"nu_bias_lo", "-"}, {"nu_bias_hi", "-"}, {"pairs", "-"}, {"nu_bias_paired_lo", "-"},
           {"nu_bias_paired_hi", "-"}, {"inside_reference_ci", "-"}, {"csr_bias", "-"}, {"csr_bias_paired_lo", "-"},
           {"csr_bias_paired_hi", "-"}, {"theta_bias", "-"}, {"theta_bias_paired_lo", "-"},
           {"theta_bias_paired_hi", "-"}, {"delta_rms", "-"}, {"tolerance", "-"}, {"acceptable", "-"},
           {"pareto", "-"}})
    t.addColumn(c, u);
  for (const ConvergenceRow& r : a.rows) {
    const auto index = std::find(kConvergenceSettingNames.begin(), kConvergenceSettingNames.end(), r.setting) -
                       kConvergenceSettingNames.begin();
    t.rows.push_back({double(index), r.value, 100 * r.csa, double(r.reference), double(r.own), double(r.tests),
                      double(r.liquefied), double(r.censored), double(r.failed), r.wallSeconds, r.particleSteps,
                      r.nuMean, r.nuLo, r.nuHi, r.nuBias, r.nuBiasLo, r.nuBiasHi, double(r.pairs), r.nuPairedLo,
                      r.nuPairedHi, double(r.insideReferenceInterval), r.csrBias, r.csrPairedLo, r.csrPairedHi,
                      r.thetaBias, r.thetaPairedLo, r.thetaPairedHi, r.deltaRms, r.tolerance, double(r.acceptable),
                      double(r.pareto)});
  }
  return t;
}

std::string convergenceReportText(const ConvergenceAnalysis& a) {
  std::ostringstream o;
  for (std::size_t k = 0; k < a.csa.size(); ++k) {
    o << "Error against run time at CSA " << num(100 * a.csa[k]) << " % (bias of mean N_U against the ladder's most "
      << "accurate setting, with its paired 95 % interval over the common samples; ok: N_U, CSR and θ biases within "
      << "the tolerance; * Pareto front, R reference, = the campaign's own)\n";
    o << "  setting                  value      wall [s]  Gps   liq/cens/fail  N_U mean  95 % CI        bias     paired interval     "
         "CSR bias  θ bias   δ rms  ok\n";
    for (const ConvergenceRow& r : a.rows) {
      if (r.csa != a.csa[k]) continue;
      char line[360];
      std::snprintf(line, sizeof line, "  %-23s  %-9s  %-8s  %-4s  %-13s  %-8s  %-13s  %-7s  %-18s  %-8s  %-7s  %-5s  %-3s %s%s%s\n",
                    r.setting.c_str(), num(r.value).c_str(), num(r.wallSeconds).c_str(), num(1e-9 * r.particleSteps, 2).c_str(),
                    (std::to_string(r.liquefied) + "/" + std::to_string(r.censored) + "/" + std::to_string(r.failed)).c_str(),
                    num(r.nuMean).c_str(), range(num(r.nuLo), num(r.nuHi)).c_str(), pct(r.nuBias).c_str(),
                    range(pct(r.nuPairedLo), pct(r.nuPairedHi)).c_str(), pct(r.csrBias).c_str(), pct(r.thetaBias).c_str(),
                    num(r.deltaRms, 2).c_str(), r.reference ? "" : (r.acceptable ? "yes" : "no"), r.pareto ? "*" : "",
                    r.reference ? "R" : "", r.own ? "=" : "");
      o << line;
    }
    const MonteCarloError& m = a.monteCarlo[k];
    o << "  Monte Carlo error of mean N_U at the campaign's own settings: COV of N_U " << num(m.cov, 2)
      << "; standard error";
    for (std::size_t i = 0; i < m.realizations.size(); ++i)
      if (m.realizations[i] == 2 || m.realizations[i] == 4 || i + 1 == m.realizations.size())
        o << " " << pct(m.relative[i]) << " at n = " << m.realizations[i];
    o << "; bootstrap 95 % interval of the mean " << range(num(m.bootstrapLo), num(m.bootstrapHi))
      << "; a 5 % standard error needs about " << num(std::ceil(m.realizationsFor5Percent), 3) << " realizations\n\n";
  }
  return o.str();
}

std::vector<std::string> writeConvergenceReport(const ConvergenceAnalysis& a, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(dir) / "plots");
  std::vector<std::string> files;
  const auto write = [&](const std::string& name, const std::string& text) {
    const fs::path p = fs::path(dir) / name;
    std::ofstream f(p);
    f << text;
    if (!f) throw Error(ErrorKind::Runtime, "cannot write " + p.string());
    files.push_back(p.string());
  };
  write("convergence.csv", toCsv(convergenceTable(a)));
  ResultTable mc{"monte_carlo_error", "standard error of mean N_U against the number of realizations", {}, {}, {}};
  for (const char* c : {"csa_percent", "realizations", "standard_error", "relative"}) mc.addColumn(c, "-");
  for (std::size_t k = 0; k < a.csa.size(); ++k)
    for (std::size_t i = 0; i < a.monteCarlo[k].realizations.size(); ++i)
      mc.rows.push_back({100 * a.csa[k], double(a.monteCarlo[k].realizations[i]), a.monteCarlo[k].standardError[i],
                         a.monteCarlo[k].relative[i]});
  write("monte_carlo_error.csv", toCsv(mc));
  std::ostringstream md;
  md << "# Error against run time\n\n```\n" << convergenceReportText(a) << "```\n\n";
  for (std::size_t k = 0; k < a.csa.size(); ++k) {
    Plot p;
    p.title = "Error against run time, CSA " + num(100 * a.csa[k]) + " %";
    p.xlabel = "wall time of one realization [s]";
    p.ylabel = "|bias of mean N_U| against the most accurate setting [%]";
    p.logx = p.logy = true;
    p.legend = "top right";
    PlotSeries all{"settings", {}, {}, {}, {}, {}, PlotStyle::Points}, front{"Pareto front", {}, {}, {}, {}, {}, PlotStyle::LinesPoints};
    std::vector<std::pair<double, double>> frontPoints;
    for (const ConvergenceRow& r : a.rows) {
      if (r.csa != a.csa[k] || !std::isfinite(r.nuBias) || r.reference) continue;  // the reference's bias is 0
      const double y = std::max(100 * std::abs(r.nuBias), 0.1);  // a log axis: 0.1 % stands for "below 0.1 %"
      all.x.push_back(r.wallSeconds);
      all.y.push_back(y);
      all.pointLabels.push_back(r.setting + " " + num(r.value));
      if (r.pareto) frontPoints.emplace_back(r.wallSeconds, y);
    }
    std::sort(frontPoints.begin(), frontPoints.end());
    for (const auto& [x, y] : frontPoints) {
      front.x.push_back(x);
      front.y.push_back(y);
    }
    if (all.x.empty()) continue;
    p.series = {all};
    if (!front.x.empty()) p.series.push_back(front);
    const std::string stem = "error_vs_time_csa" + num(100 * a.csa[k]);
    const PlotFiles out = writePlot(p, (fs::path(dir) / "plots").string(), stem);
    files.insert(files.end(), out.files.begin(), out.files.end());
    if (out.rendered) md << "![" << stem << "](plots/" << stem << ".png)\n\n";
  }
  write("report.md", md.str());
  return files;
}

}  // namespace sgf
