#include "Engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>
#include <type_traits>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "BinaryStream.h"
#include "ContactBatch.h"
#include "Error.h"
#include "Integrator.h"
#include "Partition.h"

namespace sgf {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The hot loops (the pair loop, the batched law, the velocity and position updates) compiled three
// times, for x86-64-v4 (AVX-512, eight doubles per instruction), x86-64-v3 (AVX2, four, and FMA) and
// the x86-64 baseline (two, and libm's exact std::fma), picked at load time by the CPU. All are the same
// IEEE operations lane by lane, so the choice changes the speed and never a bit of the result (the
// AVX-512 clone ran the 3000-particle bench 1.07× faster than the AVX2 one, tests/bench/README.md).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SGF_BATCH_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SGF_BATCH_CLONES
#endif

// Arrays of Vec3 read as x, y, z interleaved doubles, as the loops below and the batched law read them.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
double* flat(std::vector<Vec3>& a, std::size_t i) { return reinterpret_cast<double*>(a.data() + i); }

// The integrator's loops (Integrator.h) in the clones.
SGF_BATCH_CLONES double dampedUpdate(double* __restrict vel, const double* __restrict f,
                                     const double* __restrict invM, std::size_t n, double lambda, double dt) {
  return integrate::dampedUpdate(vel, f, invM, n, lambda, dt);
}
SGF_BATCH_CLONES void advanceDiagonal(double* __restrict s, double* __restrict x, double* __restrict disp2,
                                      const double* __restrict v, const double* __restrict s0, std::size_t n,
                                      const double* h, const double* hInv, double dt) {
  integrate::advanceDiagonal(s, x, disp2, v, s0, n, h, hInv, dt);
}
}  // namespace

Engine::Engine(const PeriodicCell& cell, const EngineSettings& settings, const ContactParams& law)
    : cell_(cell), settings_(settings), law_(law) {}

void Engine::addParticle(const Vec3& x, double radius, std::uint64_t id) {
  if (!(radius > 0) || !std::isfinite(radius) || !x.allFinite())
    badInput("particle " + std::to_string(id) + ": radius must be positive and position finite");
  const std::size_t i = p_.size();
  p_.resize(i + 1);
  p_.id[i] = id;
  p_.s[i] = cell_.hInverse() * x;
  p_.x[i] = x;
  p_.v[i].setZero();
  p_.omega[i].setZero();
  p_.force[i].setZero();
  p_.torque[i].setZero();
  p_.radius[i] = radius;
  const double volume = 4.0 / 3.0 * kPi * radius * radius * radius;
  p_.mass[i] = settings_.density * volume;
  p_.inertia[i] = 0.4 * p_.mass[i] * radius * radius;
  p_.refreshInverse(i);
  p_.stiffness[i] = particleStiffness(law_, radius);
  solidVolume_ += volume;
  list_.rowStart.clear();  // the list no longer matches the particles
  forcesValid_ = false;
  // The critical step is a minimum over particles: fold this one in (a full update per add is O(N²)).
  if (settings_.fixedTimeStep > 0) dt_ = settings_.fixedTimeStep;
  else {
    const double own = settings_.timeStepFactor * radius * std::sqrt(2 * radius * settings_.density / p_.stiffness[i]) /
                       rotationalTimeStepDivisor(law_);
    dt_ = i == 0 ? own : std::min(dt_, own);
  }
}

void Engine::setVelocity(std::size_t index, const Vec3& v, const Vec3& omega) {
  p_.v.at(index) = v;
  p_.omega.at(index) = omega;
  forcesValid_ = false;
}

void Engine::updateTimeStep() {
  if (settings_.fixedTimeStep > 0) {
    dt_ = settings_.fixedTimeStep;
    return;
  }
  double best = INFINITY;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double r = p_.radius[i];
    best = std::min(best, r * std::sqrt(2 * r * settings_.density / p_.stiffness[i]));
  }
  dt_ = std::isfinite(best) ? settings_.timeStepFactor * best / rotationalTimeStepDivisor(law_) : 0.0;
}

void Engine::setDensity(double density) {
  if (!(density > 0) || !std::isfinite(density)) badInput("density must be positive and finite");
  const double ratio = density / settings_.density;
  settings_.density = density;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.mass[i] *= ratio;
    p_.inertia[i] *= ratio;
    p_.refreshInverse(i);
  }
  if (ledgerStarted_) ledger_.parameterJumps += kinetic_ * (ratio - 1);
  kinetic_ *= ratio;
  updateTimeStep();
}

void Engine::setTimeStepFactor(double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) badInput("the time-step factor must be positive and finite");
  settings_.timeStepFactor = factor;
  updateTimeStep();
}

void Engine::setContactParams(const ContactParams& law) {
  const bool track = ledgerStarted_ && forcesValid_;
  const double before = track ? elasticEnergy() : 0.0;
  law_ = law;
  for (std::size_t i = 0; i < p_.size(); ++i) p_.stiffness[i] = particleStiffness(law_, p_.radius[i]);
  list_.normalStiffness.clear();
  const std::size_t m = list_.candidates();
  if (law_.rolling && list_.rollingMoment.size() != m) list_.rollingMoment.assign(m, Vec3::Zero());
  if (!law_.rolling) list_.rollingMoment.clear();
  if (law_.twisting && list_.twistingMoment.size() != m) list_.twistingMoment.assign(m, 0.0);
  if (!law_.twisting) list_.twistingMoment.clear();
  updateTimeStep();
  if (!forcesValid_) return;
  // Re-evaluate at zero increment: new stiffness, new caps. The whole change of stored energy, caps
  // included, is one jump of the ledger, not a dissipation.
  const EnergyLedger saved = ledger_;
  computeForces(0.0);
  ledger_.frictionDissipation = saved.frictionDissipation;
  ledger_.rollingDissipation = saved.rollingDissipation;
  if (track) ledger_.parameterJumps += elasticEnergy() - before;
}

