#include "Consolidation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "Error.h"
#include "IsotropicCompression.h"
#include "PortableMath.h"

namespace sgf {

namespace {

constexpr double kMaxRelativeOverlap = 0.01;  // ⟨u_n / r⟩ above which e stops describing the packing

CompressionOptions servo(const ConsolidationOptions& o) {
  CompressionOptions c;
  c.targetPressure = o.sigma0;
  c.pressureTolerance = o.pressureTolerance;
  c.unbalancedTolerance = o.unbalancedTolerance;
  c.maxStrainPerStep = o.maxStrainPerStep;
  c.maxSteps = o.maxStepsPerStage;
  return c;
}

[[noreturn]] void outOfReach(const ConsolidationOptions& o, double reached, const std::string& why) {
  std::ostringstream os;
  os.precision(4);
  os << "target void ratio e0 = " << o.targetVoidRatio << " is out of reach: e = " << reached << " " << why;
  throw Error(ErrorKind::Physical, os.str());
}

[[noreturn]] void notSettled(const Engine& e, const ConsolidationOptions& o, double mu) {
  throw Error(ErrorKind::Numerical,
              "consolidation servo did not reach equilibrium within " + std::to_string(o.maxStepsPerStage) +
                  " steps at friction " + std::to_string(mu) + "° (step " + std::to_string(e.stepCount()) +
                  ", p = " + std::to_string(e.meanStress()) + " Pa, e = " + std::to_string(e.voidRatio()) +
                  ", unbalanced force ratio " + std::to_string(e.unbalancedForceRatio()) +
                  "): raise consolidation.max_steps (stiffer contacts need proportionally more steps) or "
                  "loosen consolidation.unbalanced_tolerance");
}

std::string stateText(const Engine& e, const ConsolidationOptions& o, double mu) {
  std::ostringstream s;
  s.precision(4);
  s << "friction " << mu << "°, p = " << e.meanStress() / 1e3 << " kPa (σ0 " << o.sigma0 / 1e3 << "), e = "
    << e.voidRatio() << " (e0 " << o.targetVoidRatio << "), unbalanced force ratio " << e.unbalancedForceRatio();
  return s.str();
}

// What every stage polls (every 100 steps): the interrupt, and the steps against the plan's
// expectation, so that a consolidation that makes no progress says so and ends instead of running on
// silently for hours.
class Watch {
 public:
  Watch(const Engine& e, const ConsolidationOptions& o) : e_(e), o_(o), start_(e.stepCount()) {}
  void friction(double mu) { mu_ = mu; }
  bool operator()() {
    if (o_.expectedSteps > 0) {
      const std::uint64_t steps = e_.stepCount() - start_;
      // A raised consolidation.max_steps raises the bound with it: the user expects a long consolidation.
      const double raised = std::max(1.0, static_cast<double>(o_.maxStepsPerStage) / ConsolidationOptions{}.maxStepsPerStage);
      const auto bound = static_cast<std::uint64_t>(raised * static_cast<double>(o_.expectedSteps * ConsolidationOptions::kNoProgressFactor));
      if (steps >= bound)
        throw Error(ErrorKind::Numerical,
                    "consolidation made no progress in " + std::to_string(steps) + " steps (the plan expects " +
                        std::to_string(o_.expectedSteps) + "; at " + stateText(e_, o_, mu_) +
                        "): lower numerics.time_step_factor, or raise consolidation.max_steps if the contacts are "
                        "much stiffer than the calibrated law's");
      while (o_.onSlow && next_ < ConsolidationOptions::kNoProgressFactor && steps >= next_ * o_.expectedSteps) {
        o_.onSlow("consolidation slower than planned: step " + std::to_string(steps) + ", " + std::to_string(next_) +
                  " times the plan's " + std::to_string(o_.expectedSteps) + ", at " + stateText(e_, o_, mu_));
        next_ *= 2;
      }
    }
    return o_.stopRequested && o_.stopRequested();
  }

 private:
  const Engine& e_;
  const ConsolidationOptions& o_;
  std::uint64_t start_, next_ = 2;
  double mu_ = o_.initialFrictionDeg;
};

void settle(Engine& e, const ConsolidationOptions& o, const std::function<bool()>& poll) {
  e.setVelocityGradient(Mat3::Zero());
  for (std::uint64_t k = 0; k < o.maxStepsPerStage; k += 100) {
    pollStop(poll);
    e.run(100);
    if (e.unbalancedForceRatio() <= o.unbalancedTolerance) return;
  }
}

// The consolidation's damping for the scope of consolidate(), the engine's own again after it, also
// when a stage throws.
class DampingDuring {
 public:
  DampingDuring(Engine& e, double damping) : e_(e), own_(e.settings().damping) {
    if (damping >= 0) e_.setDamping(damping);
  }
  ~DampingDuring() { e_.setDamping(own_); }
  DampingDuring(const DampingDuring&) = delete;
  DampingDuring& operator=(const DampingDuring&) = delete;

