#include "SimplexCalibration.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>

#include "Error.h"
#include "PortableMath.h"

namespace sgf {

namespace {

std::vector<std::uint64_t> key(const std::vector<double>& v) {
  std::vector<std::uint64_t> k(v.size());
  if (!v.empty()) std::memcpy(k.data(), v.data(), v.size() * sizeof(double));
  return k;
}

double logistic(double u) {
  if (u >= 0) return 1 / (1 + portable::exp(-u));
  const double e = portable::exp(u);
  return e / (1 + e);
}

double logit(double t) { return portable::log(t / (1 - t)); }


struct GslHandlerOff {  // GSL reports errors by return code here, never by abort()
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  ~GslHandlerOff() { gsl_set_error_handler(old); }
};

struct FreeMinimizer {
  void operator()(gsl_multimin_fminimizer* m) const { gsl_multimin_fminimizer_free(m); }
};
struct FreeVector {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};

struct RunState {
  const SimplexCalibration* self;
  const SimplexCalibration::Evaluator* evaluate;
  const SimplexCalibration::Observer* observe;
  EvaluationCache* cache;
  CalibrationResult* result;
  std::map<std::vector<std::uint64_t>, int> seen;  // point → first history index in this run
  bool exhausted = false;
  std::exception_ptr error;
};

void checkResults(const std::vector<PointResult>& results, std::size_t points, std::size_t targets) {
  if (results.size() != points)
    throw Error(ErrorKind::Runtime, "calibration: the evaluator returned " + std::to_string(results.size()) +
                                        " results for " + std::to_string(points) + " points");
  for (const PointResult& r : results)
    if (r.targets.size() != targets)
      throw Error(ErrorKind::Runtime, "calibration: the evaluator returned " + std::to_string(r.targets.size()) +
                                          " target results for " + std::to_string(targets) + " targets");
}

// GSL's objective. Never lets an exception into GSL's C frames: it is kept and rethrown by run(). Once the
// budget is spent (or an exception is kept), returns NaN, which makes GSL end the iteration it is in.
double trampoline(const gsl_vector* x, void* raw) {
  RunState& s = *static_cast<RunState*>(raw);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (s.error || s.exhausted) return nan;
  CalibrationResult& out = *s.result;
  if (static_cast<int>(out.history.size()) >= s.self->settings().maxEvaluations) {
    s.exhausted = true;
    return nan;
  }
  try {
    CalibrationEvaluation e;
    e.index = static_cast<int>(out.history.size());
    e.transformed.resize(x->size);
    for (std::size_t i = 0; i < x->size; ++i) e.transformed[i] = gsl_vector_get(x, i);
    e.parameters = s.self->toPhysical(e.transformed);
    const PointResult* r = s.cache->find(e.parameters);
    if (!r) {
      const std::vector<PointResult> fresh = (*s.evaluate)({e.parameters});
      ++out.evaluatorCalls;
      ++out.evaluatorPoints;
      checkResults(fresh, 1, s.self->targets().size());
      s.cache->insert(e.parameters, fresh.front());
      r = s.cache->find(e.parameters);
    }
    e.result = *r;
    e.objective = s.self->objective(e.result, &e.terms);
    e.firstIndex = s.seen.emplace(key(e.parameters), e.index).first->second;
    out.history.push_back(e);
    if (*s.observe) (*s.observe)(out.history.back());
    return e.objective;
  } catch (...) {
    s.error = std::current_exception();
    return nan;
  }
}

}  // namespace

double CalibrationParameter::unitOf(double value) const {
  if (!logScale) return (value - lo) / (hi - lo);
  return (portable::log(value) - portable::log(lo)) / (portable::log(hi) - portable::log(lo));
}

double CalibrationParameter::valueAt(double t) const {
  const double x = logScale ? portable::exp(portable::log(lo) + t * (portable::log(hi) - portable::log(lo)))
                            : lo + t * (hi - lo);
  return std::clamp(x, lo, hi);
}

void selectBest(CalibrationResult& out) {
  out.best = -1;
  for (const CalibrationEvaluation& e : out.history)
    if (out.best < 0 || e.objective < out.history[out.best].objective) out.best = e.index;
  if (out.best >= 0) {
    out.bestParameters = out.history[out.best].parameters;
    out.bestObjective = out.history[out.best].objective;
  }
}

const PointResult* EvaluationCache::find(const std::vector<double>& parameters) const {
  const auto it = map_.find(key(parameters));
  return it == map_.end() ? nullptr : &it->second;
}

void EvaluationCache::insert(const std::vector<double>& parameters, const PointResult& result) {
  map_.emplace(key(parameters), result);
}

void EvaluationCache::insert(const std::vector<CalibrationEvaluation>& history) {
  for (const CalibrationEvaluation& e : history) insert(e.parameters, e.result);
}

SimplexCalibration::SimplexCalibration(std::vector<CalibrationParameter> parameters,
                                       std::vector<CalibrationTarget> targets, SimplexSettings settings)
    : parameters_(std::move(parameters)), targets_(std::move(targets)), settings_(settings) {
  if (parameters_.empty()) badInput("calibration: no free parameters");
  if (targets_.empty()) badInput("calibration: no targets");
  for (const CalibrationParameter& p : parameters_) {
    if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.lo < p.hi))
      badInput("calibration: parameter '" + p.name + "' needs finite lo < hi");
    if (p.logScale && !(p.lo > 0)) badInput("calibration: log-scaled parameter '" + p.name + "' needs lo > 0");
    if (!(p.start > p.lo && p.start < p.hi))
      badInput("calibration: start of '" + p.name + "' must lie strictly inside (" + std::to_string(p.lo) + ", " +
               std::to_string(p.hi) + ")");
  }
  for (const CalibrationTarget& t : targets_) {
    if (!(t.cycles > 0) || !std::isfinite(t.cycles)) badInput("calibration: target '" + t.name + "' needs cycles > 0");
    if (!(t.weight >= 0) || !(t.csrWeight >= 0)) badInput("calibration: target '" + t.name + "' has a negative weight");
    if (t.csrWeight > 0 && !(t.csr > 0)) badInput("calibration: target '" + t.name + "' weighs CSR but has no CSR > 0");
  }
  const int n = static_cast<int>(parameters_.size());
  if (settings_.maxEvaluations < n + 1)
    badInput("calibration: a budget of " + std::to_string(settings_.maxEvaluations) +
             " evaluations cannot hold the initial simplex of " + std::to_string(n + 1));
  if (!(settings_.sizeTolerance > 0)) badInput("calibration: size tolerance must be > 0");
  if (!(settings_.initialStep > 0 && settings_.initialStep < 1)) badInput("calibration: initial step must lie in (0, 1)");
  if (!(settings_.failurePenalty >= 0) || !std::isfinite(settings_.failurePenalty))
    badInput("calibration: failure penalty must be finite and ≥ 0");

  // u0 from the start; each initial step goes s of the normalised range inwards (up, unless that leaves
  // the range).
  for (const CalibrationParameter& p : parameters_) {
    const double t0 = p.unitOf(p.start);
    const double s = settings_.initialStep;
    const double t1 = t0 + s < 1 ? t0 + s : t0 - s > 0 ? t0 - s : (t0 < 0.5 ? (t0 + 1) / 2 : t0 / 2);
    start_.push_back(logit(t0));
    step_.push_back(logit(t1) - start_.back());
  }
}

