#include "AnalysisReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "DegradationModel.h"
#include "Error.h"
#include "Gnuplot.h"
#include "NumberText.h"

namespace sgf {

namespace {

std::string num(double x, int digits = 3) { return significantOrDash(x, digits); }

std::string range(double lo, double hi, int digits = 3) {
  if (!std::isfinite(lo)) return "–";
  return num(lo, digits) + "–" + num(hi, digits);
}

std::string percent(double csa) { return num(100 * csa, 3); }

// A table rendered either as aligned text or as Markdown, from the same cells.
struct TextTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> notes;

  static std::size_t width(const std::string& s) {
    std::size_t w = 0;
    for (unsigned char c : s) w += (c & 0xC0) != 0x80;  // UTF-8 code points, for θ and –
    return w;
  }

  std::string text() const {
    std::vector<std::size_t> w(header.size(), 0);
    for (std::size_t c = 0; c < header.size(); ++c) w[c] = width(header[c]);
    for (const auto& r : rows)
      for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], width(r[c]));
    std::ostringstream o;
    o << title << "\n";
    auto line = [&](const std::vector<std::string>& cells) {
      o << " ";
      for (std::size_t c = 0; c < cells.size(); ++c) o << " " << cells[c] << std::string(w[c] - width(cells[c]) + 1, ' ');
      o << "\n";
    };
    line(header);
    for (const auto& r : rows) line(r);
    for (const auto& n : notes) o << "  " << n << "\n";
    return o.str();
  }

  std::string markdown() const {
    std::ostringstream o;
    o << "### " << title << "\n\n|";
    for (const auto& h : header) o << " " << h << " |";
    o << "\n|";
    for (std::size_t c = 0; c < header.size(); ++c) o << (c ? "---:|" : "---|");
    o << "\n";
    for (const auto& r : rows) {
      o << "|";
      for (const auto& cell : r) o << " " << cell << " |";
      o << "\n";
    }
    if (!notes.empty()) o << "\n";
    for (const auto& n : notes) o << n << "\n";
    return o.str() + "\n";
  }
};

const NormalityTest& sw(const CellStatistics& c, bool log) {
  return log ? c.normality.log.shapiroWilk : c.normality.raw.shapiroWilk;
}

std::string pValueText(const CellStatistics& c, bool log) {
  if (log && !c.normality.logApplicable) return "–";
  const NormalityTest& t = sw(c, log);
  return t.valid ? num(t.pValue, 2) : "–";
}