std::size_t Engine::indexOf(std::uint64_t id) const {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.id[i] == id) return i;
  throw Error(ErrorKind::Runtime, "no particle with id " + std::to_string(id));
}

// Neighbours in space become neighbours in memory (Morton order of the reduced coordinates, slabs in a
// large scene: localityKey), so the pair loop's reads of partner j mostly hit cache lines already loaded
// for earlier pairs: measured 1.7× on 30,000 particles (tests/bench/README.md).
void Engine::sortForLocality() {
  const std::size_t n = p_.size();
  std::vector<std::pair<std::uint32_t, std::size_t>> keys(n);
  for (std::size_t i = 0; i < n; ++i) keys[i] = {localityKey(p_.s[i], n), i};
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  p_.permute(order);
}

void Engine::setThreads(int threads) {
  if (threads < 1 || threads > 1024) badInput("threads must be in [1, 1024], got " + std::to_string(threads));
  settings_.threads = threads;
  if (!partStart_.empty()) indexCutContacts();
}

void Engine::setPartitioning(std::int64_t particlesPerPart, std::int64_t parts) {
  if (particlesPerPart < 0 || parts < 0) badInput("particles per part and parts must not be negative");
  settings_.particlesPerPart = particlesPerPart;
  settings_.parts = parts;
  if (list_.rowStart.size() != p_.size() + 1) return;  // the next prepare() partitions
  const int wanted = wantedParts();
  if (wanted == static_cast<int>(partCount()) && (wanted == 1 || partitionings_ > 0)) return;
  if (wanted > 1) partition(wanted);
  else {
    partStart_.clear();
    indexCutContacts();
  }
}

int Engine::wantedParts() const {
  if (settings_.parts > 0) return static_cast<int>(settings_.parts);
  if (settings_.particlesPerPart <= 0) return 1;
  const auto parts = static_cast<std::int64_t>(p_.size()) / settings_.particlesPerPart;
  return parts >= 2 ? static_cast<int>(std::min<std::int64_t>(parts, 1 << 20)) : 1;
}

// METIS parts of the candidate graph, then particles renumbered part by part (locality order inside),
// so that a part is one index range and a thread's particles are contiguous in memory.
void Engine::partition(int parts) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::int32_t> part = partitionCandidateGraph(list_, p_.size(), parts);
  const std::vector<std::size_t> order = partitionOrder(part, p_, parts, partStart_);
  p_.permute(order);
  permuteContactList(list_, order);
  ++partitionings_;
  indexCutContacts();
  cutBaseline_ = cutFraction_;
  partitionSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The cut candidates (partner in a later part) get slots in candidate order; each particle's arriving
// slots are listed in that order too, which fixes the order in which the second pass adds them.
void Engine::indexCutContacts() {
  const std::size_t n = p_.size(), parts = partCount();
  partCutStart_.assign(parts + 1, 0);
  cutInStart_.assign(n + 1, 0);
  std::size_t cut = 0;
  std::vector<double> work(parts, 0.0);
  for (std::size_t q = 0; q < parts; ++q) {
    const std::size_t lo = partBegin(q), hi = partEnd(q);
    for (std::size_t i = lo; i < hi; ++i)
      for (std::int32_t c = list_.rowStart[i]; c < list_.rowStart[i + 1]; ++c)
        if (static_cast<std::size_t>(list_.partner[c]) >= hi) {
          ++cut;
          ++cutInStart_[list_.partner[c] + 1];
        }
    partCutStart_[q + 1] = static_cast<std::int32_t>(cut);
    work[q] = static_cast<double>(hi - lo) + (hi > lo ? list_.rowStart[hi] - list_.rowStart[lo] : 0);
  }
  std::partial_sum(cutInStart_.begin(), cutInStart_.end(), cutInStart_.begin());
  cutInSlot_.resize(cut);
  std::vector<std::int32_t> fill(cutInStart_.begin(), cutInStart_.end() - 1);
  std::int32_t slot = 0;
  for (std::size_t q = 0; q < parts; ++q) {
    const std::size_t hi = partEnd(q);
    for (std::size_t i = partBegin(q); i < hi; ++i)
      for (std::int32_t c = list_.rowStart[i]; c < list_.rowStart[i + 1]; ++c)
        if (static_cast<std::size_t>(list_.partner[c]) >= hi) cutInSlot_[fill[list_.partner[c]]++] = slot++;
  }
  partTargetStart_.assign(parts + 1, 0);
  cutTargets_.clear();
  for (std::size_t q = 0; q < parts; ++q) {
    for (std::size_t j = partBegin(q); j < partEnd(q); ++j)
      if (cutInStart_[j + 1] > cutInStart_[j]) cutTargets_.push_back(static_cast<std::int32_t>(j));
    partTargetStart_[q + 1] = static_cast<std::int32_t>(cutTargets_.size());
  }
  cutForce_.assign(cut, Vec3::Zero());
  cutTorque_.assign(cut, Vec3::Zero());
  partSums_.assign(parts, PartSums{});
  cutFraction_ = list_.candidates() ? static_cast<double>(cut) / static_cast<double>(list_.candidates()) : 0.0;

  // Threads take contiguous runs of parts of about equal work (particles + candidates).
  const int threads = static_cast<int>(std::min<std::size_t>(settings_.threads, parts));
  threadPartStart_.assign(threads + 1, static_cast<int>(parts));
  threadPartStart_[0] = 0;
  const double total = std::accumulate(work.begin(), work.end(), 0.0);
  double done = 0;
  int t = 1;
  for (std::size_t q = 0; q < parts && t < threads; ++q) {
    done += work[q];
    while (t < threads && done >= total * t / threads) threadPartStart_[t++] = static_cast<int>(q + 1);
  }
}

