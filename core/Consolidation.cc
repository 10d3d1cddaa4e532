#include "Consolidation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "Error.h"
#include "IsotropicCompression.h"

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
  c.stopRequested = o.stopRequested;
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

void settle(Engine& e, const ConsolidationOptions& o) {
  e.setVelocityGradient(Mat3::Zero());
  for (std::uint64_t k = 0; k < o.maxStepsPerStage; k += 100) {
    pollStop(o.stopRequested);
    e.run(100);
    if (e.unbalancedForceRatio() <= o.unbalancedTolerance) return;
  }
}

}  // namespace

ConsolidationResult consolidate(Engine& engine, const ContactParams& calibrated, const ConsolidationOptions& o) {
  ConsolidationResult r;
  const std::uint64_t start = engine.stepCount();
  r.voidRatioBefore = engine.voidRatio();
  ContactParams law = calibrated;
  law.frictionDeg = o.initialFrictionDeg;
  law.rolling = calibrated.rolling && o.rollingDuringCompression;
  law.twisting = calibrated.twisting && o.rollingDuringCompression;
  engine.setContactParams(law);

  // 1. Compression at the initial friction.
  CompressionResult c = compressIsotropically(engine, servo(o));
  if (!c.converged) notSettled(engine, o, o.initialFrictionDeg);
  r.voidRatioInitial = engine.voidRatio();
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
  CompressionOptions toTarget = servo(o);
  toTarget.stopAtVoidRatio = o.targetVoidRatio;
  double mu = o.initialFrictionDeg;
  while (engine.voidRatio() > o.targetVoidRatio) {
    if (mu == 0) outOfReach(o, engine.voidRatio(), "at zero friction: the target is denser than this sample gets");
    mu = o.frictionStepDeg > 0 ? mu - o.frictionStepDeg
                               : std::atan(o.frictionFactor * std::tan(mu * M_PI / 180)) * 180 / M_PI;
    if (mu < o.minFrictionDeg) mu = 0;
    law.frictionDeg = mu;
    engine.setContactParams(law);
    ++r.frictionSteps;
    c = compressIsotropically(engine, toTarget);
    if (!c.reachedVoidRatio && !c.converged)
      notSettled(engine, o, mu);
  }
  r.frictionAtTargetDeg = mu;

  // 3. Calibrated parameters at constant volume, re-servo when p drifted.
  engine.setContactParams(calibrated);
  settle(engine, o);
  if (std::abs(engine.meanStress() - o.sigma0) > o.pressureTolerance * o.sigma0) {
    compressIsotropically(engine, servo(o));
    settle(engine, o);
    r.reServoed = true;
  }
  r.voidRatio = engine.voidRatio();
  r.pressure = engine.meanStress();
  r.coordination = engine.coordinationNumber();
  r.unbalanced = engine.unbalancedForceRatio();
  r.steps = engine.stepCount() - start;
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
