#include "SeismicSimulation.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <numbers>
#include <sstream>

#include "BinaryStream.h"
#include "DegradationModel.h"
#include "Error.h"
#include "NumberText.h"

namespace sgf {

namespace {

constexpr double kGravity = 9.80665;

double infNorm(const Eigen::VectorXd& x) { return x.size() ? x.cwiseAbs().maxCoeff() : 0.0; }

// max |x_i| over the lateral (offset 0) or rotational (offset 1) DOFs.
double everyOther(const Eigen::VectorXd& x, Eigen::Index offset) {
  double m = 0;
  for (Eigen::Index i = offset; i < x.size(); i += 2) m = std::max(m, std::abs(x[i]));
  return m;
}

std::string fmt(double x) { return significant(x, 4); }

}  // namespace

// ---- SeismicSystem ----------------------------------------------------------------------------------

SeismicSystem::SeismicSystem(MonopileModel model, const StructureSpec& structure) : model_(std::move(model)) {
  const BeamModel& beam = model_.beam;
  gravity_ = structure.gravityStiffness;
  elastic_ = beam.stiffness(false);
  stiffness_ = beam.stiffness(structure.gravityStiffness);
  mass_ = beam.mass();
  weight_ = kGravity * beam.totalMass();

  // Modes of the structure on the springs' initial stiffness (or clamped at the mudline).
  BandedMatrix k0 = stiffness_;
  for (const SoilSpringSite& s : model_.springs) k0.addDiagonal(BeamModel::uDof(s.node), s.spring.stiffness);
  const std::size_t count = static_cast<std::size_t>(std::max({structure.dampingModes[0], structure.dampingModes[1], 6}));
  modes_ = modalAnalysis(k0, mass_, model_.fixedDofs(), count);
  if (modes_.frequencies.size() < static_cast<std::size_t>(std::max(structure.dampingModes[0], structure.dampingModes[1])))
    throw Error(ErrorKind::BadInput, "structure.damping_modes: the model has only " +
                                         std::to_string(modes_.frequencies.size()) + " modes");
  rayleigh_.ratio = structure.dampingRatio;
  for (int i = 0; i < 2; ++i) {
    rayleigh_.modes[i] = structure.dampingModes[i];
    rayleigh_.frequencies[i] = modes_.frequencies[static_cast<std::size_t>(structure.dampingModes[i] - 1)];
  }
  const double w1 = 2 * std::numbers::pi * rayleigh_.frequencies[0], w2 = 2 * std::numbers::pi * rayleigh_.frequencies[1];
  rayleigh_.a0 = 2 * rayleigh_.ratio * w1 * w2 / (w1 + w2);
  rayleigh_.a1 = 2 * rayleigh_.ratio / (w1 + w2);
  damping_ = BandedMatrix(mass_.size(), mass_.halfBandwidth());
  damping_.addScaled(mass_, rayleigh_.a0);
  damping_.addScaled(elastic_, rayleigh_.a1);

  // Supports.
  if (model_.foundation == Foundation::Springs) {
    for (std::size_t i = 0; i < model_.springs.size(); ++i) {
      const SoilSpringSite& s = model_.springs[i];
      supports_.push_back({BeamModel::uDof(s.node), s.spring, s.dashpot, static_cast<int>(i), true});
      channelDepths_.push_back(s.depth);
    }
  } else {
    // A penalty clamp, 10⁶ times the stiffness of the first element's end.
    const std::size_t n = model_.mudlineNode;
    const double ei = beam.section(n).bendingStiffness, l = beam.length(n);
    PySpringParams tr{SpringLaw::Linear, 0, 1e6 * 12 * ei / (l * l * l)};
    PySpringParams rot{SpringLaw::Linear, 0, 1e6 * 4 * ei / l};
    supports_.push_back({BeamModel::uDof(n), tr, 0, 0, false});
    supports_.push_back({BeamModel::thetaDof(n), rot, 0, -1, false});
    channelDepths_.push_back(0.0);
  }
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(beam.dofs()));
  for (std::size_t i = 0; i < beam.nodes(); ++i) r[static_cast<Eigen::Index>(BeamModel::uDof(i))] = 1.0;
  massInfluence_ = mass_.multiply(r);
}

// ---- SeismicSimulation ---------------------------------------------------------------------------------------

