#include "CyclicTriaxialTest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "BinaryStream.h"
#include "Error.h"
#include "PortableMath.h"

namespace sgf {

CycleTracker::CycleTracker(double frequency, double p0, double deltaFailure, double pressureRatio)
    : frequency_(frequency), p0_(p0), deltaFailure_(deltaFailure), pressureRatio_(pressureRatio) {}

void CycleTracker::add(double time, double q, double p, double strain) {
  // A sample at the end of a step belongs to the cycle its time falls in; one exactly on a boundary
  // t = N/f closes cycle N (the step that ends there is the cycle's last).
  const long index = std::max(0L, static_cast<long>(std::ceil(time * frequency_)) - 1);
  while (open_ && index > index_) close();
  if (!open_) {
    current_ = CycleRecord{q, q, p, p, p, strain, strain};
    open_ = true;
    index_ = index;
  }
  if (q > current_.qMax) { current_.qMax = q; current_.pAtQMax = p; }
  if (q < current_.qMin) { current_.qMin = q; current_.pAtQMin = p; }
  current_.pEnd = p;
  current_.strainMax = std::max(current_.strainMax, strain);
  current_.strainMin = std::min(current_.strainMin, strain);
  if (!strain_.met) {
    strain_.met = current_.strainMax - current_.strainMin >= doubleAmplitude_;
    strain_.cycles = time * frequency_;
  }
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

void CycleTracker::save(std::ostream& out) const {
  using namespace binary;
  put(out, frequency_); put(out, p0_); put(out, deltaFailure_); put(out, pressureRatio_);
  putVector(out, cycles_);
  put(out, current_); put(out, open_); put(out, index_); put(out, degradation_); put(out, pressure_);
  put(out, strain_); put(out, doubleAmplitude_);
}

void CycleTracker::load(std::istream& in) {
  using namespace binary;
  get(in, frequency_); get(in, p0_); get(in, deltaFailure_); get(in, pressureRatio_);
  getVector(in, cycles_);
  get(in, current_); get(in, open_); get(in, index_); get(in, degradation_); get(in, pressure_);
  get(in, strain_); get(in, doubleAmplitude_);
}

CyclicTriaxialTest::CyclicTriaxialTest(Engine& engine, const CyclicTestOptions& o)
    : engine_(engine), o_(o), tracker_(o.frequency, 0, o.deltaFailure, o.pressureRatio) {
  if (!(o.frequency > 0)) badInput("cyclic test: the frequency must be positive");
  if (o.control == CyclicControl::Strain && !(o.csa > 0)) badInput("cyclic test: CSA must be positive");
  if (o.control == CyclicControl::Stress && !(o.csr > 0)) badInput("cyclic test: CSR must be positive");
  engine_.prepare();
  r_.p0 = engine_.meanStress();
  r_.voidRatio = engine_.voidRatio();
  if (!(r_.p0 > 0))  // δ_N, p/p0 and I all divide by it
    throw Error(ErrorKind::Physical, "cyclic test: the sample carries no stress (p0 = " + std::to_string(r_.p0) +
                                         " Pa): consolidate it to sigma0 first");
  tracker_ = CycleTracker(o.frequency, r_.p0, o.deltaFailure, o.pressureRatio);
  if (o.control == CyclicControl::Stress) {
    tracker_.trackStrain(o.doubleAmplitudeStrain);
    if (o_.maxStrainRate <= 0) o_.maxStrainRate = 2 * M_PI * o.frequency * o.doubleAmplitudeStrain;
    // dq/dε_zz of an isotropic fabric along this path, normal springs only: 0.6·K (a lower bound, so the
    // servo's effective gain is at most `servoGain`).
    stiffness_ = 0.6 * engine_.isotropicStiffness();
  }
  v0_ = engine_.cell().volume();
  t0_ = engine_.time();
  steps0_ = engine_.stepCount();
  diameter_ = o.grainDiameter > 0 ? o.grainDiameter : 2 * engine_.meanRadius();
  stopAt_ = o.cycleCap;
  // Strain control knows its peak rate before the first step: refuse (or warn) now rather than after a
  // whole cycle of a test that is not quasi-static. The stress servo's rate is known only as it runs.
  if (o.control == CyclicControl::Strain) checkInertialNumber(o.csa * 2 * M_PI * o.frequency);
}

void CyclicTriaxialTest::checkInertialNumber(double strainRate) {
  const double inertial = engine_.inertialNumber(strainRate, diameter_, r_.p0);
  if (warned_ || inertial <= o_.inertialLimit * (1 + 1e-3)) return;  // time scaling aims at the limit itself
  std::ostringstream os;
  os << "inertial number " << inertial << " exceeds the quasi-static limit " << o_.inertialLimit
     << ": lower the frequency or the density scaling";
  if (o_.refuseAboveInertialLimit) badInput(os.str());
  r_.warnings.push_back(os.str());
  warned_ = true;
}

namespace {
constexpr std::uint64_t kTestMagic = 0x31304c4359434753ull;  // "SGCYCL01"
}  // namespace

void CyclicTriaxialTest::save(std::ostream& out) const {
  using namespace binary;
  put(out, kTestMagic);
  put(out, o_);
  tracker_.save(out);
  put(out, r_.p0); put(out, r_.voidRatio); put(out, r_.inertialNumberMax);
  putVector(out, r_.history);
  put(out, static_cast<std::uint64_t>(r_.warnings.size()));
  for (const auto& w : r_.warnings) putString(out, w);
  put(out, v0_); put(out, t0_); put(out, diameter_); put(out, wallSeconds_); put(out, steps0_);
  put(out, stopAt_); put(out, warned_); put(out, finished_); put(out, strain_); put(out, stiffness_); put(out, appliedRateMax_);
  putString(out, r_.stopReason);
  if (!out) throw Error(ErrorKind::Runtime, "writing the cyclic test state failed");
}

CyclicTriaxialTest::CyclicTriaxialTest(Engine& engine, std::istream& in)
    : engine_(engine), tracker_(1, 0, 0, 0) {
  using namespace binary;
  std::uint64_t magic = 0;
  get(in, magic);
  if (magic != kTestMagic) throw Error(ErrorKind::Runtime, "not an sgf-mc cyclic test state (bad magic)");
  get(in, o_);
  tracker_.load(in);
  get(in, r_.p0); get(in, r_.voidRatio); get(in, r_.inertialNumberMax);
  getVector(in, r_.history);
  std::uint64_t warnings = 0;
  get(in, warnings);
  if (warnings > 1000) throw Error(ErrorKind::Runtime, "cyclic test state corrupt");
  for (std::uint64_t k = 0; k < warnings; ++k) r_.warnings.push_back(getString(in));
  get(in, v0_); get(in, t0_); get(in, diameter_); get(in, wallSeconds_); get(in, steps0_);
  get(in, stopAt_); get(in, warned_); get(in, finished_); get(in, strain_); get(in, stiffness_); get(in, appliedRateMax_);
  r_.stopReason = getString(in);
}

void CyclicTriaxialTest::stepOnce() {
  const double omega = 2 * M_PI * o_.frequency;
  const bool stress = o_.control == CyclicControl::Stress;
  const double strainRateMax = stress ? o_.maxStrainRate : o_.csa * omega;
  const double dt = engine_.timeStep();
  const double t = engine_.time() - t0_;
  double rate;  // ε̇_zz, compression positive
  if (stress) {
    const double target = o_.csr * o_.sigma0 * portable::sin(omega * (t + dt));
    const double error = target - engine_.deviatorStress();
    rate = std::clamp(o_.servoGain * error / std::max(stiffness_, 1.0) / dt, -o_.maxStrainRate, o_.maxStrainRate);
  } else {
    rate = o_.csa * (portable::sin(omega * (t + dt)) - portable::sin(omega * t)) / dt;
  }
  strain_ = stress ? strain_ + rate * dt : o_.csa * portable::sin(omega * (t + dt));
  Mat3 l = Mat3::Zero();
  l(2, 2) = -rate;
  l(0, 0) = l(1, 1) = 0.5 * rate;
  engine_.setVelocityGradient(l);
  engine_.step();
  const double now = engine_.time() - t0_;
  const double p = engine_.meanStress(), q = engine_.deviatorStress();
  // Strain control: the peak rate of the sine; stress control: the rate the servo applies.
  const double peakRate = stress ? std::abs(rate) : strainRateMax;
  if (p > 0 && !tracker_.byPressure().met)
    r_.inertialNumberMax = std::max(r_.inertialNumberMax, engine_.inertialNumber(peakRate, diameter_, p));
  if (stress) appliedRateMax_ = std::max(appliedRateMax_, std::abs(rate));
  if (o_.historyEvery && (engine_.stepCount() - steps0_) % o_.historyEvery == 0)
    r_.history.push_back({now, strain_, q, p, engine_.coordinationNumber()});
  const std::size_t completed = tracker_.cycles().size();
  tracker_.add(now, q, p, strain_);
  if (tracker_.cycles().size() == completed) return;

  // A cycle has just closed. The stress servo adopts that cycle's secant stiffness, which falls as the
  // sample softens (a fixed initial estimate would let q lag its target more and more).
  if (stress) {
    const CycleRecord& c = tracker_.cycles().back();
    const double secant = (c.qMax - c.qMin) / (c.strainMax - c.strainMin);
    if (std::isfinite(secant) && secant > 0) stiffness_ = secant;
  }
  // The inertial guard, then the stopping rule.
  checkInertialNumber(stress ? appliedRateMax_ : strainRateMax);
  const int n = static_cast<int>(tracker_.cycles().size());
  const bool a = stress ? tracker_.byStrain().met : tracker_.byDegradation().met;
  const bool b = tracker_.byPressure().met;
  if ((a || b) && stopAt_ == o_.cycleCap) stopAt_ = std::min(o_.cycleCap, n + o_.cyclesAfterFirst);
  if (a && b) {
    r_.stopReason = "both criteria";
    finished_ = true;
  } else if (n >= stopAt_) {
    r_.stopReason = n >= o_.cycleCap ? "cycle cap" : "after first criterion";
    finished_ = true;
  }
}

bool CyclicTriaxialTest::advance(std::uint64_t maxSteps) {
  const auto wall0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < maxSteps && !finished_; ++k) stepOnce();
  if (finished_) engine_.setVelocityGradient(Mat3::Zero());
  wallSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return finished_;
}

CyclicTestResult CyclicTriaxialTest::result() const {
  CyclicTestResult r = r_;
  r.cycles = tracker_.cycles();
  for (std::size_t k = 0; k < r.cycles.size(); ++k) r.delta.push_back(tracker_.delta(k));
  r.byDegradation = tracker_.byDegradation();
  r.byPressure = tracker_.byPressure();
  r.byStrain = tracker_.byStrain();
  r.control = o_.control;
  r.csa = r.cycles.empty() ? 0.0 : 0.5 * (r.cycles[0].strainMax - r.cycles[0].strainMin);
  const double rate = o_.control == CyclicControl::Stress ? appliedRateMax_ : o_.csa * 2 * M_PI * o_.frequency;
  r.inertialNumber = engine_.inertialNumber(rate, diameter_, r_.p0);
  r.csr = r.cycles.empty() ? 0.0 : r.cycles[0].qMax / o_.sigma0;
  r.volumeDrift = std::abs(engine_.cell().volume() / v0_ - 1);
  r.steps = engine_.stepCount() - steps0_;
  r.wallSeconds = wallSeconds_;
  return r;
}

CyclicTestResult runCyclicTest(Engine& engine, const CyclicTestOptions& o) {
  CyclicTriaxialTest test(engine, o);
  while (!test.advance(1u << 20)) {
  }
  return test.result();
}

}  // namespace sgf
