// The store without MPI: created atomically with every dataset at its final size, a task's rows
// written and read back as the task produced them, reopened after a kill -9 of its writer, accepted
// by io/CampaignStoreCheck; and the atomic task checkpoints.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "Campaign.h"
#include "CampaignStoreCheck.h"
#include "Checkpoint.h"
#include "CostEstimate.h"
#include "Error.h"
#include "FakeTask.h"
#include "FarmTestSupport.h"
#include "Hdf5.h"
#include "TaskList.h"
#include "RecordSchema.h"
#include "Store.h"

namespace sgf {
namespace {

struct Fixture {
  test::TempDir dir;
  std::string campaignFile = dir.write("fake.yaml", test::fakeCampaign());
  CampaignSpec spec = loadCampaign(campaignFile, LoadOptions{dir.file("fake.h5")});
  TaskList plan = makeTaskList(spec);
};

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSameResult(const RealizationResult& a, const RealizationResult& b) {
  EXPECT_EQ(a.covIndex, b.covIndex);
  EXPECT_EQ(a.realization, b.realization);
  EXPECT_TRUE(same(a.cov, b.cov));
  EXPECT_EQ(a.targetPercentFiner, b.targetPercentFiner);
  EXPECT_EQ(a.repairs.clampedBelow, b.repairs.clampedBelow);
  EXPECT_EQ(a.repairs.clampedAbove, b.repairs.clampedAbove);
  EXPECT_EQ(a.repairs.raised, b.repairs.raised);
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_TRUE(same(a.scaleFactor, b.scaleFactor));
  EXPECT_TRUE(same(a.cloudEdge, b.cloudEdge));
  for (auto [g, h] : {std::pair{&a.byMass, &b.byMass}, std::pair{&a.byNumber, &b.byNumber}}) {
    EXPECT_EQ(g->percentFiner, h->percentFiner);
    EXPECT_TRUE(same(g->d10, h->d10) && same(g->d30, h->d30) && same(g->d50, h->d50) && same(g->d60, h->d60));
    EXPECT_TRUE(same(g->cu, h->cu) && same(g->cc, h->cc) && same(g->fines, h->fines));
  }
  EXPECT_TRUE(same(a.consolidation.voidRatio, b.consolidation.voidRatio));
  EXPECT_TRUE(same(a.consolidation.pressure, b.consolidation.pressure));
  EXPECT_EQ(a.consolidation.frictionSteps, b.consolidation.frictionSteps);
  EXPECT_EQ(a.consolidation.reServoed, b.consolidation.reServoed);
  EXPECT_EQ(a.consolidation.steps, b.consolidation.steps);
  EXPECT_TRUE(same(a.consolidation.coordination, b.consolidation.coordination));
  EXPECT_TRUE(same(a.consolidation.voidRatioBefore, b.consolidation.voidRatioBefore));
  EXPECT_TRUE(same(a.consolidation.pressureBefore, b.consolidation.pressureBefore));
  EXPECT_TRUE(same(a.consolidation.coordinationBefore, b.consolidation.coordinationBefore));
  EXPECT_EQ(a.consolidation.asIs, b.consolidation.asIs);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (std::size_t j = 0; j < a.tests.size(); ++j) {
    const TestRecord &x = a.tests[j], &y = b.tests[j];
    EXPECT_TRUE(same(x.amplitude, y.amplitude));
    EXPECT_EQ(x.failure, y.failure);
    EXPECT_EQ(x.result.byDegradation.met, y.result.byDegradation.met);
    EXPECT_TRUE(same(x.result.byDegradation.cycles, y.result.byDegradation.cycles));
    EXPECT_TRUE(same(x.result.byPressure.cycles, y.result.byPressure.cycles));
    EXPECT_TRUE(same(x.result.csr, y.result.csr));
    EXPECT_TRUE(same(x.result.p0, y.result.p0));
    EXPECT_EQ(x.result.stopReason, y.result.stopReason);
    EXPECT_EQ(x.result.warnings, y.result.warnings);
    ASSERT_EQ(x.result.cycles.size(), y.result.cycles.size());
    for (std::size_t k = 0; k < x.result.cycles.size(); ++k) {
      EXPECT_TRUE(same(x.result.cycles[k].qMax, y.result.cycles[k].qMax));
      EXPECT_TRUE(same(x.result.cycles[k].pEnd, y.result.cycles[k].pEnd));
    }
    EXPECT_EQ(x.result.delta, y.result.delta);
  }
}

TEST(Store, CreatedAtItsFinalSizeAndAcceptedAsTheCampaignsOwn) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  EXPECT_FALSE(test::fs::exists(f.spec.storePath + ".creating"));
  EXPECT_EQ(inspectStore(f.spec), StoreState::SameCampaign);
  const StoreReader r(f.spec.storePath);
  EXPECT_EQ(r.info().campaignYaml, f.spec.sourceText);
  EXPECT_EQ(r.info().campaignName, "fake");
  EXPECT_EQ(r.info().schemaVersion, kStoreSchemaVersion);
  EXPECT_EQ(r.layout(), storeLayout(f.spec));
  std::vector<std::size_t> dims;
  const std::vector<double> qmax = r.numeric("/cycles/q_max", &dims);
  EXPECT_EQ(dims, (std::vector<std::size_t>{12, 2, 12}));
  EXPECT_TRUE(std::all_of(qmax.begin(), qmax.end(), [](double v) { return std::isnan(v); }));
  for (TaskStatus s : r.statuses()) EXPECT_EQ(s, TaskStatus::Pending);
  const std::vector<double> seeds = r.numeric("/tasks/realization");
  EXPECT_EQ(seeds[5], 1.0);
}

TEST(Store, AStoreWithoutTheBeforeAndAfterDatasetsStillOpensResumesAndReads) {
  // Stores made before imported packings (sample.packing) were added have no
  // /consolidation/{coordination,*_before,as_is}.
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  {
    const hid_t file = H5Fopen(f.spec.storePath.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    for (const char* d : {"/consolidation/coordination", "/consolidation/void_ratio_before",
                          "/consolidation/pressure_before", "/consolidation/coordination_before", "/consolidation/as_is"})
      EXPECT_GE(H5Ldelete(file, d, H5P_DEFAULT), 0) << d;
    H5Fclose(file);
  }
  RealizationResult produced = test::fakeResult(f.spec, f.plan.tasks[1].key, test::FakeConfig{});
  produced.consolidation.pressureBefore = 123;
  {
    StoreWriter w(f.spec.storePath, StoreAccess::Serial);
    w.writeTask(1, produced, TaskStatus::Done, "", f.spec.test.nuCriterion);
    w.close();
  }
  const RealizationResult back = StoreReader(f.spec.storePath).realization(1);
  EXPECT_TRUE(std::isnan(back.consolidation.pressureBefore));
  EXPECT_FALSE(back.consolidation.asIs);
  EXPECT_TRUE(same(back.consolidation.voidRatio, produced.consolidation.voidRatio));
}

TEST(Store, ATaskReadsBackAsItWasProducedAndStatusComesLast) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  const test::FakeConfig config;
  const RealizationResult produced = test::fakeResult(f.spec, f.plan.tasks[5].key, config);
  {
    StoreWriter w(f.spec.storePath, StoreAccess::Serial);
    bool sawPending = false;
    w.writeTask(5, produced, TaskStatus::Done, "", f.spec.test.nuCriterion, [&] {
      sawPending = w.statuses()[5] == TaskStatus::Pending;  // results are in, the status is not yet
    });
    EXPECT_TRUE(sawPending);
    w.close();
  }
  const StoreReader r(f.spec.storePath);
  EXPECT_EQ(r.statuses()[5], TaskStatus::Done);
  EXPECT_EQ(r.statuses()[4], TaskStatus::Pending);
  expectSameResult(r.realization(5), produced);
  // Outcomes: liquefied when criterion (a) is met, failed when the test failed.
  const std::vector<double> outcome = r.numeric("/tests/outcome");
  for (std::size_t j = 0; j < produced.tests.size(); ++j)
    EXPECT_EQ(static_cast<int>(outcome[5 * 2 + j]),
              static_cast<int>(testNu(produced.tests[j], NuCriterion::Degradation).outcome));
  // Padding past cycles_run is NaN.
  const std::vector<double> pEnd = r.numeric("/cycles/p_end");
  const std::size_t n = produced.tests[0].result.cycles.size();
  if (n < 12) {
    EXPECT_TRUE(std::isnan(pEnd[5 * 24 + n]));
  }
}

TEST(Store, AFailedTaskKeepsItsReasonAndFailsItsUnrunTests) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  RealizationResult partial;
  partial.failure = "target void ratio 0.5 out of reach (e reached 0.61)";
  {
    StoreWriter w(f.spec.storePath, StoreAccess::Serial);
    w.writeTask(3, partial, TaskStatus::Failed, partial.failure, NuCriterion::Degradation);
  }
  {
    const StoreReader r(f.spec.storePath);  // (HDF5 opens a file read-only and read-write not at once)
    EXPECT_EQ(r.statuses()[3], TaskStatus::Failed);
    EXPECT_EQ(r.reasons()[3], partial.failure);
    const std::vector<double> outcome = r.numeric("/tests/outcome");
    EXPECT_EQ(outcome[6], 3.0);
    EXPECT_EQ(outcome[7], 3.0);
    EXPECT_EQ(r.strings("/tests/failure")[6], "not run: the realization failed");
  }
  // A long reason is cut to the fixed length on a character boundary.
  {
    StoreWriter w(f.spec.storePath, StoreAccess::Serial);
    std::string longReason(300, 'x');
    longReason.replace(254, 3, "\xc3\xa9\xc3");  // an é straddling byte 256
    w.writeTask(4, partial, TaskStatus::Failed, longReason, NuCriterion::Degradation);
  }
  EXPECT_EQ(StoreReader(f.spec.storePath).reasons()[4].size(), 256u);
}