SeismicSimulation::SeismicSimulation(const SeismicSystem& system, const SupportMotion& motion, const DegradationParams& degradation,
                       const SeismicSimulationOptions& options)
    : system_(&system), motion_(&motion), degradation_(degradation), options_(options) {
  if (motion.channels() != system.channelDepths().size() || motion.velocity.rows() != motion.displacement.rows() ||
      motion.velocity.cols() != motion.displacement.cols())
    throw Error(ErrorKind::BadInput, "seismic run: the support motion has " + std::to_string(motion.channels()) +
                                         " channels for " + std::to_string(system.channelDepths().size()) + " supports");
  if (motion.samples() < 2 || !(motion.dt > 0))
    throw Error(ErrorKind::BadInput, "seismic run: the support motion needs at least 2 samples and dt > 0");
  if (options.newmark.substeps < 1) throw Error(ErrorKind::BadInput, "seismic run: substeps < 1");
  const Eigen::Index n = static_cast<Eigen::Index>(system.model().beam.dofs());
  u_ = v_ = a_ = Eigen::VectorXd::Zero(n);
  uTrial_ = vTrial_ = aTrial_ = u_;
  for (const SeismicSystem::Support& s : system.supports()) springs_.emplace_back(s.spring);
  counters_.resize(springs_.size());
  damage_.assign(springs_.size(), 0.0);
  delta_.assign(springs_.size(), 1.0);
  if (degradation.initialDamage > 0)
    for (std::size_t i = 0; i < springs_.size(); ++i)
      if (system.supports()[i].soil) {
        damage_[i] = degradation.initialDamage;
        if (degradation.enabled) delta_[i] = alloteyElNaggarDelta(damage_[i], degradation.theta, degradation.deltaF);
      }
  const std::size_t nodes = system.model().beam.nodes();
  envelope_.assign(nodes, 0.0);
  history_.reserve(nodes * motion.samples());
  record();
}

void SeismicSimulation::setInitialState(const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  if (sample_ != 0 || steps_ != 0) throw Error(ErrorKind::Runtime, "seismic run: initial state set after the start");
  u_ = u;
  v_ = v;
  // a0 = M⁻¹·(−K·u − C·v − F_supports), with the supports at their undeformed ground (t = 0).
  const BeamModel& beam = system_->model().beam;
  Eigen::VectorXd f = beam.stiffnessTimes(u, true, system_->gravity()) + system_->damping().multiply(v);
  Eigen::VectorXd dg, vg;
  ground(0, dg, vg);
  for (std::size_t i = 0; i < springs_.size(); ++i) {
    const SeismicSystem::Support& s = system_->supports()[i];
    const double g = s.channel >= 0 ? dg[s.channel] : 0.0, gv = s.channel >= 0 ? vg[s.channel] : 0.0;
    springs_[i].trial(u[static_cast<Eigen::Index>(s.dof)] - g);
    springs_[i].commit();
    f[static_cast<Eigen::Index>(s.dof)] += delta_[i] * springs_[i].force() + s.dashpot * (v[static_cast<Eigen::Index>(s.dof)] - gv);
  }
  BandedMatrix m = system_->mass();
  if (!m.factorize()) throw Error(ErrorKind::Numerical, "seismic run: the mass matrix is not positive definite");
  a_ = m.solve(-f);
  history_.clear();
  std::fill(envelope_.begin(), envelope_.end(), 0.0);
  record();
}

void SeismicSimulation::ground(double s, Eigen::VectorXd& dg, Eigen::VectorXd& vg) const {
  const std::size_t last = motion_->samples() - 1;
  double k0d = std::floor(s);
  if (k0d < 0) k0d = 0;
  std::size_t k0 = std::min(static_cast<std::size_t>(k0d), last);
  double w = s - static_cast<double>(k0);
  if (k0 == last) k0 = last - 1, w = 1.0;
  const Eigen::Index c0 = static_cast<Eigen::Index>(k0), c1 = c0 + 1;
  if (w == 0.0) {
    dg = motion_->displacement.col(c0);
    vg = motion_->velocity.col(c0);
  } else if (w == 1.0) {
    dg = motion_->displacement.col(c1);
    vg = motion_->velocity.col(c1);
  } else {
    dg = (1 - w) * motion_->displacement.col(c0) + w * motion_->displacement.col(c1);
    vg = (1 - w) * motion_->velocity.col(c0) + w * motion_->velocity.col(c1);
  }
}

