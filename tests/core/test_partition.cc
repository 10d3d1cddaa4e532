// Partitioned scenes (core/README.md §3): METIS parts, renumbering through stable ids, the owner-computes pair
// loop with its second pass over cut contacts, and results that do not depend on the thread count.
#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <sstream>

#include "Partition.h"
#include "Scenes.h"

namespace sgf {
namespace {

std::string state(const Engine& e) {
  std::ostringstream out;
  e.save(out);
  return out.str();
}

// Constant-volume cyclic strain at a large rate (Δt ≈ 8 ms at ρ = 1e13), so that a few hundred steps
// slide and open contacts.
void cyclicSteps(Engine& e, int steps) {
  for (int k = 0; k < steps; ++k) {
    const double rate = 2e-3 * std::cos(0.01 * k);  // [1/s]: about 1e-5 strain per step
    Mat3 l = Mat3::Zero();
    l(2, 2) = -rate;
    l(0, 0) = l(1, 1) = 0.5 * rate;
    e.setVelocityGradient(l);
    e.step();
  }
}

struct ById {
  std::map<std::uint64_t, Vec3> force, torque;
};

ById forcesById(const Engine& e) {
  ById out;
  const Particles& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.force[p.id[i]] = p.force[i];
    out.torque[p.id[i]] = p.torque[i];
  }
  return out;
}

// The same forces up to the order of summation: each component within 1e-9 of the largest force.
void expectSameForces(const Engine& a, const Engine& b) {
  const ById fa = forcesById(a), fb = forcesById(b);
  ASSERT_EQ(fa.force.size(), fb.force.size());
  double fScale = 0, tScale = 0;
  for (const auto& [id, f] : fa.force) fScale = std::max(fScale, f.norm());
  for (const auto& [id, t] : fa.torque) tScale = std::max(tScale, t.norm());
  ASSERT_GT(fScale, 0);
  for (const auto& [id, f] : fa.force) {
    ASSERT_TRUE(fb.force.count(id)) << id;
    EXPECT_LE((f - fb.force.at(id)).norm(), 1e-9 * fScale) << "particle " << id;
    EXPECT_LE((fa.torque.at(id) - fb.torque.at(id)).norm(), 1e-9 * tScale) << "particle " << id;
  }
  const double s = a.stress().norm();
  EXPECT_LE((a.stress() - b.stress()).norm(), 1e-12 * s);
  EXPECT_EQ(a.contactCount(), b.contactCount());
}

class PartitionTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    packing_ = new Engine(test::densePacking(1200, Mat3::Identity(), test::law(true)));
    packing_->prepare();
  }
  static void TearDownTestSuite() { delete packing_; }
  static Engine partitioned(int parts, int threads) {
    Engine e = *packing_;
    e.setThreads(threads);
    e.setPartitioning(0, parts);
    return e;
  }
  static Engine* packing_;
};
Engine* PartitionTest::packing_ = nullptr;

TEST_F(PartitionTest, PartitionedForcesEqualSerialOnesUpToSummationOrder) {
  const Engine serial = *packing_;
  Engine split = partitioned(6, 1);
  EXPECT_EQ(split.partCount(), 6u);
  EXPECT_GT(split.cutFraction(), 0.0);
  EXPECT_LT(split.cutFraction(), 0.5);
  split.prepare();
  // Renumbered particles, the same contacts with their history: recompute at zero increment.
  Engine a = serial, b = split;
  a.setContactParams(a.contactParams());
  b.setContactParams(b.contactParams());
  expectSameForces(a, b);
  EXPECT_NE(state(a), state(b));  // the order really changed
}

TEST_F(PartitionTest, ResultsDoNotDependOnTheThreadCount) {
  std::string reference;
  for (const int threads : {1, 2, 4, 3}) {
    Engine e = partitioned(7, threads);
    cyclicSteps(e, 400);
    EXPECT_EQ(e.partCount(), 7u);
    if (threads == 1) reference = state(e);
    else EXPECT_EQ(state(e), reference) << threads << " threads";
  }
}

TEST_F(PartitionTest, StaysCloseToTheSerialTrajectory) {
  Engine serial = *packing_;
  Engine split = partitioned(5, 2);
  cyclicSteps(serial, 300);
  cyclicSteps(split, 300);
  EXPECT_NEAR(split.meanStress(), serial.meanStress(), 1e-6 * serial.meanStress());
  EXPECT_NEAR(split.deviatorStress(), serial.deviatorStress(), 1e-6 * serial.meanStress());
  EXPECT_NEAR(split.energyImbalance(), serial.energyImbalance(), 1e-6 * serial.elasticEnergy());
}

