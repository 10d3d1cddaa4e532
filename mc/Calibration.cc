#include "Calibration.h"

#include <mpi.h>

#include <cmath>
#include <exception>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "CalibrationReport.h"
#include "Error.h"
#include "GaussNewtonCalibration.h"
#include "Log.h"
#include "NumberText.h"
#include "PortableMath.h"
#include "SimplexCalibration.h"
#include "Store.h"
#include "TestOutcome.h"

namespace sgf {

namespace {

struct Interrupted {};

using Batch = std::vector<std::pair<std::size_t, std::vector<double>>>;  // (slot, point)

// Rank 0's batch to every rank; false: the stop message instead (n < 0).
bool broadcastBatch(Batch& batch, std::size_t parameters) {
  long long n = static_cast<long long>(batch.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  if (n < 0) return false;
  std::vector<double> flat;
  for (const auto& [slot, v] : batch) {
    flat.push_back(static_cast<double>(slot));
    flat.insert(flat.end(), v.begin(), v.end());
  }
  flat.resize(static_cast<std::size_t>(n) * (parameters + 1));
  MPI_Bcast(flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  batch.clear();
  for (long long i = 0; i < n; ++i) {
    const double* row = flat.data() + i * static_cast<long long>(parameters + 1);
    batch.emplace_back(static_cast<std::size_t>(row[0]), std::vector<double>(row + 1, row + 1 + parameters));
  }
  return true;
}

void broadcastStop() {
  long long n = -1;
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
}

FarmSummary runBatch(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& base, const Batch& batch) {
  const std::size_t S = spec.seedsPerPoint();
  FarmOptions o = base;
  o.adjustTaskList = [&](TaskList& plan) {
    plan.order.clear();
    for (const auto& [slot, point] : batch)
      for (std::size_t s = 0; s < S; ++s) {
        plan.tasks.at(slot * S + s).key.point = point;
        plan.order.push_back(slot * S + s);
      }
  };
  return runFarm(spec, factory, o);
}

// The calibration's view of one slot of the store.
PointResult pointResult(const CampaignSpec& spec, const std::vector<RealizationResult>& rows,
                        const std::vector<TaskStatus>& status, std::size_t slot) {
  const std::size_t S = spec.seedsPerPoint(), C = spec.test.csa.size();
  PointResult p;
  for (std::size_t c = 0; c < C; ++c) {
    double logSum = 0, csrSum = 0;
    int used = 0, liquefied = 0;
    for (std::size_t s = 0; s < S; ++s) {
      const std::size_t t = slot * S + s;
      if (status[t] != TaskStatus::Done || c >= rows[t].tests.size()) continue;
      const TestRecord& rec = rows[t].tests[c];
      const TestNu n = testNu(rec, spec.test.nuCriterion);
      if (n.outcome == TestOutcome::Failed || n.outcome == TestOutcome::Pending) continue;
      if (!(n.cycles > 0)) continue;
      logSum += portable::log(n.cycles);
      csrSum += rec.result.csr;
      ++used;
      liquefied += n.liquefied();
    }
    TargetResult r;
    if (used == 0) {
      r.outcome = TestOutcome::Failed;
      r.cycles = NAN;
      r.csr = NAN;
    } else {
      // One censored seed makes the point's N_U a lower bound: the campaign's censored policy decides.
      r.outcome = liquefied == used ? TestOutcome::Liquefied : TestOutcome::Censored;
      r.cycles = portable::exp(logSum / used);
      r.csr = csrSum / used;
    }
    p.targets.push_back(r);
  }
  return p;
}

bool slotComplete(const CampaignSpec& spec, const std::vector<TaskStatus>& status, std::size_t slot) {
  for (std::size_t s = 0; s < spec.seedsPerPoint(); ++s)
    if (status[slot * spec.seedsPerPoint() + s] == TaskStatus::Pending) return false;
  return true;
}

std::string num(double x, int digits = 4) { return significant(x, digits); }

}  // namespace

int runCalibration(const CampaignSpec& spec, const TaskFactory& factory, const FarmOptions& options) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const CalibrateSpec& c = spec.calibrate;
  const std::size_t np = c.parameters.size(), S = spec.seedsPerPoint(), slots = spec.points();
  std::vector<CalibrationParameter> parameters;
  for (const PointParameter& p : c.parameters) parameters.push_back({p.name, p.lo, p.hi, p.start, p.logScale});
  std::vector<CalibrationTarget> targets;
  for (const CalibrationTargetSpec& t : c.targets)
    targets.push_back({"CSA " + num(100 * t.csa) + " %", t.cycles, t.weight, t.csr, t.csrWeight});
  const CensoredPolicy censored = c.censoredAsCap ? CensoredPolicy::AsCap : CensoredPolicy::Penalty;
  // The optimiser as one call: both share the evaluator, the cache (resume by replay) and the observer.
  std::function<CalibrationResult(const SimplexCalibration::Evaluator&, EvaluationCache&, const SimplexCalibration::Observer&)>
      optimise;
  if (c.method == CalibrationMethod::Simplex) {
    SimplexSettings settings;
    settings.maxEvaluations = static_cast<int>(c.maxEvaluations);
    settings.sizeTolerance = c.sizeTolerance;
    settings.initialStep = c.initialStep;
    settings.censored = censored;
    optimise = [cal = SimplexCalibration(parameters, targets, settings)](const auto& e, auto& k, const auto& o) {
      return cal.run(e, k, o);
    };
  } else {
    GaussNewtonSettings settings;
    settings.maxEvaluations = static_cast<int>(c.maxEvaluations);
    settings.initialRadius = c.trustRadius;
    settings.maxRadius = std::max(0.5, c.trustRadius);
    settings.minRadius = std::min(c.sizeTolerance, c.trustRadius);
    settings.censored = censored;
    optimise = [cal = GaussNewtonCalibration(parameters, targets, settings)](const auto& e, auto& k, const auto& o) {
      return cal.run(e, k, o);
    };
  }

  if (rank != 0) {
    // A batch that throws here throws on rank 0 too (runFarm's collective steps agree): keep in step
    // with rank 0 until its stop message, then rethrow.
    std::exception_ptr failure;
    bool interrupted = false;
    for (;;) {
      Batch batch;
      if (!broadcastBatch(batch, np)) break;
      if (failure) continue;
      try {
        interrupted = runBatch(spec, factory, options, batch).interrupted || interrupted;
      } catch (...) {
        failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    return interrupted ? Error::kInterruptedExitCode : 0;
  }

  // Rank 0: what the store holds already (a resume), then the optimiser.
  EvaluationCache cache;
  std::map<std::vector<double>, std::size_t> slotOf;
  std::size_t nextSlot = 0;
  try {
    if (std::filesystem::exists(spec.storePath)) {
      const StoreReader store(spec.storePath, StoreDamagePolicy::Report);  // damaged evaluations: recomputed
      const std::vector<TaskStatus> status = store.statuses();
      const std::vector<RealizationResult> rows = store.realizations();
      for (std::size_t e = 0; e < slots; ++e) {
        std::vector<double> point;
        for (std::size_t s = 0; s < S && point.empty(); ++s) point = rows[e * S + s].parameters;
        if (point.empty()) continue;
        slotOf.emplace(point, e);
        nextSlot = std::max(nextSlot, e + 1);
        if (slotComplete(spec, status, e)) cache.insert(point, pointResult(spec, rows, status, e));
      }
      if (cache.size()) log::info("calibration resumed: {} evaluations in the store", cache.size());
    }
  } catch (...) {
    broadcastStop();  // the other ranks wait for a batch
    throw;
  }
  const auto evaluate = [&](const std::vector<std::vector<double>>& points) {
    Batch batch;
    for (const auto& p : points) {
      auto it = slotOf.find(p);
      if (it == slotOf.end()) {
        if (nextSlot >= slots) throw Error(ErrorKind::Runtime, "calibration: the store's evaluation budget is spent");
        it = slotOf.emplace(p, nextSlot++).first;
      }
      batch.emplace_back(it->second, p);
    }
    broadcastBatch(batch, np);
    const FarmSummary summary = runBatch(spec, factory, options, batch);
    if (summary.interrupted) throw Interrupted{};
    const StoreReader store(spec.storePath);
    const std::vector<TaskStatus> status = store.statuses();
    const std::vector<RealizationResult> rows = store.realizations();
    std::vector<PointResult> out;
    for (const auto& [slot, point] : batch) out.push_back(pointResult(spec, rows, status, slot));
    return out;
  };
  const auto observe = [&](const CalibrationEvaluation& e) {
    std::ostringstream o;
    o << "evaluation " << e.index << ":";
    for (std::size_t i = 0; i < np; ++i) o << " " << c.parameters[i].name << " " << num(e.parameters[i]);
    o << " -> N_U";
    for (const TargetResult& t : e.result.targets)
      o << " " << (t.outcome == TestOutcome::Failed ? std::string("failed")
                                                     : num(t.cycles, 3) + (t.outcome == TestOutcome::Censored ? "+" : ""));
    o << " (targets";
    for (const CalibrationTargetSpec& t : c.targets) o << " " << num(t.cycles, 3);
    o << "), CSR";
    for (const TargetResult& t : e.result.targets) o << " " << num(t.csr, 3);
    o << ", objective " << num(e.objective, 3);
    log::info("{}", o.str());
  };
  CalibrationResult result;
  try {
    result = optimise(evaluate, cache, observe);
  } catch (const Interrupted&) {
    // The line before the stop: a worker that exits 3 first makes mpirun abort this rank, and the
    // line would be lost.
    int ranks = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    log::error("{}", interruptedLine(ranks, "(store " + spec.storePath + ")"));
    broadcastStop();
    return Error::kInterruptedExitCode;
  } catch (...) {
    broadcastStop();
    throw;
  }
  broadcastStop();
  writeCalibrationReport(spec, result);
  return 0;
}

}  // namespace sgf
