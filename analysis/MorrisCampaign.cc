#include "MorrisCampaign.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "Error.h"
#include "Gnuplot.h"
#include "NumberText.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string percentName(double csa) { return significant(100 * csa, 6); }

std::string num(double x, int digits = 3) { return significantOrDash(x, digits); }
}  // namespace

MorrisDesign morrisDesignOf(const CampaignSpec& spec) {
  std::vector<MorrisParameter> parameters;
  for (const PointParameter& p : spec.morris.parameters) parameters.push_back({p.name, p.lo, p.hi, p.logScale});
  MorrisSettings s;
  s.trajectories = static_cast<int>(spec.morris.trajectories);
  s.levels = static_cast<int>(spec.morris.levels);
  s.seed = spec.seed;
  s.selection = spec.morris.campolongo ? TrajectorySelection::Campolongo : TrajectorySelection::Random;
  s.candidates = static_cast<int>(spec.morris.candidates);
  return MorrisDesign(parameters, s);
}

MorrisCampaignAnalysis analyzeMorrisCampaign(const StoreReader& store, const CampaignSpec& spec) {
  if (spec.type != CampaignType::Morris) throw Error(ErrorKind::BadInput, "not a Morris campaign's store");
  const MorrisDesign design = morrisDesignOf(spec);
  const std::size_t P = design.points().size(), S = spec.seedsPerPoint(), C = spec.test.csa.size();
  const std::vector<TaskStatus> status = store.statuses();
  const std::vector<RealizationResult> results = store.realizations();
  MorrisCampaignAnalysis a;
  for (const PointParameter& p : spec.morris.parameters) a.parameters.push_back(p.name);
  a.points = static_cast<int>(P);
  for (std::size_t c = 0; c < C; ++c) {
    const std::string pc = percentName(spec.test.csa[c]);
    a.outputs.push_back({"N_U at " + pc + " %", "nu_csa" + pc, std::vector<double>(P, kNaN)});
    a.outputs.push_back({"log10 N_U at " + pc + " %", "log10_nu_csa" + pc, std::vector<double>(P, kNaN)});
    a.outputs.push_back({"CSR at " + pc + " %", "csr_csa" + pc, std::vector<double>(P, kNaN)});
  }
  for (std::size_t i = 0; i < P; ++i) {
    bool complete = true;
    std::vector<double> nu(C, 0), lognu(C, 0), csr(C, 0);
    std::vector<bool> nuOk(C, true), csrOk(C, true);
    for (std::size_t s = 0; s < S; ++s) {
      const std::size_t t = i * S + s;
      if (t >= status.size() || status[t] != TaskStatus::Done) {
        complete = false;
        continue;
      }
      if (!results[t].parameters.empty() && results[t].parameters != design.points()[i].value)
        throw Error(ErrorKind::BadInput, "task " + std::to_string(t) +
                                             " ran at another point than this sgf-mc's design of the campaign "
                                             "(a different version made the store?)");
      for (std::size_t c = 0; c < C; ++c) {
        if (c >= results[t].tests.size()) {
          nuOk[c] = csrOk[c] = false;
          ++a.testsFailed;
          continue;
        }
        const TestRecord& rec = results[t].tests[c];
        const TestNu n = testNu(rec, spec.test.nuCriterion);
        if (n.outcome == TestOutcome::Failed) {
          ++a.testsFailed;
          nuOk[c] = csrOk[c] = false;
          continue;
        }
        csr[c] += rec.result.csr / static_cast<double>(S);
        if (!n.liquefied()) {
          ++a.testsCensored;
          nuOk[c] = false;
          continue;
        }
        nu[c] += n.cycles / static_cast<double>(S);
        lognu[c] += std::log10(n.cycles) / static_cast<double>(S);
      }
    }
    if (!complete) continue;
    ++a.pointsComplete;
    for (std::size_t c = 0; c < C; ++c) {
      if (nuOk[c]) {
        a.outputs[3 * c].values[i] = nu[c];
        a.outputs[3 * c + 1].values[i] = lognu[c];
      }
      if (csrOk[c]) a.outputs[3 * c + 2].values[i] = csr[c];
    }
  }
  std::vector<std::vector<double>> byPoint(P, std::vector<double>(a.outputs.size(), kNaN));
  for (std::size_t k = 0; k < a.outputs.size(); ++k)
    for (std::size_t i = 0; i < P; ++i) byPoint[i][k] = a.outputs[k].values[i];
  MorrisAnalysisSettings settings;
  settings.seed = spec.seed;
  const MorrisAnalysis m(design, byPoint, settings);
  for (int k = 0; k < m.outputCount(); ++k) {
    std::vector<MorrisEffects> row;
    for (int p = 0; p < m.parameterCount(); ++p) row.push_back(m.effects(k, p));
    a.effects.push_back(row);
    a.ranking.push_back(m.ranking(k));
  }
  return a;
}

