#pragma once
// One seismic time history of the monopile turbine on (degrading) p-y springs (analysis/seismic/README.md).
//
// SeismicSystem: the configuration's matrices, shared by every run — K (elastic minus geometric), M
// (consistent), Rayleigh C = a0·M + a1·K_elastic with ζ at two fore-aft modes of the structure on the
// springs' initial stiffness (fixed: clamped), and the supports: one p-y spring + radiation dashpot per
// embedded node, or a penalty clamp at the mudline for a fixed foundation.
//
// SeismicSimulation: total-displacement formulation with support excitation. A spring joins its pile node to
// the free-field soil at its depth (SupportMotion: displacement and velocity per spring from the site
// response): its force is δ·p(u − u_g) + c·(u̇ − u̇_g). The mass-proportional part of the Rayleigh
// damping acts on the velocity relative to the mudline's free field (so a rigid translation with the
// ground is not damped); the stiffness part is unaffected by rigid motion.
// Time integration: Newmark average acceleration (γ = 1/2, β = 1/4: unconditionally stable, energy
// conserving for linear undamped systems), Newton–Raphson on the residual with the consistent tangent
// of the springs and a backtracking line search; converged when the lateral forces' residual is below
// tolerance·max(|M·a|∞, |K·u|∞, |F_springs|∞, 10⁻⁶·weight) and the moments' residual below tolerance·
// max(|M·a|∞, |K·u|∞, 10⁻⁶·weight·1 m) over the rotations (forces and moments each against their own
// scale). K·u is summed element by element from chord differences, which keeps the round-off of the
// nearly cancelling bending terms small. A step that does not converge in maxIterations is retried in 2, 4, …
// 2^maxHalvings substeps (counted in the result); beyond that the run throws Error(Numerical) saying
// when, how far the residual got and which spring was softest. Nothing is hidden: the number of
// substepped steps and the deepest halving are in the result.
//
// Degradation (analysis/README.md §4, analysis/seismic/README.md): after every converged step each
// spring's reaction δ·p is pushed into its own online rainflow counter (analysis/signals
// RainflowCounter: full cycles and ASTM step-5 half cycles as they close); a counted range S gives
// CSR = (S/2)/(δ·P) [a reading: half-range over the current ultimate capacity],
// N_U = 10^((S1 − CSR)/k_s) from the fatigue line, and D += count/N_U (cycles with CSR below
// csrThreshold do no damage). The spring's stiffness and capacity are then both δ(D) times
// their initial values, δ the Allotey–El Naggar curve (θ, δ_f): since both scale together the law's
// shape in y is unchanged and the force is simply δ·p(y) on the undegraded history. With degradation
// disabled δ stays exactly 1, so a run whose δ(D) ≡ 1 (δ_f = 1) is bit-identical to it. D is counted
// in either case (the non-degrading run reports the damage it would have done).
//
// Outputs: the internal bending moment at every node at every record sample; its envelope max|M|, the
// peak and its elevation, the history at the peak's node, that history's rainflow cycles and DEL.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "BandedMatrix.h"
#include "BeamModel.h"
#include "DamageEquivalentLoad.h"
#include "MonopileModel.h"
#include "PySpring.h"
#include "Rainflow.h"

namespace sgf {

/// Free-field soil motion per support channel, at the record's samples.
struct SupportMotion {
  double dt = 0;                 // [s]
  Eigen::MatrixXd displacement;  // [m], row = channel, column = sample
  Eigen::MatrixXd velocity;      // [m/s]
  std::size_t samples() const { return static_cast<std::size_t>(displacement.cols()); }
  std::size_t channels() const { return static_cast<std::size_t>(displacement.rows()); }
};

struct RayleighDamping {
  double ratio = 0;               // ζ [-]
  int modes[2] = {1, 2};          // 1-based
  double frequencies[2] = {0, 0}; // [Hz] of those modes
  double a0 = 0;                  // [1/s] on M
  double a1 = 0;                  // [s] on K_elastic
};

class SeismicSystem {
public:
  struct Support {
    std::size_t dof = 0;
    PySpringParams spring;
    double dashpot = 0;   // [N·s/m]
    int channel = -1;     // SupportMotion row; −1: no ground motion (a clamped rotation)
    bool soil = false;    // a p-y spring (degradable, counted)
  };

  /// Throws Error(Numerical) when the modal analysis fails (e.g. gravity beyond buckling).
  SeismicSystem(MonopileModel model, const StructureSpec& structure);