// After every list build: a partitioned scene re-indexes its cut contacts, and repartitions once the
// particles have moved enough that the cut has grown by repartitionGrowth (plus one point, so that a
// cut near zero does not trigger on noise).
void Engine::afterListBuild() {
  if (partStart_.empty()) return;
  indexCutContacts();
  if (cutFraction_ > settings_.repartitionGrowth * cutBaseline_ && cutFraction_ > cutBaseline_ + 0.01)
    partition(static_cast<int>(partCount()));
}

template <class First, class Second>
void Engine::onParts(First&& first, Second&& second) {
  constexpr bool twoPhases = !std::is_same_v<std::decay_t<Second>, std::nullptr_t>;
  const std::size_t parts = partCount();
  const int runs = static_cast<int>(threadPartStart_.size()) - 1;
  if (runs <= 1) {
    for (std::size_t q = 0; q < parts; ++q) first(q);
    if constexpr (twoPhases)
      for (std::size_t q = 0; q < parts; ++q) second(q);
    return;
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(runs)
  {
    // A smaller team than asked for (OMP_THREAD_LIMIT, nesting) takes the runs in turn.
    const int team = omp_get_num_threads(), me = omp_get_thread_num();
    for (int r = me; r < runs; r += team)
      for (int q = threadPartStart_[r]; q < threadPartStart_[r + 1]; ++q) first(static_cast<std::size_t>(q));
    if constexpr (twoPhases) {
#pragma omp barrier
      for (int r = me; r < runs; r += team)
        for (int q = threadPartStart_[r]; q < threadPartStart_[r + 1]; ++q) second(static_cast<std::size_t>(q));
    }
  }
#else
  for (std::size_t q = 0; q < parts; ++q) first(q);
  if constexpr (twoPhases)
    for (std::size_t q = 0; q < parts; ++q) second(q);
#endif
}

void Engine::prepare() {
  if (list_.rowStart.size() != p_.size() + 1) {
    if (list_.rowStart.empty() && settings_.renumber) sortForLocality();
    const double skin = settings_.skinFactor * meanRadius();
    rebuildContactList(list_, p_, cell_, skin, law_.rolling, law_.twisting);
    maxDisplacement_ = 0;
    const int parts = wantedParts();
    if (parts > 1) partition(parts);
    else partStart_.clear();
  }
  if (!forcesValid_) {
    computeForces(0.0);
    forcesValid_ = true;
  }
}

void Engine::resetLedger() {
  prepare();
  double ke = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    ke += 0.5 * (p_.mass[i] * p_.v[i].squaredNorm() + p_.inertia[i] * p_.omega[i].squaredNorm());
  kinetic_ = ke;
  ledger_ = EnergyLedger{};
  ledger_.initial = elasticEnergy() + ke;
  ledgerStarted_ = true;
}

double Engine::energyImbalance() const {
  const EnergyLedger& g = ledger_;
  return g.initial + g.boundaryWork + g.parameterJumps -
         (elasticEnergy() + kinetic_ + g.frictionDissipation + g.rollingDissipation + g.dampingDissipation);
}

// 1. Velocities, with local non-viscous damping F_d = −λ·|F|·sign(v) per component, v estimated at t.
// One elementwise loop over the components (vectorised), then the kinetic energy in particle order.
void Engine::advanceVelocities(std::size_t lo, std::size_t hi, double dt, PartSums& sums) {
  const double lambda = settings_.damping;
  const std::size_t n = 3 * (hi - lo);
  const double damped = dampedUpdate(flat(p_.v, lo), flat(p_.force, lo), flat(p_.inverseMass, lo), n, lambda, dt) +
                        dampedUpdate(flat(p_.omega, lo), flat(p_.torque, lo), flat(p_.inverseInertia, lo), n, lambda, dt);
  double kinetic = 0;
  for (std::size_t i = lo; i < hi; ++i)
    kinetic += 0.5 * (p_.mass[i] * p_.v[i].squaredNorm() + p_.inertia[i] * p_.omega[i].squaredNorm());
  sums.kinetic = kinetic;
  sums.damped = damped;
}

// 2. Positions in the already deformed cell.
void Engine::advancePositions(std::size_t lo, std::size_t hi, double dt, PartSums& sums) {
  const Mat3& h = cell_.h();
  const Mat3& hInv = cell_.hInverse();
  double maxDisp2 = 0;
  const bool diagonal = h(0, 1) == 0 && h(0, 2) == 0 && h(1, 0) == 0 && h(1, 2) == 0 && h(2, 0) == 0 && h(2, 1) == 0 &&
                        hInv(0, 1) == 0 && hInv(0, 2) == 0 && hInv(1, 0) == 0 && hInv(1, 2) == 0 && hInv(2, 0) == 0 &&
                        hInv(2, 1) == 0;
  if (diagonal) {
    constexpr std::size_t kChunk = 256;  // displacements per pass, on the stack
    double disp2[kChunk];
    const double hd[3] = {h(0, 0), h(1, 1), h(2, 2)}, gd[3] = {hInv(0, 0), hInv(1, 1), hInv(2, 2)};
    for (std::size_t a = lo; a < hi; a += kChunk) {
      const std::size_t n = std::min(kChunk, hi - a);
      advanceDiagonal(flat(p_.s, a), flat(p_.x, a), disp2, flat(p_.v, a), flat(list_.s0, a), n, hd, gd, dt);
      for (std::size_t m = 0; m < n; ++m) maxDisp2 = std::max(maxDisp2, disp2[m]);
    }
  } else {
    for (std::size_t i = lo; i < hi; ++i) {
      p_.s[i] += hInv * (p_.v[i] * dt);
      p_.x[i] = h * p_.s[i];
      maxDisp2 = std::max(maxDisp2, (h * (p_.s[i] - list_.s0[i])).squaredNorm());
    }
  }
  sums.maxDisp2 = maxDisp2;
}

void Engine::step() {
  if (p_.size() == 0) badInput("the engine has no particles");
  prepare();
  if (!ledgerStarted_) resetLedger();
  const double dt = dt_;
  const std::size_t n = p_.size();

  // 1. and 2., with the cell deformed in between; sums in part order.
  double kinetic = 0, damped = 0, maxDisp2 = 0;
  appliedGradient_ = velocityGradient_;
  if (partStart_.empty()) {
    PartSums sums;
    advanceVelocities(0, n, dt, sums);
    cell_.deform(velocityGradient_, dt);
    advancePositions(0, n, dt, sums);
    kinetic = sums.kinetic;
    damped = sums.damped;
    maxDisp2 = sums.maxDisp2;
  } else {
    onParts([&](std::size_t q) { advanceVelocities(partBegin(q), partEnd(q), dt, partSums_[q]); });
    cell_.deform(velocityGradient_, dt);
    onParts([&](std::size_t q) { advancePositions(partBegin(q), partEnd(q), dt, partSums_[q]); });
    for (const PartSums& s : partSums_) {
      kinetic += s.kinetic;
      damped += s.damped;
      maxDisp2 = std::max(maxDisp2, s.maxDisp2);
    }
  }
  maxDisplacement_ = std::sqrt(maxDisp2);

  // 3. Neighbour list.
  if (contactListExpired(list_, cell_, maxDisplacement_)) {
    rebuildContactList(list_, p_, cell_, list_.skin, law_.rolling, law_.twisting);
    maxDisplacement_ = 0;
    afterListBuild();
  }

  // 4. Forces at the new positions.
  computeForces(dt);
  time_ += dt;
  ++steps_;
  kinetic_ = kinetic;
  ledger_.dampingDissipation += damped;
  checkHealth();
}

// Two checks. Every step: a kinetic energy ten times all that was put in, or non-finite values (an
// unstable step grows by orders of magnitude within a few steps). Every kLedgerCheckInterval steps:
// the energy ledger, which also catches a slow gain that goes into the springs, or an integrator heating
// a collisional packing (undamped, frictionless, at c = 0.5: tests/core/test_stability.cc). Healthy runs
// stay below 0.5 % of the energy that flowed (1 % for contacts 100× stiffer); kLedgerTolerance is 5 %.
void Engine::checkHealth() const {
  constexpr std::uint64_t kLedgerCheckInterval = 1000;
  constexpr double kLedgerTolerance = 0.05;
  const EnergyLedger& g = ledger_;
  const double available = g.initial + g.boundaryWork + g.parameterJumps;
  const bool finite = std::isfinite(kinetic_) && stressMoment_.allFinite();
  const auto advice = [this](std::ostream& os) {
    os << "the time step " << dt_ << " s is too large for the contact stiffness: lower numerics.time_step_factor (now "
       << settings_.timeStepFactor << ") or the stiffness";
  };
  if (!finite || kinetic_ > 10 * std::max(available, 0.0) + 1e-300) {
    std::ostringstream os;
    os << (finite ? "kinetic energy blew up" : "non-finite values") << " at step " << steps_ << " (t = " << time_
       << " s): kinetic energy " << kinetic_ << " J against " << available << " J put in; ";
    advice(os);
    throw Error(ErrorKind::Numerical, os.str());
  }
  if (steps_ % kLedgerCheckInterval != 0) return;
  const double flowed = g.initial + std::abs(g.boundaryWork) + std::abs(g.parameterJumps) + g.frictionDissipation +
                        g.rollingDissipation + g.dampingDissipation;
  const double imbalance = energyImbalance();
  if (!(flowed > 0) || std::abs(imbalance) <= kLedgerTolerance * flowed) return;
  std::ostringstream os;
  os.precision(3);
  os << "energy ledger off by " << 100 * std::abs(imbalance) / flowed << " % at step " << steps_ << " (t = " << time_
     << " s): the run " << (imbalance < 0 ? "gained " : "lost ") << std::abs(imbalance) << " J of " << flowed
     << " J that flowed; ";
  advice(os);
  if (settings_.damping == 0) os << " (an undamped collisional packing needs about half the usual c), or add damping";
  throw Error(ErrorKind::Numerical, os.str());
}

void Engine::computeForces(double dtIncrement) {
  if (law_.rolling && law_.twisting) computeForcesWith<true, true>(dtIncrement);
  else if (law_.rolling) computeForcesWith<true, false>(dtIncrement);
  else if (law_.twisting) computeForcesWith<false, true>(dtIncrement);
  else computeForcesWith<false, false>(dtIncrement);
}

// From kLargeSceneParticles (20,000, Partition.h) on the arrays outgrow the 1 MB L2 cache, and a step
// streams ~70 MB at 125,000, so a partner's position, force, torque, velocities and spring were last
// touched a whole step earlier and come from memory: at 125,000 particles the loads of x_j, F_j and
// T_j took a third of the pair loop (perf). Such scenes ask for them early: x_j, r_j and the histories of the candidate
// kAhead places on, the partner's force, torque, velocities and spring when its candidate is scanned
// (up to a batch before the law and the flush use them). Prefetches change no value; a small
// unpartitioned scene keeps the loop without them, where they only cost instructions (a partitioned
// scene, 20,000 particles or more at the default 10,000 per part, always prefetches).
constexpr std::int32_t kPrefetchAhead = 16;

// k_n is CundallStrackConstants::normalStiffness of the two springs: the double elasticEnergy() and the
// one-pair law use too.
void Engine::refreshPairConstants() {
  const CundallStrackConstants law(law_);
  const std::size_t m = list_.candidates();
  list_.normalStiffness.resize(m);
  list_.shearCompliance.resize(m);
  list_.rotationCompliance.resize(m);
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::int32_t c = list_.rowStart[i]; c < list_.rowStart[i + 1]; ++c) {
      const std::int32_t j = list_.partner[c];
      const double kn = law.normalStiffness(p_.stiffness[i], p_.stiffness[j]);
      const double halfShear = 0.5 / (law.shearRatio * kn);
      list_.normalStiffness[c] = kn;
      list_.shearCompliance[c] = halfShear;
      list_.rotationCompliance[c] = halfShear / (p_.radius[i] * p_.radius[j]);
    }
}

