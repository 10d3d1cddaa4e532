#pragma once
// The analysis stage (analysis/README.md §1–§6): a campaign store reduced to what the paper reports
// and what a reliability engineer feeds into a Monte Carlo model.
//   - per COV level, the samples (the paper's Table 3): COV_t of the generated curves, Cu, fines, N;
//   - per (COV, CSA), N_U (Table 4) and θ (Table 5) with their spread, shape and normality tests;
//   - per COV, the fatigue line CSR = S1 − k_s·log10(N_U) on the means (the paper's way) and per
//     realization (the k_s, S1 ensembles);
//   - per realization, the ensemble row (k_s, S1, δ_f, θ and N_U per CSA) for downstream Monte Carlo.
//
// Censored tests (no liquefaction by the cycle cap) only bound N_U from below. They are counted and
// kept out of every mean, COV and fit, and the Kaplan–Meier median of each cell uses them properly; a
// cell whose censored share is large is flagged in the report, because its mean over the liquefied
// tests is biased low. Failed tests and failed realizations are counted and never enter a statistic.
#include <cstdint>
#include <string>
#include <vector>

#include "DegradationFit.h"
#include "FatigueCurve.h"
#include "Histogram.h"
#include "Normality.h"
#include "ResultTable.h"
#include "Statistics.h"
#include "TestOutcome.h"

namespace sgf {

class StoreReader;

struct AnalysisOptions {
  bool idriss = false;        // also fit the Idriss exponent t of δ = N^(−t)
  double deltaFailure = 0.05; // δ_f of the degradation model (the liquefaction criterion's δ)
  int bootstrapResamples = 2000;
  std::uint64_t seed = 1;     // bootstrap streams
  double targetStandardError = 0;  // the campaign's sample.target_standard_error (0: off)
  std::size_t minRealizations = 5; // and sample.min_realizations
};

/// One cyclic test of the store, with its θ fit.
struct AnalyzedTest {
  std::size_t task = 0, covIndex = 0, csaIndex = 0;
  std::int64_t realization = 0;
  double cov = 0, csa = 0;        // csa as a fraction (0.002 = 0.2 %)
  TestOutcome outcome = TestOutcome::Pending;
  double nu = 0;                  // testNu: N_U when liquefied, cycles run when censored, NaN when failed
  double nuPressure = 0;          // N_U by p ≤ 0.05·p0 (NaN when not met)
  double csr = 0;
  int cyclesRun = 0;
  ThetaFit theta;                 // fitted when liquefied
  bool thetaFitted = false;       // liquefied and at least 3 cycles: a fit was attempted
  double idrissT = 0;             // NaN unless AnalysisOptions::idriss
  std::vector<double> delta;      // δ_N, N = 1 … cycles run
};

/// A sample of one quantity in one cell, with everything the report states about it.
struct CellStatistics {
  std::vector<double> values;
  Summary summary;                // n = 0 when empty
  Interval meanInterval;          // 95 % interval of the mean: log-normal (Cox) for positive values, else t; NaN for n < 2
  NormalityReport normality;      // on raw and log values (invalid for small n)
  LogNormalFit logNormal;         // n = 0 when not fitted (n < 2 or a value ≤ 0)
};

struct NuCell {
  std::size_t covIndex = 0, csaIndex = 0;
  double cov = 0, covT = 0, csa = 0;
  int tests = 0, liquefied = 0, censored = 0, failed = 0;
  CellStatistics nu, csr;         // csr: of every test that ran (liquefied and censored)
  double csrLiquefiedMean = 0;    // CSR of the liquefied tests alone: the fatigue line's partner of N_U
  KaplanMeier km;                 // over liquefied and censored tests
  double censoredCap = 0;         // the largest cycle count a censored test reached
};

struct ThetaCell {
  std::size_t covIndex = 0, csaIndex = 0;
  double cov = 0, csa = 0;
  int liquefied = 0, fitted = 0, notIdentifiable = 0, tooFewCycles = 0;
  CellStatistics theta;           // identifiable fits only
  double residualMean = 0;        // root-mean-square misfit of δ, averaged over the identifiable fits
  CellStatistics idrissT;         // when AnalysisOptions::idriss
};

struct SampleCell {
  std::size_t covIndex = 0;
  double cov = 0;
  int samples = 0, failed = 0, pending = 0;
  int notNeeded = 0;              // past the stopping rule's n* (sample.target_standard_error)
  std::size_t stoppedAt = 0;      // n*, or kNoStop (StoppingRule.h)
  double covT = 0;                // of the generated samples by mass (the paper's COV_t); NaN below two samples
  double covTNumber = 0;          // the same by number
  double covTTarget = 0;          // of the perturbed target curves alone: COV_t less the finite-N scatter
  double cuMin = 0, cuMax = 0, finesMin = 0, finesMax = 0;  // by mass; fines [%]
  double cuNumberMin = 0, cuNumberMax = 0;                 // by number (the paper's Table 3 Cu reads so)
  double particlesMean = 0, d50Mean = 0;                   // d50 [m]
  double voidRatioMean = 0, frictionAtTargetMean = 0;      // after consolidation; μ [°]
};

struct FatigueCell {
  std::size_t covIndex = 0;
  double cov = 0;
  FatigueLine onMeans;            // over the CSAs' (mean N_U, mean CSR) of liquefied tests
  FatigueLine pooled;             // over every liquefied test of the level
  CellStatistics ks, s1;          // one line per realization with ≥ 2 liquefied CSAs
  int realizationsFitted = 0, realizationsUnfitted = 0;
};

struct EnsembleMember {
  double cov = 0;
  std::int64_t realization = 0;
  double ks = 0, s1 = 0, deltaFailure = 0;  // NaN when the realization's line has < 2 points
  std::vector<double> theta, nu;            // per CSA; NaN when censored, failed or not identifiable
};

struct CampaignAnalysis {
  std::string campaignName, storePath, nuCriterion;
  std::vector<double> cov, csa;             // the plan's levels; csa as fractions
  double sigma0 = 0;                        // [Pa], the mean p0 of the tests (NaN when none ran)
  std::size_t tasks = 0, tasksDone = 0, tasksFailed = 0, tasksPending = 0, tasksNotNeeded = 0;
  std::vector<AnalyzedTest> tests;
  std::vector<SampleCell> samples;          // per COV level
  std::vector<NuCell> nu;                   // per (COV, CSA), cov-major
  std::vector<ThetaCell> theta;             // per (COV, CSA), cov-major
  std::vector<FatigueCell> fatigue;         // per COV level
  std::vector<EnsembleMember> ensemble;     // per done realization, in task order
  AnalysisOptions options;
};

CampaignAnalysis analyzeCampaign(const StoreReader& store, const AnalysisOptions& options = {});

/// The tables of an analysis (what goes into CSV files and the store's /analysis group):
/// samples_by_cov, nu_by_cov_csa, theta_by_cov_csa, fatigue_by_cov, tests, ensemble.
std::vector<ResultTable> analysisTables(const CampaignAnalysis& a);

/// The ensemble as the seismic application reads it: header
/// cov,realization,ks,s1,delta_f,theta_csa<P>…,nu_csa<P>… with <P> the CSA in percent (%g).
std::string ensembleCsv(const CampaignAnalysis& a);

}  // namespace sgf
