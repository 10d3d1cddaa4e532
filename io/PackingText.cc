#include "PackingText.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "Error.h"

namespace sgf {

void writePackingText(const std::string& path, const Packing& p) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error(ErrorKind::Runtime, "cannot write packing file " + path);
    out.precision(17);
    out << "# sgf-mc packing 1\ncell";
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out << ' ' << p.cell(a, b);
    out << "\nn " << p.radius.size() << "\n";
    for (std::size_t i = 0; i < p.radius.size(); ++i)
      out << p.position[i].x() << ' ' << p.position[i].y() << ' ' << p.position[i].z() << ' ' << p.radius[i] << '\n';
    if (!out.flush()) throw Error(ErrorKind::Runtime, "writing packing file " + path + " failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw Error(ErrorKind::Runtime, "cannot move packing into " + path);
}

Packing readPackingText(const std::string& path) {
  std::ifstream in(path);
  if (!in) badInput(path + ": cannot open packing file");
  Packing p;
  std::string line;
  std::size_t lineNo = 0, expected = 0;
  bool haveCell = false, haveCount = false;
  const auto fail = [&](const std::string& why) { badInput(path + ":" + std::to_string(lineNo) + ": " + why); };
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    if (!haveCell) {
      std::string word;
      is >> word;
      if (word != "cell") fail("expected 'cell' followed by the 9 entries of H");
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (!(is >> p.cell(a, b))) fail("the cell needs 9 numbers");
      if (!p.cell.allFinite() || !(p.cell.determinant() > 0)) fail("the cell matrix must be finite with det H > 0");
      haveCell = true;
      continue;
    }
    if (!haveCount) {
      std::string word;
      long long n = -1;
      if (!(is >> word >> n) || word != "n" || n < 0) fail("expected 'n' followed by the particle count");
      expected = static_cast<std::size_t>(n);
      p.position.reserve(expected);
      p.radius.reserve(expected);
      haveCount = true;
      continue;
    }
    Vec3 x;
    double r;
    if (!(is >> x.x() >> x.y() >> x.z() >> r)) fail("expected 'x y z r'");
    if (!x.allFinite() || !(r > 0) || !std::isfinite(r)) fail("position must be finite and radius positive");
    p.position.push_back(x);
    p.radius.push_back(r);
  }
  if (!haveCell || !haveCount) badInput(path + ": not a packing file (missing 'cell' or 'n' line)");
  if (p.radius.size() != expected)
    badInput(path + ": header says " + std::to_string(expected) + " particles, file has " + std::to_string(p.radius.size()));
  return p;
}

}  // namespace sgf