template <bool Rolling, bool Twisting>
void Engine::computeForcesWith(double dt) {
  if (list_.normalStiffness.size() != list_.candidates()) refreshPairConstants();
  PartSums total;
  if (partStart_.empty()) {
    std::fill(p_.force.begin(), p_.force.end(), Vec3::Zero());
    std::fill(p_.torque.begin(), p_.torque.end(), Vec3::Zero());
    if (p_.size() >= kLargeSceneParticles) pairLoop<Rolling, Twisting, false, true>(0, p_.size(), dt, total, nullptr, nullptr);
    else pairLoop<Rolling, Twisting, false, false>(0, p_.size(), dt, total, nullptr, nullptr);
  } else {
    // Owner computes: a part's rows add to its own particles directly and leave the forces on partners
    // in later parts in their cut slots; the second pass adds those slots, in slot order, once every
    // part has written its own. No two threads write the same memory, and no sum depends on which
    // thread ran which part.
    onParts(
        [&](std::size_t q) {
          const std::size_t lo = partBegin(q), hi = partEnd(q);
          std::fill(p_.force.begin() + lo, p_.force.begin() + hi, Vec3::Zero());
          std::fill(p_.torque.begin() + lo, p_.torque.begin() + hi, Vec3::Zero());
          pairLoop<Rolling, Twisting, true, true>(lo, hi, dt, partSums_[q], cutForce_.data() + partCutStart_[q],
                                            cutTorque_.data() + partCutStart_[q]);
        },
        [&](std::size_t q) { gatherCutContacts(q); });
    for (const PartSums& s : partSums_) {
      total.moment += s.moment;
      total.friction += s.friction;
      total.rolling += s.rolling;
      total.contacts += s.contacts;
    }
  }
  const Mat3 l = appliedGradient_;
  if (dt > 0) ledger_.boundaryWork -= 0.5 * dt * (stressMoment_ + total.moment).cwiseProduct(l).sum();
  stressMoment_ = total.moment;
  activeContacts_ = total.contacts;
  ledger_.frictionDissipation += total.friction;
  ledger_.rollingDissipation += total.rolling;
}

