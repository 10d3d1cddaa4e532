// The stop contract (README, "The command line") with sgf-mc-fake: SIGTERM and SIGINT end a run with
// code 3 and one line naming the exact command to resume with, and that command finishes the store of
// an uninterrupted run; a killed mpirun takes its ranks along at once and a resume started right away
// runs; a kill during a checkpoint's write, a second kill during a resume and a full disk all end, after
// a resume, in the uninterrupted store; a complete store in a read-only folder is a no-op; a failing
// `analyze` leaves nothing behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "FarmTestSupport.h"

namespace sgf {
namespace {

using Clock = std::chrono::steady_clock;
using test::fs::exists;

const std::string kEnv = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1";
// Tasks of about 0.2 s each, so that a signal lands mid-run.
const std::string kArgs = "fake.yaml --output fake.h5 --fake-steps 10000 --slice-steps 100 --fake-step-us 50 --cost-spread";
const std::string kLauncher = std::string(SGF_MPIEXEC) + " -n 2 --oversubscribe --mca mpi_yield_when_idle 1";

const std::string& reference() {
  static test::TempDir dir;
  static const std::string path = [] {
    dir.write("fake.yaml", test::fakeCampaign());
    const test::RunResult r = test::runFake(dir.path(), 2, kArgs);
    if (r.code != 0) throw std::runtime_error("reference run failed: " + r.err);
    return dir.file("fake.h5");
  }();
  return path;
}

// A command started in the background with `exec`, so that its pid is the command's (mpiexec or the
// binary): the tests signal only what they started.
class Background {
 public:
  Background(const test::fs::path& cwd, const std::string& command) : cwd_(cwd) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string c = "cd " + test::quote(cwd.string()) + " && exec env " + kEnv + " " + command + " > " +
                            test::quote(cwd.string() + ".bg.out") + " 2> " + test::quote(cwd.string() + ".bg.err") +
                            " < /dev/null";
      ::execl("/bin/sh", "sh", "-c", c.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0 && code_ == kRunning) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  pid_t pid() const { return pid_; }
  void signal(int s) const { ::kill(pid_, s); }
  /// The exit code (-signal when a signal ended it); waits at most `seconds`.
  int wait(double seconds = 120) {
    const auto t0 = Clock::now();
    while (code_ == kRunning && std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_)
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return code_;
  }
  std::string err() const { return test::readText(cwd_.string() + ".bg.err"); }

