// The logger's rule (mc/Log.h): the threshold of --quiet/--verbose, and rank 0 speaking for the job,
// checked on the bytes each rank writes to its stderr. Run alone and under mpiexec -n 2 (then
// SGF_LOG_TEST_RANKS=2 makes sure rank 1's side was seen).
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "Log.h"

namespace sgf {
namespace {

using log::From;
using log::Level;

TEST(LogRule, TheThresholdDropsLowerLevels) {
  EXPECT_FALSE(log::prints(Level::debug, Level::info, 0));
  EXPECT_TRUE(log::prints(Level::info, Level::info, 0));
  EXPECT_TRUE(log::prints(Level::debug, Level::debug, 0));
  EXPECT_FALSE(log::prints(Level::info, Level::warn, 0));  // --quiet
  EXPECT_TRUE(log::prints(Level::warn, Level::warn, 0));
  EXPECT_TRUE(log::prints(Level::error, Level::warn, 0));
}

TEST(LogRule, OtherRanksPrintOnlyWarningsErrorsAndLinesOfTheirOwn) {
  EXPECT_FALSE(log::prints(Level::info, Level::info, 1));
  EXPECT_FALSE(log::prints(Level::debug, Level::debug, 3));
  EXPECT_TRUE(log::prints(Level::warn, Level::info, 1));
  EXPECT_TRUE(log::prints(Level::error, Level::warn, 2));  // a failing worker is heard even with --quiet
  EXPECT_TRUE(log::prints(Level::info, Level::info, 1, From::ThisRank));
  EXPECT_FALSE(log::prints(Level::info, Level::warn, 1, From::ThisRank));  // but not past --quiet
}

// What `f` writes to this process's stderr (file descriptor 2, where the logger's sink writes).
std::string stderrOf(const std::function<void()>& f) {
  std::fflush(stderr);
  char path[] = "/tmp/sgf-log-test-XXXXXX";
  const int fd = ::mkstemp(path);
  const int saved = ::dup(2);
  ::dup2(fd, 2);
  f();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(path);
  return text.str();
}

std::string linesAt(Level threshold, int rank) {
  log::setThreshold(threshold);
  const std::string r = std::to_string(rank);
  const std::string text = stderrOf([&] {
    log::debug("debug {}", rank);
    log::info("info {} {:g}", rank, 0.1 + 0.2);
    log::warn("warning {}", rank);
    log::error("error {}", rank);
    log::sgfmc.write(Level::info, "own line " + r, From::ThisRank);
    constexpr log::Channel analyze{"sgf-mc analyze"};
    analyze.warn("note {}", rank);
  });
  log::setThreshold(Level::info);
  return text;
}

TEST(Log, EachRankWritesWhatTheRuleAllows) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const char* expected = std::getenv("SGF_LOG_TEST_RANKS");
  EXPECT_EQ(size, expected ? std::atoi(expected) : 1);
  const std::string r = std::to_string(rank);
  if (rank == 0) {
    EXPECT_EQ(linesAt(Level::info, 0),
              "sgf-mc: info 0 0.3\nsgf-mc: warning 0\nsgf-mc: error 0\nsgf-mc: own line 0\nsgf-mc analyze: note 0\n");
    EXPECT_EQ(linesAt(Level::warn, 0), "sgf-mc: warning 0\nsgf-mc: error 0\nsgf-mc analyze: note 0\n");
    EXPECT_EQ(linesAt(Level::debug, 0), "sgf-mc: debug 0\nsgf-mc: info 0 0.3\nsgf-mc: warning 0\nsgf-mc: error 0\n"
                                        "sgf-mc: own line 0\nsgf-mc analyze: note 0\n");
  } else {
    EXPECT_EQ(linesAt(Level::info, rank),
              "sgf-mc: warning " + r + "\nsgf-mc: error " + r + "\nsgf-mc: own line " + r + "\nsgf-mc analyze: note " + r + "\n");
    EXPECT_EQ(linesAt(Level::warn, rank), "sgf-mc: warning " + r + "\nsgf-mc: error " + r + "\nsgf-mc analyze: note " + r + "\n");
    EXPECT_EQ(linesAt(Level::debug, rank),
              "sgf-mc: warning " + r + "\nsgf-mc: error " + r + "\nsgf-mc: own line " + r + "\nsgf-mc analyze: note " + r + "\n");
  }
  EXPECT_TRUE(log::enabled(Level::warn));
  EXPECT_EQ(log::enabled(Level::info), rank == 0);
}

}  // namespace
}  // namespace sgf

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int failed = RUN_ALL_TESTS();
  int anyFailed = 0;
  MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return anyFailed;
}
