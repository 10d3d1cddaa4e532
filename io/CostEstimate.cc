#include "CostEstimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "CundallStrack.h"
#include "NumberText.h"
#include "RandomStream.h"
#include "YamlSchema.h"

namespace sgf {

double particleStepsPerCoreSecondAt(double particles) {
  // (N, rate ÷ the rate at 3000) from tests/bench/README.md, "Large scenes".
  static constexpr double kTable[][2] = {{8000, 1.0}, {27000, 0.80}, {64000, 0.74}, {100000, 0.71}, {125000, 0.65}};
  constexpr std::size_t kRows = sizeof kTable / sizeof kTable[0];
  if (!(particles > kTable[0][0])) return kParticleStepsPerCoreSecond;
  for (std::size_t k = 1; k < kRows; ++k)
    if (particles <= kTable[k][0]) {
      const double t = std::log(particles / kTable[k - 1][0]) / std::log(kTable[k][0] / kTable[k - 1][0]);
      return kParticleStepsPerCoreSecond * (kTable[k - 1][1] + t * (kTable[k][1] - kTable[k - 1][1]));
    }
  return kParticleStepsPerCoreSecond * kTable[kRows - 1][1];
}

namespace {

// Mean grain volume of the target PSD. Each sieve interval is represented by its geometric-mean
// diameter (the mass below the finest sieve by the finest size): by mass, a bin's number of grains is
// its mass over its grain volume; by number, the percents are number fractions directly.
double meanGrainVolume(const MaterialSpec& m, SizeBasis drawing) {
  double mass = 0, count = 0, volume = 0;
  for (std::size_t i = 0; i < m.sieveSize.size(); ++i) {
    const double share = i == 0 ? m.percentFiner[0] : m.percentFiner[i] - m.percentFiner[i - 1];
    if (share <= 0) continue;
    const double d = i == 0 ? m.sieveSize[0] : std::sqrt(m.sieveSize[i - 1] * m.sieveSize[i]);
    const double v = M_PI / 6 * d * d * d;
    mass += share;
    count += share / v;
    volume += share * v;
  }
  return drawing == SizeBasis::Mass ? mass / count : volume / mass;
}

// "%g" with the exponent written short: 2e7, 1.4e-3.
std::string num(double x, int digits = 3) { return shortExponent(x, digits); }

// Whole counts below a million in full, with thousands separators; larger ones short.
std::string count(double x) { return x >= 1e6 ? num(x, 2) : thousands(std::llround(x)); }

std::string duration(double seconds) {
  if (seconds < 120) return num(seconds, 2) + " s";
  if (seconds < 7200) return num(seconds / 60, 2) + " min";
  if (seconds < 2 * 86400) return num(seconds / 3600, 2) + " h";
  return num(seconds / 86400, 2) + " days";
}

std::string percentList(const std::vector<double>& csa) {
  std::vector<std::string> parts;
  for (double c : csa) parts.push_back(yaml::formatNumber(std::round(c * 1e2 * 1e9) / 1e9));
  return yaml::joinChoices(parts, ", ") + " %";
}

std::string plural(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string covText(const CovLevel& c) {
  return c.perSieve.empty() ? yaml::formatNumber(c.value) : "per sieve (mean " + num(c.value) + ")";
}

}  // namespace

namespace {

CostEstimate estimate(const CampaignSpec& spec, bool eachPoint) {
  CostEstimate plan;
  plan.covLevels = spec.sample.cov.size();
  plan.realizations = static_cast<std::size_t>(spec.sample.realizations);
  plan.samples = spec.samples();
  plan.csaCount = spec.test.csa.size();
  plan.tests = spec.tests();

  const SamplingSpec& s = spec.sample;
  const double e0 = spec.consolidation.e0;
  plan.meanParticleVolume = meanGrainVolume(spec.material, s.drawing);
  const double cellSolid = s.cellSize * s.cellSize * s.cellSize / (1 + e0);
  plan.particles = static_cast<double>(s.particles);
  if (s.cellPolicy == CellPolicy::FixedCell) {
    plan.particles = std::round(cellSolid / plan.meanParticleVolume);
    plan.particlesEstimated = true;
  } else if (s.cellPolicy == CellPolicy::FixedCellAndCount) {
    plan.sizeScale = std::cbrt(cellSolid / (plan.particles * plan.meanParticleVolume));
  }
  plan.minRadius = plan.sizeScale * spec.material.sieveSize.front() / 2;
  plan.d50 = plan.sizeScale * targetPsd(spec).d50();
  if (!s.packings.empty()) {  // the user's own samples: the first file stands for them all
    const ImportedPacking& f = s.packings.front();
    plan.particles = static_cast<double>(f.particles);
    plan.particlesEstimated = false;
    plan.meanParticleVolume = f.meanParticleVolume;
    plan.sizeScale = 1;
    plan.minRadius = f.minRadius;
    plan.d50 = f.d50;
  }

  // Time scaling picks f (or ρ) so that the largest CSA reaches the target inertial number, and every
  // test shares that loading, as in the paper's constant-frequency tests; with test.scale_each_csa every
  // CSA reaches the target on its own, so a small amplitude costs no more steps per cycle than it needs.
  const CyclicTestSpec& t = spec.test;
  const double sigma0 = spec.consolidation.sigma0;
  const double csaMax = *std::max_element(t.csa.begin(), t.csa.end());
  const ContactParams law = contactParams(spec);
  const double r = plan.minRadius;
  for (double csa : t.csa) {
    const double scaled = t.scaleEachCsa ? csa : csaMax;
    double f = t.frequency, rho = spec.numerics.density;
    const double target = targetInertialNumberAt(spec, scaled);
    if (t.timeScaling == TimeScaling::Frequency)
      f = target / (2 * M_PI * scaled * plan.d50 * std::sqrt(rho / sigma0));
    else if (t.timeScaling == TimeScaling::Density)
      rho = sigma0 * std::pow(target / (2 * M_PI * scaled * f * plan.d50), 2);
    // core/README.md §3 with the engine's own per-particle spring: the smallest grain limits Δt for both laws.
    const double dt = spec.numerics.fixedTimeStep > 0
                          ? spec.numerics.fixedTimeStep
                          : testTimeStepFactor(spec) * r * std::sqrt(2 * r * rho / particleStiffness(law, r)) /
                                rotationalTimeStepDivisor(law);
    plan.csaFrequency.push_back(f);
    plan.csaDensity.push_back(rho);
    plan.csaTimeStep.push_back(dt);
    plan.csaStepsPerCycle.push_back(1 / (f * dt));
    plan.peakInertialNumber.push_back(csa * 2 * M_PI * f * plan.d50 * std::sqrt(rho / sigma0));
    if (csa == csaMax) {
      plan.frequency = f;
      plan.testDensity = rho;
      plan.timeStep = dt;
    }
  }
  plan.stepsPerCycle = 0;
  for (double n : plan.csaStepsPerCycle) plan.stepsPerCycle += n / static_cast<double>(plan.csaStepsPerCycle.size());
  plan.maxCycles = static_cast<double>(t.maxCycles);
  const double perCycle = static_cast<double>(plan.tests) * plan.particles * plan.stepsPerCycle;
  // Σ over CSAs of steps per cycle × typical cycles, per sample.
  double typicalSteps = 0;
  plan.typicalCycles = 0;
  for (std::size_t k = 0; k < t.csa.size(); ++k) {
    const double cycles = std::min(typicalCyclesAt(t.csa[k]), plan.maxCycles);
    typicalSteps += plan.csaStepsPerCycle[k] * cycles;
    plan.typicalCycles += cycles / static_cast<double>(t.csa.size());
  }
  plan.consolidationSteps = consolidationStepsAt(spec.numerics);
  plan.consolidationParticleSteps = static_cast<double>(plan.samples) * plan.particles * plan.consolidationSteps;
  plan.particleStepsTypical =
      static_cast<double>(plan.samples) * plan.particles * typicalSteps + plan.consolidationParticleSteps;
  plan.particleStepsUpper = perCycle * plan.maxCycles + plan.consolidationParticleSteps;
  const double rate = particleStepsPerCoreSecondAt(plan.particles);
  plan.ratePerCore = rate;
  plan.coreSecondsTypical = plan.particleStepsTypical / rate;
  plan.coreSecondsUpper = plan.particleStepsUpper / rate;

  // The engine's own rule (EngineSettings::particlesPerPart) on the planned count.
  const std::int64_t ppp = spec.numerics.particlesPerPart;
  const double parts = ppp > 0 ? std::floor(plan.particles / static_cast<double>(ppp)) : 1.0;
  plan.parts = parts >= 2 ? static_cast<int>(std::min(parts, 1048576.0)) : 1;
  plan.threadsPerTask = plan.parts > 1 ? std::min(plan.parts, taskThreads(spec)) : 1;

  // A convergence study's rungs cost what their own settings cost: a particle ladder of 1000, 3000 and
  // 8000 costs 12000/9000 of three rungs at the campaign's 3000, a time-step ladder 1/c per rung.
  if (eachPoint && spec.type == CampaignType::Convergence) {
    const double seeds = static_cast<double>(spec.seedsPerPoint());
    plan.particleStepsTypical = plan.particleStepsUpper = plan.consolidationParticleSteps = 0;
    plan.coreSecondsTypical = plan.coreSecondsUpper = 0;
    for (const std::vector<double>& point : spec.convergence.points) {
      const CostEstimate p = estimate(withPoint(spec, point), false);
      const double perSample = seeds / static_cast<double>(p.samples);
      plan.particleStepsTypical += p.particleStepsTypical * perSample;
      plan.particleStepsUpper += p.particleStepsUpper * perSample;
      plan.consolidationParticleSteps += p.consolidationParticleSteps * perSample;
      plan.coreSecondsTypical += p.coreSecondsTypical * perSample;  // each rung at its own size's rate
      plan.coreSecondsUpper += p.coreSecondsUpper * perSample;
    }
  }

  const double cov0 = spec.sample.cov.front().seedKey();
  for (std::string_view name : {stream::kPsd, stream::kRadii, stream::kPlacement})
    plan.exampleSeeds.emplace_back(std::string(name), streamSeed(spec.seed, name, cov0, 0));
  return plan;
}

}  // namespace

CostEstimate estimateCost(const CampaignSpec& spec) { return estimate(spec, true); }

void priceAtRate(CostEstimate& plan, double rateAt3000) {
  const double factor = rateAt3000 / kParticleStepsPerCoreSecond;
  plan.coreSecondsTypical /= factor;
  plan.coreSecondsUpper /= factor;
  plan.ratePerCore *= factor;
  plan.givenRate = rateAt3000;
}

// ---- `check`'s samples line, one per campaign type (their rows in io/Campaign.cc) ---------------------

std::string sweepSamplesLine(const CampaignSpec& spec, const CostEstimate& plan) {
  std::vector<std::string> covs;
  for (const CovLevel& level : spec.sample.cov) covs.push_back(covText(level));
  std::ostringstream o;
  if (spec.sample.realizationsPerLevel.empty()) {
    o << plural(plan.covLevels, "COV level") << " (" << yaml::joinChoices(covs, ", ") << ") x "
      << plural(plan.realizations, "realization") << " = " << plural(plan.samples, "sample");
  } else {
    std::vector<std::string> counts;
    for (std::int64_t n : spec.sample.realizationsPerLevel) counts.push_back(std::to_string(n));
    o << plural(plan.covLevels, "COV level") << " (" << yaml::joinChoices(covs, ", ") << ") with "
      << yaml::joinChoices(counts, " and ") << " realizations = " << plural(plan.samples, "sample");
  }
  return o.str();
}

std::string morrisSamplesLine(const CampaignSpec& spec, const CostEstimate& plan) {
  std::ostringstream o;
  o << spec.points() << " Morris points (" << spec.morris.trajectories << " trajectories x "
    << spec.morris.parameters.size() + 1 << ", " << spec.morris.levels << " levels) x "
    << plural(spec.seedsPerPoint(), "seed") << " (the same samples at every point) = " << plural(plan.samples, "sample");
  return o.str();
}

std::string calibrateSamplesLine(const CampaignSpec& spec, const CostEstimate& plan) {
  std::ostringstream o;
  o << "a budget of " << spec.points()
    << (spec.calibrate.method == CalibrationMethod::Simplex ? " Nelder-Mead" : " Gauss-Newton") << " evaluations x "
    << plural(spec.seedsPerPoint(), "seed") << " (the same samples at every point) = at most "
    << plural(plan.samples, "sample");
  return o.str();
}

std::string convergenceSamplesLine(const CampaignSpec& spec, const CostEstimate& plan) {
  std::vector<std::string> ladders;
  for (const ConvergenceLadder& l : spec.convergence.ladders)
    ladders.push_back(l.name + " (" + std::to_string(l.values.size()) + ")");
  std::ostringstream o;
  o << spec.points() << " settings, one at a time: " << yaml::joinChoices(ladders, ", ") << ", x "
    << plural(spec.seedsPerPoint(), "seed") << " (the same samples at every setting) = " << plural(plan.samples, "sample");
  return o.str();
}

std::string checkText(const CampaignSpec& spec, const CostEstimate& plan, StoreState store, int ranks) {
  std::ostringstream o;
  const MaterialSpec& m = spec.material;
  const SamplingSpec& s = spec.sample;
  const ConsolidationSpec& c = spec.consolidation;
  const ContactSpec& k = spec.contact;
  const CyclicTestSpec& t = spec.test;
  const NumericsSpec& n = spec.numerics;

  o << "campaign " << spec.name << " (" << toString(spec.type) << ", schema " << spec.schema << ") from "
    << spec.sourcePath << "\n";
  o << "  store:         " << spec.storePath
    << (store == StoreState::Absent ? " (does not exist: a run creates it)"
                                    : " (exists, same campaign: a run resumes it)")
    << "\n";
  o << "  material:      " << m.name << " (" << m.source << "), " << m.sieveSize.size() << " sieves "
    << num(m.sieveSize.front() * 1e3) << "-" << num(m.sieveSize.back() * 1e3) << " mm, d50 "
    << num(targetPsd(spec).d50() * 1e3) << " mm\n";
  o << "  samples:       " << campaignTypeInfo(spec.type).samplesLine(spec, plan) << "\n";
  o << "  tests:         " << plural(plan.samples, "sample") << " x " << plural(plan.csaCount, "CSA") << " ("
    << percentList(t.csa) << ") = " << plural(plan.tests, "test") << "\n";
  if (s.packings.empty()) {
    o << "  each sample:   " << (plan.particlesEstimated ? "about " : "") << count(plan.particles) << " particles ("
      << yamlName(s.cellPolicy) << " policy";
    if (s.cellPolicy != CellPolicy::Particles) o << ", cell " << num(s.cellSize * 1e3) << " mm";
    if (s.cellPolicy == CellPolicy::FixedCellAndCount) o << ", sizes scaled by about " << num(plan.sizeScale);
    o << ", " << yamlName(s.drawing) << "-based drawing)\n";
  }
  for (const ImportedPacking& f : s.packings) {
    const Mat3& h = f.cell;
    const bool box = h(0, 1) == 0 && h(0, 2) == 0 && h(1, 0) == 0 && h(1, 2) == 0 && h(2, 0) == 0 && h(2, 1) == 0;
    o << "  packing:       " << f.path << " (" << toString(f.format) << " format, " << (f.detected ? "detected" : "as set")
      << "): " << count(static_cast<double>(f.particles)) << " particles, e " << num(f.voidRatio) << ", d50 "
      << num(f.d50 * 1e3) << " mm, cell ";
    if (box) {
      o << num(h(0, 0) * 1e3) << " x " << num(h(1, 1) * 1e3) << " x " << num(h(2, 2) * 1e3) << " mm";
    } else {
      o << "H [mm] =";
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) o << (b == 0 ? (a == 0 ? " [" : "; ") : " ") << num(h(a, b) * 1e3);
      o << "] (triclinic)";
    }
    o << (f.cellFromFile ? "" : " from sample.packing_cell_mm") << ", largest overlap " << num(100 * f.maxOverlap)
      << " % of r";
    if (f.wrapped > 0) o << ", " << f.wrapped << " centres wrapped into the cell";
    o << "\n";
  }
  if (const std::string w = representativenessWarning(plan.particles); !w.empty())
    o << "                 warning: " << w << "\n";
  if (c.mode == ConsolidationMode::AsIs)
    o << "  consolidation: as_is: positions kept, zero contact history, constant volume for at most "
      << c.restabiliseSteps << " steps or until p changes by less than " << num(100 * c.restabiliseChange)
      << " % per 1000 steps (sigma0 " << num(c.sigma0 / 1e3) << " kPa enters the pressure-scaled k only)\n";
  else
  o << "  consolidation: to sigma0 " << num(c.sigma0 / 1e3) << " kPa and e0 " << num(c.e0) << ", friction from "
    << num(c.initialFrictionDeg) << " deg down, "
    << (c.frictionStepDeg > 0 ? "in " + num(c.frictionStepDeg) + " deg steps"
                              : "tan(friction) x " + num(c.frictionFactor) + " per step, 0 below " +
                                    num(c.minFrictionDeg) + " deg")
    << ", damping " << num(consolidationDamping(spec)) << "\n";
  o << "  contact:       " << toString(k.law) << " ";
  if (k.law == StiffnessLaw::PressureScaled)
    o << "k " << num(k.k) << " 1/m";
  else
    o << "E " << num(k.youngModulus / 1e6) << " MPa";
  o << " (" << toString(k.combination) << "), shear ratio " << num(k.shearRatio) << ", friction " << num(k.frictionDeg)
    << " deg, rolling " << (k.rolling ? "alpha_r " + num(k.alphaR) + " eta_r " + num(k.etaR) : "off") << ", twisting "
    << (k.twisting ? "alpha_tw " + num(k.alphaTw) + " eta_tw " + num(k.etaTw) : "off") << "\n";
  if (!k.lawName.empty())
    o << "                 law " << k.lawName << " (" << k.lawSource << ")"
      << (k.overridden.empty() ? std::string() : ", the campaign overrides " + yaml::joinChoices(k.overridden, ", "))
      << "\n";

