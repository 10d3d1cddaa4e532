#include "CalibrationReport.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "Gnuplot.h"
#include "NumberText.h"

namespace sgf {

namespace {

std::string num(double x, int digits = 4) { return significant(x, digits); }

}  // namespace

std::string calibrationReportDir(const std::string& storePath) {
  const std::filesystem::path store(storePath);
  std::string stem = store.filename().string();
  if (stem.size() > 3 && stem.ends_with(".h5")) stem.resize(stem.size() - 3);
  return (store.parent_path() / (stem + "-calibration")).string();
}

void writeCalibrationReport(const CampaignSpec& spec, const CalibrationResult& r) {
  namespace fs = std::filesystem;
  const fs::path store(spec.storePath);
  const fs::path dir = calibrationReportDir(spec.storePath);
  // The report follows from the store alone: one written after the store's last change is current,
  // so a finished calibration reruns as a no-op, in a read-only folder too.
  std::error_code ec;
  const auto storeTime = fs::last_write_time(store, ec);
  const fs::path existing = dir / "report.md";
  if (!ec && fs::exists(existing, ec) && fs::last_write_time(existing, ec) >= storeTime && !ec) {
    std::cout << std::ifstream(existing).rdbuf() << "\nreport: " << existing.string()
              << " (current: written after the store's last change)\n";
    return;
  }
  fs::create_directories(dir / "plots");
  const auto& params = spec.calibrate.parameters;
  const auto& targets = spec.calibrate.targets;
  std::ofstream h(dir / "history.csv");
  h << "evaluation,first_evaluation";
  for (const auto& p : params) h << "," << p.name;
  h << ",objective";
  for (const auto& t : targets) h << ",nu_csa" << num(100 * t.csa);
  for (const auto& t : targets) h << ",csr_csa" << num(100 * t.csa);
  h << "\n";
  for (const CalibrationEvaluation& e : r.history) {
    h << e.index << "," << e.firstIndex;
    for (double v : e.parameters) h << "," << num(v, 10);
    h << "," << num(e.objective, 10);
    for (const TargetResult& t : e.result.targets) h << "," << num(t.cycles, 10);
    for (const TargetResult& t : e.result.targets) h << "," << num(t.csr, 10);
    h << "\n";
  }
  std::ostringstream md;
  md << "# Calibration of campaign " << spec.name << "\n\n"
     << "status: "
     << (r.status == CalibrationStatus::Converged        ? "converged"
         : r.status == CalibrationStatus::BudgetExhausted ? "evaluation budget spent"
                                                           : "stalled")
     << "; " << r.history.size() << " evaluations, " << r.iterations << " iterations, "
     << (spec.calibrate.method == CalibrationMethod::Simplex ? "Nelder-Mead, simplex size " : "Gauss-Newton, trust radius ")
     << num(r.simplexSize, 3) << "\n\n| parameter | calibrated | range |\n|---|---:|---|\n";
  for (std::size_t i = 0; i < params.size(); ++i)
    md << "| " << params[i].name << " | " << num(r.bestParameters[i]) << " | " << num(params[i].lo) << "–"
       << num(params[i].hi) << " |\n";
  md << "\nobjective " << num(r.bestObjective) << "\n\n| CSA [%] | target N_U | calibrated N_U | target CSR | CSR |\n|---:|---:|---:|---:|---:|\n";
  const CalibrationEvaluation& best = r.history.at(static_cast<std::size_t>(r.best));
  Plot plot;
  plot.title = "Calibration: N_U against CSA";
  plot.xlabel = "CSA [%]";
  plot.ylabel = "N_U [cycles]";
  plot.logx = plot.logy = true;
  PlotSeries tgt{"targets", {}, {}, {}, {}, {}, PlotStyle::Points}, got{"calibrated", {}, {}, {}, {}, {}, PlotStyle::LinesPoints},
      first{"start", {}, {}, {}, {}, {}, PlotStyle::LinesPoints};
  for (std::size_t j = 0; j < targets.size(); ++j) {
    md << "| " << num(100 * targets[j].csa) << " | " << num(targets[j].cycles) << " | "
       << num(best.result.targets[j].cycles) << (best.result.targets[j].outcome == TestOutcome::Censored ? " (censored)" : "")
       << " | " << (targets[j].csr > 0 ? num(targets[j].csr, 3) : std::string("–")) << " | "
       << num(best.result.targets[j].csr, 3) << " |\n";
    tgt.x.push_back(100 * targets[j].csa);
    tgt.y.push_back(targets[j].cycles);
    got.x.push_back(100 * targets[j].csa);
    got.y.push_back(best.result.targets[j].cycles);
    first.x.push_back(100 * targets[j].csa);
    first.y.push_back(r.history.front().result.targets[j].cycles);
  }
  plot.series = {tgt, first, got};
  const PlotFiles pf = writePlot(plot, (dir / "plots").string(), "nu_against_targets");
  Plot obj;
  obj.title = "Objective per evaluation";
  obj.xlabel = "evaluation";
  obj.ylabel = "Σ w (ln N_U − ln target)^2";
  obj.logy = true;
  PlotSeries os{"", {}, {}, {}, {}, {}, PlotStyle::LinesPoints};
  for (const CalibrationEvaluation& e : r.history) {
    os.x.push_back(e.index);
    os.y.push_back(e.objective);
  }
  obj.series = {os};
  obj.legend = "off";
  writePlot(obj, (dir / "plots").string(), "objective");
  if (pf.rendered) md << "\n![N_U against the targets](plots/nu_against_targets.png)\n\n![objective](plots/objective.png)\n";
  std::ofstream(dir / "report.md") << md.str();
  std::cout << md.str() << "\nreport: " << (dir / "report.md").string() << " (history.csv, plots/)\n";
}


}  // namespace sgf
