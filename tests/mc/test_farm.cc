// The farm end to end with fake tasks (sgf-mc-fake under mpiexec): the store is bit-identical for
// 1, 2 and 3 ranks; a kill -9 at every injection point followed by a resume ends with the store of an
// uninterrupted run; failures are recorded with their reasons; a store of another campaign is refused;
// SIGUSR1 checkpoints and exits cleanly; `sgf-mc status` reports it all.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "FarmTestSupport.h"

namespace sgf {
namespace {

using test::fs::exists;

// Tasks that take a little time (so that ranks overlap and kills land mid-run).
const std::string kArgs = "fake.yaml --output fake.h5 --fake-steps 1000 --slice-steps 100 --fake-step-us 20 --cost-spread";

// The uninterrupted reference store, made once on 1 rank.
const std::string& reference() { return test::referenceStore(kArgs); }

struct FakeRun {
  test::TempDir dir;
  FakeRun() { dir.write("fake.yaml", test::fakeCampaign()); }
  std::string store() const { return dir.file("fake.h5"); }
  test::RunResult go(int ranks, const std::string& env = "", const std::string& extra = "") const {
    return test::runFake(dir.path(), ranks, kArgs + " " + extra, env);
  }
};

TEST(Farm, StoresAreBitIdenticalOnOneTwoAndThreeRanks) {
  for (int ranks : {1, 2, 3}) {
    FakeRun run;
    const test::RunResult r = run.go(ranks);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("complete: 12 done, 0 failed"), std::string::npos) << r.err;
    EXPECT_EQ(test::storeDifferences(reference(), run.store()), "") << ranks << " ranks";
    const StoreReader s(run.store());
    EXPECT_EQ(s.lastRanks(), ranks);
    // The checkpoint folder is gone once the campaign is complete.
    EXPECT_FALSE(exists(run.store() + ".checkpoints"));
  }
}

TEST(Farm, APlainRerunOfACompleteCampaignRunsNothing) {
  FakeRun run;
  ASSERT_EQ(run.go(2).code, 0);
  const auto before = StoreReader(run.store()).raw("/tests/nu");
  const test::RunResult again = run.go(2);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("resumed: 12 done, 0 failed, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "");
}

// expectCheckpoint: the kill comes mid-task after a checkpoint, possibly in the very first task.
void killThenResume(int ranks, const std::string& env, bool expectCheckpoint) {
  FakeRun run;
  const test::RunResult killed = run.go(ranks, env);
  EXPECT_NE(killed.code, 0) << "the injected kill did not happen: " << killed.err;
  ASSERT_TRUE(exists(run.store())) << killed.err;
  {
    const StoreReader partial(run.store());
    const auto status = partial.statuses();
    EXPECT_GT(test::countOf(status, TaskStatus::Pending), 0u) << env;
    if (!expectCheckpoint) {
      EXPECT_LT(test::countOf(status, TaskStatus::Pending), 12u) << env;
    }
  }
  if (expectCheckpoint) {
    bool any = false;
    for (const auto& e : test::fs::directory_iterator(run.store() + ".checkpoints"))
      any = any || e.path().filename().string().starts_with("task-");
    EXPECT_TRUE(any) << "no checkpoint after " << env;
  }
  const test::RunResult resumed = run.go(ranks);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  if (expectCheckpoint) EXPECT_NE(resumed.err.find("resumes from its checkpoint"), std::string::npos) << resumed.err;
  else EXPECT_NE(resumed.err.find("resumed:"), std::string::npos) << resumed.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "") << env << " on " << ranks << " ranks";
  EXPECT_FALSE(exists(run.store() + ".checkpoints"));
}

TEST(Farm, ResumeAfterKillAfterTasksEqualsUninterrupted) {
  killThenResume(1, "SGF_TEST_KILL_AFTER_TASKS=4", false);
  killThenResume(2, "SGF_TEST_KILL_AFTER_TASKS=3", false);
}

TEST(Farm, ResumeAfterKillDuringWriteEqualsUninterrupted) {
  killThenResume(1, "SGF_TEST_KILL_DURING_WRITE=3", false);
  killThenResume(3, "SGF_TEST_KILL_DURING_WRITE=2", false);
}

TEST(Farm, ResumeFromACheckpointAfterKillMidTaskEqualsUninterrupted) {
  killThenResume(1, "SGF_TEST_KILL_MID_TASK=500", true);
  killThenResume(2, "SGF_TEST_KILL_MID_TASK=600", true);
}

TEST(Farm, FailingTasksAreRecordedWithTheirReasonsAndTheCampaignCompletes) {
  FakeRun run;
  const test::RunResult r = run.go(2, "", "--fake-throw 2 --fake-fail 7");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("task 2 (cov 0, realization 2) failed: fake blow-up"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("complete: 10 done, 2 failed"), std::string::npos) << r.err;
  {
    const StoreReader s(run.store());
    const auto status = s.statuses();
    EXPECT_EQ(status[2], TaskStatus::Failed);
    EXPECT_EQ(status[7], TaskStatus::Failed);
    EXPECT_EQ(test::countOf(status, TaskStatus::Done), 10u);
    EXPECT_EQ(s.reasons()[2], "fake blow-up: kinetic energy not finite at step 500");
    EXPECT_EQ(s.reasons()[7], "fake physical failure: e0 out of reach");
    EXPECT_EQ(s.reasons()[3], "");
  }
  // Status lists them.
  const test::RunResult st = test::runFake(run.dir.path(), 0, "status fake.h5", "", SGF_MC_BINARY);
  EXPECT_EQ(st.code, 0) << st.err;
  EXPECT_NE(st.out.find("12 total, 10 done, 2 failed, 0 pending"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("task 2 (cov 0, realization 2): fake blow-up"), std::string::npos) << st.out;
  // A resume leaves failed tasks failed ...
  const test::RunResult again = run.go(2);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("resumed: 10 done, 2 failed, 0 to run"), std::string::npos) << again.err;
  EXPECT_EQ(StoreReader(run.store()).statuses()[2], TaskStatus::Failed);
  // ... unless asked: then they run again (here without the fault) and the store is the reference.
  const test::RunResult retry = run.go(2, "", "--retry-failed");
  EXPECT_EQ(retry.code, 0) << retry.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "");
}