  std::vector<std::string> inertial, limits;
  for (double i : plan.peakInertialNumber) inertial.push_back(num(i, 2));
  for (double csa : t.csa) limits.push_back(num(inertialLimitAt(spec, csa)));
  std::vector<std::string> targets;
  for (double csa : t.csa) targets.push_back(num(targetInertialNumberAt(spec, csa)));
  const bool oneTarget = std::adjacent_find(targets.begin(), targets.end(), std::not_equal_to<>()) == targets.end();
  const bool oneLimit = std::adjacent_find(limits.begin(), limits.end(), std::not_equal_to<>()) == limits.end();
  const double csaLargest = *std::max_element(t.csa.begin(), t.csa.end());
  if (t.scaleEachCsa) {
    std::vector<std::string> each;
    for (std::size_t c = 0; c < t.csa.size(); ++c)
      each.push_back(num(100 * t.csa[c]) + " %: " +
                     (t.timeScaling == TimeScaling::Frequency ? num(plan.csaFrequency[c]) + " Hz"
                                                              : num(plan.csaDensity[c]) + " kg/m^3"));
    o << "  cyclic test:   " << (t.timeScaling == TimeScaling::Frequency ? "f" : "density") << " per CSA ("
      << yaml::joinChoices(each, ", ") << "), " << toString(t.timeScaling) << " scaled to inertial number "
      << (oneTarget ? targets.front() + " at each CSA" : yaml::joinChoices(targets, ", ") + " per CSA");
  } else {
    o << "  cyclic test:   f " << num(plan.frequency) << " Hz, density " << num(plan.testDensity) << " kg/m^3";
    if (t.timeScaling != TimeScaling::None)
      o << " (" << toString(t.timeScaling) << " scaled to inertial number "
        << num(targetInertialNumberAt(spec, csaLargest)) << " at the largest CSA)";
  }
  o << "; peak inertial number " << yaml::joinChoices(inertial, ", ") << " (limit "
    << (oneLimit ? limits.front() : yaml::joinChoices(limits, ", ")) << ", " << toString(n.inertialAction) << ")\n";
  bool tooFast = false;
  for (std::size_t c = 0; c < t.csa.size(); ++c)
    tooFast = tooFast || plan.peakInertialNumber[c] > inertialLimitAt(spec, t.csa[c]) * (1 + 1e-3);
  if (tooFast) o << "                 warning: some tests exceed the quasi-static limit numerics.inertial_limit\n";
  o << "                 N_U from "
    << (t.nuCriterion == NuCriterion::Degradation ? "delta <= " + num(t.deltaF) : "p/p0 <= " + num(t.pressureRatio))
    << " ("
    << (t.nuCriterion == NuCriterion::Degradation ? "p/p0 <= " + num(t.pressureRatio) : "delta <= " + num(t.deltaF))
    << " recorded too), " << (t.fractionalNu ? "interpolated between cycles" : "whole cycles") << ", "
    << t.cyclesAfterFirst << " cycles after the first criterion, at most " << t.maxCycles << " cycles\n";