 private:
  Engine& e_;
  double own_;
};

}  // namespace

ConsolidationResult consolidate(Engine& engine, const ContactParams& calibrated, const ConsolidationOptions& o) {
  ConsolidationResult r;
  const std::uint64_t start = engine.stepCount();
  r.voidRatioBefore = engine.voidRatio();
  const DampingDuring damping(engine, o.damping);
  ContactParams law = calibrated;
  law.frictionDeg = o.initialFrictionDeg;
  Watch watch(engine, o);
  const std::function<bool()> poll = [&watch] { return watch(); };
  const auto watched = [&](CompressionOptions c) {
    c.stopRequested = poll;
    return c;
  };
  law.rolling = calibrated.rolling && o.rollingDuringCompression;
  law.twisting = calibrated.twisting && o.rollingDuringCompression;
  engine.setContactParams(law);

  // 1. Compression at the initial friction.
  CompressionResult c = compressIsotropically(engine, watched(servo(o)));
  if (!c.converged) notSettled(engine, o, o.initialFrictionDeg);
  r.voidRatioInitial = engine.voidRatio();
  r.compressionSteps = engine.stepCount() - start;
  if (r.voidRatioInitial < o.targetVoidRatio) {
    // Soft contacts at σ0 overlap so much that e (overlaps ignored) falls: then friction is not the fix.
    const double overlap = engine.meanRelativeOverlap();
    std::ostringstream soft;
    soft.precision(3);
    if (overlap > kMaxRelativeOverlap)
      soft << "; the contacts overlap by " << 100 * overlap << " % of the smaller radius on average, so the "
           << "contact stiffness is too low for σ0 (raise contact.k_per_m, or contact.young_modulus_MPa, until it is below "
           << 100 * kMaxRelativeOverlap << " %)";
    outOfReach(o, r.voidRatioInitial,
               "already at σ0 with the initial friction of " + std::to_string(static_cast<int>(o.initialFrictionDeg)) +
                   "°: the target is looser than this sample gets (raise the initial friction)" + soft.str());
  }

  // 2. Friction reduction at σ0 until e ≤ e0.
  CompressionOptions toTarget = watched(servo(o));
  toTarget.stopAtVoidRatio = o.targetVoidRatio;
  double mu = o.initialFrictionDeg;
  while (engine.voidRatio() > o.targetVoidRatio) {
    if (mu == 0) outOfReach(o, engine.voidRatio(), "at zero friction: the target is denser than this sample gets");
    mu = o.frictionStepDeg > 0 ? mu - o.frictionStepDeg
                               : portable::atan(o.frictionFactor * portable::tan(mu * M_PI / 180)) * 180 / M_PI;
    if (mu < o.minFrictionDeg) mu = 0;
    law.frictionDeg = mu;
    engine.setContactParams(law);
    watch.friction(mu);
    ++r.frictionSteps;
    c = compressIsotropically(engine, toTarget);
    if (!c.reachedVoidRatio && !c.converged)
      notSettled(engine, o, mu);
  }
  r.frictionAtTargetDeg = mu;
  r.reductionSteps = engine.stepCount() - start - r.compressionSteps;

  // 3. Calibrated parameters at constant volume, re-servo when p drifted.
  engine.setContactParams(calibrated);
  watch.friction(calibrated.frictionDeg);
  settle(engine, o, poll);
  if (std::abs(engine.meanStress() - o.sigma0) > o.pressureTolerance * o.sigma0) {
    compressIsotropically(engine, watched(servo(o)));
    settle(engine, o, poll);
    r.reServoed = true;
  }
  r.voidRatio = engine.voidRatio();
  r.pressure = engine.meanStress();
  r.coordination = engine.coordinationNumber();
  r.unbalanced = engine.unbalancedForceRatio();
  r.steps = engine.stepCount() - start;
  r.finalSteps = r.steps - r.compressionSteps - r.reductionSteps;
  return r;
}

ConsolidationResult restabilise(Engine& engine, const ContactParams& law, const RestabiliseOptions& o) {
  ConsolidationResult r;
  r.asIs = true;
  const std::uint64_t start = engine.stepCount();
  engine.setContactParams(law);
  engine.setVelocityGradient(Mat3::Zero());
  engine.prepare();
  r.voidRatioBefore = engine.voidRatio();
  r.pressureBefore = engine.meanStress();
  r.coordinationBefore = engine.coordinationNumber();
  r.frictionAtTargetDeg = law.frictionDeg;
  r.voidRatioInitial = r.voidRatioBefore;
  r.settled = false;
  double p = r.pressureBefore;
  for (std::uint64_t done = 0; done < o.maxSteps;) {
    pollStop(o.stopRequested);
    const std::uint64_t n = std::min(o.window, o.maxSteps - done);
    engine.run(n);
    done += n;
    const double now = engine.meanStress();
    if (o.pressureChange > 0 && n == o.window && std::abs(now - p) <= o.pressureChange * std::abs(now)) {
      r.settled = true;
      break;
    }
    p = now;
  }
  r.voidRatio = engine.voidRatio();
  r.pressure = engine.meanStress();
  r.coordination = engine.coordinationNumber();
  r.unbalanced = engine.unbalancedForceRatio();
  r.steps = engine.stepCount() - start;
  return r;
}

}  // namespace sgf
