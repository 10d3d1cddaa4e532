#pragma once
// The Monte Carlo study of a seismic file (analysis/seismic/README.md): for every event, the non-degrading run, the
// ensemble-mean baseline and one run per ensemble realization (tasks), and their reduction across
// realizations — envelope bands (percentiles per elevation), peak and DEL statistics, DEL_norm =
// DEL/DEL(non-degrading) histogram — written as CSV files and gnuplot PNGs, with the summary table
// that `sgf-mc seismic` prints. Statistics: GSL (mean, sample standard deviation) and
// analysis/Statistics.h (type-7 quantiles).
// Calls no MPI: mc/verb_seismic.cc farms the tasks out.
#include <cstddef>
#include <string>
#include <vector>

#include "AccelerationRecord.h"
#include "SeismicConfig.h"
#include "SeismicSimulation.h"

namespace sgf {

/// Folders searched for built-in turbine names: the source tree's analysis/seismic/turbines, then
/// turbines/ beside the binary.
std::vector<std::string> builtinTurbineDirs();

enum class RunKind { NonDegrading, Baseline, Realization };

struct SeismicTask {
  std::size_t event = 0;
  RunKind kind = RunKind::Realization;
  std::size_t member = 0;  // ensemble member (Realization)
};

/// The system, the events' records and support motions: everything a task needs, built identically on
/// every process from the spec.
struct SeismicCase {
  SeismicSpec spec;
  SeismicSystem system;
  std::vector<AccelerationRecord> records;   // per event, at the target PGA
  std::vector<SupportMotion> motions;        // per event
  std::vector<FatigueParameterSet> members;  // the ensemble members used (after --realizations)
  FatigueParameterSet baseline;              // their mean
  std::vector<SeismicTask> tasks;            // per event: non-degrading, baseline, members

  /// Throws Error(BadInput) for bad input (records, damping modes), Error(Numerical) when the model's
  /// modal analysis fails.
  explicit SeismicCase(SeismicSpec spec);

  DegradationParams degradation(const SeismicTask& task) const;
  SeismicSimulationOptions runOptions() const;
  std::string label(const SeismicTask& task) const;  // "short/nondegrading", "long/r3", ...
  /// Expected relative cost of a task (record samples), for longest-first scheduling.
  double cost(const SeismicTask& task) const;
  /// Model, modes, damping, the API-vs-G stiffness check, events and ensemble: the header rank 0 prints.
  std::string describe() const;
};

struct TaskOutcome {
  bool ok = false;
  std::string failure;       // why, when !ok
  SeismicSimulationResult result;   // complete when ok
};

/// Runs one task to the end (tests and single-process use).
TaskOutcome runTask(const SeismicCase& c, const SeismicTask& task);

struct StatLine {
  std::size_t n = 0;
  double mean = 0, cov = 0, min = 0, max = 0;  // NaN when n = 0 (cov NaN for n < 2)
};
StatLine statLine(const std::vector<double>& x);

struct EventReduction {
  std::string event;
  bool referenceOk = false, baselineOk = false;
  SeismicSimulationResult reference, baseline;      // non-degrading and ensemble-mean runs
  std::vector<std::size_t> okMembers;        // indices into SeismicCase::members
  std::vector<std::string> failures;         // "label: reason"
  StatLine peak, del, delNorm, peakRatio, elevation;  // over the realizations (peakRatio = peak/peak_nondeg)
  StatLine minDelta;                         // the realizations' softest spring at the end
  std::vector<double> delNormValues;
  std::vector<double> elevations;            // node z [m]
  std::vector<std::vector<double>> bands;    // per percentile, per node [N·m]
  std::vector<double> bandMean;              // per node [N·m]
};

/// The reduction of one event; `outcomes` are indexed like c.tasks.
EventReduction reduceEvent(const SeismicCase& c, std::size_t event, const std::vector<TaskOutcome>& outcomes);

/// The summary table (peak moments, elevations, DEL, DEL_norm per event: mean, COV, range).
std::string summaryTable(const SeismicCase& c, const std::vector<EventReduction>& events);

/// Writes DIR (created): runs.csv, summary.txt, per event <event>/envelopes.csv, springs.csv,
/// del_norm_histogram.csv and, with outputs.histories, <event>/histories/<run>.csv and <run>-cycles.csv;
/// with outputs.plots, PNGs through gnuplot (pngcairo): <event>-envelopes.png, <event>-peak-history.png,
/// del_norm.png. Returns the files written and any plotting problem (a missing gnuplot is not an error).
std::vector<std::string> writeSeismicOutputs(const SeismicCase& c, const std::vector<TaskOutcome>& outcomes,
                                             const std::vector<EventReduction>& events, const std::string& dir,
                                             std::string& plotMessage);

}  // namespace sgf