  if (!s.packings.empty()) {
    o << "  seeds:         none drawn: realization r is packing file r (mod " << s.packings.size() << ")\n";
  } else {
    o << "  seeds:         each realization's random streams are seeded by a hash of (campaign seed " << spec.seed
      << ", stream name, COV value, realization index),\n"
      << "                 so rank count, order and edits of the COV list change no other realization; at COV "
      << covText(s.cov.front()) << ", realization 0:";
    for (const auto& [name, seed] : plan.exampleSeeds) {
      char hex[32];
      std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(seed));
      o << " " << name << " " << hex;
    }
    o << "\n";
  }

  o << "  outputs:       per-cycle q_max, q_min and p for every test";
  if (spec.outputs.historyPerCycle > 0) o << ", a history of " << spec.outputs.historyPerCycle << " points per cycle";
  if (spec.outputs.packings) o << ", consolidated packings";
  if (spec.outputs.fabric) o << ", per-cycle fabric";
  o << "; checkpoints " << (spec.checkpoint.interval > 0 ? "every " + duration(spec.checkpoint.interval) : "off")
    << "\n";

  if (plan.parts > 1) {
    o << "  threads:       each sample is cut into " << plan.parts << " METIS parts (numerics.particles_per_part "
      << count(static_cast<double>(n.particlesPerPart)) << "); here each task runs on "
      << plural(static_cast<std::size_t>(plan.threadsPerTask), "thread")
      << (n.threads > 0 ? " (numerics.threads)" : " (auto: the CPUs this process may use)")
      << "; results do not depend on it.\n"
      << "                 Give each rank its cores: mpirun --map-by slot:PE=T, or sbatch --cpus-per-task=T\n";
  } else {
    o << "  threads:       one per task (samples below 2 x numerics.particles_per_part = "
      << (n.particlesPerPart > 0 ? count(2.0 * static_cast<double>(n.particlesPerPart)) : std::string("never"))
      << " particles are not partitioned); one rank per core\n";
  }
  o << "  cost:          time step " << num(plan.timeStep) << " s ("
    << (n.fixedTimeStep > 0 ? std::string("fixed")
                            : "c " + num(testTimeStepFactor(spec)) +
                                  (testTimeStepFactor(spec) != n.timeStepFactor
                                       ? " in the test, " + num(n.timeStepFactor) + " in the consolidation"
                                       : std::string()) +
                                  ", r_min " + num(plan.minRadius * 1e3) + " mm")
    << "), " << count(plan.stepsPerCycle) << " steps per cycle" << (t.scaleEachCsa ? " (mean over the CSAs)" : "")
    << "\n";
  o << "                 typical (" << num(plan.typicalCycles, 2)
    << " cycles per test on average, the calibrated law's): " << num(plan.particleStepsTypical, 2) << " particle-steps, about "
    << duration(plan.coreSecondsTypical) << " on one core";
  if (ranks > 1) o << ", " << duration(plan.coreSecondsTypical / ranks) << " on " << ranks << " ranks";
  o << "\n";
  o << "                 upper bound (" << t.maxCycles << "-cycle cap): " << num(plan.particleStepsUpper, 2)
    << " particle-steps, about " << duration(plan.coreSecondsUpper) << " on one core";
  if (ranks > 1) o << ", " << duration(plan.coreSecondsUpper / ranks) << " on " << ranks << " ranks";
  o << "\n";
  o << "                 (at " << num(plan.ratePerCore) << " particle-steps/s per core at this size, "
    << (plan.givenRate > 0 ? "from --rate " + num(plan.givenRate) + " at 3000 particles"
                           : std::string("measured on the reference machine; --rate prices at yours"))
    << "; consolidation included, " << count(plan.consolidationSteps) << " steps per sample)\n";
  return o.str();
}

