// --quiet and --verbose through the binaries: on `check`, on the run verb (a finished store's no-op
// rerun with sgf-mc, a run with failures on 2 ranks with sgf-mc-fake), and the first-line contract
// of a failure under --quiet.
#include <gtest/gtest.h>

#include <algorithm>

#include "FarmTestSupport.h"

namespace sgf {
namespace {

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

test::RunResult mc(const test::TempDir& dir, const std::string& args) {
  return test::runFake(dir.path(), 0, args, "", SGF_MC_BINARY);
}

TEST(LogLevels, CheckIsSilentOnStderrAndVerboseAddsTheBuildLine) {
  test::TempDir dir;
  dir.write("fake.yaml", test::fakeCampaign());
  const test::RunResult plain = mc(dir, "check fake.yaml");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  ASSERT_NE(plain.out, "");
  const test::RunResult verbose = mc(dir, "check fake.yaml --verbose");
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_EQ(verbose.out, plain.out);  // stdout is not the logger's
  EXPECT_EQ(firstLine(verbose.err).rfind("sgf-mc: sgf-mc ", 0), 0u) << verbose.err;
  EXPECT_NE(verbose.err.find(" (git "), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find(", verb check\n"), std::string::npos) << verbose.err;
  // Before the verb too.
  const test::RunResult before = mc(dir, "--verbose check fake.yaml");
  EXPECT_EQ(before.code, 0) << before.err;
  EXPECT_EQ(before.err, verbose.err);
  const test::RunResult quiet = mc(dir, "check --quiet fake.yaml");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.out, plain.out);
  EXPECT_EQ(quiet.err, "");
}

TEST(LogLevels, TheRunVerbsLinesAreInfoAndQuietDropsThem) {
  test::TempDir dir;
  dir.write("fake.yaml", test::fakeCampaign());
  const test::RunResult made = test::runFake(dir.path(), 0, "fake.yaml --output fake.h5 --fake-steps 50");
  ASSERT_EQ(made.code, 0) << made.err;
  // The finished store's rerun by sgf-mc itself: two info lines.
  const test::RunResult plain = mc(dir, "fake.yaml --output fake.h5 --no-summary");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(plain.err,
            "sgf-mc: campaign fake: 12 tasks; store fake.h5 (resumed: 12 done, 0 failed, 0 to run)\n"
            "sgf-mc: campaign fake complete: 12 done, 0 failed (store fake.h5)\n");
  const test::RunResult quiet = mc(dir, "fake.yaml --output fake.h5 --no-summary --quiet");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, plain.out);
  const test::RunResult verbose = mc(dir, "--verbose fake.yaml --output fake.h5 --no-summary");
  EXPECT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_NE(verbose.err.find(", verb run\n" + plain.err), std::string::npos) << verbose.err;
  EXPECT_EQ(mc(dir, "fake.yaml --output fake.h5 --quiet --verbose").code, 2);
}

TEST(LogLevels, OnTwoRanksQuietKeepsOnlyTheFailuresAndDefaultKeepsRankZerosLines) {
  const std::string args = "fake.yaml --output fake.h5 --fake-steps 50 --fake-throw 2 --progress-interval 0";
  test::TempDir a, b;
  a.write("fake.yaml", test::fakeCampaign());
  b.write("fake.yaml", test::fakeCampaign());
  const test::RunResult plain = test::runFake(a.path(), 2, args);
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(firstLine(plain.err), "sgf-mc: campaign fake: 12 tasks (24 tests) on 2 ranks; store fake.h5");
  EXPECT_NE(plain.err.find("\nsgf-mc: task 2 (cov 0, realization 2) failed: fake blow-up"), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find("\nsgf-mc: 11/12 done, 1 failed"), std::string::npos) << plain.err;  // progress: info
  EXPECT_NE(plain.err.find("\nsgf-mc: campaign fake complete: 11 done, 1 failed"), std::string::npos) << plain.err;
  const test::RunResult quiet = test::runFake(b.path(), 2, args + " --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "sgf-mc: task 2 (cov 0, realization 2) failed: fake blow-up: kinetic energy not finite at step 25\n");
  EXPECT_EQ(quiet.out, plain.out);
  EXPECT_EQ(test::storeDifferences(a.file("fake.h5"), b.file("fake.h5")), "");
}

TEST(LogLevels, AFailureIsTheFirstLineUnderQuiet) {
  test::TempDir dir;
  const test::RunResult r = mc(dir, "status --quiet missing.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("sgf-mc: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("missing.h5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sgf