bool SeismicSimulation::advance(std::size_t samples) {
  const auto t0 = std::chrono::steady_clock::now();
  const int sub = options_.newmark.substeps;
  for (std::size_t i = 0; i < samples && !finished(); ++i) {
    const double start = static_cast<double>(sample_);
    halved_ = false;
    for (int j = 0; j < sub; ++j) {
      const double s0 = start + static_cast<double>(j) / sub;
      const double s1 = j + 1 == sub ? start + 1 : start + static_cast<double>(j + 1) / sub;
      step(s0, s1, 0);
    }
    if (halved_) ++substepped_;
    ++sample_;
    record();
  }
  wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return finished();
}

// One step from fractional sample s0 to s1; on failure, two halves (recursively).
void SeismicSimulation::step(double s0, double s1, int depth) {
  const double h = (s1 - s0) * motion_->dt;
  Eigen::VectorXd dg, vg;
  ground(s1, dg, vg);
  std::string why;
  if (newton(h, dg, vg, vg[0], why)) {
    commitStep(h, dg, vg);
    if (depth > 0) halved_ = true;
    deepest_ = std::max(deepest_, depth);
    return;
  }
  if (depth >= options_.newmark.maxHalvings) {
    std::size_t softest = 0;
    for (std::size_t i = 0; i < delta_.size(); ++i)
      if (delta_[i] < delta_[softest]) softest = i;
    std::string spring;
    if (!delta_.empty() && system_->supports()[softest].soil)
      spring = "; softest spring at depth " +
               fmt(system_->channelDepths()[static_cast<std::size_t>(system_->supports()[softest].channel)]) +
               " m, delta " + fmt(delta_[softest]) + ", D " + fmt(damage_[softest]);
    throw Error(ErrorKind::Numerical,
                "Newton did not converge at t = " + fmt(s1 * motion_->dt) + " s after " + std::to_string(depth) +
                    " halvings of the step (h = " + fmt(h) + " s): " + why + spring);
  }
  const double mid = 0.5 * (s0 + s1);
  step(s0, mid, depth + 1);
  step(mid, s1, depth + 1);
}

bool SeismicSimulation::newton(double h, const Eigen::VectorXd& dg, const Eigen::VectorXd& vg, double vRef, std::string& why) {
  const SeismicSystem& sys = *system_;
  const BandedMatrix& M = sys.mass();
  const BandedMatrix& C = sys.damping();
  const BandedMatrix& K = sys.stiffness();
  const Eigen::VectorXd& mr = sys.massTimesInfluence();
  const double a0 = sys.rayleigh().a0, a1 = sys.rayleigh().a1;
  const BeamModel& beam = sys.model().beam;
  const bool gravity = sys.gravity();
  const double c1 = 4.0 / (h * h), c2 = 2.0 / h;
  const std::vector<SeismicSystem::Support>& sup = sys.supports();

  BandedMatrix base = K;
  base.addScaled(M, c1);
  base.addScaled(C, c2);

  // Kinematics of a trial displacement (Newmark average acceleration).
  const Eigen::VectorXd uPred = u_ + h * v_;  // a = c1·(u − u_n − h·v_n) − a_n
  Eigen::VectorXd u = u_;
  Eigen::VectorXd residual;
  // Forces (lateral DOFs) and moments (rotations) are measured against their own scales.
  double scaleU = 0, scaleT = 0, normU = 0, normT = 0;
  const auto evaluate = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    aTrial_ = c1 * (x - uPred) - a_;
    vTrial_ = c2 * (x - u_) - v_;
    const Eigen::VectorXd inertia = M.multiply(aTrial_);
    const Eigen::VectorXd elastic = beam.stiffnessTimes(x, true, gravity);
    r = inertia + a0 * (M.multiply(vTrial_) - vRef * mr) + a1 * beam.stiffnessTimes(vTrial_, true, false) + elastic;
    double fmax = 0;
    for (std::size_t i = 0; i < springs_.size(); ++i) {
      const SeismicSystem::Support& s = sup[i];
      const Eigen::Index d = static_cast<Eigen::Index>(s.dof);
      const double g = s.channel >= 0 ? dg[s.channel] : 0.0, gv = s.channel >= 0 ? vg[s.channel] : 0.0;
      springs_[i].trial(x[d] - g);
      const double f = delta_[i] * springs_[i].force() + s.dashpot * (vTrial_[d] - gv);
      r[d] += f;
      fmax = std::max(fmax, std::abs(f));
    }
    const double floor = 1e-6 * sys.weight();  // [N], and [N·m] per metre for the moments
    scaleU = std::max({everyOther(inertia, 0), everyOther(elastic, 0), fmax, floor});
    scaleT = std::max({everyOther(inertia, 1), everyOther(elastic, 1), floor});
    normU = everyOther(r, 0), normT = everyOther(r, 1);
    const double rel = std::max(normU / scaleU, normT / scaleT);
    return std::isfinite(rel) ? rel : std::numeric_limits<double>::infinity();
  };

  const double tol = options_.newmark.tolerance;
  double norm = evaluate(u, residual);
  for (int it = 0;; ++it) {
    if (!std::isfinite(norm)) break;
    if (norm <= tol) {
      uTrial_ = u;
      return true;
    }
    if (it == options_.newmark.maxIterations) break;
    ++iterations_;
    BandedMatrix a = base;
    for (std::size_t i = 0; i < springs_.size(); ++i)
      a.addDiagonal(sup[i].dof, delta_[i] * springs_[i].tangent() + c2 * sup[i].dashpot);
    if (!a.factorize()) {
      why = "the tangent is not positive definite (|R| = " + fmt(normU) + " N, " + fmt(normT) + " N m)";
      return false;
    }
    const Eigen::VectorXd du = a.solve(-residual);
    // Backtracking: halve the increment while the residual grows (at most 4 times), unless the full
    // step already converged (round-off noise must not trigger it).
    double alpha = 1.0;
    Eigen::VectorXd trial = u + du, r;
    double n2 = evaluate(trial, r);
    for (int ls = 0; ls < 4 && !(n2 <= norm || n2 <= tol); ++ls) {
      alpha *= 0.5;
      trial = u + alpha * du;
      n2 = evaluate(trial, r);
    }
    u = trial;
    residual = r;
    norm = n2;
    if (infNorm(alpha * du) <= 1e-15 * std::max(infNorm(u), 1e-300) && norm <= 1e3 * tol) {
      uTrial_ = u;  // stagnated at round-off next to the tolerance
      return true;
    }
  }
  why = std::string(std::isfinite(norm) ? "" : "non-finite residual; ") + "|R| = " + fmt(normU) + " N and " +
        fmt(normT) + " N m after " + std::to_string(options_.newmark.maxIterations) + " iterations, tolerance " +
        fmt(tol * scaleU) + " N and " + fmt(tol * scaleT) + " N m";
  return false;
}

