#include "FakeTask.h"

#include <chrono>
#include <cmath>
#include <istream>
#include <ostream>

#include "BinaryStream.h"
#include "Error.h"
#include "RandomStream.h"

namespace sgf::test {

namespace {

constexpr std::uint64_t kMagic = 0x314b534154454b46ull;  // "FKETASK1"

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double unit(std::uint64_t& x) { return static_cast<double>(splitmix(x) >> 11) * 0x1.0p-53; }

class FakeTask final : public Task {
 public:
  FakeTask(const CampaignSpec& spec, const TaskKey& key, const FakeConfig& config)
      : spec_(spec), key_(key), config_(config) {
    state_ = streamSeed(spec.seed, "fake", spec.sample.cov.at(key.covIndex).seedKey(),
                        static_cast<std::uint64_t>(key.realization));
  }
  FakeTask(const CampaignSpec& spec, const TaskKey& key, const FakeConfig& config, std::istream& in)
      : FakeTask(spec, key, config) {
    using namespace binary;
    std::uint64_t magic = 0;
    get(in, magic);
    if (magic != kMagic) throw Error(ErrorKind::Runtime, "not a fake task checkpoint");
    get(in, done_);
    get(in, state_);
    get(in, wall_);
  }

  bool advance(std::uint64_t maxSteps) override {
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t end = std::min(config_.steps, done_ + maxSteps);
    for (; done_ < end; ++done_) {
      if (config_.throwIn.count(key_.index) && done_ == config_.steps / 2)
        throw Error(ErrorKind::Numerical, "fake blow-up: kinetic energy not finite at step " + std::to_string(done_));
      splitmix(state_);
      if (config_.stepMicros) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(config_.stepMicros);
        while (std::chrono::steady_clock::now() < until) {
        }
      }
    }
    wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (done_ < config_.steps) return false;
    if (!finished_) build();
    return true;
  }

  void save(std::ostream& out) const override {
    using namespace binary;
    put(out, kMagic);
    put(out, done_);
    put(out, state_);
    put(out, wall_);
  }

  const RealizationResult& result() const override { return result_; }
  double expectedCost() const override { return fakeCost(spec_, key_, config_.costSpread); }

