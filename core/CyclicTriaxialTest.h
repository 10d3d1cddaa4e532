#pragma once
// Driver: strain-controlled undrained (constant-volume) cyclic triaxial test (core/README.md §5).
//   ε_zz(t) = CSA·sin(2πf·t), compression positive (axial shortening first), ε_xx = ε_yy = −ε_zz/2.
// ε is the logarithmic strain: H_zz = H_zz(0)·exp(−ε_zz). Each step applies L_zz·Δt = −(ε(t+Δt) − ε(t)),
// so the strain telescopes to the sine exactly and tr L = 0 keeps the volume to round-off.
// Cycle N is [(N−1)/f, N/f). Liquefaction, both recorded:
//   (a) δ_N = q_max,N / q_max,1 ≤ δ_f         (N_U: fractional, linear between the cycles around the crossing)
//   (b) p ≤ ratio·p0                           (N_U_p: the time of the first step below, in cycles)
// The test runs until both are met, or `cyclesAfterFirst` cycles after the first, or the cycle cap; a
// criterion never met is censored at the cycles run.
//
// Stress control (the link between the stress and strain approaches) prescribes q(t) = CSR·σ0·sin(2πf·t)
// at constant volume through a servo on ε̇_zz; there δ stays near 1 until collapse, so its criteria are
//   (a') the double-amplitude axial strain within a cycle ≥ `doubleAmplitudeStrain` (5 %, ASTM D5311)
//   (b)  p ≤ ratio·p0, as above,
// and N_U is (a').
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "Engine.h"

