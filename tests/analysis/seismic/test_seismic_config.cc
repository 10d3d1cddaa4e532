// io/SeismicConfig: a bad seismic file names the file, the key and the accepted range (BadInput); the
// shipped example and turbine load; the ensemble CSV reader keeps one COV level, skips NaN rows and
// takes the θ of the chosen CSA.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "Error.h"
#include "SeismicConfig.h"

namespace sgf {
namespace {

namespace fs = std::filesystem;

const std::string kSource = SGF_SOURCE_DIR;

SeismicLoadOptions options() {
  SeismicLoadOptions o;
  o.turbineDirs = {kSource + "/analysis/seismic/turbines"};
  return o;
}

// A seismic file in a temporary folder next to a small ensemble.
class SeismicFile : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sgf-seismic-config-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "ens.csv") << "cov,realization,ks,s1,delta_f,theta_csa0.1,theta_csa0.2,nu_csa0.2\n"
                                       "0.05,0,0.29,1.05,0.05,0.8,1.2,5\n"
                                       "0.05,1,nan,1.04,0.05,0.9,1.1,6\n"
                                       "0.1,0,0.30,1.06,0.05,0.7,1.4,4\n"
                                       "0.05,2,0.27,1.01,nan,0.6,0.9,7\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "s.yaml").string(); }
  SeismicSpec parse(const std::string& body) const {
    return parseSeismicConfig(path(), "schema: 1\ndegradation: {ensemble: ens.csv}\n" + body, options());
  }
  std::string error(const std::string& body) const {
    try {
      parse(body);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::BadInput);
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << body;
    return "";
  }
  fs::path dir_;
};

TEST_F(SeismicFile, DefaultsAndEnsemble) {
  const SeismicSpec s = parse("");
  EXPECT_EQ(s.turbine.name, "iea15mw_monopile");
  EXPECT_DOUBLE_EQ(s.turbine.rnaMass, 1017e3);
  EXPECT_DOUBLE_EQ(s.soil.shearModulus, 140e6);
  EXPECT_DOUBLE_EQ(s.soil.frictionAngleDeg, 35);
  EXPECT_DOUBLE_EQ(s.structure.dampingRatio, 0.014);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.events[0].preset, "short");
  EXPECT_EQ(s.events[1].preset, "long");
  EXPECT_NEAR(s.events[0].pga, 0.25 * 9.80665, 1e-12);
  EXPECT_DOUBLE_EQ(s.analysis.wohlerExponent, 4);
  EXPECT_DOUBLE_EQ(s.analysis.equivalentCycles, 2e8);
  // cov 0.05, θ at 0.2 %: rows 0 and 2 (row 1 has a NaN k_s, the cov 0.1 row is another level).
  ASSERT_EQ(s.ensemble.members.size(), 2u);
  EXPECT_EQ(s.ensemble.skippedNan, 1u);
  EXPECT_EQ(s.ensemble.otherCov, 1u);
  EXPECT_DOUBLE_EQ(s.ensemble.members[0].theta, 1.2);
  EXPECT_DOUBLE_EQ(s.ensemble.members[1].deltaF, 0.05);  // nan → the default
  const FatigueParameterSet mean = s.ensemble.mean();
  EXPECT_DOUBLE_EQ(mean.ks, (0.29 + 0.27) / 2);
  EXPECT_DOUBLE_EQ(mean.theta, (1.2 + 0.9) / 2);
  EXPECT_EQ(s.outputDir, (dir_ / "s-seismic").string());
}