TEST_F(PartitionTest, RepartitioningMidRunKeepsTheContactHistory) {
  // From 4 to 9 parts: pairs whose ends swap rank are flipped, with their shear force and rolling
  // moment negated. Forces recomputed after it must be those before it.
  Engine e = partitioned(4, 2);
  cyclicSteps(e, 200);
  Engine again = e;
  again.setPartitioning(0, 9);
  EXPECT_EQ(again.partCount(), 9u);
  EXPECT_EQ(again.partitionings(), e.partitionings() + 1);
  Engine a = e, b = again;
  a.setContactParams(a.contactParams());
  b.setContactParams(b.contactParams());
  expectSameForces(a, b);
  // And joining the parts again gives the serial pair loop on the renumbered particles.
  Engine joined = again;
  joined.setPartitioning(0, 0);
  EXPECT_EQ(joined.partCount(), 1u);
  joined.setContactParams(joined.contactParams());
  expectSameForces(a, joined);
}

TEST_F(PartitionTest, EmptyPartsAndMorePartsThanParticles) {
  Engine tiny = test::densePacking(60, Mat3::Identity(), test::law(true));
  tiny.prepare();
  Engine serial = tiny;
  std::string reference;
  for (const int threads : {1, 3}) {
    Engine e = tiny;
    e.setThreads(threads);
    e.setPartitioning(0, 150);  // 60 parts of one particle, 90 empty ones
    EXPECT_EQ(e.partCount(), 150u);
    cyclicSteps(e, 200);
    if (threads == 1) reference = state(e);
    else EXPECT_EQ(state(e), reference);
  }
  cyclicSteps(serial, 200);
  Engine e = tiny;
  e.setPartitioning(0, 150);
  cyclicSteps(e, 200);
  EXPECT_NEAR(e.meanStress(), serial.meanStress(), 1e-6 * serial.meanStress());
}

TEST_F(PartitionTest, SavedMidRunContinuesBitIdenticallyOnAnotherThreadCount) {
  Engine straight = partitioned(6, 2);
  cyclicSteps(straight, 150);
  std::stringstream saved;
  straight.save(saved);
  cyclicSteps(straight, 150);

  Engine resumed = Engine::load(saved);
  EXPECT_EQ(resumed.partCount(), 6u);
  resumed.setThreads(3);
  cyclicSteps(resumed, 150);
  EXPECT_EQ(state(resumed), state(straight));
}

TEST_F(PartitionTest, CompressionFromAGasRepartitionsAsTheGraphChanges) {
  // A gas compressed to a packing rewires its contact graph completely: the cut grows and the engine
  // repartitions. Thread counts still agree bit for bit.
  std::string reference;
  for (const int threads : {1, 2}) {
    EngineSettings s = test::settings();
    s.parts = 6;
    s.repartitionGrowth = 1.1;
    s.threads = threads;
    ContactParams law = test::law(false, 10);
    Engine e = test::cloud(800, 0.3, Mat3::Identity(), law, s);
    CompressionOptions o;
    o.pressureTolerance = 0.05;
    o.unbalancedTolerance = 0.05;
    o.maxSteps = 200000;
    compressIsotropically(e, o);
    EXPECT_GT(e.partitionings(), 1u);
    EXPECT_NEAR(e.meanStress(), 1e5, 0.06e5);
    EXPECT_LT(std::abs(e.energyImbalance()), 0.01 * (e.ledger().initial + std::abs(e.ledger().boundaryWork)));
    if (threads == 1) reference = state(e);
    else EXPECT_EQ(state(e), reference);
  }
}

