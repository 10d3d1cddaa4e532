// sgf-mc triaxial FILE.yaml: one sample of a campaign through generation, consolidation and every CSA,
// for calibration and debugging; --json for machines, --plot DIR for the q–ε loops, the q–p stress path,
// q_max and p per cycle and r_u (gnuplot).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "Campaign.h"
#include "DegradationFit.h"
#include "Error.h"
#include "Log.h"
#include "Gnuplot.h"
#include "PackingText.h"
#include "RealizationTask.h"
#include "TestOutcome.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct TriaxialOptions {
  std::string file, plotDir, packing, exportFormat = "sgf", importPacking, importFormat;
  std::size_t covIndex = 0;
  std::int64_t realization = 0;
  bool json = false;
};

// NaN for "not met" in JSON would be invalid: null instead.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// One page per test, the four views an engineer reads first: the q–ε loops, the effective stress path
// q–p (the "butterfly" as p falls towards zero), the decay of q_max and p per cycle, and the excess
// pore-pressure ratio r_u = 1 − p/p0 (constant volume stands for undrained: the fall of p is the rise of
// the pore pressure).
void plot(const std::string& dir, const TestRecord& t, std::size_t index) {
  std::filesystem::create_directories(dir);
  const std::string stem = "test-" + std::to_string(index + 1);
  const std::string base = dir + "/" + stem;
  const double p0 = t.result.p0 > 0 ? t.result.p0 : 1;
  const double f = t.frequency > 0 ? t.frequency : 1;
  {
    std::ofstream h(base + "-history.csv");
    h << "t_s,strain_zz,q_Pa,p_Pa,coordination,cycles,r_u\n";
    for (const auto& s : t.result.history)
      h << s.time << ',' << s.strainZZ << ',' << s.q << ',' << s.p << ',' << s.coordination << ',' << s.time * f << ','
        << 1 - s.p / p0 << '\n';
    std::ofstream c(base + "-cycles.csv");
    c << "cycle,qmax_Pa,qmin_Pa,p_at_qmax_Pa,p_end_Pa,delta,r_u_end\n";
    for (std::size_t k = 0; k < t.result.cycles.size(); ++k) {
      const auto& r = t.result.cycles[k];
      c << k + 1 << ',' << r.qMax << ',' << r.qMin << ',' << r.pAtQMax << ',' << r.pEnd << ',' << t.result.delta[k] << ','
        << 1 - r.pEnd / p0 << '\n';
    }
  }
  const TestNu n = testNu(t, NuCriterion::Degradation);
  char nu[64];
  if (n.outcome == TestOutcome::Failed) std::snprintf(nu, sizeof nu, "failed");
  else std::snprintf(nu, sizeof nu, n.liquefied() ? "N_U = %.3g" : "N_U > %.3g (censored)", n.cycles);
  const double cycles = std::max<double>(1, static_cast<double>(t.result.cycles.size()));
  std::ofstream g(base + ".gp");
  g << "set datafile separator ','\nset terminal pngcairo size 1400,1000 font ',10'\n"
    << "set output '" << stem << ".png'\nset multiplot layout 2,2 title 'CSA " << 100 * t.amplitude << " %, CSR "
    << std::to_string(t.result.csr).substr(0, 5) << ": " << nu << "'\nset grid\nset key top right\n"
    << "set xlabel 'axial strain {/Symbol e}_{zz} [%]'\nset ylabel 'q [kPa]'\n"
    << "plot '" << stem << "-history.csv' every ::1 using ($2*100):($3/1000) with lines lw 1 title 'q–{/Symbol e} loops'\n"
    << "set xlabel \"mean effective stress p' [kPa]\"\nset ylabel 'q [kPa]'\nset xrange [0:*]\n"
    << "plot '" << stem << "-history.csv' every ::1 using ($4/1000):($3/1000) with lines lw 1 title 'effective stress path'\n"
    << "set xrange [1:" << cycles << "]\nset xlabel 'cycle'\nset ylabel 'stress [kPa]'\nset yrange [0:*]\n"
    << "plot '" << stem << "-cycles.csv' every ::1 using 1:($2/1000) with linespoints title 'q_{max}', "
    << "'' every ::1 using 1:($5/1000) with linespoints title 'p at cycle end'\n"
    << "set xrange [0:" << cycles << "]\nset ylabel 'r_u = 1 - p/p_0'\nset yrange [*:1.05]\nset key bottom right\n"
    << "plot '" << stem << "-history.csv' every ::1 using 6:7 with lines lw 1 title 'r_u', 0.95 with lines dt 2 title 'r_u = 0.95'\n"
    << "unset multiplot\n";
  g.close();
  const std::string failed = runGnuplotScript(dir, stem + ".gp");
  if (!failed.empty()) log::warn("{}", failed);
}