std::vector<TextTable> tables(const CampaignAnalysis& a) {
  std::vector<TextTable> out;
  {
    TextTable t{"Samples per COV level (the paper's Table 3)",
                {"COV", "COV_t", "COV_t by number", "COV_t of targets", "samples", "Cu", "Cu by number", "fines [%]",
                 "N mean", "d50 [mm]", "e0 mean", "μ at e0 [°]"},
                {},
                {"COV_t: mean over sieves of the COV of the generated percent finer (by mass; sieves at 0 or 100 % "
                 "left out); 'of targets': of the perturbed curves the samples follow, without the finite-N scatter."}};
    for (const SampleCell& s : a.samples) {
      std::string n = std::to_string(s.samples);
      if (s.failed) n += " (" + std::to_string(s.failed) + " failed)";
      if (s.pending) n += " (" + std::to_string(s.pending) + " pending)";
      if (s.notNeeded) n += " (stopped at " + std::to_string(s.stoppedAt) + " by the standard-error rule)";
      // Identical curves (COV 0) give a COV of round-off: print it as the 0 it is.
      const auto cov = [](double x) { return num(std::abs(x) < 1e-12 ? 0.0 : x); };
      t.rows.push_back({num(s.cov), cov(s.covT), cov(s.covTNumber), cov(s.covTTarget), n, range(s.cuMin, s.cuMax),
                        range(s.cuNumberMin, s.cuNumberMax), range(s.finesMin, s.finesMax, 2),
                        num(s.particlesMean, 4), num(1e3 * s.d50Mean), num(s.voidRatioMean, 4),
                        num(s.frictionAtTargetMean, 2)});
    }
    out.push_back(t);
  }
  {
    TextTable t{"N_U per COV level and CSA (the paper's Table 4)",
                {"COV", "CSA [%]", "liq/cens/fail", "N_U mean", "95 % CI", "COV", "range", "KM median", "skew",
                 "SW p", "SW p (log)", "CSR mean"},
                {},
                {}};
    int cellsTested = 0, rejectedRaw = 0, rejectedLog = 0, heavyCensoring = 0;
    for (const NuCell& n : a.nu) {
      const Summary& s = n.nu.summary;
      t.rows.push_back({num(n.cov), percent(n.csa),
                        std::to_string(n.liquefied) + "/" + std::to_string(n.censored) + "/" + std::to_string(n.failed),
                        s.n ? num(s.mean) : "–", range(n.nu.meanInterval.lo, n.nu.meanInterval.hi),
                        s.n > 1 ? num(s.cov, 2) : "–", s.n ? range(s.min, s.max) : "–",
                        n.km.n ? (n.km.medianReached ? num(n.km.median) : "> " + num(n.censoredCap)) : "–",
                        s.n > 2 ? num(s.skewness, 2) : "–", pValueText(n.nu, false), pValueText(n.nu, true),
                        n.csr.summary.n ? num(n.csr.summary.mean) : "–"});
      if (sw(n.nu, false).valid) {
        ++cellsTested;
        rejectedRaw += sw(n.nu, false).pValue < 0.05;
        rejectedLog += n.nu.normality.logApplicable && sw(n.nu, true).valid && sw(n.nu, true).pValue < 0.05;
      }
      heavyCensoring += n.censored > 0 && n.censored * 5 >= n.tests;
    }
    t.notes.push_back("N_U: cycles to " + std::string(a.nuCriterion == "p_ratio" ? "p ≤ 0.05·p0" : "δ ≤ δ_f") +
                      ", interpolated between cycles, over the liquefied tests only; CI: 95 % interval of the mean (log-normal, Cox), never below zero; KM "
                      "median: Kaplan–Meier, counting censored tests as surviving their last cycle.");
    t.notes.push_back("SW p: Shapiro–Wilk p-value of N_U and of ln N_U (H0: normal; small p rejects it).");
    if (cellsTested)
      t.notes.push_back("Normality of N_U rejected at 5 % in " + std::to_string(rejectedRaw) + " of " +
                        std::to_string(cellsTested) + " cells (log-normality in " + std::to_string(rejectedLog) +
                        ").");
    if (heavyCensoring)
      t.notes.push_back(std::to_string(heavyCensoring) +
                        " cell(s) have ≥ 20 % censored tests: their mean over the liquefied tests is biased low; "
                        "read the KM median, or raise test.max_cycles.");
    out.push_back(t);
  }
  {
    TextTable t{"θ of the Allotey–El Naggar degradation per COV level and CSA (the paper's Table 5)",
                {"COV", "CSA [%]", "θ mean", "COV", "range", "fits used", "not ident.", "< 3 cycles", "rms misfit",
                 "SW p (log)"},
                {},
                {"θ fitted to δ_N, N ≥ 2, of every liquefied test (δ_1 ≡ 1 is the normalisation); 'not ident.': "
                 "standard error of ln θ above 1 (θ known to worse than a factor e)."}};
    for (const ThetaCell& c : a.theta) {
      const Summary& s = c.theta.summary;
      t.rows.push_back({num(c.cov), percent(c.csa), s.n ? num(s.mean) : "–", s.n > 1 ? num(s.cov, 2) : "–",
                        s.n ? range(s.min, s.max) : "–", std::to_string(s.n), std::to_string(c.notIdentifiable),
                        std::to_string(c.tooFewCycles), num(c.residualMean, 2), pValueText(c.theta, true)});
    }
    if (a.options.idriss) {
      t.header.push_back("Idriss t");
      for (std::size_t i = 0; i < a.theta.size(); ++i)
        t.rows[i].push_back(a.theta[i].idrissT.summary.n ? num(a.theta[i].idrissT.summary.mean) : "–");
    }
    out.push_back(t);
  }
  {
    TextTable t{"Fatigue line CSR = S1 − k_s·log10(N_U) per COV level",
                {"COV", "k_s (means)", "S1 (means)", "R²", "k_s ensemble", "COV", "S1 ensemble", "COV", "lines",
                 "SW p k_s"},
                {},
                {"(means): fitted on the CSAs' mean N_U and CSR, ± 95 % half-width (the paper's deterministic way; "
                 "paper at 100 kPa: 0.286, 1.049; 200 kPa: 0.313, 1.093).",
                 "ensemble: one line per realization over its liquefied CSAs (at least two); 'lines': fitted / not."}};
    for (const FatigueCell& f : a.fatigue) {
      const bool ok = f.onMeans.points >= 2;
      auto pm = [](double v, double hw) { return std::isfinite(hw) ? num(v) + " ± " + num(hw, 2) : num(v); };
      t.rows.push_back({num(f.cov), ok ? pm(f.onMeans.ks, f.onMeans.ksHalfWidth) : "–",
                        ok ? pm(f.onMeans.s1, f.onMeans.s1HalfWidth) : "–", ok ? num(f.onMeans.rSquared, 3) : "–",
                        f.ks.summary.n ? num(f.ks.summary.mean) : "–",
                        f.ks.summary.n > 1 ? num(f.ks.summary.cov, 2) : "–",
                        f.s1.summary.n ? num(f.s1.summary.mean) : "–",
                        f.s1.summary.n > 1 ? num(f.s1.summary.cov, 2) : "–",
                        std::to_string(f.realizationsFitted) + "/" + std::to_string(f.realizationsUnfitted),
                        pValueText(f.ks, false)});
    }
    out.push_back(t);
  }
  return out;
}

