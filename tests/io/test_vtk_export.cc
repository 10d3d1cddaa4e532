// VTK export: the legacy ASCII files read back as text, line by line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "Error.h"
#include "VtkExport.h"

namespace sgf {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<double> numbers(const std::string& line) {
  std::istringstream is(line);
  std::vector<double> v;
  for (double x; is >> x;) v.push_back(x);
  return v;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() : path(std::filesystem::temp_directory_path() / ("sgf_vtk_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

TEST(VtkExport, ThreeParticlesReadBack) {
  const TempDir dir;
  const std::string path = (dir.path / "sample.vtk").string();
  Mat3 h;
  h << 2e-3, 0.5e-3, 0,  //
      0, 2e-3, 0,        //
      0, 0, 3e-3;
  const std::vector<Vec3> x = {{1e-4, 2e-4, 3e-4}, {1.0 / 3.0 * 1e-3, 1.1e-3, 0.7e-3}, {1.9e-3, 1.5e-3, 2.9e-3}};
  const std::vector<double> r = {1e-4, 1.25e-4, 0.1 / 3 * 1e-3};
  const std::vector<Vec3> v = {{0, 0, 0}, {1e-3, -2e-3, 0}, {0, 0, 5.5}};
  writeVtk(path, h, x, r, v);

  const std::vector<std::string> f = lines(path);
  ASSERT_GE(f.size(), 19u);
  EXPECT_EQ(f[0], "# vtk DataFile Version 3.0");
  EXPECT_EQ(f[2], "ASCII");
  EXPECT_EQ(f[3], "DATASET POLYDATA");
  EXPECT_EQ(f[4], "POINTS 3 double");
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> p = numbers(f[5 + i]);
    ASSERT_EQ(p.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p[k], x[i][k]) << "point " << i;  // 17 digits round-trip
  }
  EXPECT_EQ(f[8], "VERTICES 3 6");
  EXPECT_EQ(f[9], "1 0");
  EXPECT_EQ(f[11], "1 2");
  EXPECT_EQ(f[12], "POINT_DATA 3");
  EXPECT_EQ(f[13], "SCALARS radius double 1");
  EXPECT_EQ(f[14], "LOOKUP_TABLE default");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::stod(f[15 + i]), r[i]);
  EXPECT_EQ(f[18], "VECTORS velocity double");
  EXPECT_EQ(numbers(f[21])[2], 5.5);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  // The cell: 8 corners H·(0|1, 0|1, 0|1) and 12 edges, each joining corners that differ in one axis.
  const std::string cellPath = cellVtkPath(path);
  EXPECT_EQ(cellPath, (dir.path / "sample.cell.vtk").string());
  const std::vector<std::string> c = lines(cellPath);
  ASSERT_EQ(c.size(), 5u + 8 + 1 + 12);
  EXPECT_EQ(c[4], "POINTS 8 double");
  std::vector<Vec3> corner;
  for (int i = 0; i < 8; ++i) {
    const std::vector<double> p = numbers(c[5 + i]);
    corner.emplace_back(p[0], p[1], p[2]);
  }
  EXPECT_EQ(corner[0], Vec3::Zero());
  EXPECT_EQ(corner[7], h * Vec3(1, 1, 1));
  EXPECT_EQ(c[13], "LINES 12 36");
  for (int e = 0; e < 12; ++e) {
    const std::vector<double> l = numbers(c[14 + e]);
    ASSERT_EQ(l.size(), 3u);
    EXPECT_EQ(l[0], 2);
    const Vec3 edge = corner[int(l[2])] - corner[int(l[1])];
    const bool alongACellVector = edge == h.col(0) || edge == h.col(1) || edge == h.col(2);
    EXPECT_TRUE(alongACellVector) << c[14 + e];
  }
}

TEST(VtkExport, NoVelocitiesNoVelocityArrayAndMismatchesAreBadInput) {
  const TempDir dir;
  const std::string path = (dir.path / "a").string();
  writeVtk(path, Mat3::Identity(), {{0.5, 0.5, 0.5}}, {0.1});
  const std::vector<std::string> f = lines(path);
  EXPECT_EQ(f.back(), "0.10000000000000001");
  EXPECT_TRUE(std::filesystem::exists(path + ".cell.vtk"));
  try {
    writeVtk(path, Mat3::Identity(), {{0.5, 0.5, 0.5}}, {0.1, 0.2});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadInput);
  }
  EXPECT_THROW(writeVtk((dir.path / "no/such/dir/b.vtk").string(), Mat3::Identity(), {}, {}), Error);
}

}  // namespace
}  // namespace sgf