int runTriaxial(const TriaxialOptions& o) {
  LoadOptions load;
  load.packingOverride = o.importPacking;
  load.packingFormatOverride = o.importFormat;
  const CampaignSpec spec = loadCampaign(o.file, load);
  if (o.covIndex >= spec.sample.cov.size())
    badInput(o.file + ": --cov-index " + std::to_string(o.covIndex) + " out of range; accepted: 0.." +
             std::to_string(spec.sample.cov.size() - 1));
  const std::int64_t count = spec.sample.realizationsOf(static_cast<std::size_t>(o.covIndex));
  if (o.realization < 0 || o.realization >= count)
    badInput(o.file + ": --realization out of range; accepted: 0.." + std::to_string(count - 1));
  CampaignSpec run = spec;
  if (!o.plotDir.empty() && run.outputs.historyPerCycle == 0) run.outputs.historyPerCycle = 200;

  RealizationTask task(run, TaskKey{0, o.covIndex, o.realization, {}});
  task.advance(0);  // sample and consolidation
  const double timeStep = task.consolidated() ? task.consolidated()->timeStep() : 0;
  if (!o.packing.empty() && task.consolidated()) {
    const Engine& e = *task.consolidated();
    const auto format = std::find(kPackingFormatNames.begin(), kPackingFormatNames.end(), o.exportFormat);
    writePacking(o.packing, Packing{e.cell().h(), e.particles().x, e.particles().radius},
                 static_cast<PackingFormat>(format - kPackingFormatNames.begin()));
  }
  while (!task.advance(1u << 16)) {
  }
  const RealizationResult& r = task.result();
  if (!r.failure.empty()) {
    log::error("triaxial: {}", r.failure);
    return 1;
  }

  nlohmann::json j;
  const ConsolidationResult& c = r.consolidation;
  j["n_particles"] = r.particles;
  j["void_ratio"] = c.voidRatio;
  j["p0_Pa"] = c.pressure;
  j["friction_at_target_deg"] = c.frictionAtTargetDeg;
  j["void_ratio_initial"] = c.voidRatioInitial;
  j["re_servoed"] = c.reServoed;
  j["Cu"] = r.byMass.cu;
  j["Cu_by_number"] = r.byNumber.cu;
  j["fines_percent"] = r.byMass.fines;
  j["scale_factor"] = r.scaleFactor;
  j["consolidation_steps"] = c.steps;
  j["consolidation_stage_steps"] = {{"compression", c.compressionSteps}, {"friction_reduction", c.reductionSteps}, {"final", c.finalSteps}};
  j["friction_steps"] = c.frictionSteps;
  j["time_step_s"] = timeStep;
  j["consolidation_mode"] = spec.sample.packings.empty() ? "generated" : toString(spec.consolidation.mode);
  j["before"] = {{"void_ratio", c.voidRatioBefore}, {"p_Pa", c.pressureBefore}, {"coordination", c.coordinationBefore}};
  j["after"] = {{"void_ratio", c.voidRatio}, {"p_Pa", c.pressure}, {"coordination", c.coordination}};
  if (!spec.sample.packings.empty()) {
    const ImportedPacking& f = spec.sample.packings[static_cast<std::size_t>(o.realization) % spec.sample.packings.size()];
    j["packing"] = {{"file", f.path}, {"format", toString(f.format)}, {"particles", f.particles},
                    {"restabilised", c.settled}};
  }
  j["steps"] = r.steps;
  j["wall_s"] = r.wallSeconds;
  j["tests"] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.tests.size(); ++k) {
    const TestRecord& t = r.tests[k];
    const CyclicTestResult& x = t.result;
    nlohmann::json tj;
    tj["csa"] = t.amplitude;
    tj["N_U"] = x.byDegradation.cycles;
    tj["N_U_censored"] = !x.byDegradation.met;
    tj["N_U_p_criterion"] = x.byPressure.cycles;
    tj["N_U_p_censored"] = !x.byPressure.met;
    tj["N_U_interpolated"] = true;
    tj["CSR"] = x.csr;
    tj["liquefied"] = x.byDegradation.met;
    tj["p0_Pa"] = x.p0;
    std::vector<double> qmax, pend;
    for (const auto& cyc : x.cycles) {
      qmax.push_back(cyc.qMax);
      pend.push_back(cyc.pEnd);
    }
    tj["qmax_per_cycle_Pa"] = qmax;
    tj["p_end_of_cycle_Pa"] = pend;
    tj["delta_per_cycle"] = x.delta;
    const ThetaFit theta = x.byDegradation.met ? fitTheta(x.delta, x.byDegradation.cycles, run.test.deltaF) : ThetaFit{};
    tj["theta"] = theta.points > 0 ? number(theta.theta) : nlohmann::json(nullptr);
    tj["theta_identifiable"] = theta.identifiable;
    tj["theta_rms_residual"] = theta.points > 0 ? number(theta.residual) : nlohmann::json(nullptr);
    tj["frequency_Hz"] = t.frequency;
    tj["density_kg_m3"] = t.density;
    tj["inertial_number"] = x.inertialNumber;
    tj["inertial_number_max"] = x.inertialNumberMax;
    tj["volume_drift"] = x.volumeDrift;
    tj["stop_reason"] = x.stopReason;
    tj["warnings"] = x.warnings;
    tj["failure"] = t.failure;
    tj["steps"] = x.steps;
    tj["wall_s"] = x.wallSeconds;
    j["tests"].push_back(tj);
    if (!o.plotDir.empty()) plot(o.plotDir, t, k);
  }

  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (!spec.sample.packings.empty())
    std::cout << "packing " << j["packing"]["file"].get<std::string>() << " (" << j["packing"]["format"].get<std::string>()
              << "), " << toString(spec.consolidation.mode) << ": e " << c.voidRatioBefore << " -> " << c.voidRatio
              << ", p " << c.pressureBefore / 1e3 << " -> " << c.pressure / 1e3 << " kPa, Z " << c.coordinationBefore
              << " -> " << c.coordination
              << (c.settled || spec.consolidation.restabiliseChange == 0 ? "" : " (p still changing at consolidation.restabilise_steps)")
              << "\n";
  std::cout << spec.name << ": " << r.particles << " particles, e = " << c.voidRatio << ", p0 = " << c.pressure / 1e3
            << " kPa (friction " << c.frictionAtTargetDeg << "° at e0), Cu = " << r.byMass.cu << " by mass, "
            << r.byNumber.cu << " by number; " << r.wallSeconds << " s, " << r.steps << " steps\n";
  std::cout << "  CSA [%]   N_U (a)   N_U_p (b)   CSR     theta   stop\n";
  for (const auto& t : j["tests"]) {
    std::printf("  %-8.3f  %-8.2f%s %-8.2f%s  %-6.3f  %-6s  %s\n", 100 * t["csa"].get<double>(), t["N_U"].get<double>(),
                t["N_U_censored"].get<bool>() ? "+" : " ", t["N_U_p_criterion"].get<double>(),
                t["N_U_p_censored"].get<bool>() ? "+" : " ", t["CSR"].get<double>(),
                t["theta"].is_null() ? "-" : std::to_string(t["theta"].get<double>()).substr(0, 5).c_str(),
                t["stop_reason"].get<std::string>().c_str());
  }
  std::cout << "  (+: censored at the cycles run; N_U by criterion (a) δ ≤ δ_f, interpolated between cycles)\n";
  return 0;
}

}  // namespace