TEST(Farm, AStoreOfAnotherCampaignIsRefusedAndUnchanged) {
  FakeRun run;
  ASSERT_EQ(run.go(1, "SGF_TEST_KILL_AFTER_TASKS=2").code != 0, true);
  run.dir.write("other.yaml", test::fakeCampaign(8));
  const auto before = test::snapshot(run.dir.path());
  const test::RunResult r = test::runFake(run.dir.path(), 2, "other.yaml --output fake.h5");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the store of a different campaign"), std::string::npos) << r.err;
  EXPECT_EQ(test::snapshot(run.dir.path()), before);
}

TEST(Farm, AnUnwritableStorePathFailsClearlyWithoutAStore) {
  FakeRun run;
  run.dir.write("blocker", "a file where a folder should be");
  const auto before = test::snapshot(run.dir.path());
  // Caught by the campaign's validation: exit 2, the folder named.
  const test::RunResult r = test::runFake(run.dir.path(), 2, "fake.yaml --output blocker/fake.h5");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("blocker"), std::string::npos) << r.err;
  EXPECT_EQ(test::snapshot(run.dir.path()), before);
  // A folder that exists but takes no file (procfs, also for root): exit 1, the path named, nothing made.
  const test::RunResult p = test::runFake(run.dir.path(), 2, "fake.yaml --output /proc/sgf-mc-test.h5");
  EXPECT_EQ(p.code, 1) << p.err;
  EXPECT_NE(p.err.find("cannot create the store /proc/sgf-mc-test.h5"), std::string::npos) << p.err;
  EXPECT_FALSE(exists("/proc/sgf-mc-test.h5.checkpoints"));
  EXPECT_EQ(test::snapshot(run.dir.path()), before);
}

