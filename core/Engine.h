#pragma once
// The DEM engine: spheres in a deforming periodic cell (core/README.md §2–§3).
//
// One step (leap-frog, forces always current with positions):
//   1. v ← v + Δt·(F + F_damp)/m,  ω ← ω + Δt·(T + T_damp)/I   (local non-viscous damping)
//   2. H ← exp(L·Δt)·H;  s ← s + H⁻¹·v·Δt;  x = H·s           (homogeneous flow + fluctuation)
//   3. rebuild the Verlet list if some pair may have closed the skin
//   4. contact forces at the new positions; the incremental shear uses the velocities and L that
//      produced this very displacement, so the spring update and the geometry agree exactly.
// Velocities are fluctuations about the homogeneous flow L·x; for the quasi-static tests this engine
// exists for, the flow's own inertia (|L|·|v|, order 10⁻⁴ s⁻¹ times a tiny v) is left out.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "ContactList.h"
#include "CundallStrack.h"
#include "EnergyLedger.h"
#include "Particles.h"
#include "PeriodicCell.h"

namespace sgf {

struct EngineSettings {
  double density = 2650;        // ρ [kg/m³]; quasi-static tests scale it up (paper: 1e13)
  double damping = 0.2;         // local non-viscous damping coefficient λ ∈ [0, 1)
  double timeStepFactor = 0.5;  // c in Δt = c·min_i r_i·sqrt(2·r_i·ρ/k_i) / rotationalTimeStepDivisor(law)
  double fixedTimeStep = 0;     // [s]; > 0 replaces the critical-step estimate
  double skinFactor = 0.3;      // Verlet skin as a fraction of the mean radius
  bool renumber = true;         // locality order (Morton; slabs in a large scene) at the first list build
  // Large scenes (core/README.md §3): a scene of at least 2·particlesPerPart particles is cut into
  // N / particlesPerPart METIS parts, which threads share out. The parts fix the order in which forces
  // are summed, so results depend on the scene and these settings, never on `threads`.
  std::int64_t particlesPerPart = 10000;  // 0: never partition
  std::int64_t parts = 0;                 // > 0: exactly this many parts, whatever the size
  double repartitionGrowth = 1.3;         // repartition when the cut fraction has grown by this factor
  int threads = 1;                        // threads of a partitioned scene (an execution setting, not state)
};

struct Fabric {
  Mat3 tensor = Mat3::Zero();  // φ = ⟨n ⊗ n⟩ over contacts
  double anisotropy = 0;       // a = sqrt(3/2·a':a'), a' = 15/2·(φ − I/3)
};

class Engine {
public:
  Engine(const PeriodicCell& cell, const EngineSettings& settings, const ContactParams& law);

  /// Adds a sphere at Cartesian position x [m] with radius r [m]; ids must be unique.
  void addParticle(const Vec3& x, double radius, std::uint64_t id);
  void setVelocity(std::size_t index, const Vec3& v, const Vec3& omega = Vec3::Zero());

  /// The velocity gradient L [1/s] applied from the next step on.
  void setVelocityGradient(const Mat3& l) { velocityGradient_ = l; }
  const Mat3& velocityGradient() const { return velocityGradient_; }

  /// Swaps the contact law without moving particles: stored forces stay, the change of stored elastic
  /// energy is booked in the ledger, forces are re-capped, and the time step follows the stiffness.
  void setContactParams(const ContactParams& law);
  const ContactParams& contactParams() const { return law_; }
  void setDensity(double density);
  /// c of the critical-step estimate; the time step follows (no effect under a fixed time step).
  void setTimeStepFactor(double factor);
  void setDamping(double damping) { settings_.damping = damping; }
  const EngineSettings& settings() const { return settings_; }
  /// Threads for the pair loop and integrator of a partitioned scene; a one-part scene runs on one.
  void setThreads(int threads);
  /// Changes EngineSettings::particlesPerPart and ::parts; partitions (or joins) the scene now if it
  /// has a list, else at the next prepare(). Results then follow the new parts.
  void setPartitioning(std::int64_t particlesPerPart, std::int64_t parts);

  // The partition of a large scene: one part below the threshold.
  std::size_t partCount() const { return partStart_.empty() ? 1 : partStart_.size() - 1; }
  /// Fraction of the Verlet candidates whose partner lies in another part (0 with one part).
  double cutFraction() const { return cutFraction_; }
  std::uint64_t partitionings() const { return partitionings_; }
  double partitionSeconds() const { return partitionSeconds_; }

  /// Builds the neighbour list and evaluates the forces of the current configuration, if not done yet
  /// (step() does it by itself; call it to read forces or stress before the first step).
  /// The first build after particles were added sorts them for memory locality (localityKey in
  /// Partition.h): indices change there, ids never do (use indexOf).
  void prepare();
  /// Index of the particle with this id (a linear search: not for loops over particles).
  std::size_t indexOf(std::uint64_t id) const;
  void step();
  void run(std::uint64_t steps) {
    for (std::uint64_t k = 0; k < steps; ++k) step();
  }

  const Particles& particles() const { return p_; }
  const PeriodicCell& cell() const { return cell_; }
  const ContactList& contactList() const { return list_; }
  double time() const { return time_; }
  double timeStep() const { return dt_; }
  std::uint64_t stepCount() const { return steps_; }