TEST(Store, ReopensAfterItsWriterWasKilled) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  const RealizationResult produced = test::fakeResult(f.spec, f.plan.tasks[0].key, test::FakeConfig{});
  const pid_t child = ::fork();
  if (child == 0) {
    StoreWriter w(f.spec.storePath, StoreAccess::Serial);
    w.writeTask(0, produced, TaskStatus::Done, "", NuCriterion::Degradation);
    w.writeTask(1, produced, TaskStatus::Done, "", NuCriterion::Degradation, [] { ::raise(SIGKILL); });
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  // Readable, writable again, and the first task's rows are there; the second is still pending.
  StoreWriter w(f.spec.storePath, StoreAccess::Serial);
  EXPECT_EQ(w.statuses()[0], TaskStatus::Done);
  EXPECT_EQ(w.statuses()[1], TaskStatus::Pending);
  w.close();
  EXPECT_EQ(inspectStore(f.spec), StoreState::SameCampaign);
}

// Replaces the store's settings record (nullptr: removes it, as in a store made before it was recorded).
void rewriteSettings(const std::string& path, const nlohmann::json* record) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete(f, kCampaignSettingsAttribute), 0);
  if (record) h5::writeStringAttribute(f, kCampaignSettingsAttribute, record->dump());
  H5Fclose(f);
}