TEST(Partition, MetisCutsAGridFarBelowARandomSplit) {
  // A 20³ lattice with its nearest neighbours as candidates (periodic): METIS into 8 parts should cut
  // about the faces of 8 cubes (6 % of the edges), far below the 7/8 of a random assignment.
  const int m = 20;
  const std::size_t n = m * m * m;
  ContactList list;
  list.rowStart.assign(n + 1, 0);
  const auto index = [m](int a, int b, int c) { return ((a + m) % m) + m * (((b + m) % m) + m * ((c + m) % m)); };
  for (int c = 0; c < m; ++c)
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        const int i = index(a, b, c);
        std::vector<int> row;
        for (const int j : {index(a + 1, b, c), index(a - 1, b, c), index(a, b + 1, c), index(a, b - 1, c),
                            index(a, b, c + 1), index(a, b, c - 1)})
          if (j > i) row.push_back(j);
        std::sort(row.begin(), row.end());
        for (const int j : row) {
          list.partner.push_back(j);
          list.shift.push_back(13);
        }
        list.rowStart[i + 1] = static_cast<std::int32_t>(list.partner.size());
      }
  const std::vector<std::int32_t> part = partitionCandidateGraph(list, n, 8);
  std::vector<int> size(8, 0);
  for (const std::int32_t q : part) ++size.at(q);
  for (const int s : size) EXPECT_NEAR(s, n / 8.0, 0.05 * n / 8.0);
  std::size_t cut = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t c = list.rowStart[i]; c < list.rowStart[i + 1]; ++c) cut += part[i] != part[list.partner[c]];
  EXPECT_LT(static_cast<double>(cut) / list.candidates(), 0.15);
  // Deterministic: the same graph gives the same parts.
  EXPECT_EQ(partitionCandidateGraph(list, n, 8), part);
}

TEST(Partition, OrderGroupsPartsAndPermutingTheListRoundTrips) {
  Particles p;
  p.resize(5);
  for (std::size_t i = 0; i < 5; ++i) p.s[i] = Vec3(0.1 * i, 0.5, 0.5);
  std::vector<std::int32_t> start;
  const std::vector<std::size_t> order = partitionOrder({2, 0, 2, 1, 0}, p, 4, start);
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 4, 3, 0, 2}));
  EXPECT_EQ(start, (std::vector<std::int32_t>{0, 2, 3, 5, 5}));  // part 3 is empty

  // A list (0,3) shift +x, (1,2), (2,4) with history; reverse the particles and back.
  ContactList list;
  list.rowStart = {0, 1, 2, 3, 3, 3};
  list.partner = {3, 2, 4};
  list.shift = {static_cast<std::uint8_t>(PeriodicCell::shiftCode(1, 0, 0)), 13, 13};
  list.active = {1, 0, 1};
  list.shearForce = {Vec3(1, 2, 3), Vec3::Zero(), Vec3(4, 5, 6)};
  list.rollingMoment = {Vec3(7, 8, 9), Vec3::Zero(), Vec3(1, 1, 1)};
  list.twistingMoment = {0.5, 0, 0.25};
  list.s0 = p.s;
  const ContactList original = list;
  const std::vector<std::size_t> reverse = {4, 3, 2, 1, 0};
  permuteContactList(list, reverse);
  // (0,3) → (4,1): flipped to row 1, partner 4, shift −x, negated history, the same twist.
  EXPECT_EQ(list.rowStart, (std::vector<std::int32_t>{0, 1, 2, 3, 3, 3}));
  EXPECT_EQ(list.partner, (std::vector<std::int32_t>{2, 4, 3}));
  EXPECT_EQ(list.shift[1], PeriodicCell::shiftCode(-1, 0, 0));
  EXPECT_EQ(list.shearForce[1], Vec3(-1, -2, -3));
  EXPECT_EQ(list.rollingMoment[1], Vec3(-7, -8, -9));
  EXPECT_EQ(list.twistingMoment[1], 0.5);
  EXPECT_EQ(list.s0[0], original.s0[4]);
  permuteContactList(list, reverse);
  EXPECT_EQ(list.rowStart, original.rowStart);
  EXPECT_EQ(list.partner, original.partner);
  EXPECT_EQ(list.shift, original.shift);
  EXPECT_EQ(list.active, original.active);
  EXPECT_EQ(list.shearForce, original.shearForce);
  EXPECT_EQ(list.rollingMoment, original.rollingMoment);
  EXPECT_EQ(list.twistingMoment, original.twistingMoment);
}

