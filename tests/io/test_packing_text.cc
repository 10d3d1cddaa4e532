// Plain-text packings: export → import → export is byte-identical, values survive exactly, and bad
// files are refused with the file and line named.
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
    EXPECT_NE(std::string(e.what()).find(f + ":5: position must be finite and radius positive"), std::string::npos)
        << e.what();
  }
  std::ofstream(f) << "cell 1 0 0 0 1 0 0 0 1\nn 3\n0 0 0 0.1\n";
  EXPECT_THROW(readPackingText(f), Error);
  EXPECT_THROW(readPackingText(tempPath("missing.txt")), Error);
}

}  // namespace
}  // namespace sgf