// Only the particles some cut contact arrives at (about a fifth at 6 % cut candidates) are touched.
void Engine::gatherCutContacts(std::size_t part) {
  for (std::int32_t k = partTargetStart_[part]; k < partTargetStart_[part + 1]; ++k) {
    const std::int32_t j = cutTargets_[k];
    Vec3 f = p_.force[j], t = p_.torque[j];
    for (std::int32_t s = cutInStart_[j]; s < cutInStart_[j + 1]; ++s) {
      f += cutForce_[cutInSlot_[s]];
      t += cutTorque_[cutInSlot_[s]];
    }
    p_.force[j] = f;
    p_.torque[j] = t;
  }
}

namespace {
SGF_BATCH_CLONES void evaluateRolling(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                      const Mat3& l) {
  b.evaluate<true, false>(n, law, dt, l);
  b.sum<true, false>(n);
}
SGF_BATCH_CLONES void evaluateRollingTwisting(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                              const Mat3& l) {
  b.evaluate<true, true>(n, law, dt, l);
  b.sum<true, true>(n);
}
SGF_BATCH_CLONES void evaluateTwisting(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                       const Mat3& l) {
  b.evaluate<false, true>(n, law, dt, l);
  b.sum<false, true>(n);
}
SGF_BATCH_CLONES void evaluateSliding(ContactBatch& b, int n, const CundallStrackConstants& law, double dt,
                                      const Mat3& l) {
  b.evaluate<false, false>(n, law, dt, l);
  b.sum<false, false>(n);
}

template <bool Rolling, bool Twisting>
void evaluateBatch(ContactBatch& b, int n, const CundallStrackConstants& law, double dt, const Mat3& l) {
  if constexpr (Rolling && Twisting) evaluateRollingTwisting(b, n, law, dt, l);
  else if constexpr (Rolling) evaluateRolling(b, n, law, dt, l);
  else if constexpr (Twisting) evaluateTwisting(b, n, law, dt, l);
  else evaluateSliding(b, n, law, dt, l);
}
}  // namespace

