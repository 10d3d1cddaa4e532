// Plain-text packings in the three formats (sgf, YADE text, LAMMPS data): export → import → export is
// byte-identical, values survive exactly (a triclinic cell included), the format is detected by content,
// and bad files are refused with the file and line named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "Error.h"
#include "PackingText.h"

namespace sgf {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("sgf-packing-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(PackingText, ExportImportExportIsIdentical) {
  Packing p;
  p.cell << 2.1e-3, 1e-4, 0, 0, 1.9e-3, -2e-5, 0, 0, 2.3e-3;
  for (int i = 0; i < 50; ++i) {
    p.position.emplace_back(std::sin(i) * 1e-3, std::cos(1.3 * i) * 1e-3, 1e-3 / (i + 1.7));
    p.radius.push_back(1e-4 * (1 + 0.01 * i) / 3.0);  // not representable in few digits
  }
  const std::string a = tempPath("a.txt"), b = tempPath("b.txt");
  writePackingText(a, p);
  const Packing q = readPackingText(a);
  writePackingText(b, q);
  EXPECT_EQ(slurp(a), slurp(b));
  ASSERT_EQ(q.radius.size(), p.radius.size());
  EXPECT_EQ(q.cell, p.cell);
  for (std::size_t i = 0; i < p.radius.size(); ++i) {
    EXPECT_EQ(q.radius[i], p.radius[i]);  // 17 significant digits round-trip doubles exactly
    EXPECT_EQ(q.position[i], p.position[i]);
  }
}

TEST(PackingText, BadFilesNameTheFileAndLine) {
  const std::string f = tempPath("bad.txt");
  std::ofstream(f) << "# sgf-mc packing 1\ncell 1 0 0 0 1 0 0 0 1\nn 2\n0 0 0 0.1\n0 0 0 -1\n";
  try {
    readPackingText(f);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    EXPECT_NE(std::string(e.what()).find(f + ":5: radius -1 is not positive"), std::string::npos)
        << e.what();
  }
  std::ofstream(f) << "cell 1 0 0 0 1 0 0 0 1\nn 3\n0 0 0 0.1\n";
  EXPECT_THROW(readPackingText(f), Error);
  EXPECT_THROW(readPackingText(tempPath("missing.txt")), Error);
}

// A triclinic cell whose H is not upper triangular (LAMMPS's writer has to rotate it) and centres
// whose digits do not round in few places.
Packing triclinicPacking() {
  Packing p;
  p.cell << 2.1e-3, 1e-4, 3e-5, 2e-5, 1.9e-3, -2e-5, -1e-5, 4e-5, 2.3e-3;
  for (int i = 0; i < 40; ++i) {
    p.position.emplace_back((0.5 + 0.4 * std::sin(i)) * 1.9e-3, (0.5 + 0.4 * std::cos(1.3 * i)) * 1.8e-3,
                            2.2e-3 / (i + 1.7));
    p.radius.push_back(1e-4 * (1 + 0.01 * i) / 3.0);
  }
  return p;
}

class EveryFormat : public ::testing::TestWithParam<PackingFormat> {};

TEST_P(EveryFormat, ExportImportExportIsIdentical) {
  const PackingFormat f = GetParam();
  const std::string a = tempPath(std::string("rt-a-") + toString(f)), b = tempPath(std::string("rt-b-") + toString(f));
  const Packing p = triclinicPacking();
  writePacking(a, p, f);
  const PackingRead q = readPacking(a);  // auto-detected
  EXPECT_EQ(q.format, f);
  EXPECT_EQ(q.wrapped, 0u);
  writePacking(b, q.packing, f);
  EXPECT_EQ(slurp(a), slurp(b));
  ASSERT_EQ(q.packing.radius.size(), p.radius.size());
  EXPECT_NEAR(q.packing.cell.determinant(), p.cell.determinant(), 1e-15 * p.cell.determinant());
  if (f != PackingFormat::Lammps) {  // LAMMPS's frame is a rotation of this one
    EXPECT_EQ(q.packing.cell, p.cell);
    for (std::size_t i = 0; i < p.radius.size(); ++i) EXPECT_EQ(q.packing.position[i], p.position[i]);
  } else {
    EXPECT_EQ(q.packing.cell(1, 0), 0);
    EXPECT_EQ(q.packing.cell(2, 0), 0);
    EXPECT_EQ(q.packing.cell(2, 1), 0);
    // Distances between centres are a rotation's invariant.
    EXPECT_NEAR((q.packing.position[3] - q.packing.position[7]).norm(), (p.position[3] - p.position[7]).norm(), 1e-15);
  }
  for (std::size_t i = 0; i < p.radius.size(); ++i) EXPECT_EQ(q.packing.radius[i], p.radius[i]);
  EXPECT_DOUBLE_EQ(voidRatio(q.packing), voidRatio(p));
}

INSTANTIATE_TEST_SUITE_P(Packing, EveryFormat,
                         ::testing::Values(PackingFormat::Sgf, PackingFormat::Yade, PackingFormat::Lammps),
                         [](const ::testing::TestParamInfo<PackingFormat>& info) { return std::string(toString(info.param)); });

TEST(PackingFormats, LammpsTriclinicBoxOriginAndImageFlags) {
  const std::string f = tempPath("tilted.data");
  std::ofstream(f) << "a title line\n\n2 atoms\n1 atom types\n\n-1 1 xlo xhi\n0 3 ylo yhi\n1 5 zlo zhi\n"
                      "0.5 0.25 -0.5 xy xz yz\n\nAtoms # sphere\n\n"
                      "1 1 0.2 2650 0 1 2\n2 1 0.4 2650 -0.5 0.5 1.5 1 0 -1\n\nVelocities\n\n1 0 0 0 0 0 0\n";
  const PackingRead r = readPacking(f);
  EXPECT_EQ(r.format, PackingFormat::Lammps);
  Mat3 h;
  h << 2, 0.5, 0.25, 0, 3, -0.5, 0, 0, 4;
  EXPECT_EQ(r.packing.cell, h);
  EXPECT_EQ(r.packing.radius, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(r.packing.position[0], Vec3(1, 1, 1));
  // Image flags (1, 0, -1) unwrap atom 2 to (0.5, 0.5, 0.5) + a − c, outside the cell: it is wrapped back.
  EXPECT_NEAR((r.packing.position[1] - Vec3(0.5, 0.5, 0.5)).norm(), 0, 1e-14);
  EXPECT_EQ(r.wrapped, 1u);
}

TEST(PackingFormats, YadeCellFromTheHeaderOrTheCampaign) {
  const std::string headed = tempPath("headed.txt"), bare = tempPath("bare.txt");
  std::ofstream(headed) << "#format x_y_z_r\n# cell 1 2 3\n0.5 0.5 0.5 0.1\n0.2 1.5 2.5 0.2 7\n";
  std::ofstream(bare) << "0.5 0.5 0.5 0.1\n0.2 1.5 2.5 0.2\n";
  const PackingRead a = readPacking(headed);
  EXPECT_EQ(a.format, PackingFormat::Yade);
  EXPECT_TRUE(a.cellFromFile);
  EXPECT_EQ(a.packing.cell, Mat3(Vec3(1, 2, 3).asDiagonal()));
  EXPECT_EQ(a.packing.radius, (std::vector<double>{0.1, 0.2}));  // a fifth column is ignored
  const PackingRead b = readPacking(bare, PackingFormat::Yade, Mat3(Vec3(1, 2, 3).asDiagonal()));
  EXPECT_FALSE(b.cellFromFile);
  EXPECT_EQ(b.packing.cell, a.packing.cell);
  EXPECT_THROW(readPacking(bare), Error);  // no cell anywhere
}

TEST(PackingFormats, VoidRatioOfAKnownPacking) {
  // One sphere of radius 0.25 mm in a 1 mm cube: e = (1 − π/48)/(π/48) = 48/π − 1 = 14.279...
  Packing p;
  p.cell = 1e-3 * Mat3::Identity();
  p.position = {Vec3(5e-4, 5e-4, 5e-4)};
  p.radius = {2.5e-4};
  EXPECT_NEAR(voidRatio(p), 48 / M_PI - 1, 1e-12);
  EXPECT_DOUBLE_EQ(massMedianDiameter(p), 5e-4);
}

std::string errorOf(const std::string& text, PackingFormat format = PackingFormat::Auto) {
  static int k = 0;
  const std::string f = tempPath("bad-" + std::to_string(++k) + ".txt");
  std::ofstream(f) << text;
  try {
    readPacking(f, format);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
    return std::string(e.what()).substr(f.size());
  }
  return "no error";
}

TEST(PackingFormats, FaultsGetOneClearLine) {
  EXPECT_EQ(errorOf(""), ": the packing file is empty");
  EXPECT_EQ(errorOf("\n  \n", PackingFormat::Sgf), ": the packing file is empty");
  EXPECT_EQ(errorOf("# hSize 1 0 0 0 1 0 0 0 1\n0.5 0.5 0.5 0.1\n0.5 nan 0.5 0.1\n"), ":3: y is nan, not a finite number");
  EXPECT_EQ(errorOf("# hSize 1 0 0 0 1 0 0 0 1\n0.5 0.5 0.5 -0.1\n"), ":2: radius -0.1 is not positive");
  EXPECT_EQ(errorOf("# hSize 1 0 0 0 1 0 0 0 1\n0.5 0.5 0.5 abc\n"), ":2: r 'abc' is not a number");
  EXPECT_EQ(errorOf("# hSize 1 0 0 0 1 0 0 0 1\n0.5 0.5\n"), ":2: expected 4 numbers (x y z r)");
  EXPECT_EQ(errorOf("# hSize 1 0 0 0 1 0 0 0 1\n"), ": has no particles (yade format)");
  EXPECT_EQ(errorOf("# sgf-mc packing 1\ncell 1 0 0 0 1 0 0 0 0.3\nn 1\n0.5 0.5 0.1 0.2\n"),
            ": periodic cell too small for its largest grain: width 0.3 m across cell axis 2 is not above its "
            "diameter 2·r_max = 0.4 m");
  EXPECT_EQ(errorOf("t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 -0.2 2650 0 0 0\n"),
            ":10: diameter -0.2 is not positive");
  EXPECT_EQ(errorOf("t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms # sphere\n\n1 1 0.2 2650 0 0 0\n"),
            ": no 'zlo zhi' line in the header; accepted: a LAMMPS data file");
  EXPECT_EQ(errorOf("t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # atomic\n\n1 1 0 0 0\n"),
            ":8: the Atoms section is '# atomic'; accepted: atom_style sphere (id type diameter density x y z)");
}

TEST(PackingFormats, CentresOutsideTheCellAreWrapped) {
  const std::string f = tempPath("outside.txt");
  std::ofstream(f) << "# cell 1 1 1\n1.25 -0.5 0.5 0.1\n0.5 0.5 0.5 0.1\n";
  const PackingRead r = readPacking(f);
  EXPECT_EQ(r.wrapped, 1u);
  EXPECT_EQ(r.packing.position[0], Vec3(0.25, 0.5, 0.5));
  EXPECT_EQ(r.packing.position[1], Vec3(0.5, 0.5, 0.5));
}

}  // namespace
}  // namespace sgf