TEST(Store, RefusesToResumeWhenThisVersionResolvesTheSameTextDifferently) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  std::string recorded;
  {
    const hid_t file = H5Fopen(f.spec.storePath.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_TRUE(h5::readStringAttribute(file, kCampaignSettingsAttribute, recorded));
    H5Fclose(file);
  }
  EXPECT_EQ(recorded, settingsRecord(f.spec, estimateCost(f.spec)));
  const nlohmann::json own = nlohmann::json::parse(recorded);

  // An older version's default: the same text, another target inertial number at the first CSA.
  nlohmann::json older = own;
  older["test"]["target_inertial_number"][0] = 0.5 * own["test"]["target_inertial_number"][0].get<double>();
  rewriteSettings(f.spec.storePath, &older);
  const std::string before = test::readText(f.spec.storePath);
  try {
    inspectStore(f.spec);
    FAIL() << "a store made with other resolved settings was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    const std::string what = e.what();
    EXPECT_NE(what.find("test.target_inertial_number[0]: "), std::string::npos) << what;
    EXPECT_NE(what.find("resume it with the version that made it"), std::string::npos) << what;
  }
  EXPECT_EQ(test::readText(f.spec.storePath), before);  // refused, untouched

  // A derived number rounded differently in its last bits (another libm) is the same setting.
  nlohmann::json rounded = own;
  double& dt = rounded["loading"]["time_step_per_csa_s"][0].get_ref<double&>();
  dt *= 1 + 4e-16;
  rewriteSettings(f.spec.storePath, &rounded);
  EXPECT_EQ(inspectStore(f.spec), StoreState::SameCampaign);

  // A store made before the record existed resumes on its text alone.
  rewriteSettings(f.spec.storePath, nullptr);
  EXPECT_EQ(inspectStore(f.spec), StoreState::SameCampaign);
}