std::string headline(const CampaignAnalysis& a) {
  std::ostringstream o;
  o << "campaign " << a.campaignName << ": " << a.tasksDone << " of " << a.tasks << " realizations done";
  if (a.tasksFailed) o << ", " << a.tasksFailed << " failed";
  if (a.tasksPending) o << ", " << a.tasksPending << " pending (a partial analysis)";
  if (a.tasksNotNeeded) o << ", " << a.tasksNotNeeded << " not needed (sample.target_standard_error)";
  o << "; " << a.tests.size() << " tests; σ0 " << num(a.sigma0 / 1e3) << " kPa\n";
  return o.str();
}

void writeFile(const std::filesystem::path& path, const std::string& text, ReportFiles& files) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) throw Error(ErrorKind::Runtime, "cannot write " + path.string());
  files.files.push_back(path.string());
}

// ---- plots -------------------------------------------------------------------------------------------

std::string covLabel(double cov) { return "COV " + num(cov); }

Plot csrNuPlot(const CampaignAnalysis& a) {
  Plot p;
  p.title = "Fatigue curves: CSR against N_U";
  p.xlabel = "cycles to liquefaction N_U";
  p.ylabel = "cyclic stress ratio CSR = q_{max,1}/σ_0";
  p.logx = true;
  p.legend = "bottom left";
  for (std::size_t l = 0; l < a.cov.size(); ++l) {
    PlotSeries points{covLabel(a.cov[l]), {}, {}, {}, {}, {}, PlotStyle::Points};
    double lo = INFINITY, hi = 0;
    for (const AnalyzedTest& t : a.tests)
      if (t.covIndex == l && t.outcome == TestOutcome::Liquefied && t.nu > 0) {
        points.x.push_back(t.nu);
        points.y.push_back(t.csr);
        lo = std::min(lo, t.nu);
        hi = std::max(hi, t.nu);
      }
    if (points.x.empty()) continue;
    p.series.push_back(points);
    const FatigueLine& f = a.fatigue[l].onMeans;
    if (f.points >= 2) {
      PlotSeries line{"fit on means, " + covLabel(a.cov[l]) + ": k_s " + num(f.ks) + ", S1 " + num(f.s1), {}, {}, {}, {}, {},
                      PlotStyle::Lines};
      for (int k = 0; k <= 20; ++k) {
        const double x = lo * std::pow(hi / lo, k / 20.0);
        line.x.push_back(x);
        line.y.push_back(f.s1 - f.ks * std::log10(x));
      }
      p.series.push_back(line);
    }
  }
  return p;
}