// The pair loop over rows [lo, hi), written once; the law's optional parts are compiled in or out.
// Partitioned: a partner at or beyond hi belongs to a later part, and its force and torque go to the
// next cut slot instead (zero when the pair does not touch), in candidate order.
//
// Three phases per batch of touching pairs: find them (about half the candidates touch, in no pattern
// a branch predictor could learn, so the append is branch-free) and gather their inputs; evaluate the
// law over the batch and sum its stress moment and dissipations in four fixed lanes (ContactBatch.h);
// add the forces and torques to the particles in candidate order. Every sum has an order fixed by the
// list, none by the instruction set (the loop fuses no product: its clones differ in encoding only).
template <bool Rolling, bool Twisting, bool Partitioned, bool Prefetch>
SGF_BATCH_CLONES void Engine::pairLoop(std::size_t lo, std::size_t hi, double dt, PartSums& sums, Vec3* cutForce, Vec3* cutTorque) {
  const CundallStrackConstants law(law_);
  const auto& shifts = cell_.shifts();
  const Mat3 l = appliedGradient_;
  const Vec3* x = p_.x.data();
  const Vec3* v = p_.v.data();
  const Vec3* w = p_.omega.data();
  const double* r = p_.radius.data();
  const double* kn = list_.normalStiffness.data();
  const double* shearCompliance = list_.shearCompliance.data();
  const double* rotationCompliance = list_.rotationCompliance.data();
  Vec3* force = p_.force.data();
  Vec3* torque = p_.torque.data();
  const std::int32_t* rowStart = list_.rowStart.data();
  const std::int32_t* partner = list_.partner.data();
  const std::uint8_t* shift = list_.shift.data();
  std::uint8_t* active = list_.active.data();
  Vec3* shear = list_.shearForce.data();
  Vec3* rolling = Rolling ? list_.rollingMoment.data() : nullptr;
  double* twisting = Twisting ? list_.twistingMoment.data() : nullptr;

  ContactBatch batch;  // on the stack: one per thread of a partitioned scene
  constexpr int kSize = ContactBatch::kSize;
  std::int32_t cutOf[kSize];  // partitioned: the pair's cut slot, or −1 for a partner in this part

  Mat3 moment = Mat3::Zero();
  double friction = 0, rollingLoss = 0;
  std::size_t contacts = 0;
  std::size_t slot = 0;
  // The row whose sums are open, and its sums; rows close in order (force[i] += fi), touching or not.
  std::size_t open = lo;
  Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();

  const auto flush = [&](int n) {
    evaluateBatch<Rolling, Twisting>(batch, n, law, dt, l);
    for (int m = 0; m < n; ++m) {
      const auto i = static_cast<std::size_t>(batch.ii[m]);
      for (; open < i; ++open) {
        force[open] += fi;
        torque[open] += ti;
        fi.setZero();
        ti.setZero();
      }
      const std::int32_t c = batch.cc[m], j = batch.jj[m];
      Vec3* fj = force + j;
      Vec3* tj = torque + j;
      if constexpr (Partitioned) {
        if (cutOf[m] >= 0) {
          fj = cutForce + cutOf[m];
          tj = cutTorque + cutOf[m];
        }
      }
      shear[c] = Vec3(batch.sx[m], batch.sy[m], batch.sz[m]);
      const Vec3 f(batch.fx[m], batch.fy[m], batch.fz[m]);
      fi -= f;
      *fj += f;
      ti += Vec3(batch.tix[m], batch.tiy[m], batch.tiz[m]);
      *tj += Vec3(batch.tjx[m], batch.tjy[m], batch.tjz[m]);
      if constexpr (Rolling) {
        rolling[c] = Vec3(batch.mx[m], batch.my[m], batch.mz[m]);
      }
      if constexpr (Twisting) {
        twisting[c] = batch.mt[m];
      }
    }
    for (int e = 0; e < 9; ++e) moment(e / 3, e % 3) += batch.momentTotal[e];
    friction += batch.frictionTotal;
    rollingLoss += batch.rollingLossTotal;
  };

  batch.r = r;
  batch.kn = kn;
  batch.shearCompliance = shearCompliance;
  batch.rotationCompliance = rotationCompliance;
  batch.v = v->data();
  batch.w = w->data();
  // The constants and histories of a batch's pairs, once its touching pairs are known.
  const auto gather = [&](int n) {
    for (int m = 0; m < n; ++m) {
      const std::int32_t c = batch.cc[m];
      batch.sx[m] = shear[c][0]; batch.sy[m] = shear[c][1]; batch.sz[m] = shear[c][2];
      if constexpr (Rolling) {
        batch.mx[m] = rolling[c][0]; batch.my[m] = rolling[c][1]; batch.mz[m] = rolling[c][2];
      }
      if constexpr (Twisting) batch.mt[m] = twisting[c];
    }
  };

  // Each candidate is written to the next batch slot and the slot is kept only if the pair touches:
  // about half touch, in no pattern a branch predictor learns, so the append has no branch on it.
  int n = 0;
  [[maybe_unused]] const std::int32_t lastCandidate = rowStart[hi];
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 xi = x[i];
    const double ri = r[i];
    const std::int32_t end = rowStart[i + 1];
    for (std::int32_t c = rowStart[i]; c < end; ++c) {
      const std::int32_t j = partner[c];
      if constexpr (Prefetch) {
        if (c + kPrefetchAhead < lastCandidate) {
          const std::int32_t ahead = partner[c + kPrefetchAhead];
          __builtin_prefetch(x + ahead);
          __builtin_prefetch(r + ahead);
          __builtin_prefetch(shear + c + kPrefetchAhead, 1);
          if constexpr (Rolling) __builtin_prefetch(rolling + c + kPrefetchAhead, 1);
        }
        __builtin_prefetch(force + j, 1);
        __builtin_prefetch(torque + j, 1);
        __builtin_prefetch(v + j);
        __builtin_prefetch(w + j);
      }
      if constexpr (Partitioned) {
        cutOf[n] = -1;
        if (static_cast<std::size_t>(j) >= hi) {
          cutOf[n] = static_cast<std::int32_t>(slot);
          cutForce[slot].setZero();
          cutTorque[slot].setZero();
          ++slot;
        }
      }
      const Vec3 branch = x[j] + shifts[shift[c]] - xi;
      const double d2 = branch.squaredNorm();
      const double rj = r[j], reach = ri + rj;
      const bool touches = d2 < reach * reach;
      if (__builtin_expect(active[c] & static_cast<std::uint8_t>(!touches), 0)) {  // a contact opening: rare, so predicted
        shear[c].setZero();
        if constexpr (Rolling) rolling[c].setZero();
        if constexpr (Twisting) twisting[c] = 0;
      }
      active[c] = touches;
      batch.cc[n] = c;
      batch.ii[n] = static_cast<std::int32_t>(i);
      batch.jj[n] = j;
      batch.bx[n] = branch[0]; batch.by[n] = branch[1]; batch.bz[n] = branch[2]; batch.d2[n] = d2;
      n += touches;
      if (__builtin_expect(n == kSize, 0)) {
        contacts += static_cast<std::size_t>(n);
        gather(n);
        flush(n);
        n = 0;
      }
    }
  }
  contacts += static_cast<std::size_t>(n);
  gather(n);
  flush(n);
  for (; open < hi; ++open) {
    force[open] += fi;
    torque[open] += ti;
    fi.setZero();
    ti.setZero();
  }

  sums.moment = moment;
  sums.friction = friction;
  sums.rolling = rollingLoss;
  sums.contacts = contacts;
}

