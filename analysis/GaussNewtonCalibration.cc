#include "GaussNewtonCalibration.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "Error.h"
#include "PortableMath.h"

namespace sgf {

namespace {

// Points stay this far inside [0, 1]: a bound is a valid value, but a finite-difference step from it
// must have somewhere to go.
constexpr double kEdge = 1e-3;
constexpr double kLn10 = 2.302585092994045684;  // 10^x as exp(x·ln 10): the damping must not depend on libm

SimplexSettings simplexSettings(const GaussNewtonSettings& s, std::size_t n) {
  SimplexSettings out;
  out.maxEvaluations = std::max(s.maxEvaluations, static_cast<int>(n) + 1);
  out.failurePenalty = s.failurePenalty;
  out.censored = s.censored;
  return out;
}

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> k(v.size());
  if (!v.empty()) std::memcpy(k.data(), v.data(), v.size() * sizeof(double));
  return k;
}

struct Evaluated {
  Eigen::VectorXd z, r;
  double f = 0;
};

}  // namespace

GaussNewtonCalibration::GaussNewtonCalibration(std::vector<CalibrationParameter> parameters,
                                               std::vector<CalibrationTarget> targets, GaussNewtonSettings settings)
    : base_(parameters, targets, simplexSettings(settings, parameters.size())), settings_(settings) {
  const auto n = static_cast<int>(base_.parameters().size());
  if (settings_.maxEvaluations < n + 1)
    badInput("calibration: a budget of " + std::to_string(settings_.maxEvaluations) +
             " evaluations cannot hold the first model's " + std::to_string(n + 1) + " points");
  if (!(settings_.minRadius > 0 && settings_.minRadius <= settings_.initialRadius &&
        settings_.initialRadius <= settings_.maxRadius && settings_.maxRadius < 1))
    badInput("calibration: trust radii need 0 < min <= initial <= max < 1");
}

std::vector<double> GaussNewtonCalibration::toPhysical(const std::vector<double>& z) const {
  const auto& ps = base_.parameters();
  std::vector<double> v(ps.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const CalibrationParameter& p = ps[i];
    const double t = std::clamp(z.at(i), 0.0, 1.0);
    v[i] = p.valueAt(t);
  }
  return v;
}

std::vector<double> GaussNewtonCalibration::toNormalised(const std::vector<double>& values) const {
  const auto& ps = base_.parameters();
  std::vector<double> z(ps.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    z[i] = ps[i].unitOf(values.at(i));
  }
  return z;
}

std::vector<double> GaussNewtonCalibration::residuals(const PointResult& result) const {
  const auto& targets = base_.targets();
  if (result.targets.size() != targets.size())
    throw Error(ErrorKind::Runtime, "calibration: a result has " + std::to_string(result.targets.size()) +
                                        " targets, expected " + std::to_string(targets.size()));
  const double penalty = settings_.failurePenalty;
  std::vector<double> r;
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const CalibrationTarget& t = targets[j];
    const TargetResult& x = result.targets[j];
    const bool usable = x.outcome == TestOutcome::Liquefied ||
                        (x.outcome == TestOutcome::Censored && settings_.censored == CensoredPolicy::AsCap);
    if (t.weight > 0) {
      const double d = portable::log(x.cycles) - portable::log(t.cycles);
      r.push_back(usable && x.cycles > 0 && std::isfinite(d) ? std::sqrt(t.weight) * d : std::sqrt(t.weight * penalty));
    }
    if (t.csrWeight > 0) {
      const double e = (x.csr - t.csr) / t.csr;
      r.push_back(x.outcome != TestOutcome::Failed && std::isfinite(e) ? std::sqrt(t.csrWeight) * e
                                                                           : std::sqrt(t.csrWeight * penalty));
    }
  }
  return r;
}

