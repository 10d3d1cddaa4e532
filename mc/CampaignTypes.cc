#include "CampaignTypes.h"

#include <mpi.h>

#include <filesystem>
#include <iostream>

#include "AnalysisReport.h"
#include "AnalysisStore.h"
#include "BuildInfo.h"
#include "Calibration.h"
#include "CalibrationReport.h"
#include "CampaignAnalysis.h"
#include "CampaignSummary.h"
#include "ConvergenceStudy.h"
#include "Error.h"
#include "Log.h"
#include "MorrisCampaign.h"
#include "TaskList.h"

namespace sgf {

CampaignSpec storedCampaign(const StoreReader& store, const std::string& storePath) {
  const std::filesystem::path beside = std::filesystem::path(storePath).parent_path() / "campaign.yaml";
  return parseCampaign(beside.string(), store.info().campaignYaml, LoadOptions{storePath});
}

namespace {

constexpr log::Channel analyzeLog{"sgf-mc analyze"};

// ---- task lists ----------------------------------------------------------------------------------------

std::vector<std::vector<double>> morrisPoints(const CampaignSpec& spec) {
  const MorrisDesign design = morrisDesignOf(spec);  // held: points() refers into it
  std::vector<std::vector<double>> points;
  for (const auto& p : design.points()) points.push_back(p.value);
  return points;
}

std::vector<std::vector<double>> convergencePoints(const CampaignSpec& spec) { return spec.convergence.points; }

std::vector<std::vector<double>> calibrationSlots(const CampaignSpec& spec) {
  return std::vector<std::vector<double>>(spec.points());
}

std::size_t wholeTaskList(const CampaignSpec& spec) { return makeTaskList(spec).tasks.size(); }

// A calibration runs one point's seeds at a time.
std::size_t onePointsSeeds(const CampaignSpec& spec) { return spec.seedsPerPoint(); }

// ---- runs ----------------------------------------------------------------------------------------------

int runSweep(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options, bool summary) {
  const int code = runCampaign(spec, factory, options);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (code == 0 && rank == 0 && summary) {
    const StoreReader store(spec.storePath, StoreDamagePolicy::Report);  // an interrupted recompute: pending
    std::cout << "\nN_U per COV level and CSA (" << spec.storePath << "):\n" << campaignSummary(store) << std::flush;
  }
  return code;
}

int runPoints(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options, bool) {
  return runCampaign(spec, factory, options);
}

int runCalibrate(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options, bool) {
  return runCalibration(spec, factory, options);
}

// ---- analyses ------------------------------------------------------------------------------------------

int analyzeSweep(const AnalyzeRequest& request) {
  AnalysisOptions options;
  options.idriss = request.idriss;
  try {
    // δ_f is the campaign's (the liquefaction criterion N_U was found with).
    const StoreReader reader(request.store);
    const CampaignSpec spec = storedCampaign(reader, request.store);
    options.deltaFailure = spec.test.deltaF;
    options.targetStandardError = spec.sample.targetStandardError;
    options.minRealizations = static_cast<std::size_t>(spec.sample.minRealizations);
  } catch (const Error& e) {
    analyzeLog.warn("the stored campaign does not parse here ({}); θ is fitted with δ_f = 0.05", e.what());
  }
  // The reader is closed before the store is reopened for writing (HDF5 refuses both in one process).
  const CampaignAnalysis a = analyzeCampaign(StoreReader(request.store), options);
  const ReportFiles files = writeReport(a, request.dir);
  std::string where;
  if (!request.noStore) {
    const AnalysisWrite w = writeAnalysis(request.store, analysisTables(a), SGF_VERSION);
    where = w.sideFile ? "tables in " + w.path + " (" + w.reason + ")" : "tables in " + w.path + ":/analysis";
  }
  if (!request.quiet) std::cout << reportText(a) << "\n";
  for (const std::string& n : files.notes) analyzeLog.warn("{}", n);
  std::cout << "report: " << request.dir << "/report.md (CSV tables, ensemble.csv, plots/)"
            << (where.empty() ? "" : "; " + where) << "\n";
  return 0;
}

int analyzeMorris(const AnalyzeRequest& request) {
  const StoreReader reader(request.store);
  const MorrisCampaignAnalysis m = analyzeMorrisCampaign(reader, storedCampaign(reader, request.store));
  writeMorrisReport(m, request.dir);
  if (!request.quiet) std::cout << morrisReportText(m) << "\n";
  std::cout << "report: " << request.dir << "/report.md (morris_effects.csv, plots/)\n";
  return 0;
}

int analyzeConvergenceStore(const AnalyzeRequest& request) {
  const StoreReader reader(request.store);
  const ConvergenceAnalysis c = analyzeConvergence(reader, storedCampaign(reader, request.store));
  writeConvergenceReport(c, request.dir);
  if (!request.quiet) std::cout << convergenceReportText(c);
  std::cout << "report: " << request.dir << "/report.md (convergence.csv, monte_carlo_error.csv, plots/)\n";
  return 0;
}

// A calibration's report is its run's (the optimiser's history is not in the store's task rows alone).
int pointToCalibrationReport(const AnalyzeRequest& request) {
  std::cout << "a calibration's report is written by its run: " << calibrationReportDir(request.store) << "/report.md\n";
  return 0;
}

const std::vector<CampaignTypeActions> kActions = {
    {CampaignType::Sweep, nullptr, wholeTaskList, runSweep, analyzeSweep},
    {CampaignType::Morris, morrisPoints, wholeTaskList, runPoints, analyzeMorris},
    {CampaignType::Calibrate, calibrationSlots, onePointsSeeds, runCalibrate, pointToCalibrationReport},
    {CampaignType::Convergence, convergencePoints, wholeTaskList, runPoints, analyzeConvergenceStore},
};

}  // namespace

const CampaignTypeActions& campaignTypeActions(CampaignType type) {
  const auto i = static_cast<std::size_t>(type);
  if (i >= kActions.size() || kActions[i].type != type)
    throw Error(ErrorKind::Runtime, std::string("campaign type ") + toString(type) + " has no actions");
  return kActions[i];
}

}  // namespace sgf