void SeismicSimulation::commitStep(double h, const Eigen::VectorXd& dg, const Eigen::VectorXd& vg) {
  (void)dg;
  (void)vg;
  // newton() left the springs' trial and (aTrial_, vTrial_) at the converged uTrial_.
  const double c1 = 4.0 / (h * h), c2 = 2.0 / h;
  aTrial_ = c1 * (uTrial_ - u_ - h * v_) - a_;
  vTrial_ = c2 * (uTrial_ - u_) - v_;
  u_ = uTrial_;
  v_ = vTrial_;
  a_ = aTrial_;
  ++steps_;
  const std::vector<SeismicSystem::Support>& sup = system_->supports();
  for (std::size_t i = 0; i < springs_.size(); ++i) {
    springs_[i].trial(u_[static_cast<Eigen::Index>(sup[i].dof)] - (sup[i].channel >= 0 ? dg[sup[i].channel] : 0.0));
    springs_[i].commit();
    if (!sup[i].soil) continue;
    const double capacity = delta_[i] * sup[i].spring.ultimate;
    const double reaction = delta_[i] * springs_[i].force();
    for (const RainflowCycle& c : counters_[i].push(reaction)) {
      const double csr = 0.5 * c.range / capacity;
      if (csr < degradation_.csrThreshold) continue;
      damage_[i] += c.count / cyclesToFailure(csr, degradation_.ks, degradation_.s1);
    }
    if (degradation_.enabled)
      delta_[i] = alloteyElNaggarDelta(std::min(damage_[i], 1.0), degradation_.theta, degradation_.deltaF);
  }
}

void SeismicSimulation::record() {
  const SeismicSystem& sys = *system_;
  sys.model().beam.nodalMoments(u_, moments_);
  for (std::size_t j = 0; j < moments_.size(); ++j) envelope_[j] = std::max(envelope_[j], std::abs(moments_[j]));
  history_.insert(history_.end(), moments_.begin(), moments_.end());
  Eigen::VectorXd dg, vg;
  ground(static_cast<double>(sample_), dg, vg);
  const double ref = dg[0];
  const MonopileModel& m = sys.model();
  maxTop_ = std::max(maxTop_, std::abs(u_[static_cast<Eigen::Index>(BeamModel::uDof(m.towerTopNode))] - ref));
  if (m.foundation == Foundation::Springs)
    maxMud_ = std::max(maxMud_, std::abs(u_[static_cast<Eigen::Index>(BeamModel::uDof(m.mudlineNode))] - ref));
}