Plot nuAgainstCovT(const CampaignAnalysis& a) {
  Plot p;
  p.title = "N_U against COV_t (mean ± sd of the liquefied tests)";
  p.xlabel = "COV_t of the generated gradings";
  p.ylabel = "N_U [cycles]";
  p.logy = true;
  const std::size_t C = a.csa.size();
  for (std::size_t c = 0; c < C; ++c) {
    PlotSeries s{"CSA " + percent(a.csa[c]) + " %", {}, {}, {}, {}, {}, PlotStyle::LinesPoints};
    std::vector<std::size_t> levels;
    for (std::size_t l = 0; l < a.cov.size(); ++l)
      if (a.nu[l * C + c].nu.summary.n && std::isfinite(a.nu[l * C + c].covT)) levels.push_back(l);
    // COV_t is not monotonic in COV at small N (the finite-N scatter dominates): join the points in x order.
    std::sort(levels.begin(), levels.end(), [&](std::size_t i, std::size_t j) { return a.nu[i * C + c].covT < a.nu[j * C + c].covT; });
    for (std::size_t l : levels) {
      const NuCell& n = a.nu[l * C + c];
      s.x.push_back(n.covT);
      s.y.push_back(n.nu.summary.mean);
      s.yerr.push_back(n.nu.summary.n > 1 ? n.nu.summary.sd : 0);
      s.pointLabels.push_back(covLabel(n.cov));
    }
    if (!s.x.empty()) p.series.push_back(s);
  }
  return p;
}

Plot deltaCurves(const CampaignAnalysis& a, std::size_t cov) {
  Plot p;
  p.title = "Degradation δ_N = q_{max,N}/q_{max,1} with the fitted θ (" + covLabel(a.cov[cov]) + ")";
  p.xlabel = "cycle N";
  p.ylabel = "δ_N";
  p.ymin = 0;
  p.ymax = 1.05;
  p.xmin = 1;  // cycles count from 1: the axis starts where the data do
  const std::size_t C = a.csa.size();
  // Two realizations per CSA while the legend stays readable; one each for a long amplitude list, with
  // the legend beside the plot and a log axis when the amplitudes' N_U span more than a decade.
  const int perCsa = C > 3 ? 1 : 2;
  if (C > 3) p.legend = "outside right top";
  double shortest = INFINITY, longest = 0;
  for (std::size_t c = 0; c < C; ++c) {
    int shown = 0;
    for (const AnalyzedTest& t : a.tests) {
      if (t.covIndex != cov || t.csaIndex != c || t.outcome != TestOutcome::Liquefied || !t.thetaFitted) continue;
      if (shown++ == perCsa) break;
      shortest = std::min(shortest, t.nu);
      longest = std::max(longest, static_cast<double>(t.delta.size()));
      PlotSeries d{"CSA " + percent(t.csa) + " %, realization " + std::to_string(t.realization), {}, {}, {}, {}, {},
                   PlotStyle::Points};
      for (std::size_t k = 0; k < t.delta.size(); ++k) {
        d.x.push_back(static_cast<double>(k + 1));
        d.y.push_back(t.delta[k]);
      }
      PlotSeries m{"θ = " + num(t.theta.theta, 2) + (t.theta.identifiable ? "" : " (not identifiable)"), {}, {}, {}, {}, {},
                   PlotStyle::Lines};
      const double last = static_cast<double>(t.delta.size());
      for (int k = 0; k <= 100; ++k) {
        const double n = 1 + (last - 1) * k / 100.0;
        m.x.push_back(n);
        m.y.push_back(alloteyElNaggarDelta(n / t.nu, t.theta.theta, a.options.deltaFailure));
      }
      p.series.push_back(d);
      p.series.push_back(m);
    }
  }
  p.logx = longest > 10 * shortest;
  return p;
}

Plot histogramPlot(const std::string& title, const std::string& xlabel,
                   const std::vector<std::pair<std::string, std::vector<double>>>& samples) {
  Plot p;
  p.title = title;
  p.xlabel = xlabel;
  p.ylabel = "tests";
  // One common set of bins, so the series' boxes line up.
  std::vector<double> all;
  for (const auto& s : samples) all.insert(all.end(), s.second.begin(), s.second.end());
  if (all.size() < 2) return p;
  const Histogram common = histogram(all);
  HistogramOptions o;
  o.rule = BinRule::Explicit;
  o.bins = static_cast<int>(common.bins());
  o.lo = common.edges.front();
  o.hi = common.edges.back();
  if (!(*o.hi > *o.lo)) return p;
  const std::size_t count = samples.size();
  for (std::size_t i = 0; i < count; ++i) {
    if (samples[i].second.empty()) continue;
    PlotSeries s = histogramSeries(histogram(samples[i].second, o), samples[i].first + " (n = " +
                                                                        std::to_string(samples[i].second.size()) + ")");
    // Side by side within each bin rather than on top of each other.
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double w = s.width.empty() ? common.width(k) : s.width[k];
      s.x[k] += (static_cast<double>(i) - (static_cast<double>(count) - 1) / 2) * w / static_cast<double>(count);
      if (!s.width.empty()) s.width[k] = w / static_cast<double>(count);
    }
    if (s.width.empty()) s.width.assign(s.x.size(), common.width(0) / static_cast<double>(count));
    p.series.push_back(s);
  }
  p.extra.push_back("set style fill solid 0.6 border -1");
  return p;
}

}  // namespace

