// The run verb under mpirun at a fixed rank count (2): bad input ends every rank with code 2, one
// message, instead of leaving one rank waiting. (Running campaigns is the farm's to test.)
#include <gtest/gtest.h>

#include "IoTestSupport.h"

namespace sgf {
namespace {

std::string mpirun() {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 " + test::quote(SGF_MPIEXEC) + " -n 2";
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(RunVerbMpi, BadInputEndsEveryRankWithCodeTwo) {
  test::TempDir dir;
  dir.write("campaign.yaml", "schema: 1\ntest: {max_cycle: 10}\n");
  const auto before = test::snapshot(dir.path());
  const test::RunResult r = test::run(dir.path(), "campaign.yaml", mpirun());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(occurrences(r.err, "campaign.yaml:2:8: test.max_cycle: unknown key"), 1u) << r.err;
  EXPECT_NE(r.err.find("did you mean 'max_cycles'?"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("sgf-mc: ", 0), 0u) << "the first line must be ours: " << r.err;
  EXPECT_EQ(test::snapshot(dir.path()), before);
}

}  // namespace
}  // namespace sgf