SeismicSimulationResult SeismicSimulation::result() const {
  SeismicSimulationResult r;
  const SeismicSystem& sys = *system_;
  const std::size_t nodes = sys.model().beam.nodes();
  r.dt = motion_->dt;
  r.elevation = sys.model().beam.z();
  r.envelope = envelope_;
  r.peakNode = static_cast<std::size_t>(std::max_element(envelope_.begin(), envelope_.end()) - envelope_.begin());
  r.peakMoment = envelope_[r.peakNode];
  r.peakElevation = r.elevation[r.peakNode];
  std::vector<double> h;
  const std::size_t count = history_.size() / nodes;
  h.reserve(count);
  for (std::size_t k = 0; k < count; ++k) h.push_back(history_[k * nodes + r.peakNode]);
  r.cycles = rainflow(h);
  r.del = damageEquivalentLoad(std::span<const RainflowCycle>(r.cycles), options_.del);
  if (options_.keepPeakHistory) r.peakHistory = std::move(h);
  for (std::size_t i = 0; i < springs_.size(); ++i) {
    const SeismicSystem::Support& s = sys.supports()[i];
    if (!s.soil) continue;
    r.springDepth.push_back(sys.channelDepths()[static_cast<std::size_t>(s.channel)]);
    r.springDamage.push_back(damage_[i]);
    r.springDelta.push_back(delta_[i]);
    r.minDelta = std::min(r.minDelta, delta_[i]);
    r.maxDamage = std::max(r.maxDamage, damage_[i]);
  }
  r.maxTopDisplacement = maxTop_;
  r.maxMudlineDeflection = maxMud_;
  r.samples = count;
  r.steps = steps_;
  r.iterations = iterations_;
  r.substeppedSamples = substepped_;
  r.deepestHalving = deepest_;
  r.wallSeconds = wall_;
  return r;
}

// ---- serialization ------------------------------------------------------------------------------------

std::string encodeResult(const SeismicSimulationResult& r) {
  std::ostringstream out(std::ios::binary);
  using namespace binary;
  put(out, r.dt);
  putVector(out, r.elevation);
  putVector(out, r.envelope);
  put(out, r.peakMoment);
  put(out, r.peakElevation);
  put(out, static_cast<std::uint64_t>(r.peakNode));
  putVector(out, r.peakHistory);
  putVector(out, r.cycles);
  put(out, r.del);
  putVector(out, r.springDepth);
  putVector(out, r.springDamage);
  putVector(out, r.springDelta);
  put(out, r.minDelta);
  put(out, r.maxDamage);
  put(out, r.maxTopDisplacement);
  put(out, r.maxMudlineDeflection);
  for (std::size_t v : {r.samples, r.steps, r.iterations, r.substeppedSamples}) put(out, static_cast<std::uint64_t>(v));
  put(out, static_cast<std::int64_t>(r.deepestHalving));
  put(out, r.wallSeconds);
  return out.str();
}

SeismicSimulationResult decodeResult(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  using namespace binary;
  SeismicSimulationResult r;
  std::uint64_t u = 0;
  std::int64_t i = 0;
  get(in, r.dt);
  getVector(in, r.elevation);
  getVector(in, r.envelope);
  get(in, r.peakMoment);
  get(in, r.peakElevation);
  get(in, u), r.peakNode = u;
  getVector(in, r.peakHistory);
  getVector(in, r.cycles);
  get(in, r.del);
  getVector(in, r.springDepth);
  getVector(in, r.springDamage);
  getVector(in, r.springDelta);
  get(in, r.minDelta);
  get(in, r.maxDamage);
  get(in, r.maxTopDisplacement);
  get(in, r.maxMudlineDeflection);
  get(in, u), r.samples = u;
  get(in, u), r.steps = u;
  get(in, u), r.iterations = u;
  get(in, u), r.substeppedSamples = u;
  get(in, i), r.deepestHalving = static_cast<int>(i);
  get(in, r.wallSeconds);
  return r;
}

}  // namespace sgf