 private:
  void build() {
    finished_ = true;
    std::uint64_t x = state_;
    RealizationResult& r = result_;
    r.covIndex = key_.covIndex;
    r.realization = key_.realization;
    r.cov = spec_.sample.cov.at(key_.covIndex).seedKey();
    const std::size_t S = spec_.material.sieveSize.size();
    for (std::size_t s = 0; s < S; ++s) {
      r.targetPercentFiner.push_back(spec_.material.percentFiner[s] * (1 + 0.01 * (unit(x) - 0.5)));
      r.byMass.percentFiner.push_back(100 * unit(x));
      r.byNumber.percentFiner.push_back(100 * unit(x));
      const std::uint64_t bits = splitmix(x);
      if ((bits & 7) == 1) r.repairs.clampedBelow.push_back(s);
      if ((bits & 7) == 2) r.repairs.clampedAbove.push_back(s);
      if ((bits & 3) == 3) r.repairs.raised.push_back(s);
    }
    r.particles = static_cast<std::size_t>(spec_.sample.particles);
    r.scaleFactor = 1 + unit(x);
    r.cloudEdge = 1e-3 * (1 + unit(x));
    for (GradingStatistics* g : {&r.byMass, &r.byNumber}) {
      g->d10 = 1e-4 * (1 + unit(x));
      g->d30 = 1.5e-4 * (1 + unit(x));
      g->d50 = 2e-4 * (1 + unit(x));
      g->d60 = 2.2e-4 * (1 + unit(x));
      g->cu = g->d60 / g->d10;
      g->cc = g->d30 * g->d30 / (g->d10 * g->d60);
      g->fines = unit(x);
    }
    ConsolidationResult& c = r.consolidation;
    c.voidRatio = 0.6 + 0.01 * unit(x);
    c.pressure = 1e5 * (1 + 0.01 * unit(x));
    c.frictionAtTargetDeg = 30 * unit(x);
    c.voidRatioInitial = 0.7 + 0.01 * unit(x);
    c.unbalanced = 1e-4 * unit(x);
    c.frictionSteps = static_cast<int>(splitmix(x) % 10);
    c.reServoed = (splitmix(x) & 1) != 0;
    c.steps = config_.steps / 2;
    const auto K = static_cast<std::size_t>(spec_.test.maxCycles);
    for (std::size_t j = 0; j < spec_.test.csa.size(); ++j) {
      TestRecord t;
      t.amplitude = spec_.test.csa[j];
      t.frequency = spec_.test.frequency;
      t.density = spec_.numerics.density;
      CyclicTestResult& y = t.result;
      const std::size_t n = 1 + static_cast<std::size_t>(splitmix(x) % K);
      for (std::size_t k = 0; k < n; ++k) {
        CycleRecord cr;
        cr.qMax = 5e4 * (1 + unit(x)) / static_cast<double>(k + 1);
        cr.qMin = -cr.qMax * unit(x);
        cr.pAtQMax = 1e5 * unit(x);
        cr.pAtQMin = 1e5 * unit(x);
        cr.pEnd = 1e5 * unit(x);
        cr.strainMax = t.amplitude;
        cr.strainMin = -t.amplitude;
        y.cycles.push_back(cr);
        y.delta.push_back(cr.qMax / y.cycles[0].qMax);
      }
      y.byDegradation = {n < K, static_cast<double>(n) - unit(x)};
      y.byPressure = {(splitmix(x) & 1) != 0, static_cast<double>(n) - unit(x)};
      y.csr = 0.1 + unit(x);
      y.csa = t.amplitude;
      y.p0 = c.pressure;
      y.voidRatio = c.voidRatio;
      y.inertialNumber = 1e-4 * unit(x);
      y.inertialNumberMax = 2e-4 * unit(x);
      y.volumeDrift = 1e-12 * unit(x);
      y.steps = config_.steps / 2;
      y.wallSeconds = wall_ / 2;
      y.stopReason = n >= K ? "cycle cap" : (splitmix(x) & 1) ? "both criteria" : "after first criterion";
      if ((splitmix(x) % 4) == 0) y.warnings.push_back("inertial number above the limit (fake)");
      if ((splitmix(x) % 7) == 0) t.failure = "fake test failure: time step collapsed";
      if (!key_.point.empty()) {
        // Parameter points (Morris, calibrate): a smooth known model instead, with 2 % seed noise:
        // N_U = 5 (k/2e7)^1.5 (CSA/0.2 %)^(−μ/10), μ in degrees; censored at the cap.
        const CampaignSpec at = withPoint(spec_, key_.point);
        const double nu = 5 * std::pow(at.contact.k / 2e7, 1.5) * std::pow(t.amplitude / 0.002, -at.contact.frictionDeg / 10) *
                          std::exp(0.02 * (unit(x) - 0.5));
        const double cap = static_cast<double>(K);
        y.byDegradation = {nu < cap, nu < cap ? nu : cap};
        y.csr = 1.0 - 0.3 * std::log10(std::min(nu, cap));
        t.failure.clear();
      }
      if (config_.stressControl) {
        y.control = CyclicControl::Stress;
        y.byStrain = y.byDegradation;
        y.byDegradation = {false, static_cast<double>(y.cycles.size())};
      }
      r.tests.push_back(t);
    }
    if (config_.failResultIn.count(key_.index)) r.failure = "fake physical failure: e0 out of reach";
    r.steps = config_.steps;
    r.wallSeconds = wall_;
  }

  const CampaignSpec& spec_;
  TaskKey key_;
  FakeConfig config_;
  std::uint64_t done_ = 0, state_ = 0;
  double wall_ = 0;
  bool finished_ = false;
  RealizationResult result_;
};

}  // namespace

double fakeCost(const CampaignSpec& spec, const TaskKey& key, bool spread) {
  (void)spec;
  return spread ? 1000.0 + static_cast<double>((key.index * 7919) % 13) : 1000.0;
}

TaskFactory fakeTaskFactory(const FakeConfig& config) {
  return [config](const CampaignSpec& spec, const TaskKey& key, std::istream* checkpoint) -> std::unique_ptr<Task> {
    if (checkpoint) return std::make_unique<FakeTask>(spec, key, config, *checkpoint);
    return std::make_unique<FakeTask>(spec, key, config);
  };
}

RealizationResult fakeResult(const CampaignSpec& spec, const TaskKey& key, const FakeConfig& config) {
  FakeTask t(spec, key, config);
  while (!t.advance(1u << 20)) {
  }
  return t.result();
}

}  // namespace sgf::test