TEST(Store, HoldsACampaignTextLargerThanACompactAttribute) {
  test::TempDir dir;
  std::string text = test::fakeCampaign();
  for (int i = 0; i < 3000; ++i) text += "# a long comment line to make the campaign text larger than 64 KiB\n";
  ASSERT_GT(text.size(), 65536u);
  const std::string file = dir.write("big.yaml", text);
  const CampaignSpec spec = loadCampaign(file, LoadOptions{dir.file("big.h5")});
  createStore(spec.storePath, storeCreateInfo(spec, makeTaskList(spec)));
  EXPECT_EQ(StoreReader(spec.storePath).info().campaignYaml, text);
  EXPECT_EQ(inspectStore(spec), StoreState::SameCampaign);
}

TEST(Store, UncreatableStoreFailsNamingThePathAndLeavesNothing) {
  Fixture f;
  const std::string path = f.dir.file("no-such-folder/fake.h5");
  try {
    createStore(path, storeCreateInfo(f.spec, f.plan));
    FAIL() << "created " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Runtime);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(test::fs::exists(f.dir.file("no-such-folder")));
}

TEST(Store, ReaderRefusesWhatIsNoStore) {
  test::TempDir dir;
  const std::string junk = dir.write("junk.h5", "not hdf5");
  EXPECT_THROW(StoreReader{junk}, Error);
  try {
    StoreReader r(dir.file("missing.h5"));
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
}

// Every record field's dataset carries the table's units and description, and /tasks/checksum names
// the columns of every schema-3 store so far, in their order: a change here is a new schema version.
TEST(Store, ItsDatasetsAreTheRecordTableAndItsChecksumColumnsKeepTheirOrder) {
  Fixture f;
  createStore(f.spec.storePath, storeCreateInfo(f.spec, f.plan));
  const hid_t file = H5Fopen(f.spec.storePath.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const auto text = [](hid_t object, const char* name) {
    const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    std::string v(H5Tget_size(t), '\0');
    H5Aread(a, t, v.data());
    H5Tclose(t);
    H5Aclose(a);
    return std::string(v.c_str());
  };
  for (const RecordField& field : recordFields()) {
    const hid_t d = H5Dopen2(file, field.path, H5P_DEFAULT);
    ASSERT_GE(d, 0) << field.path;
    EXPECT_EQ(text(d, "units"), field.units) << field.path;
    EXPECT_EQ(text(d, "description"), field.description) << field.path;
    H5Dclose(d);
  }
  const hid_t d = H5Dopen2(file, "/tests/nu", H5P_DEFAULT);
  EXPECT_EQ(text(d, "units"), "cycles");
  EXPECT_EQ(text(d, "description"), "criterion (a) delta_N <= delta_f: N_U when met, cycles run when censored");
  H5Dclose(d);
  const hid_t c = H5Dopen2(file, "/tasks/checksum", H5P_DEFAULT);
  EXPECT_EQ(text(c, "datasets"),
            "/tasks/status,/tasks/reason,/tasks/wall_seconds,/tasks/steps,/tasks/tests_run,/tasks/parameters,"
            "/sample/particles,/sample/scale_factor,/sample/cloud_edge,/sample/target_percent_finer,"
            "/sample/percent_finer_mass,/sample/percent_finer_number,/sample/d10_mass,/sample/d30_mass,"
            "/sample/d50_mass,/sample/d60_mass,/sample/cu_mass,/sample/cc_mass,/sample/fines_mass,/sample/d10_number,"
            "/sample/d30_number,/sample/d50_number,/sample/d60_number,/sample/cu_number,/sample/cc_number,"
            "/sample/fines_number,/sample/repair_flags,/sample/repairs_clamped_below,/sample/repairs_clamped_above,"
            "/sample/repairs_raised,/consolidation/void_ratio,/consolidation/pressure,"
            "/consolidation/friction_at_target_deg,/consolidation/void_ratio_initial,/consolidation/unbalanced,"
            "/consolidation/friction_steps,/consolidation/re_servoed,/consolidation/steps,/consolidation/coordination,"
            "/consolidation/void_ratio_before,/consolidation/pressure_before,/consolidation/coordination_before,"
            "/consolidation/as_is,/tests/amplitude,/tests/frequency,/tests/density,/tests/nu,/tests/nu_met,"
            "/tests/nu_p,/tests/nu_p_met,/tests/nu_strain,/tests/nu_strain_met,/tests/outcome,/tests/control,"
            "/tests/csr,/tests/csa,/tests/p0,/tests/void_ratio,/tests/inertial_number,/tests/inertial_number_max,"
            "/tests/volume_drift,/tests/steps,/tests/wall_seconds,/tests/stop_reason,/tests/cycles_run,"
            "/tests/warnings,/tests/failure,/tests/warning,/cycles/q_max,/cycles/q_min,/cycles/p_at_qmax,"
            "/cycles/p_at_qmin,/cycles/p_end,/cycles/strain_max,/cycles/strain_min,/cycles/delta");
  H5Dclose(c);
  H5Fclose(file);
}

// A checkpoint keeps the whole record, also what the store keeps only in part (every warning, the stop
// reason's text, the repair lists) or not at all (the history, whether a restabilisation settled).
TEST(Checkpoint, ARecordRoundTripsWholeThroughTheTable) {
  Fixture f;
  RealizationResult a = test::fakeResult(f.spec, f.plan.tasks[7].key, test::FakeConfig{});
  ASSERT_EQ(a.tests.size(), 2u);
  a.failure = "a reason";
  a.parameters = {1.5, -2.25};
  a.repairs = {{0, 3}, {19}, {4, 5, 6}};
  a.consolidation.settled = false;
  a.consolidation.asIs = true;
  a.consolidation.frictionSteps = 7;
  a.steps = (1ull << 52) + 3;
  a.tests[0].result.stopReason = "a stop the store codes as other";
  a.tests[0].result.warnings = {"first", "second"};
  a.tests[0].result.history = {{0.5, 1e-3, 2e3, 1e5, 4.5}, {1.0, -1e-3, -2e3, 9e4, 4.25}};
  a.tests[1].result.control = CyclicControl::Stress;
  a.tests[1].result.byStrain = {true, 3.75};
  a.tests[1].failure = "diverged";
  std::stringstream bytes;
  saveResult(bytes, a);
  const RealizationResult b = loadResult(bytes);
  expectSameResult(a, b);
  EXPECT_EQ(b.parameters, a.parameters);
  EXPECT_FALSE(b.consolidation.settled);
  EXPECT_EQ(b.tests[0].result.history.size(), 2u);
  EXPECT_TRUE(same(b.tests[0].result.history[1].coordination, 4.25));
  EXPECT_EQ(b.tests[1].result.control, CyclicControl::Stress);
  EXPECT_TRUE(b.tests[1].result.byStrain.met);
  EXPECT_TRUE(same(b.tests[1].result.byStrain.cycles, 3.75));
  std::ostringstream again;
  saveResult(again, b);
  EXPECT_EQ(again.str(), bytes.str());
}

TEST(Checkpoint, AtomicRoundTripGuardedByItsHeader) {
  test::TempDir dir;
  const std::string path = dir.file("task-3.bin");
  const CheckpointHeader h{campaignFingerprint("campaign text"), 3, "0.1.0 abc"};
  EXPECT_FALSE(readCheckpoint(path, h).found);
  std::string payload(100000, '\0');
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(i * 7);
  writeCheckpoint(path, h, payload);
  CheckpointRead r = readCheckpoint(path, h);
  ASSERT_TRUE(r.valid) << r.problem;
  EXPECT_EQ(r.payload, payload);
  // No temporary left behind; another task, campaign or producer is refused.
  EXPECT_EQ(test::snapshot(dir.path()).size(), 1u);
  EXPECT_FALSE(readCheckpoint(path, {h.campaign, 4, h.producer}).valid);
  EXPECT_FALSE(readCheckpoint(path, {h.campaign + 1, 3, h.producer}).valid);
  EXPECT_FALSE(readCheckpoint(path, {h.campaign, 3, "0.2.0 def"}).valid);
  // A flipped byte or a truncation is caught.
  std::string bytes = test::readText(path);
  bytes[bytes.size() - 10] ^= 1;
  dir.write("task-3.bin", bytes);
  r = readCheckpoint(path, h);
  EXPECT_TRUE(r.found);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.problem, "checksum mismatch");
  dir.write("task-3.bin", bytes.substr(0, 30));
  EXPECT_FALSE(readCheckpoint(path, h).valid);
  removeCheckpoint(path);
  EXPECT_FALSE(test::fs::exists(path));
  EXPECT_TRUE(removeDirectoryIfEmpty(dir.path().string()));
}

// A run whose mpirun was just killed holds the lock for a moment: a resume waits for it (bounded); a
// holder that stays is named, with when to retry.
TEST(StoreRunLock, WaitsForAHolderThatEndsAndNamesOneThatStays) {
  test::TempDir dir;
  const std::string store = dir.file("s.h5");
  const auto holder = [&](int seconds) {
    int ready[2];
    EXPECT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const StoreRunLock lock(store, 0);
      char c = 1;
      if (::write(ready[1], &c, 1) != 1) ::_exit(1);
      ::sleep(static_cast<unsigned>(seconds));
      ::_exit(0);
    }
    char c = 0;
    EXPECT_EQ(::read(ready[0], &c, 1), 1);
    ::close(ready[0]);
    ::close(ready[1]);
    return pid;
  };
  const pid_t ending = holder(1);
  const auto t0 = std::chrono::steady_clock::now();
  { const StoreRunLock lock(store); }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(waited, 0.5);
  EXPECT_LT(waited, StoreRunLock::kWaitSeconds);
  ::waitpid(ending, nullptr, 0);

  const pid_t staying = holder(60);
  try {
    const StoreRunLock lock(store, 0.3);
    ADD_FAILURE() << "a second run took the lock";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.exitCode(), 2);
    EXPECT_NE(m.find("another run holds this store"), std::string::npos) << m;
    EXPECT_NE(m.find("pid " + std::to_string(staying) + " on "), std::string::npos) << m;
    EXPECT_NE(m.find("retry in a minute"), std::string::npos) << m;
  }
  ::kill(staying, SIGKILL);
  ::waitpid(staying, nullptr, 0);
}

}  // namespace
}  // namespace sgf
