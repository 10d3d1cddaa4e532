#pragma once
// A campaign's cost estimate, and the text `sgf-mc check` prints around it (checkText): how many samples
// and tests, how their seeds are made, and what they cost. The farm's task list (mc/TaskList) is built
// from the same spec.
//
// The cost is an estimate, checked against the paper's sweep as run (jobs/examples/paper-report/,
// paper-idle-report/ and paper-i-per-csa-report/: particle-steps within 3 %; on idle cores CPU time
// within 5 % and the wall time of 2 ranks within 2 %): Δt from core/README.md §3 at the smallest
// possible grain (half the finest sieve; within
// 0.1 % of the drawn samples' steps per cycle), steps per cycle 1/(f·Δt), particle-steps
// N × (Σ over CSAs of steps per cycle × typical cycles + the consolidation's steps), at a measured rate
// per core. The typical cycles of a test at CSA c are 1 + 6·(0.2 %/c)^1.1: the calibrated law
// ottawa_f65_leap's N_U (14–16, 6–6.5 and 3.6–3.8 at 0.1, 0.2 and 0.4 % at 100 and 200 kPa) plus the cycle
// of the crossing; Table 1's law runs 5–12× more. The upper bound runs every test to the cycle cap.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "Campaign.h"
#include "CampaignStoreCheck.h"

namespace sgf {

// Per CPU-second of a dedicated core, consolidation and I/O included, on the reference machine (the
// 2-vCPU machine of the sessions up to 12): 1.02e7 measured over a 40-sample fraction of the paper's
// sweep on 2 idle cores (jobs/examples/paper-idle-report/: its 120 tests the whole sweep's to every
// digit), 1.16e7 with the session-12 engine (jobs/examples/paper-fma-report/). A machine shared with
// other work gives less: 8.17e6 over the whole sweep run beside builds (jobs/examples/paper-report/).
// Another machine differs more: an AVX-512 one ran the sweep at 2.0e7 (jobs/examples/paper-avx512-
// report/), so `check --rate` (priceAtRate) prices at a machine's own bench rate at 3000 particles,
// which came within 11 % of that run.
inline constexpr double kParticleStepsPerCoreSecond = 1.0e7;
/// The rate at N particles per sample: kParticleStepsPerCoreSecond up to 8000 particles, where a
/// sample's arrays stay in the L2 cache, then the bench's rate against its own at 3000 (one core,
/// the default parts; tests/bench/README.md, "Large scenes"): 0.80 at 27,000, 0.74 at 64,000, 0.71 at
/// 100,000 and 0.65 at 125,000, log-linear in between and held beyond.
double particleStepsPerCoreSecondAt(double particles);
/// Typical cycles of a test at single-amplitude axial strain `csa` (0.002 = 0.2 %), before the cycle cap.
inline double typicalCyclesAt(double csa) { return 1 + 6 * std::pow(0.002 / csa, 1.1); }
inline constexpr double kConsolidationSteps = 7e4;  // per sample at c = 0.5: 51,000–80,000 measured at 3000 and 8000 particles
/// Consolidation steps per sample: kConsolidationSteps at c = 0.5, as 1/c (measured from c = 0.25 to 0.8).
inline double consolidationStepsAt(const NumericsSpec& n) {
  return n.fixedTimeStep > 0 ? kConsolidationSteps : kConsolidationSteps * 0.5 / n.timeStepFactor;
}

struct CostEstimate {
  std::size_t covLevels = 0, realizations = 0, samples = 0, csaCount = 0, tests = 0;

  double particles = 0;             // N per sample, requested or estimated from the PSD
  bool particlesEstimated = false;  // true under the fixed_cell policy
  double sizeScale = 1;             // the fixed_cell_and_count factor on every size, else 1
  double meanParticleVolume = 0;    // [m³] from the target PSD and the drawing, before scaling
  double minRadius = 0;             // [m] half the finest sieve, scaled
  double d50 = 0;                   // [m] mass median diameter of the target PSD, scaled

  // The loading of each CSA, in the order of test.csa. Without test.scale_each_csa all CSAs share the
  // largest CSA's, and the scalars below are that loading.
  std::vector<double> csaFrequency;        // [Hz] after time scaling
  std::vector<double> csaDensity;          // [kg/m³] after time scaling
  std::vector<double> csaTimeStep;         // [s]
  std::vector<double> csaStepsPerCycle;
  std::vector<double> peakInertialNumber;  // I = CSA·2πf·d50·sqrt(ρ/σ0), one per CSA
  double frequency = 0;    // [Hz] at the largest CSA
  double testDensity = 0;  // [kg/m³] at the largest CSA

  double timeStep = 0;       // [s] at the largest CSA
  double stepsPerCycle = 0;  // mean over the CSAs (what a test costs per cycle on average)
  double typicalCycles = 0, maxCycles = 0;  // typical: the mean over the CSAs of typicalCyclesAt
  double consolidationSteps = 0;          // per sample
  double consolidationParticleSteps = 0;  // of every sample together
  double particleStepsTypical = 0, particleStepsUpper = 0;  // consolidation included
  double coreSecondsTypical = 0, coreSecondsUpper = 0;
  // The rate the core-seconds are priced at, per core at this size, and the machine's own rate at
  // 3000 particles when `check --rate` gave one (0: the reference machine's kParticleStepsPerCoreSecond).
  double ratePerCore = 0;
  double givenRate = 0;

  int parts = 1;                    // METIS parts of each sample (numerics.particles_per_part)
  int threadsPerTask = 1;           // threads each task runs on in this process (1 for one part)

  std::vector<std::pair<std::string, std::uint64_t>> exampleSeeds;  // per stream, at cov[0], realization 0
};

CostEstimate estimateCost(const CampaignSpec& spec);
/// The plan priced at another machine's rate: `rateAt3000` particle-steps per CPU-second of one core at
/// 3000 particles (what `sgf-mc bench dem` prints as particle_steps_per_cpu_s), in place of
/// kParticleStepsPerCoreSecond; the size table's ratios still apply. The particle-steps do not change.
void priceAtRate(CostEstimate& plan, double rateAt3000);

/// `check`'s line counting a campaign's samples, one function per campaign type (named by its row in
/// io/Campaign.cc).
std::string sweepSamplesLine(const CampaignSpec& spec, const CostEstimate& plan);
std::string morrisSamplesLine(const CampaignSpec& spec, const CostEstimate& plan);
std::string calibrateSamplesLine(const CampaignSpec& spec, const CostEstimate& plan);
std::string convergenceSamplesLine(const CampaignSpec& spec, const CostEstimate& plan);

/// The plan for people; `ranks` > 0 adds the wall time with that many working ranks.
std::string checkText(const CampaignSpec& spec, const CostEstimate& plan, StoreState store, int ranks = 0);
/// The same as JSON, with every resolved key of the spec (SI units).
std::string checkJson(const CampaignSpec& spec, const CostEstimate& plan, StoreState store);
/// The resolved settings that define a campaign's results, as compact JSON: every default filled in,
/// the time scaling and limits per CSA, and the loading (f, ρ, Δt per CSA) the plan derives from them;
/// no file paths, checkpoint interval or thread count. A store records it when it is made, so that a
/// later version whose defaults differ refuses to resume it (io/CampaignStoreCheck.h).
std::string settingsRecord(const CampaignSpec& spec, const CostEstimate& plan);

}  // namespace sgf