 private:
  static constexpr int kRunning = 1000;
  test::fs::path cwd_;
  pid_t pid_ = -1;
  int code_ = kRunning;
};

struct FakeRun {
  test::TempDir dir;
  FakeRun() { dir.write("fake.yaml", test::fakeCampaign()); }
  std::string store() const { return dir.file("fake.h5"); }
  /// Waits until the store exists and `seconds` more have passed (the run is under way).
  void whenRunning(double seconds) const {
    for (int i = 0; i < 400 && !exists(store()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  }
  test::RunResult go(int ranks, const std::string& env = "") const { return test::runFake(dir.path(), ranks, kArgs, env); }
};

// The command between the backticks of "resume with `...`".
std::string resumeCommandIn(const std::string& err) {
  const auto at = err.find("resume with `");
  if (at == std::string::npos) return "";
  const auto begin = at + 13, end = err.find('`', begin);
  return end == std::string::npos ? "" : err.substr(begin, end - begin);
}

bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const auto paren = line.rfind(')');
  return paren == std::string::npos || line.size() < paren + 3 || line[paren + 2] == 'Z';
}

std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : test::fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto paren = line.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(line.substr(paren + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

// `command` under a file-size limit of `kb` KiB, where a write past it fails with EFBIG (SIGXFSZ
// ignored) as one on a full disk fails with ENOSPC; its stderr and stdout go through a pipe, which the
// limit does not touch.
std::string withFileSizeLimit(const std::string& kb, const std::string& command) {
  return "bash -c " + test::quote("set -o pipefail; (ulimit -f " + kb + " && trap '' XFSZ && exec " + command +
                                  ") 2>&1 | cat >&2");
}

void expectTheResumedStoreIsTheReference(const FakeRun& run, const std::string& err) {
  const std::string command = resumeCommandIn(err);
  ASSERT_FALSE(command.empty()) << err;
  const test::RunResult resumed = test::runCaptured(run.dir.path(), "env " + kEnv + " " + command);
  ASSERT_EQ(resumed.code, 0) << command << "\n" << resumed.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "") << command;
  EXPECT_FALSE(exists(run.store() + ".checkpoints"));
}

TEST(Stop, SigtermAndSigintEndARunWithCode3AndTheExactResumeCommand) {
  for (const int s : {SIGTERM, SIGINT}) {
    FakeRun run;
    Background job(run.dir.path(), test::quote(SGF_FAKE_BINARY) + " " + kArgs);
    run.whenRunning(0.5);
    job.signal(s);
    const auto t0 = Clock::now();
    ASSERT_EQ(job.wait(), 3) << job.err();
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
    const std::string name = s == SIGTERM ? "SIGTERM" : "SIGINT";
    EXPECT_NE(job.err().find("sgf-mc: interrupted by " + name + ", resume with `" + std::string(SGF_FAKE_BINARY) + " " +
                             kArgs + "` ("),
              std::string::npos)
        << job.err();
    EXPECT_GT(test::countOf(StoreReader(run.store()).statuses(), TaskStatus::Pending), 0u);
    expectTheResumedStoreIsTheReference(run, job.err());
  }
}

// mpirun turns SIGTERM and SIGINT into SIGTERM to every rank and exits 1 itself (Open MPI's rule); the
// ranks still stop cleanly and print the line, with mpirun's own command line to resume with.
TEST(Stop, SigtermToMpirunStopsEveryRankCleanly) {
  FakeRun run;
  Background job(run.dir.path(), kLauncher + " " + test::quote(SGF_FAKE_BINARY) + " " + kArgs);
  run.whenRunning(0.5);
  job.signal(SIGTERM);
  EXPECT_NE(job.wait(), 0);
  EXPECT_NE(job.err().find("sgf-mc: interrupted by SIGTERM, resume with `" + kLauncher + " "), std::string::npos)
      << job.err();
  expectTheResumedStoreIsTheReference(run, job.err());
}

TEST(Stop, AKilledMpirunTakesItsRanksAlongAndAnImmediateResumeRuns) {
  FakeRun run;
  Background job(run.dir.path(), kLauncher + " " + test::quote(SGF_FAKE_BINARY) + " " + kArgs);
  run.whenRunning(0.5);
  const std::vector<pid_t> ranks = childrenOf(job.pid());
  ASSERT_EQ(ranks.size(), 2u);
  job.signal(SIGKILL);
  job.wait();
  const auto t0 = Clock::now();
  double lived = 0;
  for (bool all = false; !all && lived < 10;) {
    all = true;
    for (pid_t p : ranks) all = all && gone(p);
    lived = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!all) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Without a watchdog Open MPI's ranks lived on for 0.6-1.1 s.
  EXPECT_LT(lived, 0.5) << "the ranks outlived their mpirun";
  // At once, as a retry loop or a requeue on the same node would.
  const test::RunResult resumed = run.go(2);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "");
}

// The real DEM task: a consolidation is one unsplittable slice of the farm, so it polls the interrupt
// itself; SIGTERM ends it within a slice, and the task, half-way through a stage, is not checkpointed.
TEST(Stop, SigtermDuringAConsolidationTakesEffectWithinASlice) {
  test::TempDir dir;
  dir.write("dem.yaml",
            "schema: 1\ncampaign: {name: dem, seed: 3}\nmaterial: {file: ottawa_f65}\n"
            "sample: {cov: [0], realizations: 1, particles: 1500}\ncontact: {file: ottawa_f65_leap}\n"
            "consolidation: {sigma0_kPa: 100, e0: 0.608}\ntest: {csa_percent: [0.2], max_cycles: 2}\n"
            "checkpoint: {interval_s: 0}\n");
  Background job(dir.path(), test::quote(SGF_MC_BINARY) + " dem.yaml --output dem.h5");
  for (int i = 0; i < 400 && !exists(dir.file("dem.h5")); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  job.signal(SIGTERM);
  const auto t0 = Clock::now();
  ASSERT_EQ(job.wait(), 3) << job.err();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0) << job.err();
  EXPECT_NE(job.err().find("interrupted by SIGTERM, resume with `"), std::string::npos) << job.err();
  EXPECT_EQ(StoreReader(dir.file("dem.h5")).statuses().at(0), TaskStatus::Pending);
  EXPECT_FALSE(exists(dir.file("dem.h5.checkpoints/task-0.bin")));
}

TEST(Stop, AKillDuringACheckpointsWriteResumesToTheUninterruptedStore) {
  for (const int ranks : {1, 2}) {
    FakeRun run;
    const test::RunResult killed = run.go(ranks, "SGF_TEST_KILL_MID_TASK=1000 SGF_TEST_KILL_DURING_CHECKPOINT=1");
    ASSERT_NE(killed.code, 0) << "the injected kill did not happen: " << killed.err;
    bool temporary = false;
    for (const auto& e : test::fs::directory_iterator(run.store() + ".checkpoints"))
      temporary = temporary || e.path().filename().string().find(".tmp-") != std::string::npos;
    EXPECT_TRUE(temporary) << "no half-written checkpoint";
    const test::RunResult resumed = run.go(ranks);
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(test::storeDifferences(reference(), run.store()), "") << ranks << " ranks";
    EXPECT_FALSE(exists(run.store() + ".checkpoints")) << "the half-written checkpoint was left behind";
  }
}

TEST(Stop, ASecondKillDuringTheResumeResumesToTheUninterruptedStore) {
  FakeRun run;
  ASSERT_NE(run.go(2, "SGF_TEST_KILL_AFTER_TASKS=3").code, 0);
  const test::RunResult second = run.go(2, "SGF_TEST_KILL_MID_TASK=1000");
  ASSERT_NE(second.code, 0) << "the second kill did not happen: " << second.err;
  EXPECT_NE(second.err.find("resumed:"), std::string::npos) << second.err;
  const test::RunResult third = run.go(1);
  ASSERT_EQ(third.code, 0) << third.err;
  EXPECT_NE(third.err.find("resumes from its checkpoint"), std::string::npos) << third.err;
  EXPECT_EQ(test::storeDifferences(reference(), run.store()), "");
}

// A full disk. The store is written at its full size when it is created, so the disk fills during a
// resume: its checkpoints cannot be written (a tmpfs filled to its last page), or its task rows (a
// file-size limit below the store's size). The run fails with one line, and a resume with room ends
// in the uninterrupted store.
struct FullDisk {
  std::string campaign = [] {
    std::string c = test::fakeCampaign();
    return c.replace(c.find("interval_s: 0}"), 14, "interval_s: 0.02}");
  }();
  test::TempDir plain, dir;
  std::string command = test::quote(SGF_FAKE_BINARY) + " " + kArgs;
  // The uninterrupted store, and a store at `where` that a kill left with 10 tasks to run.
  void prepare(const test::fs::path& where) {
    plain.write("fake.yaml", campaign);
    ASSERT_EQ(test::runFake(plain.path(), 2, kArgs).code, 0);
    std::ofstream(where / "fake.yaml") << campaign;
    ASSERT_NE(test::runCaptured(where, "env SGF_TEST_KILL_AFTER_TASKS=2 " + kEnv + " " + command).code, 0);
  }
  // The first line of sgf-mc's own after the run's header names the failure (Open MPI's I/O layer
  // may print one of its own before it: "mca_fbtl_posix_pwritev: error in (p)write(v)").
  void expectTheFailureLine(const std::string& err, const std::string& cause) const {
    std::istringstream lines(err);
    std::string line;
    while (std::getline(lines, line) && (!line.starts_with("sgf-mc: ") || line.starts_with("sgf-mc: campaign fake: "))) {
    }
    EXPECT_TRUE(line.starts_with("sgf-mc: rank 0: ")) << err;
    EXPECT_NE(err.find(cause), std::string::npos) << err;
    EXPECT_NE(line.find("rerun the same command to resume"), std::string::npos) << err;
  }
  void expectAResumeWithRoomEndsInTheUninterruptedStore(const test::fs::path& where) const {
    const test::RunResult resumed = test::runCaptured(where, "env " + kEnv + " " + command);
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(test::storeDifferences(plain.file("fake.h5"), (where / "fake.h5").string()), "");
    EXPECT_FALSE(exists(where / "fake.h5.checkpoints"));
  }
};

// A tmpfs of `size` at `at` for one test (root only), unmounted at its end.
struct Tmpfs {
  std::string at;
  bool mounted = false;
  Tmpfs(std::string where, const std::string& size) : at(std::move(where)) {
    test::fs::create_directories(at);
    mounted = ::geteuid() == 0 && ::mount("tmpfs", at.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(at.c_str(), MNT_DETACH);
  }
};

TEST(Stop, AFullTmpfsFailsCleanlyAndTheResumeEndsInTheUninterruptedStore) {
  FullDisk disk;
  const Tmpfs tmpfs(disk.dir.file("disk"), "16m");
  if (!tmpfs.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (root only); the file-size limit test stands in";
  const std::string& mount = tmpfs.at;
  disk.prepare(mount);
  struct statvfs v {};
  ASSERT_EQ(::statvfs(mount.c_str(), &v), 0);
  const std::string used = std::to_string((v.f_blocks - v.f_bfree) * v.f_frsize / 1024) + "k";
  ASSERT_EQ(::mount("tmpfs", mount.c_str(), "tmpfs", MS_REMOUNT, ("size=" + used).c_str()), 0) << used;
  const test::RunResult full = test::runCaptured(mount, "env " + kEnv + " " + disk.command);
  EXPECT_EQ(full.code, 1) << full.err;
  disk.expectTheFailureLine(full.err, "No space left on device");
  ASSERT_EQ(::mount("tmpfs", mount.c_str(), "tmpfs", MS_REMOUNT, "size=16m"), 0);
  disk.expectAResumeWithRoomEndsInTheUninterruptedStore(mount);
}

// A disk too full for the new store itself: one line with the system's reason, exit 1, and no store,
// no half-built file and no crash (HDF5 1.10 segfaulted at MPI_Finalize on a store it failed to flush).
TEST(Stop, ADiskTooFullForTheNewStoreFailsWithOneLineAndLeavesNoStore) {
  test::TempDir dir;
  const Tmpfs tmpfs(dir.file("disk"), "16k");
  if (!tmpfs.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (root only)";
  const std::string& mount = tmpfs.at;
  std::ofstream(test::fs::path(mount) / "fake.yaml") << test::fakeCampaign();
  const test::RunResult full =
      test::runCaptured(mount, "env " + kEnv + " " + test::quote(SGF_FAKE_BINARY) + " " + kArgs);
  EXPECT_EQ(full.code, 1) << full.err;
  EXPECT_NE(full.err.find("cannot create the store"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("No space left on device"), std::string::npos) << full.err;
  EXPECT_EQ(full.err.find("Segmentation"), std::string::npos) << full.err;
  EXPECT_FALSE(test::fs::exists(test::fs::path(mount) / "fake.h5"));
  EXPECT_FALSE(test::fs::exists(test::fs::path(mount) / "fake.h5.creating"));
}

// The limit is set on the running process once MPI is up (MPI_Init itself creates files larger
// than it), with SIGXFSZ ignored so that a write past it fails with EFBIG as one on a full disk fails.
TEST(Stop, AWriteLimitFailsCleanlyAndTheResumeEndsInTheUninterruptedStore) {
  FullDisk disk;
  disk.prepare(disk.dir.path());
  const std::string store = disk.dir.file("fake.h5");
  Background job(disk.dir.path(), "sh -c " + test::quote("trap '' XFSZ && exec " + disk.command));
  for (int i = 0; i < 2000 && job.err().find("sgf-mc: campaign fake: ") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const rlim_t half = static_cast<rlim_t>(test::fs::file_size(store) / 2);
  const struct rlimit limit {half, half};
  ASSERT_EQ(::prlimit(job.pid(), RLIMIT_FSIZE, &limit, nullptr), 0);
  EXPECT_EQ(job.wait(), 1) << job.err();
  disk.expectTheFailureLine(job.err(), "File too large");
  disk.expectAResumeWithRoomEndsInTheUninterruptedStore(disk.dir.path());
}

// Root writes into a read-only folder all the same: then the run is made by nobody.
std::string asAnotherUser(const test::TempDir& dir) {
  if (::geteuid() != 0) return "";
  if (std::system("command -v setpriv > /dev/null") != 0) return "-";
  test::fs::permissions(dir.path(), test::fs::perms::owner_all | test::fs::perms::group_read |
                                        test::fs::perms::group_exec | test::fs::perms::others_read |
                                        test::fs::perms::others_exec);
  return "setpriv --reuid=65534 --regid=65534 --clear-groups ";
}

TEST(Stop, ACompleteStoreInAReadOnlyFolderIsANoOp) {
  FakeRun run;
  const std::string user = asAnotherUser(run.dir);
  if (user == "-") {
    GTEST_SKIP() << "root without setpriv cannot try a read-only folder";
  }
  ASSERT_EQ(run.go(2).code, 0);
  test::fs::permissions(run.dir.path(), test::fs::perms::owner_write | test::fs::perms::group_write |
                                            test::fs::perms::others_write,
                        test::fs::perm_options::remove);
  const auto before = test::snapshot(run.dir.path());
  const test::RunResult again = test::runCaptured(run.dir.path(), user + "env " + kEnv + " " +
                                                                      test::quote(SGF_FAKE_BINARY) + " " + kArgs);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("0 to run"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("complete: 12 done"), std::string::npos) << again.err;
  EXPECT_EQ(test::snapshot(run.dir.path()), before);
}

TEST(Stop, AFailingAnalyzeLeavesNothingBehind) {
  FakeRun run;
  ASSERT_EQ(run.go(2).code, 0);
  const std::string analyze = "env " + kEnv + " " + test::quote(SGF_MC_BINARY) + " analyze fake.h5 --no-store --quiet --out ";
  // The same analysis can be written: what fails below is the write.
  const test::RunResult fine = test::runCaptured(run.dir.path(), analyze + "fine/report");
  ASSERT_EQ(fine.code, 0) << fine.err;
  ASSERT_TRUE(exists(run.dir.file("fine/report/report.md")));
  test::fs::create_directories(run.dir.file("existing"));
  const auto before = test::snapshot(run.dir.path());
  for (const std::string out : {"new/report", "existing"}) {
    const test::RunResult r = test::runCaptured(run.dir.path(), withFileSizeLimit("0", analyze + out));
    EXPECT_EQ(r.code, 1) << out << ": " << r.err;
    EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
    EXPECT_EQ(test::snapshot(run.dir.path()), before) << out;
  }
}

}  // namespace
}  // namespace sgf