std::string reportText(const CampaignAnalysis& a) {
  std::string s = headline(a);
  for (const TextTable& t : tables(a)) s += "\n" + t.text();
  return s;
}

ReportFiles writeReport(const CampaignAnalysis& a, const std::string& dir) {
  namespace fs = std::filesystem;
  ReportFiles files;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "plots", ec);
  if (ec) throw Error(ErrorKind::Runtime, "cannot create " + dir + "/plots: " + ec.message());
  for (const ResultTable& t : analysisTables(a)) writeFile(fs::path(dir) / (t.name + ".csv"), toCsv(t), files);

  // Plots.
  std::vector<std::pair<std::string, Plot>> plots;
  plots.emplace_back("csr_nu", csrNuPlot(a));
  plots.emplace_back("nu_vs_cov_t", nuAgainstCovT(a));
  if (!a.cov.empty()) plots.emplace_back("delta_curves", deltaCurves(a, 0));
  const std::size_t C = a.csa.size();
  // Per CSA, the COV levels side by side on common bins: how the spread of N_U grows with COV.
  for (std::size_t c = 0; c < C; ++c) {
    std::vector<std::pair<std::string, std::vector<double>>> samples;
    for (std::size_t l = 0; l < a.cov.size(); ++l) samples.emplace_back(covLabel(a.cov[l]), a.nu[l * C + c].nu.values);
    plots.emplace_back("nu_histogram_csa" + percent(a.csa[c]),
                       histogramPlot("N_U of the liquefied tests at CSA " + percent(a.csa[c]) + " %", "N_U [cycles]",
                                     samples));
  }
  {
    std::vector<std::pair<std::string, std::vector<double>>> samples;
    for (std::size_t c = 0; c < C; ++c) {
      std::vector<double> v;
      for (std::size_t l = 0; l < a.cov.size(); ++l) {
        const auto& x = a.theta[l * C + c].theta.values;
        v.insert(v.end(), x.begin(), x.end());
      }
      samples.emplace_back("CSA " + percent(a.csa[c]) + " %", v);
    }
    plots.emplace_back("theta_histogram", histogramPlot("θ of the identifiable fits, all COV levels", "θ", samples));
  }
  {
    std::vector<std::pair<std::string, std::vector<double>>> samples;
    for (const FatigueCell& f : a.fatigue) samples.emplace_back(covLabel(f.cov), f.ks.values);
    plots.emplace_back("ks_histogram", histogramPlot("k_s of the per-realization fatigue lines", "k_s", samples));
  }
  std::vector<std::string> images;
  for (const auto& [stem, plot] : plots) {
    if (plot.series.empty()) {
      files.notes.push_back(stem + ": no data to plot");
      continue;
    }
    const PlotFiles out = writePlot(plot, (fs::path(dir) / "plots").string(), stem);
    files.files.insert(files.files.end(), out.files.begin(), out.files.end());
    if (out.rendered)
      images.push_back(stem);
    else if (!out.message.empty())
      files.notes.push_back(stem + ": " + out.message);
  }

  std::ostringstream md;
  md << "# Analysis of campaign " << a.campaignName << "\n\n" << headline(a) << "\n";
  for (const TextTable& t : tables(a)) md << t.markdown();
  md << "## Plots\n\n";
  for (const std::string& stem : images) md << "![" << stem << "](plots/" << stem << ".png)\n\n";
  md << "## Files\n\nEvery table above is also a CSV file here (all columns, full precision); `ensemble.csv` has "
        "one row per realization (k_s, S1, δ_f, θ and N_U per CSA) for downstream Monte Carlo, e.g. "
        "`sgf-mc seismic`.\n";
  writeFile(fs::path(dir) / "report.md", md.str(), files);
  return files;
}

}  // namespace sgf
