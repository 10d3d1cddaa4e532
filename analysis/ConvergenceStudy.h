#pragma once
// Error against run time (analysis/README.md §9, campaign.type: convergence). A DEM test is chaotic: any change of a
// setting gives another realization, so every setting runs on the same `seeds` samples and is compared
// by its ensemble mean. Per setting of each ladder (one at a time, the others at the campaign's own
// values) and per CSA: the wall time of a realization, mean N_U with its 95 % t interval, the bias of
// that mean against the ladder's most accurate setting with a paired 95 % interval (sample by sample:
// the same samples run at every setting, so the sample-to-sample scatter cancels) and a Welch one, the
// same for CSR and θ, the rms difference of the mean δ_N curves, whether the mean lies inside the
// reference's interval, and whether the setting is acceptable: |bias| of N_U, CSR and θ each within 5 %
// or the reference mean's Monte Carlo standard error, whichever is larger. The Pareto front is over (wall time, |N_U bias|) across the settings of a CSA that are not
// a ladder's reference (whose bias is 0 by definition).
// The Monte Carlo error: the standard error of mean N_U against the number of realizations, from the
// campaign's own setting, with a bootstrap interval, and the count that reaches a 5 % standard error.
#include <string>
#include <vector>

#include "Campaign.h"
#include "ResultTable.h"

namespace sgf {

class StoreReader;

struct ConvergenceRow {
  std::string setting;            // ladder name
  double value = 0;
  double csa = 0;
  bool reference = false;         // the ladder's most accurate value
  bool own = false;               // the campaign's own value (the default being judged)
  int tests = 0, liquefied = 0, censored = 0, failed = 0;
  double wallSeconds = 0;         // mean wall time of one realization (consolidation and every CSA) [s]
  double particleSteps = 0;       // mean particles × steps of one realization: the cost, free of machine noise
  double nuMean = 0, nuLo = 0, nuHi = 0;          // over the liquefied tests, t interval
  double nuBias = 0, nuBiasLo = 0, nuBiasHi = 0;  // paired: mean of (N_U − reference N_U) over the common samples
                                                  // over their reference mean; the Welch interval of the means;
                                                  // NaN when either has censored tests (their means are biased low)
  int pairs = 0;                                  // samples liquefied at this setting and the reference
  double nuPairedLo = 0, nuPairedHi = 0;          // paired 95 % t interval of the bias, relative
  bool insideReferenceInterval = false;
  double csrBias = 0, thetaBias = 0;              // relative, paired, against the reference
  double csrPairedLo = 0, csrPairedHi = 0, thetaPairedLo = 0, thetaPairedHi = 0;
  double tolerance = 0;                           // max(5 %, the reference mean's relative standard error of N_U)
  bool acceptable = false;                        // |N_U|, |CSR| and |θ| bias all within the tolerance
  double deltaRms = 0;            // rms of (mean δ_N − reference mean δ_N) over the common cycles
  bool pareto = false;
};

struct MonteCarloError {
  std::vector<int> realizations;  // n = 2 … seeds
  std::vector<double> standardError, relative;  // sd/√n of mean N_U, and over the mean
  double bootstrapLo = 0, bootstrapHi = 0;      // 95 % percentile interval of the mean at n = seeds
  double cov = 0;                 // of N_U at the campaign's own setting
  double realizationsFor5Percent = 0;           // (cov / 0.05)²
};

struct ConvergenceAnalysis {
  std::vector<ConvergenceRow> rows;
  std::vector<MonteCarloError> monteCarlo;      // per CSA
  std::vector<double> csa;
};

/// Throws Error(BadInput) unless the store is a convergence campaign's.
ConvergenceAnalysis analyzeConvergence(const StoreReader& store, const CampaignSpec& spec);

ResultTable convergenceTable(const ConvergenceAnalysis& a);
std::string convergenceReportText(const ConvergenceAnalysis& a);
/// report.md, convergence.csv, monte_carlo_error.csv and error_vs_time plots (one per CSA) in DIR.
std::vector<std::string> writeConvergenceReport(const ConvergenceAnalysis& a, const std::string& dir);

}  // namespace sgf