  const MonopileModel& model() const { return model_; }
  const BandedMatrix& stiffness() const { return stiffness_; }
  const BandedMatrix& elasticStiffness() const { return elastic_; }
  const BandedMatrix& mass() const { return mass_; }
  const BandedMatrix& damping() const { return damping_; }
  const ModalResult& modes() const { return modes_; }
  const RayleighDamping& rayleigh() const { return rayleigh_; }
  const std::vector<Support>& supports() const { return supports_; }
  /// Depths below the mudline [m] of the motion channels a SupportMotion must provide, in row order.
  const std::vector<double>& channelDepths() const { return channelDepths_; }
  /// M·r, r = 1 on every lateral DOF (rigid translation).
  const Eigen::VectorXd& massTimesInfluence() const { return massInfluence_; }
  double weight() const { return weight_; }  // [N] of the whole model
  bool gravity() const { return gravity_; }  // geometric stiffness included in stiffness()

private:
  MonopileModel model_;
  BandedMatrix stiffness_, elastic_, mass_, damping_;
  ModalResult modes_;
  RayleighDamping rayleigh_;
  std::vector<Support> supports_;
  std::vector<double> channelDepths_;
  Eigen::VectorXd massInfluence_;
  double weight_ = 0;
  bool gravity_ = true;
};

struct DegradationParams {
  bool enabled = false;      // false: δ ≡ 1 (the non-degrading run)
  double ks = 0.286, s1 = 1.049;  // fatigue line
  double theta = 1;          // Allotey–El Naggar shape
  double deltaF = 0.05;      // δ_f
  double csrThreshold = 0.05;// cycles below this CSR do no damage
  double initialDamage = 0;  // D of every spring at t = 0 (tests: 1 gives δ = δ_f from the start)
};

struct NewmarkOptions {
  int substeps = 1;          // steps per record sample
  double tolerance = 1e-8;
  int maxIterations = 30;
  int maxHalvings = 8;
};

struct SeismicSimulationOptions {
  NewmarkOptions newmark;
  DelOptions del;
  bool keepPeakHistory = true;  // keep the peak section's history in the result (else only its DEL)
};

struct SeismicSimulationResult {
  double dt = 0;                       // [s] of the histories
  std::vector<double> elevation;       // node z [m]
  std::vector<double> envelope;        // max_t |M(z, t)| [N·m] per node
  double peakMoment = 0;               // max of the envelope [N·m]
  double peakElevation = 0;            // its z [m]
  std::size_t peakNode = 0;
  std::vector<double> peakHistory;     // M(z_peak, t) [N·m] at the record's samples
  std::vector<RainflowCycle> cycles;   // of peakHistory (offline ASTM count)
  double del = 0;                      // DEL of peakHistory [N·m]
  std::vector<double> springDepth, springDamage, springDelta;  // per soil spring at the end
  double minDelta = 1, maxDamage = 0;  // over the soil springs
  double maxTopDisplacement = 0;       // max |u_top − u_g(mudline)| [m]
  double maxMudlineDeflection = 0;     // max |u − u_g| at the mudline spring [m] (0: fixed)
  std::size_t samples = 0, steps = 0, iterations = 0, substeppedSamples = 0;
  int deepestHalving = 0;
  double wallSeconds = 0;
};

/// Serialization for sending a result between processes (same binary).
std::string encodeResult(const SeismicSimulationResult& r);
SeismicSimulationResult decodeResult(const std::string& bytes);

class SeismicSimulation {
public:
  /// Throws Error(BadInput) when the motion has the wrong number of channels or fewer than 2 samples.
  SeismicSimulation(const SeismicSystem& system, const SupportMotion& motion, const DegradationParams& degradation,
             const SeismicSimulationOptions& options = {});

  /// Starts from u, v instead of rest (tests: free vibration). Call before the first advance().
  void setInitialState(const Eigen::VectorXd& u, const Eigen::VectorXd& v);

  /// Integrates up to `samples` more record intervals; true once the record is done. Throws
  /// Error(Numerical) when Newton fails after every halving.
  bool advance(std::size_t samples);
  bool finished() const { return sample_ + 1 >= motion_->samples(); }
  /// The outputs (complete once finished()).
  SeismicSimulationResult result() const;

  std::size_t sample() const { return sample_; }
  const Eigen::VectorXd& displacement() const { return u_; }
  const Eigen::VectorXd& velocity() const { return v_; }
  const Eigen::VectorXd& acceleration() const { return a_; }
  const std::vector<double>& delta() const { return delta_; }
  const std::vector<double>& damage() const { return damage_; }
  const std::vector<PySpring>& springs() const { return springs_; }

private:
  void step(double s0, double s1, int depth);
  bool newton(double h, const Eigen::VectorXd& dg, const Eigen::VectorXd& vg, double vRef, std::string& why);
  void commitStep(double h, const Eigen::VectorXd& dg, const Eigen::VectorXd& vg);
  void ground(double s, Eigen::VectorXd& dg, Eigen::VectorXd& vg) const;
  void record();

  const SeismicSystem* system_;
  const SupportMotion* motion_;
  DegradationParams degradation_;
  SeismicSimulationOptions options_;
  Eigen::VectorXd u_, v_, a_;            // committed
  Eigen::VectorXd uTrial_, vTrial_, aTrial_;
  std::vector<PySpring> springs_;
  std::vector<RainflowCounter> counters_;
  std::vector<double> delta_, damage_;
  std::size_t sample_ = 0;               // the record sample of the committed state
  double time_ = 0;                      // [s] in samples (fractional during substeps)
  std::vector<double> moments_, envelope_, history_;  // history_: nodes × samples, sample-major
  double maxTop_ = 0, maxMud_ = 0;
  std::size_t steps_ = 0, iterations_ = 0, substepped_ = 0;
  int deepest_ = 0;
  double wall_ = 0;
  bool halved_ = false;
};

}  // namespace sgf