CalibrationResult GaussNewtonCalibration::run(const Evaluator& evaluate, EvaluationCache& cache, const Observer& observe) const {
  CalibrationResult out;
  const auto n = static_cast<Eigen::Index>(base_.parameters().size());
  std::map<std::vector<std::uint64_t>, int> seen;

  // Evaluates a batch of normalised points (cache first), records each in the history; false once the
  // budget cannot hold the whole batch (nothing of that batch is recorded then).
  const auto batch = [&](const std::vector<Eigen::VectorXd>& zs, std::vector<Evaluated>& got) {
    got.clear();
    if (static_cast<int>(out.history.size() + zs.size()) > settings_.maxEvaluations) return false;
    std::vector<std::vector<double>> physical, misses;
    std::map<std::vector<std::uint64_t>, int> unique;
    for (const Eigen::VectorXd& z : zs) {
      physical.push_back(toPhysical(std::vector<double>(z.data(), z.data() + n)));
      if (!cache.find(physical.back()) && unique.emplace(bits(physical.back()), 0).second) misses.push_back(physical.back());
    }
    if (!misses.empty()) {
      const std::vector<PointResult> fresh = evaluate(misses);
      ++out.evaluatorCalls;
      out.evaluatorPoints += static_cast<int>(misses.size());
      if (fresh.size() != misses.size())
        throw Error(ErrorKind::Runtime, "calibration: the evaluator returned " + std::to_string(fresh.size()) +
                                            " results for " + std::to_string(misses.size()) + " points");
      for (std::size_t k = 0; k < misses.size(); ++k) cache.insert(misses[k], fresh[k]);
    }
    for (std::size_t k = 0; k < zs.size(); ++k) {
      CalibrationEvaluation e;
      e.index = static_cast<int>(out.history.size());
      e.parameters = physical[k];
      e.transformed = std::vector<double>(zs[k].data(), zs[k].data() + n);
      e.result = *cache.find(e.parameters);
      e.objective = base_.objective(e.result, &e.terms);
      e.firstIndex = seen.emplace(bits(e.parameters), e.index).first->second;
      out.history.push_back(e);
      if (observe) observe(out.history.back());
      const std::vector<double> r = residuals(e.result);
      got.push_back({zs[k], Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())), e.objective});
    }
    return true;
  };
  // Steps of size h along each axis from z, inwards where the outward step would leave the box.
  const auto axisPoints = [&](const Eigen::VectorXd& z, double h, std::vector<double>& steps) {
    std::vector<Eigen::VectorXd> pts;
    steps.clear();
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::VectorXd y = z;
      const double s = z[i] + h <= 1 - kEdge ? h : -h;
      y[i] = std::clamp(z[i] + s, kEdge, 1 - kEdge);
      steps.push_back(y[i] - z[i]);
      pts.push_back(y);
    }
    return pts;
  };

  double radius = settings_.initialRadius;
  Evaluated centre;
  Eigen::MatrixXd jac;
  // The model from finite differences at `centre` (one batch, with `centre` itself when it is new).
  const auto buildModel = [&](bool withCentre) {
    std::vector<double> steps;
    std::vector<Eigen::VectorXd> pts = axisPoints(centre.z, radius, steps);
    if (withCentre) pts.insert(pts.begin(), centre.z);
    std::vector<Evaluated> got;
    if (!batch(pts, got)) return false;
    if (withCentre) {
      centre = got.front();
      got.erase(got.begin());
    }
    jac.resize(centre.r.size(), n);
    for (Eigen::Index i = 0; i < n; ++i) jac.col(i) = (got[i].r - centre.r) / steps[i];
    // A better point among the axis points becomes the centre (the model is linear: J holds for it too).
    for (const Evaluated& g : got)
      if (g.f < centre.f) centre = g;
    return true;
  };

  {
    std::vector<double> start;
    for (const CalibrationParameter& p : base_.parameters()) start.push_back(p.start);
    const std::vector<double> z0 = toNormalised(start);
    centre.z = Eigen::Map<const Eigen::VectorXd>(z0.data(), n).cwiseMax(kEdge).cwiseMin(1 - kEdge);
  }
  out.status = CalibrationStatus::BudgetExhausted;
  if (buildModel(true)) {
    int failures = 0;
    for (;;) {
      if (radius < settings_.minRadius) {
        out.status = CalibrationStatus::Converged;
        break;
      }
      // Levenberg–Marquardt step of the linear model inside the radius: the Gauss–Newton step when it fits,
      // else the λ (by bisection on ln λ) whose step has the radius as its length.
      const Eigen::MatrixXd jtj = jac.transpose() * jac;
      const Eigen::VectorXd g = jac.transpose() * centre.r;
      const double scale = std::max(jtj.diagonal().maxCoeff(), 1e-12);
      const auto stepFor = [&](double lambda) -> Eigen::VectorXd {
        Eigen::MatrixXd a = jtj;
        a.diagonal().array() += lambda * scale + 1e-12 * scale;
        return a.ldlt().solve(-g);
      };
      Eigen::VectorXd s = stepFor(0);
      if (!(s.norm() <= radius)) {
        double lo = -12, hi = 12;  // log10 λ
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi);
          (stepFor(portable::exp(mid * kLn10)).norm() > radius ? lo : hi) = mid;
        }
        s = stepFor(portable::exp(hi * kLn10));
      }
      const Eigen::VectorXd trial = (centre.z + s).cwiseMax(kEdge).cwiseMin(1 - kEdge);
      s = trial - centre.z;
      const double predicted = centre.f - (centre.r + jac * s).squaredNorm();
      if (s.norm() < 1e-12 || !(predicted > 0)) {  // the model sees no descent at this radius
        radius *= 0.5;
        continue;
      }
      std::vector<Evaluated> got;
      if (!batch({trial}, got)) break;
      ++out.iterations;
      const Evaluated& t = got.front();
      // Broyden's update keeps the model exact along the step just taken.
      jac += ((t.r - centre.r - jac * s) * s.transpose()) / s.squaredNorm();
      const double ratio = (centre.f - t.f) / predicted;
      if (t.f < centre.f) {
        centre = t;
        failures = 0;
        if (ratio > 0.5 && s.norm() > 0.9 * radius) radius = std::min(2 * radius, settings_.maxRadius);
        else if (ratio < 0.25) radius *= 0.5;
      } else {
        radius *= 0.5;
        if (++failures >= 2 && radius >= settings_.minRadius) {
          failures = 0;
          if (!buildModel(false)) break;
        }
      }
    }
  }
  out.simplexSize = radius;

  selectBest(out);
  return out;
}

}  // namespace sgf
