// sgf-mc bench dem: the engine's throughput on a dense periodic packing under the cyclic test's
// constant-volume loading (tests/bench/README.md explains how the numbers are compared).
#include <sys/resource.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Engine.h"
#include "Error.h"
#include "IsotropicCompression.h"
#include "PackingText.h"
#include "PortableMath.h"
#include "RandomPacking.h"
#include "Verbs.h"

namespace sgf::cli {

namespace {

struct BenchOptions {
  int particles = 3000;
  long steps = 20000;
  int tile = 1;
  std::uint64_t seed = 1;
  double skin = 0.3;
  bool rolling = true;
  bool json = false;
  int threads = 1;
  std::int64_t particlesPerPart = EngineSettings{}.particlesPerPart;
  std::int64_t parts = 0;
  bool renumber = true;
  bool shuffle = false;
  std::string exportPacking;
};

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double peakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// A dense packing at σ0 = 100 kPa: Ottawa-like diameters (log-uniform in 0.10–0.30 mm), a gas-like cloud
// at solid fraction 0.30, isotropic compression at μ = 10° without rolling (which lands near solid
// fraction 0.62, e ≈ 0.62), then the default law (μ = 15°, rolling) for the timed steps. `tile` replicates it m×m×m, which
// is exact in a periodic cell and gives large packings without preparing them.
Engine preparePacking(const BenchOptions& o, double& setupSeconds) {
  const auto t0 = std::chrono::steady_clock::now();
  RandomStream rng(o.seed, stream::kBench, 0.0, 0);
  std::vector<double> radii(static_cast<std::size_t>(o.particles));
  double solid = 0;
  for (double& r : radii) {
    r = 0.5 * 1e-4 * portable::exp(rng.uniform() * portable::log(3.0));
    solid += 4.0 / 3.0 * M_PI * r * r * r;
  }
  const PeriodicCell cell = PeriodicCell::cube(portable::cbrt(solid / 0.30));
  const Cloud cloud = placeRandomCloud(radii, cell, rng);

  EngineSettings settings;
  settings.density = 1e13;
  settings.skinFactor = o.skin;
  settings.particlesPerPart = 0;  // the packing is prepared unpartitioned; runDemBench partitions it
  ContactParams law;
  law.rolling = o.rolling;
  ContactParams compaction = law;
  compaction.frictionDeg = 10;
  compaction.rolling = false;
  Engine engine(cell, settings, compaction);
  for (std::size_t i = 0; i < cloud.radius.size(); ++i) engine.addParticle(cloud.position[i], cloud.radius[i], i);
  CompressionOptions c;
  c.targetPressure = 1e5;
  c.pressureTolerance = 0.02;
  c.unbalancedTolerance = 0.01;
  compressIsotropically(engine, c);
  engine.setContactParams(law);

  if (o.tile > 1 || o.shuffle) {
    // Copies of the packing, m×m×m, added in creation order or (--shuffle) in a random order, the
    // worst case for memory locality that renumbering repairs. Contact history starts from zero.
    const Mat3 h = engine.cell().h() * o.tile;
    EngineSettings bigSettings = settings;
    bigSettings.renumber = o.renumber;
    Engine big(PeriodicCell(h), bigSettings, law);
    const auto& p = engine.particles();
    std::vector<std::pair<Vec3, double>> all;
    for (int a = 0; a < o.tile; ++a)
      for (int b = 0; b < o.tile; ++b)
        for (int c3 = 0; c3 < o.tile; ++c3)
          for (std::size_t i = 0; i < p.size(); ++i)
            all.emplace_back(p.x[i] + engine.cell().h() * Vec3(a, b, c3), p.radius[i]);
    if (o.shuffle)
      for (std::size_t i = all.size(); i > 1; --i)
        std::swap(all[i - 1], all[static_cast<std::size_t>(rng.uniform() * static_cast<double>(i)) % i]);
    std::uint64_t id = 0;
    for (const auto& [x, r] : all) big.addParticle(x, r, id++);
    setupSeconds = seconds(t0, std::chrono::steady_clock::now());
    return big;
  }
  setupSeconds = seconds(t0, std::chrono::steady_clock::now());
  return engine;
}

std::string fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  std::ostringstream hex;
  hex << std::hex << h;
  return hex.str();
}

// FNV-1a of the whole saved state: equal hashes mean bit-identical runs (thread-count independence).
std::string stateHash(const Engine& engine) {
  std::ostringstream out;
  engine.save(out);
  return fnv1a(out.str());
}

// Of the positions, velocities and contact histories alone: equal when only the order of a diagnostic
// sum (the energy ledger, the stress moment) changed and the trajectory did not.
std::string trajectoryHash(const Engine& engine) {
  std::string bytes;
  const auto add = [&bytes](const auto& v) {
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  const Particles& p = engine.particles();
  add(p.s); add(p.v); add(p.omega);
  add(engine.contactList().shearForce); add(engine.contactList().rollingMoment);
  return fnv1a(bytes);
}

// CPU time of this process: on a shared machine it is what the engine used, whoever else ran.
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

int runDemBench(const BenchOptions& o) {
  if (o.particles < 10) badInput("bench dem: --particles must be at least 10");
  if (o.steps < 1) badInput("bench dem: --steps must be at least 1");
  double setup = 0;
  Engine engine = preparePacking(o, setup);
  if (!o.exportPacking.empty()) {
    Packing pk;
    pk.cell = engine.cell().h();
    pk.position = engine.particles().x;
    pk.radius = engine.particles().radius;
    writePackingText(o.exportPacking, pk);
  }
  const double solidFraction = engine.solidVolume() / engine.cell().volume();
  engine.setThreads(o.threads);
  const auto tp = std::chrono::steady_clock::now();
  engine.setPartitioning(o.particlesPerPart, o.parts);
  engine.prepare();  // the first list build (and the partitioning of a large scene) is not timed
  const double prepareSeconds = seconds(tp, std::chrono::steady_clock::now());

  // Constant-volume cyclic strain, CSA 0.2 %, f = 0.0083 Hz, first quarter cycle in compression.
  const double csa = 0.002, omega = 2 * M_PI * 0.0083;
  const double dt = engine.timeStep();
  const std::uint64_t buildsBefore = engine.contactList().builds;
  std::uint64_t contactSteps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = processCpuSeconds();
  for (long k = 0; k < o.steps; ++k) {
    const double t = engine.time();
    const double rate = csa * (portable::sin(omega * (t + dt)) - portable::sin(omega * t)) / dt;  // ε̇_zz, compression +
    Mat3 l = Mat3::Zero();
    l(2, 2) = -rate;
    l(0, 0) = l(1, 1) = 0.5 * rate;
    engine.setVelocityGradient(l);
    engine.step();
    contactSteps += engine.contactCount();
  }
  const double wall = seconds(t0, std::chrono::steady_clock::now());
  const double cpu = processCpuSeconds() - cpu0;
  const double n = static_cast<double>(engine.particles().size());

  nlohmann::json j;
  j["particles"] = engine.particles().size();
  j["steps"] = o.steps;
  j["wall_s"] = wall;
  j["setup_s"] = setup;
  j["particle_steps_per_s"] = n * o.steps / wall;
  j["cpu_s"] = cpu;
  j["particle_steps_per_cpu_s"] = n * o.steps / cpu;
  j["steps_per_s"] = o.steps / wall;
  j["contacts_per_particle"] = engine.coordinationNumber();
  j["candidates_per_particle"] = engine.contactList().candidates() / n;
  j["ns_per_contact"] = 1e9 * wall / static_cast<double>(contactSteps);
  j["list_rebuilds"] = engine.contactList().builds - buildsBefore;
  j["solid_fraction"] = solidFraction;
  j["p_Pa"] = engine.meanStress();
  j["time_step_s"] = dt;
  j["rolling"] = o.rolling;
  j["skin_factor"] = o.skin;
  j["peak_rss_mb"] = peakRssMb();
  j["threads"] = o.threads;
  j["parts"] = engine.partCount();
  j["cut_fraction"] = engine.cutFraction();
  j["partitionings"] = engine.partitionings();
  j["partition_s"] = engine.partitionSeconds();
  j["prepare_s"] = prepareSeconds;
  j["renumber"] = o.renumber;
  j["shuffle"] = o.shuffle;
  j["state_hash"] = stateHash(engine);
  j["trajectory_hash"] = trajectoryHash(engine);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "bench dem: " << j["particles"] << " particles, " << o.steps << " steps in " << wall << " s: "
              << j["particle_steps_per_s"].get<double>() << " particle-steps/s, "
              << j["contacts_per_particle"].get<double>() << " contacts/particle, "
              << j["ns_per_contact"].get<double>() << " ns/contact\n";
  }
  return 0;
}

}  // namespace