ResultTable morrisTable(const MorrisCampaignAnalysis& a) {
  ResultTable t{"morris_effects",
                "one row per (output, parameter): elementary effects per normalised range of the parameter (per "
                "ln(hi/lo) when log-scaled); output index into the report's list",
                {}, {}, {}};
  for (const char* c : {"output", "parameter", "mu", "mu_star", "sigma", "mu_star_conf", "mu_star_lo", "mu_star_hi",
                        "used", "lost", "rank"})
    t.addColumn(c, "-");
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    std::vector<int> rankOf(a.parameters.size(), 0);
    for (std::size_t r = 0; r < a.ranking[k].size(); ++r) rankOf[static_cast<std::size_t>(a.ranking[k][r])] = int(r) + 1;
    for (std::size_t p = 0; p < a.parameters.size(); ++p) {
      const MorrisEffects& e = a.effects[k][p];
      t.rows.push_back({double(k), double(p), e.mu, e.muStar, e.sigma, e.muStarConf, e.muStarLow, e.muStarHigh,
                        double(e.used), double(e.lost), double(rankOf[p])});
    }
  }
  return t;
}

std::string morrisReportText(const MorrisCampaignAnalysis& a) {
  std::ostringstream o;
  o << "Morris elementary effects: " << a.pointsComplete << " of " << a.points << " points complete; "
    << a.testsCensored << " censored and " << a.testsFailed
    << " failed tests (their effects are lost, counted below, not filled in)\n";
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    o << "\n  " << a.outputs[k].name << "   (μ, μ*, σ per normalised range; μ* 95 % bootstrap interval)\n";
    o << "    rank  parameter      μ*         interval            μ          σ          effects used/lost\n";
    for (std::size_t r = 0; r < a.ranking[k].size(); ++r) {
      const auto p = static_cast<std::size_t>(a.ranking[k][r]);
      const MorrisEffects& e = a.effects[k][p];
      char line[256];
      std::snprintf(line, sizeof line, "    %-4zu  %-13s  %-9s  %-18s  %-9s  %-9s  %d/%d\n", r + 1, a.parameters[p].c_str(),
                    num(e.muStar).c_str(), (num(e.muStarLow) + "–" + num(e.muStarHigh)).c_str(), num(e.mu).c_str(),
                    num(e.sigma).c_str(), e.used, e.lost);
      o << line;
    }
  }
  o << "\n  The paper ranks friction and stiffness first and the stiffness ratio (shear_ratio) last.\n";
  return o.str();
}

std::vector<std::string> writeMorrisReport(const MorrisCampaignAnalysis& a, const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  fs::create_directories(fs::path(dir) / "plots");
  const auto write = [&](const std::string& name, const std::string& text) {
    const fs::path p = fs::path(dir) / name;
    std::ofstream f(p);
    f << text;
    if (!f) throw Error(ErrorKind::Runtime, "cannot write " + p.string());
    files.push_back(p.string());
  };
  write("morris_effects.csv", toCsv(morrisTable(a)));
  std::ostringstream md;
  md << "# Morris sensitivity\n\n```\n" << morrisReportText(a) << "```\n\n";
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    Plot p;
    p.title = "Morris μ*–σ: " + a.outputs[k].name;
    p.xlabel = "μ* (mean |elementary effect|)";
    p.ylabel = "σ of the elementary effects";
    p.legend = "off";
    PlotSeries s{"", {}, {}, {}, {}, {}, PlotStyle::Points};
    for (std::size_t i = 0; i < a.parameters.size(); ++i) {
      s.x.push_back(a.effects[k][i].muStar);
      s.y.push_back(a.effects[k][i].sigma);
      s.pointLabels.push_back(a.parameters[i]);
    }
    p.series.push_back(s);
    p.xmin = 0;
    p.ymin = 0;
    const PlotFiles out = writePlot(p, (fs::path(dir) / "plots").string(), "morris_" + a.outputs[k].key);
    files.insert(files.end(), out.files.begin(), out.files.end());
    if (out.rendered) md << "![" << a.outputs[k].name << "](plots/morris_" << a.outputs[k].key << ".png)\n\n";
  }
  write("report.md", md.str());
  return files;
}

}  // namespace sgf