namespace sgf {

enum class CyclicControl { Strain, Stress };

struct CyclicTestOptions {
  CyclicControl control = CyclicControl::Strain;
  double csa = 0.002;            // strain control: single-amplitude axial strain (0.002 = 0.2 %)
  double csr = 0.2;              // stress control: amplitude of q/σ0
  double doubleAmplitudeStrain = 0.05;  // stress control: criterion (a')
  double servoGain = 0.2;        // stress control: fraction of the q error closed per step
  double maxStrainRate = 0;      // stress control: cap of |ε̇_zz| [1/s]; 0 = 2πf·doubleAmplitudeStrain
  double frequency = 0.0083;     // f [Hz]
  double sigma0 = 1e5;           // confining pressure of the consolidation [Pa]: CSR = q_max,1/σ0
  double deltaFailure = 0.05;    // δ_f of criterion (a)
  double pressureRatio = 0.05;   // criterion (b): p ≤ ratio·p0
  int cyclesAfterFirst = 3;      // cycles run after the first criterion is met
  int cycleCap = 200;
  double grainDiameter = 0;      // d of the inertial number [m]; 0: the mean diameter
  double inertialLimit = 1e-3;   // quasi-static bound on I = ε̇·d·sqrt(ρ/p)
  bool refuseAboveInertialLimit = false;  // else a warning in the result
  std::uint64_t historyEvery = 0;         // steps between history samples; 0 keeps no history
};

struct CycleRecord {
  double qMax = 0, qMin = 0;         // [Pa] compression and extension peaks of the cycle
  double pAtQMax = 0, pAtQMin = 0;   // [Pa]
  double pEnd = 0;                   // p at the end of the cycle [Pa]
  double strainMax = 0, strainMin = 0;  // ε_zz extremes of the cycle (compression positive)
};

struct HistorySample {
  double time, strainZZ, q, p, coordination;
};

struct Criterion {
  bool met = false;
  double cycles = 0;  // N_U when met; the cycles run when censored
};

/// Folds step samples into cycles and detects both criteria; the DEM-free half of the test, so it can be
/// checked on synthetic series.
class CycleTracker {
public:
  CycleTracker(double frequency, double p0, double deltaFailure, double pressureRatio);
  /// One sample at the end of a step at time t [s] (t > 0, increasing), with the axial strain ε_zz.
  void add(double time, double q, double p, double strain = 0);
  /// Closes the cycle in progress (at the end of the test) if it holds samples.
  void finish();
  const std::vector<CycleRecord>& cycles() const { return cycles_; }  // completed cycles
  double delta(std::size_t cycle) const { return cycles_[cycle].qMax / cycles_[0].qMax; }
  const Criterion& byDegradation() const { return degradation_; }
  const Criterion& byPressure() const { return pressure_; }
  /// (a'): double-amplitude strain within a cycle ≥ the given bound (set with trackStrain).
  const Criterion& byStrain() const { return strain_; }
  void trackStrain(double doubleAmplitude) { doubleAmplitude_ = doubleAmplitude; }
  void save(std::ostream& out) const;
  void load(std::istream& in);

private:
  void close();
  double frequency_, p0_, deltaFailure_, pressureRatio_;
  std::vector<CycleRecord> cycles_;
  CycleRecord current_;
  bool open_ = false;
  long index_ = 0;  // 0-based index of the cycle in progress
  Criterion degradation_, pressure_, strain_;
  double doubleAmplitude_ = INFINITY;
};

struct CyclicTestResult {
  std::vector<CycleRecord> cycles;
  std::vector<double> delta;          // δ_N per cycle
  Criterion byDegradation;            // (a): N_U
  Criterion byPressure;               // (b): N_U_p
  Criterion byStrain;                 // (a'), stress control: N_U there
  CyclicControl control = CyclicControl::Strain;
  double csr = 0;                     // q_max,1 / σ0
  double csa = 0;                     // half the first cycle's double-amplitude strain (= CSA under strain control)
  double p0 = 0;                      // p at the start [Pa]
  double voidRatio = 0;               // constant through the test
  double inertialNumber = 0;          // I at p0 and the peak strain rate
  double inertialNumberMax = 0;       // the largest I before criterion (b), as p falls
  double volumeDrift = 0;             // |V/V0 − 1| at the end
  std::uint64_t steps = 0;
  double wallSeconds = 0;
  std::string stopReason;             // "both criteria", "after first criterion", "cycle cap"
  std::vector<std::string> warnings;
  std::vector<HistorySample> history;
};

/// The test as a resumable procedure: advance() in slices, save() the driver's state beside the engine's
/// (Engine::save), and a test reloaded from both continues bit-identically.
class CyclicTriaxialTest {
public:
  /// Starts a test on a consolidated engine, which it then drives (and leaves at the end state).
  CyclicTriaxialTest(Engine& engine, const CyclicTestOptions& options);
  /// Reloads a test saved with save(), driving `engine` (itself reloaded with Engine::load).
  CyclicTriaxialTest(Engine& engine, std::istream& state);

  /// Runs at most `maxSteps` steps; true once the stopping rule has ended the test.
  bool advance(std::uint64_t maxSteps);
  bool finished() const { return finished_; }
  std::size_t cyclesCompleted() const { return tracker_.cycles().size(); }
  CyclicTestResult result() const;
  void save(std::ostream& out) const;

private:
  void stepOnce();
  void checkInertialNumber(double strainRate);  // warns once, or refuses (BadInput), above the limit
  Engine& engine_;
  CyclicTestOptions o_;
  CycleTracker tracker_;
  CyclicTestResult r_;     // the parts known before the end: p0, e, warnings, history, I_max
  double v0_ = 0, t0_ = 0, diameter_ = 0, wallSeconds_ = 0;
  std::uint64_t steps0_ = 0;
  int stopAt_ = 0;
  bool warned_ = false, finished_ = false;
  double strain_ = 0;       // ε_zz applied so far (stress control integrates it)
  double stiffness_ = 0;    // dq/dε_zz estimate of the stress servo [Pa]
  double appliedRateMax_ = 0;  // largest |ε̇_zz| the stress servo applied [1/s]
};

/// Runs a whole test on a consolidated engine (left at the end state: copy the engine to test several CSAs).
CyclicTestResult runCyclicTest(Engine& engine, const CyclicTestOptions& options);

}  // namespace sgf