#undef SGF_BATCH_CLONES

template <class Visit>
void Engine::forEachContact(Visit&& visit) const {
  if (list_.rowStart.size() != p_.size() + 1) return;  // no list yet: no contacts
  const auto& shifts = cell_.shifts();
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::int32_t c = list_.rowStart[i]; c < list_.rowStart[i + 1]; ++c) {
      if (!list_.active[c]) continue;
      const std::int32_t j = list_.partner[c];
      const Vec3 branch = p_.x[j] + shifts[list_.shift[c]] - p_.x[i];
      const double dist = branch.norm();
      const double overlap = p_.radius[i] + p_.radius[j] - dist;
      if (overlap <= 0) continue;
      visit(i, static_cast<std::size_t>(j), c, Vec3(branch / dist), overlap);
    }
}

Mat3 Engine::stress() const { return stressMoment_ / cell_.volume(); }

double Engine::elasticEnergy() const {
  const CundallStrackConstants law(law_);
  double energy = 0;
  forEachContact([&](std::size_t i, std::size_t j, std::size_t c, const Vec3&, double overlap) {
    const double kn = law.normalStiffness(p_.stiffness[i], p_.stiffness[j]);
    const double kt = law.shearRatio * kn;
    energy += 0.5 * kn * overlap * overlap + 0.5 * list_.shearForce[c].squaredNorm() / kt;
    const double rr = p_.radius[i] * p_.radius[j];
    if (law_.rolling && law.alphaR > 0) energy += 0.5 * list_.rollingMoment[c].squaredNorm() / (law.alphaR * kt * rr);
    if (law_.twisting && law.alphaTw > 0) {
      const double m = list_.twistingMoment[c];
      energy += 0.5 * m * m / (law.alphaTw * kt * rr);
    }
  });
  return energy;
}

double Engine::unbalancedForceRatio() const {
  const CundallStrackConstants law(law_);
  double contactSum = 0;
  std::size_t contacts = 0;
  forEachContact([&](std::size_t i, std::size_t j, std::size_t c, const Vec3& nrm, double overlap) {
    const double fn = law.normalStiffness(p_.stiffness[i], p_.stiffness[j]) * overlap;
    contactSum += (fn * nrm + list_.shearForce[c]).norm();
    ++contacts;
  });
  if (contacts == 0) return 0;
  double particleSum = 0;
  for (const Vec3& f : p_.force) particleSum += f.norm();
  return (particleSum / p_.size()) / (contactSum / contacts);
}

Fabric Engine::fabric() const {
  Fabric fab;
  std::size_t contacts = 0;
  forEachContact([&](std::size_t, std::size_t, std::size_t, const Vec3& nrm, double) {
    fab.tensor.noalias() += nrm * nrm.transpose();
    ++contacts;
  });
  if (contacts == 0) return fab;
  fab.tensor /= static_cast<double>(contacts);
  const Mat3 dev = 7.5 * (fab.tensor - Mat3::Identity() / 3.0);
  fab.anisotropy = std::sqrt(1.5 * dev.cwiseProduct(dev).sum());
  return fab;
}

double Engine::isotropicStiffness() const {
  const CundallStrackConstants law(law_);
  double sum = 0;
  forEachContact([&](std::size_t i, std::size_t j, std::size_t, const Vec3&, double overlap) {
    const double dist = p_.radius[i] + p_.radius[j] - overlap;
    sum += law.normalStiffness(p_.stiffness[i], p_.stiffness[j]) * dist * dist;
  });
  return sum / (3 * cell_.volume());
}

double Engine::meanRadius() const {
  double sum = 0;
  for (double r : p_.radius) sum += r;
  return p_.size() ? sum / p_.size() : 0.0;
}