Action addTriaxialVerb(CLI::App& app) {
  auto* sub = app.add_subcommand("triaxial", "One sample of a campaign: generate, consolidate, test every CSA");
  auto o = std::make_shared<TriaxialOptions>();
  sub->add_option("campaign", o->file, "campaign file")->required();
  sub->add_option("--cov-index", o->covIndex, "which COV level of the campaign (0-based)")->capture_default_str();
  sub->add_option("--realization", o->realization, "which realization (0-based)")->capture_default_str();
  sub->add_option("--plot", o->plotDir, "write histories, per-cycle tables and q–ε / p plots (PNG) here");
  sub->add_option("--export-packing", o->packing, "write the consolidated packing (text) here");
  sub->add_option("--export-format", o->exportFormat, "format of --export-packing: sgf, yade or lammps")
      ->check(CLI::IsMember({"sgf", "yade", "lammps"}))
      ->capture_default_str();
  sub->add_option("--packing", o->importPacking,
                  "test this packing file instead of a generated sample (as sample.packing; consolidation.mode applies)");
  sub->add_option("--packing-format", o->importFormat, "format of --packing: auto (by content), sgf, yade or lammps")
      ->check(CLI::IsMember({"auto", "sgf", "yade", "lammps"}));
  sub->add_flag("--json", o->json, "print the result as JSON");
  return [o] { return runTriaxial(*o); };
}

}  // namespace sgf::cli