Action addBenchVerb(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks of the engine (tests/bench/README.md)");
  bench->require_subcommand(1);
  auto* dem = bench->add_subcommand("dem", "DEM throughput: dense periodic packing, constant-volume cyclic steps");
  auto o = std::make_shared<BenchOptions>();
  dem->add_option("--particles", o->particles, "particles in the prepared packing")->capture_default_str();
  dem->add_option("--steps", o->steps, "timed cyclic steps")->capture_default_str();
  dem->add_option("--tile", o->tile, "replicate the packing m×m×m (exact in a periodic cell)")->capture_default_str()
      ->check(CLI::Range(1, 20));
  dem->add_option("--seed", o->seed, "random seed of the packing")->capture_default_str();
  dem->add_option("--skin", o->skin, "Verlet skin as a fraction of the mean radius")->capture_default_str()
      ->check(CLI::Range(0.01, 2.0));
  dem->add_flag("!--no-rolling", o->rolling, "Cundall–Strack without rolling resistance");
  dem->add_option("--export-packing", o->exportPacking, "write the prepared packing (text) to this path");
  dem->add_option("--threads", o->threads, "threads of a partitioned scene (results do not depend on it)")
      ->capture_default_str()->check(CLI::Range(1, 256));
  dem->add_option("--particles-per-part", o->particlesPerPart,
                  "partition a scene of at least twice this many particles into N / this METIS parts (0: never)")
      ->capture_default_str()->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  dem->add_option("--parts", o->parts, "partition into exactly this many parts (0: from --particles-per-part)")
      ->capture_default_str()->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 20));
  dem->add_flag("!--no-renumber", o->renumber, "keep the particles in creation order (no locality sort: Morton order, slabs from 20,000 particles)");
  dem->add_flag("--shuffle", o->shuffle, "create the particles in a random order (with --no-renumber: no locality)");
  dem->add_flag("--json", o->json, "print the result as JSON");
  return [o] { return runDemBench(*o); };
}

}  // namespace sgf::cli