namespace {

// The resolved settings: every default filled in, time scaling and limits per CSA.
nlohmann::json specJson(const CampaignSpec& spec) {
  using nlohmann::json;
  const MaterialSpec& m = spec.material;
  json covs = json::array();
  for (const CovLevel& c : spec.sample.cov) {
    json level = {{"value", c.value}};
    if (!c.perSieve.empty()) level["per_sieve"] = c.perSieve;
    covs.push_back(level);
  }
  json materialJson = {{"name", m.name},
                       {"source", m.source},
                       {"sieve_size_m", m.sieveSize},
                       {"percent_finer", m.percentFiner},
                       {"specific_gravity", m.specificGravity}};
  if (m.eMax) materialJson["e_max"] = *m.eMax;
  if (m.eMin) materialJson["e_min"] = *m.eMin;
  const SamplingSpec& s = spec.sample;
  const ContactSpec& k = spec.contact;
  const ConsolidationSpec& c = spec.consolidation;
  const CyclicTestSpec& t = spec.test;
  const NumericsSpec& n = spec.numerics;
  const auto perCsa = [&](const auto& at) {
    std::vector<double> v;
    for (double csa : t.csa) v.push_back(at(csa));
    return v;
  };
  json j = {
      {"material", materialJson},
      {"sample",
       {{"cov", covs},
        {"realizations", s.realizationsPerLevel.empty() ? nlohmann::json(s.realizations)
                                                         : nlohmann::json(s.realizationsPerLevel)},
        {"particles", s.particles},
        {"cell_policy", yamlName(s.cellPolicy)},
        {"cell_size_m", s.cellSize},
        {"drawing", yamlName(s.drawing)},
        {"d_fines_m", s.dFines},
        {"cloud_solid_fraction", s.cloudSolidFraction}}},
      {"contact",
       {{"law", toString(k.law)},
        {"k_per_m", k.k},
        {"young_modulus_Pa", k.youngModulus},
        {"combination", toString(k.combination)},
        {"shear_ratio", k.shearRatio},
        {"friction_deg", k.frictionDeg},
        {"rolling", k.rolling},
        {"alpha_r", k.alphaR},
        {"eta_r", k.etaR},
        {"twisting", k.twisting},
        {"alpha_tw", k.alphaTw},
        {"eta_tw", k.etaTw}}},
      {"consolidation",
       {{"sigma0_Pa", c.sigma0},
        {"e0", c.e0},
        {"initial_friction_deg", c.initialFrictionDeg},
        {"friction_factor", c.frictionFactor},
        {"friction_step_deg", c.frictionStepDeg},
        {"min_friction_deg", c.minFrictionDeg},
        {"rolling_during_compression", c.rollingDuringCompression},
        {"max_strain_per_step", c.maxStrainPerStep},
        {"pressure_tolerance", c.pressureTolerance},
        {"unbalanced_tolerance", c.unbalancedTolerance},
        {"max_steps", c.maxSteps},
        {"damping", consolidationDamping(spec)},
        {"mode", toString(c.mode)},
        {"restabilise_steps", c.restabiliseSteps},
        {"restabilise_change", c.restabiliseChange}}},
      {"test",
       {{"csa", t.csa},
        {"frequency_Hz", t.frequency},
        {"time_scaling", toString(t.timeScaling)},
        {"target_inertial_number", perCsa([&](double csa) { return targetInertialNumberAt(spec, csa); })},
        {"max_cycles", t.maxCycles},
        {"cycles_after_first", t.cyclesAfterFirst},
        {"delta_f", t.deltaF},
        {"p_ratio", t.pressureRatio},
        {"nu_criterion", toString(t.nuCriterion)},
        {"fractional_nu", t.fractionalNu},
        {"time_step_factor", testTimeStepFactor(spec)}}},
      {"numerics",
       {{"density_kg_m3", n.density},
        {"damping", n.damping},
        {"time_step_factor", n.timeStepFactor},
        {"fixed_time_step_s", n.fixedTimeStep},
        {"skin_factor", n.skinFactor},
        {"inertial_limit", perCsa([&](double csa) { return inertialLimitAt(spec, csa); })},
        {"inertial_action", toString(n.inertialAction)},
        {"particles_per_part", n.particlesPerPart},
        {"threads", n.threads > 0 ? nlohmann::json(n.threads) : nlohmann::json("auto")}}},
      {"outputs",
       {{"history_per_cycle", spec.outputs.historyPerCycle},
        {"packings", spec.outputs.packings},
        {"fabric", spec.outputs.fabric}}},
      {"checkpoint", {{"interval_s", spec.checkpoint.interval}}},
  };
  json packings = json::array();
  for (const ImportedPacking& f : s.packings) {
    packings.push_back({{"file", f.path},
                        {"format", toString(f.format)},
                        {"format_detected", f.detected},
                        {"particles", f.particles},
                        {"cell_m", {{f.cell(0, 0), f.cell(0, 1), f.cell(0, 2)},
                                    {f.cell(1, 0), f.cell(1, 1), f.cell(1, 2)},
                                    {f.cell(2, 0), f.cell(2, 1), f.cell(2, 2)}}},
                        {"void_ratio", f.voidRatio},
                        {"d50_m", f.d50},
                        {"max_relative_overlap", f.maxOverlap},
                        {"wrapped", f.wrapped}});
  }
  j["sample"]["packing"] = packings;
  return j;
}

}  // namespace