  // Measurements, all of the current configuration.
  Mat3 stress() const;  // Love–Weber σ = (1/V)·Σ f ⊗ l [Pa], compression positive
  double meanStress() const { return stress().trace() / 3; }                                  // p [Pa]
  double deviatorStress() const { const Mat3 s = stress(); return s(2, 2) - 0.5 * (s(0, 0) + s(1, 1)); }  // q
  double solidVolume() const { return solidVolume_; }
  double voidRatio() const { return (cell_.volume() - solidVolume_) / solidVolume_; }
  std::size_t contactCount() const { return activeContacts_; }
  double coordinationNumber() const { return p_.size() ? 2.0 * activeContacts_ / p_.size() : 0.0; }
  double unbalancedForceRatio() const;
  double kineticEnergy() const { return kinetic_; }  // fluctuating, translational + rotational, at t − Δt/2
  double elasticEnergy() const;
  Fabric fabric() const;
  double meanRadius() const;
  /// Mean overlap over contacts relative to the smaller radius, ⟨u_n / min(r_i, r_j)⟩ [-]; 0 without
  /// contacts. Soft contacts show here first: above about 1 % the void ratio (which ignores overlaps)
  /// no longer describes the packing.
  double meanRelativeOverlap() const;
  /// The largest overlap relative to the smaller radius, max u_n / min(r_i, r_j) [-]; 0 without contacts.
  double maxRelativeOverlap() const;
  /// Stress change per unit isotropic strain of one axis, (1/3V)·Σ k_n·|l|² [Pa]: the servo's plant gain.
  double isotropicStiffness() const;

  const EnergyLedger& ledger() const { return ledger_; }
  /// Restarts the ledger from the current elastic + kinetic energy.
  void resetLedger();
  /// initial + boundary work + jumps − (elastic + kinetic + dissipated) [J].
  double energyImbalance() const;

  /// The inertial number I = ε̇·d·sqrt(ρ/p) of a strain rate ε̇ [1/s] for grains of diameter d [m].
  double inertialNumber(double strainRate, double diameter, double pressure) const;

  /// Whole-state save and load: a loaded engine continues bit-identically to the saved one.
  void save(std::ostream& out) const;
  static Engine load(std::istream& in);

private:
  Engine() = default;
  void updateTimeStep();
  void sortForLocality();
  void computeForces(double dtIncrement);
  void refreshPairConstants();
  template <bool Rolling, bool Twisting>
  void computeForcesWith(double dtIncrement);
  struct PartSums {  // one part's share of the global sums, added in part order
    Mat3 moment = Mat3::Zero();
    double friction = 0, rolling = 0, kinetic = 0, damped = 0, maxDisp2 = 0;
    std::size_t contacts = 0;
  };
  template <bool Rolling, bool Twisting, bool Partitioned, bool Prefetch>
  void pairLoop(std::size_t lo, std::size_t hi, double dt, PartSums& sums, Vec3* cutForce, Vec3* cutTorque);
  void gatherCutContacts(std::size_t part);
  void advanceVelocities(std::size_t lo, std::size_t hi, double dt, PartSums& sums);
  void advancePositions(std::size_t lo, std::size_t hi, double dt, PartSums& sums);
  std::size_t partBegin(std::size_t part) const { return partStart_.empty() ? 0 : partStart_[part]; }
  std::size_t partEnd(std::size_t part) const { return partStart_.empty() ? p_.size() : partStart_[part + 1]; }
  /// Runs phase(part) for every part, the threads taking contiguous runs of parts; with two phases,
  /// every part's first phase ends before any second phase starts.
  template <class First, class Second>
  void onParts(First&& first, Second&& second);
  template <class Phase>
  void onParts(Phase&& phase) { onParts(phase, nullptr); }
  int wantedParts() const;
  void partition(int parts);
  void indexCutContacts();
  void afterListBuild();
  template <class Visit>
  void forEachContact(Visit&& visit) const;
  void checkHealth() const;

  PeriodicCell cell_;
  EngineSettings settings_;
  ContactParams law_;
  Particles p_;
  ContactList list_;
  Mat3 velocityGradient_ = Mat3::Zero();
  Mat3 appliedGradient_ = Mat3::Zero();   // L of the last step: the flow that produced the displacement
  Mat3 stressMoment_ = Mat3::Zero();      // Σ f ⊗ l = V·σ [N·m]
  double dt_ = 0, time_ = 0;
  std::uint64_t steps_ = 0;
  double solidVolume_ = 0;
  double kinetic_ = 0;
  double maxDisplacement_ = 0;            // max |H·(s − s0)| since the last list build [m]
  std::size_t activeContacts_ = 0;
  EnergyLedger ledger_;
  bool ledgerStarted_ = false;
  bool forcesValid_ = false;

  // Partition (saved with the state); empty for one part.
  std::vector<std::int32_t> partStart_;     // size parts + 1: each part's index range
  double cutBaseline_ = 0;                  // the cut fraction right after the last partitioning
  std::uint64_t partitionings_ = 0;
  // Derived from the partition and the list at every build.
  double cutFraction_ = 0;
  double partitionSeconds_ = 0;             // wall time spent partitioning (diagnostic)
  std::vector<std::int32_t> partCutStart_;  // size parts + 1: each part's first cut slot
  std::vector<std::int32_t> cutInStart_;    // size N + 1: the cut slots whose partner is each particle
  std::vector<std::int32_t> cutInSlot_;     //   in slot order, which is candidate order
  std::vector<std::int32_t> cutTargets_;    // the particles with arriving cut slots, by part
  std::vector<std::int32_t> partTargetStart_;
  std::vector<Vec3> cutForce_, cutTorque_;  // per cut slot: force and torque on the partner
  std::vector<int> threadPartStart_;        // size threads + 1: contiguous runs of parts
  std::vector<PartSums> partSums_;
};

}  // namespace sgf