double Engine::meanRelativeOverlap() const {
  double sum = 0;
  std::size_t contacts = 0;
  forEachContact([&](std::size_t i, std::size_t j, std::size_t, const Vec3&, double overlap) {
    sum += overlap / std::min(p_.radius[i], p_.radius[j]);
    ++contacts;
  });
  return contacts ? sum / contacts : 0.0;
}

double Engine::maxRelativeOverlap() const {
  double worst = 0;
  forEachContact([&](std::size_t i, std::size_t j, std::size_t, const Vec3&, double overlap) {
    worst = std::max(worst, overlap / std::min(p_.radius[i], p_.radius[j]));
  });
  return worst;
}

double Engine::inertialNumber(double strainRate, double diameter, double pressure) const {
  return std::abs(strainRate) * diameter * std::sqrt(settings_.density / pressure);
}

// ---- state ---------------------------------------------------------------------------------------

namespace {
constexpr std::uint64_t kStateMagic = 0x32304d4544464753ull;  // "SGFDEM02"
}

void Engine::save(std::ostream& out) const {
  using namespace binary;
  put(out, kStateMagic);
  put(out, cell_.h());
  EngineSettings settings = settings_;
  settings.threads = 1;  // how a run is executed is not part of its state
  put(out, settings);
  put(out, law_);
  putVector(out, p_.id); putVector(out, p_.s); putVector(out, p_.v); putVector(out, p_.omega);
  putVector(out, p_.force); putVector(out, p_.torque); putVector(out, p_.radius); putVector(out, p_.mass);
  putVector(out, p_.inertia); putVector(out, p_.stiffness);
  putVector(out, list_.rowStart); putVector(out, list_.partner); putVector(out, list_.shift);
  putVector(out, list_.active); putVector(out, list_.shearForce); putVector(out, list_.rollingMoment);
  putVector(out, list_.twistingMoment); putVector(out, list_.s0);
  put(out, list_.h0); put(out, list_.h0Inverse); put(out, list_.skin); put(out, list_.cutoffMax); put(out, list_.builds);
  put(out, velocityGradient_); put(out, appliedGradient_); put(out, stressMoment_);
  put(out, dt_); put(out, time_); put(out, steps_); put(out, solidVolume_); put(out, kinetic_);
  put(out, maxDisplacement_); put(out, activeContacts_); put(out, ledger_);
  put(out, ledgerStarted_); put(out, forcesValid_);
  putVector(out, partStart_); put(out, cutBaseline_); put(out, partitionings_);
  if (!out) throw Error(ErrorKind::Runtime, "writing the engine state failed");
}

Engine Engine::load(std::istream& in) {
  using namespace binary;
  std::uint64_t magic = 0;
  get(in, magic);
  if (magic != kStateMagic) throw Error(ErrorKind::Runtime, "not an sgf-mc engine state (bad magic)");
  Engine e;
  Mat3 h;
  get(in, h);
  e.cell_.setH(h);
  get(in, e.settings_);
  get(in, e.law_);
  Particles& p = e.p_;
  getVector(in, p.id); getVector(in, p.s); getVector(in, p.v); getVector(in, p.omega);
  getVector(in, p.force); getVector(in, p.torque); getVector(in, p.radius); getVector(in, p.mass);
  getVector(in, p.inertia); getVector(in, p.stiffness);
  p.x.resize(p.s.size());
  for (std::size_t i = 0; i < p.s.size(); ++i) p.x[i] = e.cell_.h() * p.s[i];
  p.inverseMass.resize(p.mass.size());
  p.inverseInertia.resize(p.mass.size());
  if (p.inertia.size() != p.mass.size()) throw Error(ErrorKind::Runtime, "engine state inconsistent (array sizes differ)");
  for (std::size_t i = 0; i < p.mass.size(); ++i) p.refreshInverse(i);
  ContactList& c = e.list_;
  getVector(in, c.rowStart); getVector(in, c.partner); getVector(in, c.shift); getVector(in, c.active);
  getVector(in, c.shearForce); getVector(in, c.rollingMoment); getVector(in, c.twistingMoment); getVector(in, c.s0);
  get(in, c.h0); get(in, c.h0Inverse); get(in, c.skin); get(in, c.cutoffMax); get(in, c.builds);
  get(in, e.velocityGradient_); get(in, e.appliedGradient_); get(in, e.stressMoment_);
  get(in, e.dt_); get(in, e.time_); get(in, e.steps_); get(in, e.solidVolume_); get(in, e.kinetic_);
  get(in, e.maxDisplacement_); get(in, e.activeContacts_); get(in, e.ledger_);
  get(in, e.ledgerStarted_); get(in, e.forcesValid_);
  getVector(in, e.partStart_); get(in, e.cutBaseline_); get(in, e.partitionings_);
  const std::size_t n = p.radius.size();
  const auto same = [n](std::size_t m) { return m == n; };
  if (!same(p.id.size()) || !same(p.v.size()) || !same(p.mass.size()) || (c.rowStart.size() != n + 1 && !c.rowStart.empty()) ||
      c.partner.size() != c.shift.size() || c.partner.size() != c.active.size() || !same(c.s0.size()))
    throw Error(ErrorKind::Runtime, "engine state inconsistent (array sizes differ)");
  if (!e.partStart_.empty()) {
    if (e.partStart_.front() != 0 || static_cast<std::size_t>(e.partStart_.back()) != n ||
        !std::is_sorted(e.partStart_.begin(), e.partStart_.end()) || c.rowStart.size() != n + 1)
      throw Error(ErrorKind::Runtime, "engine state inconsistent (partition does not cover the particles)");
    e.indexCutContacts();
  }
  return e;
}

}  // namespace sgf