std::string checkJson(const CampaignSpec& spec, const CostEstimate& plan, StoreState store) {
  using nlohmann::json;
  json seeds = json::object();
  for (const auto& [name, seed] : plan.exampleSeeds) seeds[name] = seed;
  json j;
  j["campaign"] = {
      {"name", spec.name},       {"type", toString(spec.type)}, {"schema", spec.schema},         {"seed", spec.seed},
      {"file", spec.sourcePath}, {"store", spec.storePath},     {"store_state", toString(store)}};
  j["spec"] = specJson(spec);
  j["plan"] = {{"cov_levels", plan.covLevels},
               {"realizations_per_cov", plan.realizations},
               {"samples", plan.samples},
               {"csa_count", plan.csaCount},
               {"tests", plan.tests},
               {"seed_policy", "streamSeed(campaign seed, stream name, COV value, realization index)"},
               {"example_seeds", seeds}};
  j["cost"] = {{"rough", true},
               {"particles_per_sample", plan.particles},
               {"particles_estimated", plan.particlesEstimated},
               {"size_scale", plan.sizeScale},
               {"min_radius_m", plan.minRadius},
               {"d50_m", plan.d50},
               {"frequency_Hz", plan.frequency},
               {"test_density_kg_m3", plan.testDensity},
               {"peak_inertial_number", plan.peakInertialNumber},
               {"frequency_per_csa_Hz", plan.csaFrequency},
               {"test_density_per_csa_kg_m3", plan.csaDensity},
               {"steps_per_cycle_per_csa", plan.csaStepsPerCycle},
               {"time_step_s", plan.timeStep},
               {"steps_per_cycle", plan.stepsPerCycle},
               {"typical_cycles", plan.typicalCycles},
               {"max_cycles", plan.maxCycles},
               {"particle_steps_typical", plan.particleStepsTypical},
               {"particle_steps_upper", plan.particleStepsUpper},
               {"particle_steps_per_core_second", plan.ratePerCore},
               {"rate_given_at_3000", plan.givenRate > 0 ? nlohmann::json(plan.givenRate) : nlohmann::json()},
               {"core_seconds_typical", plan.coreSecondsTypical},
               {"core_seconds_upper", plan.coreSecondsUpper},
               {"consolidation_included", true},
               {"consolidation_particle_steps", plan.consolidationParticleSteps},
               {"parts", plan.parts},
               {"threads_per_task", plan.threadsPerTask}};
  return j.dump(2) + "\n";
}

std::string settingsRecord(const CampaignSpec& spec, const CostEstimate& plan) {
  nlohmann::json j = specJson(spec);
  // Where the files lie, how often checkpoints are written and how many threads run change no result.
  j["material"].erase("source");
  for (auto& f : j["sample"]["packing"]) f.erase("file");
  j.erase("checkpoint");
  j["numerics"].erase("threads");
  j["loading"] = {{"frequency_per_csa_Hz", plan.csaFrequency},
                  {"test_density_per_csa_kg_m3", plan.csaDensity},
                  {"time_step_per_csa_s", plan.csaTimeStep}};
  return j.dump();
}

}  // namespace sgf