std::vector<double> SimplexCalibration::toPhysical(const std::vector<double>& u) const {
  std::vector<double> v(parameters_.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const CalibrationParameter& p = parameters_[i];
    const double t = logistic(u.at(i));
    if (t <= 0 || t >= 1) {  // saturated: exactly on the bound (exp(ln lo) need not give lo back)
      v[i] = t <= 0 ? p.lo : p.hi;
      continue;
    }
    v[i] = p.valueAt(t);
  }
  return v;
}

std::vector<double> SimplexCalibration::toTransformed(const std::vector<double>& values) const {
  std::vector<double> u(parameters_.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = logit(parameters_[i].unitOf(values.at(i)));
  return u;
}

std::vector<std::vector<double>> SimplexCalibration::initialSimplex() const {
  std::vector<std::vector<double>> simplex{start_};
  for (std::size_t i = 0; i < start_.size(); ++i) {
    std::vector<double> x = start_;
    x[i] = start_[i] + step_[i];  // the same addition as GSL's nmsimplex2 set: bitwise the same point
    simplex.push_back(x);
  }
  return simplex;
}

double SimplexCalibration::objective(const PointResult& result, std::vector<double>* terms) const {
  if (result.targets.size() != targets_.size())
    throw Error(ErrorKind::Runtime, "calibration: a result has " + std::to_string(result.targets.size()) +
                                        " targets, expected " + std::to_string(targets_.size()));
  const double penalty = settings_.failurePenalty;
  if (terms) terms->assign(targets_.size(), 0.0);
  double sum = 0;
  for (std::size_t j = 0; j < targets_.size(); ++j) {
    const CalibrationTarget& t = targets_[j];
    const TargetResult& r = result.targets[j];
    const bool usable = r.outcome == TestOutcome::Liquefied ||
                        (r.outcome == TestOutcome::Censored && settings_.censored == CensoredPolicy::AsCap);
    double term = 0;
    if (t.weight > 0) {
      const double d = portable::log(r.cycles) - portable::log(t.cycles);
      term += usable && r.cycles > 0 && std::isfinite(d) ? t.weight * d * d : t.weight * penalty;
    }
    if (t.csrWeight > 0) {
      const double e = (r.csr - t.csr) / t.csr;
      term += r.outcome != TestOutcome::Failed && std::isfinite(e) ? t.csrWeight * e * e : t.csrWeight * penalty;
    }
    if (!std::isfinite(term)) term = (t.weight + t.csrWeight) * penalty;
    if (terms) (*terms)[j] = term;
    sum += term;
  }
  return sum;
}

CalibrationResult SimplexCalibration::run(const Evaluator& evaluate, EvaluationCache& cache, const Observer& observe) const {
  CalibrationResult out;
  const std::size_t n = parameters_.size();

  // The initial simplex as one batch: its n + 1 points are known before GSL asks for them.
  {
    std::vector<std::vector<double>> misses;
    std::map<std::vector<std::uint64_t>, int> unique;
    for (const auto& u : initialSimplex()) {
      std::vector<double> x = toPhysical(u);
      if (!cache.find(x) && unique.emplace(key(x), 0).second) misses.push_back(std::move(x));
    }
    if (!misses.empty()) {
      const std::vector<PointResult> fresh = evaluate(misses);
      ++out.evaluatorCalls;
      out.evaluatorPoints += static_cast<int>(misses.size());
      checkResults(fresh, misses.size(), targets_.size());
      for (std::size_t k = 0; k < misses.size(); ++k) cache.insert(misses[k], fresh[k]);
    }
  }

  RunState state{this, &evaluate, &observe, &cache, &out, {}, false, nullptr};
  gsl_multimin_function fn{&trampoline, n, &state};
  std::unique_ptr<gsl_vector, FreeVector> x(gsl_vector_alloc(n)), step(gsl_vector_alloc(n));
  for (std::size_t i = 0; i < n; ++i) {
    gsl_vector_set(x.get(), i, start_[i]);
    gsl_vector_set(step.get(), i, step_[i]);
  }
  std::unique_ptr<gsl_multimin_fminimizer, FreeMinimizer> m(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, n));
  {
    GslHandlerOff quiet;
    int status = gsl_multimin_fminimizer_set(m.get(), &fn, x.get(), step.get());
    if (state.error) std::rethrow_exception(state.error);
    if (status != GSL_SUCCESS) {
      out.status = state.exhausted ? CalibrationStatus::BudgetExhausted : CalibrationStatus::Stalled;
    } else {
      out.simplexSize = gsl_multimin_fminimizer_size(m.get());
      for (;;) {
        if (out.simplexSize < settings_.sizeTolerance) { out.status = CalibrationStatus::Converged; break; }
        if (static_cast<int>(out.history.size()) >= settings_.maxEvaluations) {
          out.status = CalibrationStatus::BudgetExhausted;
          break;
        }
        status = gsl_multimin_fminimizer_iterate(m.get());
        if (state.error) std::rethrow_exception(state.error);
        if (state.exhausted) { out.status = CalibrationStatus::BudgetExhausted; break; }
        if (status != GSL_SUCCESS) { out.status = CalibrationStatus::Stalled; break; }
        ++out.iterations;
        out.simplexSize = gsl_multimin_fminimizer_size(m.get());
      }
    }
  }

  selectBest(out);
  return out;
}

}  // namespace sgf