TEST(Farm, InterruptCheckpointsExitsCleanlyAndResumes) {
  FakeRun run;
  // A rank's second task raises SIGUSR1 (what the job scripts' time-limit handler forwards). Which rank
  // gets there first depends on the load: rank 0 names the signal if it was its own, else "a signal to
  // another rank".
  const test::RunResult r = run.go(2, "SGF_TEST_INTERRUPT_AFTER_TASKS=2", "--fake-steps 3000");
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(r.err.find("interrupted by SIGUSR1, resume with `") != std::string::npos ||
              r.err.find("interrupted by a signal to another rank, resume with `") != std::string::npos)
      << r.err;
  EXPECT_GT(test::countOf(StoreReader(run.store()).statuses(), TaskStatus::Pending), 0u);
  const test::RunResult resumed = test::runFake(run.dir.path(), 2,
      "fake.yaml --output fake.h5 --fake-steps 3000 --slice-steps 100 --fake-step-us 20 --cost-spread");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  // Its own reference: the same options uninterrupted.
  FakeRun plain;
  ASSERT_EQ(test::runFake(plain.dir.path(), 1,
      "fake.yaml --output fake.h5 --fake-steps 3000 --slice-steps 100 --fake-step-us 20 --cost-spread").code, 0);
  EXPECT_EQ(test::storeDifferences(plain.store(), run.store()), "");
}

TEST(Farm, SigusrToMpiexecInterruptsEveryRank) {
  FakeRun run;
  // mpiexec forwards SIGUSR1 to every rank; each checkpoints its task and the job exits 3.
  const std::string capture = run.dir.path().string() + ".bg";
  const std::string cmd = "cd " + test::quote(run.dir.path().string()) +
      " && (env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + test::quote(SGF_MPIEXEC) +
      " -n 2 --oversubscribe --mca mpi_yield_when_idle 1 " + test::quote(SGF_FAKE_BINARY) +
      " fake.yaml --output fake.h5 --fake-steps 20000 --slice-steps 100 --fake-step-us 50 > " + capture +
      ".out 2> " + capture + ".err & echo $! > " + capture + ".pid; wait $!; echo $? > " + capture + ".rc)";
  std::thread job([&] { std::system(cmd.c_str()); });
  // Wait until the store exists and some work is under way, then signal mpiexec.
  for (int i = 0; i < 200 && !exists(run.store()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const pid_t pid = std::stoi(test::readText(capture + ".pid"));
  ::kill(pid, SIGUSR1);
  job.join();
  const std::string err = test::readText(capture + ".err");
  EXPECT_EQ(std::stoi(test::readText(capture + ".rc")), 3) << err;
  EXPECT_NE(err.find("interrupted by SIGUSR1, resume with `"), std::string::npos) << err;
  bool any = false;
  for (const auto& e : test::fs::directory_iterator(run.store() + ".checkpoints"))
    any = any || e.path().filename().string().starts_with("task-");
  EXPECT_TRUE(any) << "no checkpoint was written";
  for (const char* ext : {".out", ".err", ".pid", ".rc"}) test::fs::remove(capture + ext);
}

TEST(Status, ReportsCountsEtaAndJson) {
  FakeRun run;
  EXPECT_NE(run.go(1, "SGF_TEST_KILL_AFTER_TASKS=5").code, 0);
  const test::RunResult text = test::runFake(run.dir.path(), 0, "status fake.h5", "", SGF_MC_BINARY);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("campaign fake"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("12 total, 5 done, 0 failed, 7 pending"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("ETA: "), std::string::npos) << text.out;
  const test::RunResult json = test::runFake(run.dir.path(), 0, "status fake.h5 --json", "", SGF_MC_BINARY);
  ASSERT_EQ(json.code, 0) << json.err;
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["tasks"]["done"], 5);
  EXPECT_EQ(j["tasks"]["pending"], 7);
  EXPECT_EQ(j["complete"], false);
  EXPECT_TRUE(j["eta_seconds"].is_number());
  EXPECT_EQ(j["campaign"], "fake");
  // Not a store: exit 2 with the path.
  run.dir.write("junk.h5", "junk");
  const test::RunResult bad = test::runFake(run.dir.path(), 0, "status junk.h5", "", SGF_MC_BINARY);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("junk.h5"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace sgf