TEST(Partition, LocalityKeyIsMortonInASmallSceneAndSlabsInALargeOne) {
  const std::size_t small = kLargeSceneParticles - 1;
  for (const Vec3& s : {Vec3(0.1, 0.7, 0.3), Vec3(0.99, 0.01, 0.5), Vec3(1.25, -0.5, 0.75)})
    EXPECT_EQ(localityKey(s, small), mortonKey(s));

  // 27,010 particles: m = 30 cells per axis, numbered x fastest, then y, then z (wrapped into the cell).
  const std::size_t n = 27010;
  const std::uint32_t m = 30;
  const auto at = [m](int a, int b, int c) { return Vec3((a + 0.5) / m, (b + 0.5) / m, (c + 0.5) / m); };
  EXPECT_EQ(localityKey(at(0, 0, 0), n), 0u);
  EXPECT_EQ(localityKey(at(29, 29, 29), n), m * m * m - 1);
  EXPECT_EQ(localityKey(at(4, 7, 11), n), (11 * m + 7) * m + 4);
  EXPECT_EQ(localityKey(at(4, 7, 11) + Vec3(1, -2, 1), n), (11 * m + 7) * m + 4);
  // Every lattice neighbour (x and y periodic) lies within one layer of indices; away from the z faces
  // that is the whole locality promise (the Morton curve puts some neighbours half the scene apart).
  std::uint32_t farthest = 0, mortonFarthest = 0;
  for (int c = 0; c + 1 < static_cast<int>(m); ++c)
    for (int b = 0; b < static_cast<int>(m); ++b)
      for (int a = 0; a < static_cast<int>(m); ++a) {
        const std::uint32_t k = localityKey(at(a, b, c), n);
        for (const Vec3& q : {at((a + 1) % m, b, c), at(a, (b + 1) % m, c), at(a, b, c + 1)}) {
          const std::uint32_t l = localityKey(q, n);
          farthest = std::max(farthest, k > l ? k - l : l - k);
          const std::uint32_t mk = mortonKey(at(a, b, c)), ml = mortonKey(q);
          mortonFarthest = std::max(mortonFarthest, mk > ml ? mk - ml : ml - mk);
        }
      }
  EXPECT_EQ(farthest, m * m);
  EXPECT_GT(mortonFarthest, 100 * m * m);
}

TEST(Partition, ALargeSceneIsNumberedInSlabsAtItsFirstListBuildAndWithinEachPart) {
  // 21,000 spheres on a jittered 28³ lattice (the rest of it empty), created in a shuffled order.
  const int m = 28;
  const std::size_t n = 21000;
  const double spacing = 3e-4, radius = 1e-4;
  EngineSettings one = test::settings();
  one.particlesPerPart = 0;
  Engine e(PeriodicCell::cube(m * spacing), one, test::law());
  std::vector<int> cells(m * m * m);
  std::iota(cells.begin(), cells.end(), 0);
  RandomStream rng(3);
  for (std::size_t k = cells.size(); k > 1; --k)
    std::swap(cells[k - 1], cells[static_cast<std::size_t>(rng.uniform() * static_cast<double>(k)) % k]);
  for (std::size_t i = 0; i < n; ++i) {
    const int q = cells[i];
    const Vec3 x((q % m + 0.5 + 0.2 * (rng.uniform() - 0.5)) * spacing,
                 ((q / m) % m + 0.5 + 0.2 * (rng.uniform() - 0.5)) * spacing,
                 (q / (m * m) + 0.5 + 0.2 * (rng.uniform() - 0.5)) * spacing);
    e.addParticle(x, radius, static_cast<std::uint64_t>(q));
  }
  e.prepare();
  const Particles& p = e.particles();
  ASSERT_EQ(p.size(), n);
  for (std::size_t i = 1; i < n; ++i)
    ASSERT_LE(localityKey(p.s[i - 1], n), localityKey(p.s[i], n)) << "index " << i;

  // Two parts, every other particle in each: slab order inside each part.
  std::vector<std::int32_t> part(n), start;
  for (std::size_t i = 0; i < n; ++i) part[i] = static_cast<std::int32_t>(i % 2);
  const std::vector<std::size_t> order = partitionOrder(part, p, 2, start);
  ASSERT_EQ(start, (std::vector<std::int32_t>{0, static_cast<std::int32_t>(n / 2), static_cast<std::int32_t>(n)}));
  for (std::size_t k = 1; k < n; ++k) {
    if (k == n / 2) continue;
    ASSERT_LE(localityKey(p.s[order[k - 1]], n), localityKey(p.s[order[k]], n)) << "position " << k;
  }
}

}  // namespace
}  // namespace sgf
