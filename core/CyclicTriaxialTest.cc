#include "CyclicTriaxialTest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "Error.h"

namespace sgf {

CycleTracker::CycleTracker(double frequency, double p0, double deltaFailure, double pressureRatio)
    : frequency_(frequency), p0_(p0), deltaFailure_(deltaFailure), pressureRatio_(pressureRatio) {}

void CycleTracker::add(double time, double q, double p) {
  // A sample at the end of a step belongs to the cycle its time falls in; one exactly on a boundary
  // t = N/f closes cycle N (the step that ends there is the cycle's last).
  const long index = std::max(0L, static_cast<long>(std::ceil(time * frequency_)) - 1);
  while (open_ && index > index_) close();
  if (!open_) {
    current_ = CycleRecord{q, q, p, p, p};
    open_ = true;
    index_ = index;
  }
  if (q > current_.qMax) { current_.qMax = q; current_.pAtQMax = p; }
  if (q < current_.qMin) { current_.qMin = q; current_.pAtQMin = p; }
  current_.pEnd = p;
  if (!pressure_.met && p <= pressureRatio_ * p0_) {
    pressure_.met = true;
    pressure_.cycles = time * frequency_;
  }
  if (!pressure_.met) pressure_.cycles = time * frequency_;
}

void CycleTracker::close() {
  cycles_.push_back(current_);
  open_ = false;
  ++index_;
  const std::size_t n = cycles_.size();
  if (degradation_.met) return;
  degradation_.cycles = static_cast<double>(n);
  if (n < 2 || cycles_[0].qMax <= 0) return;
  const double now = delta(n - 1);
  if (now > deltaFailure_) return;
  // Linear between cycle n−1 (δ above δ_f) and cycle n (at or below).
  const double before = delta(n - 2);
  degradation_.met = true;
  degradation_.cycles = static_cast<double>(n - 1) + (before - deltaFailure_) / (before - now);
}

void CycleTracker::finish() {
  if (open_) close();
}

CyclicTestResult runCyclicTest(Engine& engine, const CyclicTestOptions& o) {
  if (!(o.csa > 0) || !(o.frequency > 0)) badInput("cyclic test: CSA and frequency must be positive");
  const auto wall0 = std::chrono::steady_clock::now();
  engine.prepare();
  CyclicTestResult r;
  r.p0 = engine.meanStress();
  r.voidRatio = engine.voidRatio();
  const double v0 = engine.cell().volume();
  const double d = o.grainDiameter > 0 ? o.grainDiameter : 2 * engine.meanRadius();
  const double omega = 2 * M_PI * o.frequency;
  const double t0 = engine.time();
  const std::uint64_t steps0 = engine.stepCount();
  CycleTracker tracker(o.frequency, r.p0, o.deltaFailure, o.pressureRatio);
  double tLocal = 0;
  const double strainRateMax = o.csa * omega;
  int stopAt = o.cycleCap;
  bool warned = false;

  for (;;) {
    const double dt = engine.timeStep();
    const double rate = o.csa * (std::sin(omega * (tLocal + dt)) - std::sin(omega * tLocal)) / dt;
    Mat3 l = Mat3::Zero();
    l(2, 2) = -rate;
    l(0, 0) = l(1, 1) = 0.5 * rate;
    engine.setVelocityGradient(l);
    engine.step();
    tLocal = engine.time() - t0;
    const double p = engine.meanStress(), q = engine.deviatorStress();
    if (p > 0 && !tracker.byPressure().met) {
      const double inertial = engine.inertialNumber(strainRateMax, d, p);
      if (inertial > r.inertialNumberMax) r.inertialNumberMax = inertial;
    }
    if (o.historyEvery && (engine.stepCount() - steps0) % o.historyEvery == 0)
      r.history.push_back({tLocal, o.csa * std::sin(omega * tLocal), q, p, engine.coordinationNumber()});
    const std::size_t completed = tracker.cycles().size();
    tracker.add(tLocal, q, p);
    if (tracker.cycles().size() == completed) continue;
    // A cycle has just closed: inertial guard on p0 (known after the first steps), stopping rule.
    if (!warned && engine.inertialNumber(strainRateMax, d, r.p0) > o.inertialLimit) {
      std::ostringstream os;
      os << "inertial number " << engine.inertialNumber(strainRateMax, d, r.p0) << " exceeds the quasi-static limit "
         << o.inertialLimit << ": lower the frequency or the density scaling";
      if (o.refuseAboveInertialLimit) badInput(os.str());
      r.warnings.push_back(os.str());
      warned = true;
    }
    const int n = static_cast<int>(tracker.cycles().size());
    const bool a = tracker.byDegradation().met, b = tracker.byPressure().met;
    if ((a || b) && stopAt == o.cycleCap) stopAt = std::min(o.cycleCap, n + o.cyclesAfterFirst);
    if (a && b) { r.stopReason = "both criteria"; break; }
    if (n >= stopAt) { r.stopReason = n >= o.cycleCap ? "cycle cap" : "after first criterion"; break; }
  }
  engine.setVelocityGradient(Mat3::Zero());

  r.cycles = tracker.cycles();
  for (std::size_t k = 0; k < r.cycles.size(); ++k) r.delta.push_back(tracker.delta(k));
  r.byDegradation = tracker.byDegradation();
  r.byPressure = tracker.byPressure();
  r.inertialNumber = engine.inertialNumber(strainRateMax, d, r.p0);
  r.csr = r.cycles.empty() ? 0.0 : r.cycles[0].qMax / o.sigma0;
  r.volumeDrift = std::abs(engine.cell().volume() / v0 - 1);
  r.steps = engine.stepCount() - steps0;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace sgf
