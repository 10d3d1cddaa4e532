// The study of a seismic file end to end on a coarse model and a 6 s record (analysis/seismic/
// SeismicStudy): the task list, a member with δ_f = 1 giving DEL_norm = 1 and the non-degrading peak
// exactly, the reduction and the files; a result survives encode/decode bit for bit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "SeismicConfig.h"
#include "SeismicStudy.h"

namespace sgf {
namespace {

namespace fs = std::filesystem;

TEST(SeismicStudy, SmallCaseEndToEnd) {
  const fs::path dir = fs::temp_directory_path() / ("sgf-seismic-study-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ens.csv") << "cov,realization,ks,s1,delta_f,theta_csa0.2\n"
                                    "0.05,0,0.29,1.05,1,1.0\n"      // δ_f = 1: never degrades
                                    "0.05,1,0.29,1.05,0.05,1.5\n";
  std::ofstream(dir / "s.yaml") << "schema: 1\nseismic: {name: tiny, output: out}\n"
                                   "structure: {element_length_embedded_m: 3, element_length_m: 8}\n"
                                   "degradation: {ensemble: ens.csv}\n"
                                   "events:\n  - {name: quake, synthetic: short, duration_s: 6, rise_time_s: 1, "
                                   "strong_end_s: 4, dt_s: 0.01, seed: 3}\n"
                                   "outputs: {plots: false}\n";
  SeismicLoadOptions lo;
  lo.turbineDirs = builtinTurbineDirs();
  const SeismicCase c(loadSeismicConfig((dir / "s.yaml").string(), lo));
  ASSERT_EQ(c.tasks.size(), 4u);  // non-degrading, baseline, two members
  EXPECT_EQ(c.motions[0].samples(), 601u);
  EXPECT_DOUBLE_EQ(c.baseline.deltaF, (1 + 0.05) / 2);
  std::vector<TaskOutcome> out;
  for (const SeismicTask& t : c.tasks) {
    out.push_back(runTask(c, t));
    ASSERT_TRUE(out.back().ok) << c.label(t) << ": " << out.back().failure;
  }
  const EventReduction r = reduceEvent(c, 0, out);
  ASSERT_TRUE(r.referenceOk && r.baselineOk);
  ASSERT_EQ(r.delNormValues.size(), 2u);
  EXPECT_EQ(r.delNormValues[0], 1.0);  // δ ≡ 1: the non-degrading run exactly
  EXPECT_EQ(out[2].result.peakMoment, out[0].result.peakMoment);
  EXPECT_LT(out[3].result.minDelta, 1.0);
  EXPECT_EQ(r.peak.n, 2u);
  EXPECT_NEAR(r.peak.mean, 0.5 * (out[2].result.peakMoment + out[3].result.peakMoment), 1e-6);
  // The median band of two values is their mean; the 5 % band lies between them.
  for (std::size_t j = 0; j < r.elevations.size(); ++j) {
    const double a = out[2].result.envelope[j], b = out[3].result.envelope[j];
    EXPECT_NEAR(r.bands[1][j], 0.5 * (a + b), 1e-9 * std::max(1.0, a));
    EXPECT_GE(r.bands[0][j], std::min(a, b) - 1e-9);
  }
  const std::string table = summaryTable(c, {r});
  EXPECT_NE(table.find("non-degrading"), std::string::npos);
  EXPECT_NE(table.find("2 of 2 realizations done"), std::string::npos) << table;
  std::string message;
  const std::vector<std::string> files = writeSeismicOutputs(c, out, {r}, c.spec.outputDir, message);
  for (const char* f : {"runs.csv", "summary.txt", "quake/envelopes.csv", "quake/springs.csv",
                        "quake/histories/nondegrading.csv", "quake/histories/r1-cycles.csv"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(c.spec.outputDir) / f)) << f;
  std::ifstream runs(fs::path(c.spec.outputDir) / "runs.csv");
  std::string line;
  int lines = 0;
  while (std::getline(runs, line)) ++lines;
  EXPECT_EQ(lines, 5);

  const SeismicSimulationResult& x = out[3].result;
  const SeismicSimulationResult y = decodeResult(encodeResult(x));
  EXPECT_EQ(y.envelope, x.envelope);
  EXPECT_EQ(y.peakHistory, x.peakHistory);
  EXPECT_EQ(y.del, x.del);
  EXPECT_EQ(y.springDelta, x.springDelta);
  ASSERT_EQ(y.cycles.size(), x.cycles.size());
  EXPECT_EQ(y.cycles.back().range, x.cycles.back().range);
  EXPECT_EQ(y.iterations, x.iterations);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sgf