TEST_F(SeismicFile, BadValuesNameFileKeyAndRange) {
  const std::string p = path();
  std::string e = error("soil: {shear_modulus_MPa: -5}\n");
  EXPECT_NE(e.find(p + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("soil.shear_modulus_MPa"), std::string::npos) << e;
  EXPECT_NE(e.find("accepted: a number in (0, 100000] MPa"), std::string::npos) << e;

  e = error("soil: {frictoin_angle_deg: 30}\n");
  EXPECT_NE(e.find("unknown key 'frictoin_angle_deg'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'friction_angle_deg'?"), std::string::npos) << e;

  e = error("structure: {damping_ratio: 0.7}\n");
  EXPECT_NE(e.find("structure.damping_ratio"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 0.5)"), std::string::npos) << e;

  e = error("events:\n  - {name: a, synthetic: medium}\n");
  EXPECT_NE(e.find("events[0].synthetic"), std::string::npos) << e;
  EXPECT_NE(e.find("one of short or long"), std::string::npos) << e;

  e = error("events:\n  - {name: a, synthetic: short, at2: x.AT2}\n");
  EXPECT_NE(e.find("events[0].at2"), std::string::npos) << e;

  e = error("events:\n  - {name: a, at2: missing.AT2}\n");
  EXPECT_NE(e.find("events[0].at2: 'missing.AT2' is not a file"), std::string::npos) << e;

  e = error("degradation: {csa_percent: 0.4}\n");  // a second degradation key: duplicate
  EXPECT_NE(e.find("duplicate key"), std::string::npos) << e;

  e = error("analysis: {percentiles: [50, 5]}\n");
  EXPECT_NE(e.find("analysis.percentiles[1]"), std::string::npos) << e;

  e = error("turbine: {file: iea15mw_monopil}\n");
  EXPECT_NE(e.find("turbine.file"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'iea15mw_monopile'?"), std::string::npos) << e;

  e = error("schema_x: 1\n");
  EXPECT_NE(e.find("unknown key 'schema_x'"), std::string::npos) << e;
}

TEST_F(SeismicFile, EnsembleErrorsNameFileLineAndColumn) {
  std::ofstream(dir_ / "bad.csv") << "cov,realization,ks,s1,theta_csa0.2\n0.05,0,0.29,x1.05,1\n";
  try {
    parseSeismicConfig(path(), "schema: 1\ndegradation: {ensemble: bad.csv}\n", options());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.csv:2: column s1: 'x1.05' is not a number"), std::string::npos) << w;
  }
  try {
    parseSeismicConfig(path(), "schema: 1\ndegradation: {ensemble: ens.csv, csa_percent: 0.4}\n", options());
    FAIL();
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("no column theta_csa0.4"), std::string::npos) << w;
    EXPECT_NE(w.find("this file has 0.1, 0.2"), std::string::npos) << w;
  }
  try {
    parseSeismicConfig(path(), "schema: 1\ndegradation: {ensemble: ens.csv, cov: 0.3}\n", options());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no usable row at cov 0.3"), std::string::npos) << e.what();
  }
}

TEST(SeismicExample, ShippedFilesLoad) {
  const SeismicSpec s = loadSeismicConfig(kSource + "/jobs/examples/seismic.yaml", options());
  EXPECT_EQ(s.ensemble.members.size(), 6u);  // the calibrated paper-small at COV 0.05: every row usable
  EXPECT_EQ(s.events.size(), 2u);
  const TurbineSpec t = loadTurbineFile(kSource + "/analysis/seismic/turbines/iea15mw_monopile.yaml");
  EXPECT_DOUBLE_EQ(t.pileZBottom, -75);
  EXPECT_DOUBLE_EQ(t.pileWallBottom, 0.0553);
  EXPECT_DOUBLE_EQ(t.pileWallConstantBelowZ, -25);
  EXPECT_DOUBLE_EQ(*t.towerMass, 860e3);
  EXPECT_DOUBLE_EQ(*t.referenceFrequency, 0.17);
}

TEST(TurbineFile, InconsistentGeometryIsRefused) {
  const std::string base =
      "tower: {z_bottom_m: 15, z_top_m: 144, diameter_bottom_m: 10, diameter_top_m: 6.5, wall_bottom_mm: 40, wall_top_mm: 24}\n"
      "monopile: {z_bottom_m: -70, z_top_m: 15, diameter_m: 10, wall_bottom_mm: 55, wall_top_mm: 41, water_depth_m: 30, "
      "embedment_m: 45}\nrna_mass_t: 1000\n";
  try {
    parseTurbineText("t.yaml", base);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find("t.yaml:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("monopile.embedment_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sgf
