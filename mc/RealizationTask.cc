#include "RealizationTask.h"

#include <mpi.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "BinaryStream.h"
#include "CostEstimate.h"
#include "Log.h"
#include "Consolidation.h"
#include "Error.h"
#include "Interrupt.h"
#include "PackingText.h"
#include "ParticleSizeDistribution.h"
#include "SampleGenerator.h"

namespace sgf {

namespace {

constexpr std::uint64_t kRunMagic = 0x33304e5552474753ull;  // "SGGRUN03" (03: the packing's before/after state)

bool recoverable(const Error& e) { return e.kind() == ErrorKind::Numerical || e.kind() == ErrorKind::Physical; }

// Past this many of the plan's steps per cycle without a cycle closing, a cyclic test stops.
constexpr double kCyclesWithoutProgress = 10;

std::string taskLabel(const TaskKey& key) {
  int rank = -1, ready = 0;
  MPI_Initialized(&ready);
  if (ready) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return (rank >= 0 ? "rank " + std::to_string(rank) + ": " : std::string()) + "task " + std::to_string(key.index) +
         " (cov index " + std::to_string(key.covIndex) + ", realization " + std::to_string(key.realization) + ")";
}

// Consolidation and re-stabilisation run as one slice of the farm: they poll the interrupt themselves,
// and a consolidation slower than the plan reports its state, then stops (core/Consolidation.h).
ConsolidationOptions interruptible(ConsolidationOptions o, const CampaignSpec& spec, const TaskKey& key) {
  o.stopRequested = interruptPending;
  o.expectedSteps = static_cast<std::uint64_t>(consolidationStepsAt(spec.numerics));
  o.onSlow = [label = taskLabel(key)](const std::string& what) { log::warn("{}: {}", label, what); };
  return o;
}
RestabiliseOptions interruptible(RestabiliseOptions o) {
  o.stopRequested = interruptPending;
  return o;
}

std::vector<double> covPerSieve(const CampaignSpec& spec, std::size_t covIndex) {
  const CovLevel& level = spec.sample.cov.at(covIndex);
  std::vector<double> cov(spec.material.sieveSize.size());
  for (std::size_t i = 0; i < cov.size(); ++i) cov[i] = level.at(i);
  return cov;
}

}  // namespace

RealizationTask::RealizationTask(const CampaignSpec& spec, const TaskKey& key)
    : spec_(key.point.empty() ? spec : withPoint(spec, key.point)), key_(key) {
  result_.parameters = key.point;
  result_.covIndex = key.covIndex;
  result_.realization = key.realization;
  result_.cov = spec.sample.cov.at(key.covIndex).seedKey();
}

RealizationTask::RealizationTask(const CampaignSpec& spec, const TaskKey& key, std::istream& in)
    : spec_(key.point.empty() ? spec : withPoint(spec, key.point)), key_(key) {
  using namespace binary;
  std::uint64_t magic = 0;
  get(in, magic);
  if (magic != kRunMagic) throw Error(ErrorKind::Runtime, "not an sgf-mc task checkpoint (bad magic)");
  get(in, phase_);
  get(in, testIndex_);
  result_ = loadResult(in);
  bool haveConsolidated = false, haveTest = false;
  get(in, haveConsolidated);
  // Threads are how this process runs the task, not part of its state: a resumed task takes this
  // process's (it gives the same results on any count).
  const int threads = taskThreads(spec_);
  if (haveConsolidated) {
    consolidated_.emplace(Engine::load(in));
    consolidated_->setThreads(threads);
  }
  get(in, haveTest);
  if (haveTest) {
    engine_.emplace(Engine::load(in));
    engine_->setThreads(threads);
    test_ = std::make_unique<CyclicTriaxialTest>(*engine_, in);
  }
}

void RealizationTask::save(std::ostream& out) const {
  using namespace binary;
  put(out, kRunMagic);
  put(out, phase_);
  put(out, testIndex_);
  saveResult(out, result_);
  put(out, consolidated_.has_value());
  if (consolidated_) consolidated_->save(out);
  const bool haveTest = test_ != nullptr;
  put(out, haveTest);
  if (haveTest) {
    engine_->save(out);
    test_->save(out);
  }
  if (!out) throw Error(ErrorKind::Runtime, "writing the task checkpoint failed");
}

double RealizationTask::expectedCost() const {
  const CostEstimate plan = estimateCost(spec_);
  return plan.particles * plan.stepsPerCycle * plan.typicalCycles * static_cast<double>(spec_.test.csa.size());
}

// The user's own sample (sample.packing): realization r is file r mod count. consolidation.mode as_is
// keeps it as it is (constant-volume re-stabilisation with the test law), reconsolidate runs the
// servo and friction reduction to σ0 and e0 from it.
void RealizationTask::prepareImported() {
  const auto wall0 = std::chrono::steady_clock::now();
  const auto& files = spec_.sample.packings;
  const ImportedPacking& f = files[static_cast<std::size_t>(key_.realization) % files.size()];
  const Packing p = readPacking(f.path, f.format, spec_.sample.packingCell).packing;
  result_.particles = p.radius.size();
  std::vector<double> diameters;
  for (double r : p.radius) diameters.push_back(2 * r);
  result_.byMass = measureGrading(diameters, spec_.material.sieveSize, SizeBasis::Mass, spec_.sample.dFines);
  result_.byNumber = measureGrading(diameters, spec_.material.sieveSize, SizeBasis::Number, spec_.sample.dFines);
  const ContactParams law = contactParams(spec_);
  Engine engine(PeriodicCell(p.cell), engineSettings(spec_), law);
  for (std::size_t i = 0; i < p.radius.size(); ++i) engine.addParticle(p.position[i], p.radius[i], i);
  if (spec_.consolidation.mode == ConsolidationMode::AsIs) {
    result_.consolidation = restabilise(engine, law, interruptible(restabiliseOptions(spec_)));
  } else {
    engine.prepare();
    const double e = engine.voidRatio(), pressure = engine.meanStress(), z = engine.coordinationNumber();
    try {
      result_.consolidation = consolidate(engine, law, interruptible(consolidationOptions(spec_), spec_, key_));
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::Physical) throw;
      throw Error(ErrorKind::Physical, std::string(e.what()) + "; or keep the packing as it is: consolidation.mode: as_is");
    }
    result_.consolidation.pressureBefore = pressure;
    result_.consolidation.coordinationBefore = z;
    result_.consolidation.voidRatioBefore = e;
  }
  result_.steps += result_.consolidation.steps;
  consolidated_.emplace(std::move(engine));
  result_.wallSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

void RealizationTask::prepareSample() {
  if (!spec_.sample.packings.empty()) return prepareImported();
  const auto wall0 = std::chrono::steady_clock::now();
  const std::uint64_t seed = spec_.seed;
  const double cov = result_.cov;
  const auto r = static_cast<std::uint64_t>(key_.realization);
  const ParticleSizeDistribution target = targetPsd(spec_);
  const PerturbedPsd perturbed = perturb(target, covPerSieve(spec_, key_.covIndex), RandomStream(seed, stream::kPsd, cov, r));
  result_.targetPercentFiner = perturbed.psd.percentFiner();
  result_.repairs = perturbed.repairs;
  const SampleGenerator generator(perturbed.psd, sampleSpec(spec_));
  const Sample sample = generator.generate(RandomStream(seed, stream::kRadii, cov, r),
                                           RandomStream(seed, stream::kPlacement, cov, r));
  result_.particles = sample.count;
  result_.scaleFactor = sample.scaleFactor;
  result_.cloudEdge = sample.cloudEdge;
  result_.byMass = sample.byMass;
  result_.byNumber = sample.byNumber;

  const ContactParams law = contactParams(spec_);
  Engine engine(sample.cell(), engineSettings(spec_), law);
  for (std::size_t i = 0; i < sample.count; ++i) engine.addParticle(sample.position[i], sample.radius[i], i);
  result_.consolidation = consolidate(engine, law, interruptible(consolidationOptions(spec_), spec_, key_));
  result_.steps += result_.consolidation.steps;
  consolidated_.emplace(std::move(engine));
  result_.wallSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

void RealizationTask::startTest() {
  const CostEstimate plan = estimateCost(spec_);
  TestRecord record;
  record.amplitude = spec_.test.csa.at(testIndex_);
  engine_.emplace(*consolidated_);
  // Time scaling (the plan's resolution of it): a test frequency, or a test density with its time step.
  record.frequency = plan.csaFrequency.at(testIndex_);
  record.density = plan.csaDensity.at(testIndex_);
  if (record.density != engine_->settings().density) engine_->setDensity(record.density);
  if (const double c = testTimeStepFactor(spec_); c != engine_->settings().timeStepFactor) engine_->setTimeStepFactor(c);
  CyclicTestOptions o = cyclicTestOptions(spec_, record.amplitude);
  o.frequency = record.frequency;
  o.grainDiameter = plan.d50;
  if (spec_.outputs.historyPerCycle > 0)
    o.historyEvery = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(1.0 / (record.frequency * engine_->timeStep() * spec_.outputs.historyPerCycle)));
  result_.tests.push_back(record);
  test_ = std::make_unique<CyclicTriaxialTest>(*engine_, o);
  watchCycles();
}

void RealizationTask::watchCycles() {
  cyclesSeen_ = test_->cyclesCompleted();
  cycleMark_ = engine_->stepCount();
  stepsPerCycle_ = 1 / (result_.tests.back().frequency * engine_->timeStep());
}

void RealizationTask::finishTest(const std::string& failure) {
  TestRecord& record = result_.tests.back();
  if (test_) record.result = test_->result();  // none when the test was refused at its start
  if (const std::string w = representativenessWarning(static_cast<double>(result_.particles)); !w.empty())
    record.result.warnings.push_back(w);
  record.failure = failure;
  result_.steps += record.result.steps;
  result_.wallSeconds += record.result.wallSeconds;
  test_.reset();
  engine_.reset();
  stepsPerCycle_ = 0;
  if (++testIndex_ >= spec_.test.csa.size()) {
    phase_ = Phase::Done;
    consolidated_.reset();
  }
}

bool RealizationTask::advance(std::uint64_t maxSteps) {
  if (phase_ == Phase::Sample) {
    try {
      prepareSample();
      phase_ = spec_.test.csa.empty() ? Phase::Done : Phase::Testing;
    } catch (const Error& e) {
      if (!recoverable(e)) throw;
      result_.failure = e.what();
      phase_ = Phase::Done;
    }
    return phase_ == Phase::Done;
  }
  std::uint64_t budget = maxSteps;
  while (phase_ == Phase::Testing && budget > 0) {
    if (!test_) {
      try {
        startTest();
      } catch (const Error& e) {
        // A test refused at its start (e.g. p0 ≤ 0, or I above the limit with inertial_action: fail)
        // fails that test, not the realization.
        if (!recoverable(e)) throw;
        if (result_.tests.size() <= testIndex_) result_.tests.push_back(TestRecord{spec_.test.csa.at(testIndex_), 0, 0, {}, {}});
        finishTest(e.what());
        continue;
      }
    }
    const std::uint64_t before = engine_->stepCount();
    try {
      if (!stepsPerCycle_) watchCycles();  // a test resumed from a checkpoint
      if (test_->advance(budget)) {
        finishTest("");
      } else if (test_->cyclesCompleted() != cyclesSeen_) {
        cyclesSeen_ = test_->cyclesCompleted();
        cycleMark_ = engine_->stepCount();
      } else if (static_cast<double>(engine_->stepCount() - cycleMark_) > kCyclesWithoutProgress * stepsPerCycle_) {
        std::ostringstream why;
        why << "cyclic test made no progress: no cycle completed in " << engine_->stepCount() - cycleMark_
            << " steps, " << kCyclesWithoutProgress << " times the plan's " << static_cast<std::uint64_t>(stepsPerCycle_)
            << " per cycle (time step now " << engine_->timeStep() << " s): lower numerics.time_step_factor or the "
            << "contact stiffness";
        throw Error(ErrorKind::Numerical, why.str());
      }
    } catch (const Error& e) {
      if (!recoverable(e)) throw;
      finishTest(e.what());
      continue;
    }
    if (engine_) budget -= std::min(budget, engine_->stepCount() - before);
    else budget = 0;  // a slice ends with the test it finished
  }
  return phase_ == Phase::Done;
}

TaskFactory demTaskFactory() {
  return [](const CampaignSpec& spec, const TaskKey& key, std::istream* checkpoint) -> std::unique_ptr<Task> {
    if (checkpoint) return std::make_unique<RealizationTask>(spec, key, *checkpoint);
    return std::make_unique<RealizationTask>(spec, key);
  };
}

}  // namespace sgf
