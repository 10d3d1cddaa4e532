#include "VtkExport.h"

#include <cstdio>
#include <fstream>
#include <functional>

#include "Error.h"

namespace sgf {

namespace {

void writeAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error(ErrorKind::Runtime, "cannot write VTK file " + path);
    out.precision(17);  // round-trips every double, so the file can be checked against the sample
    body(out);
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw Error(ErrorKind::Runtime, "writing VTK file " + path + " failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(ErrorKind::Runtime, "cannot move VTK file into " + path);
  }
}

void writeVec(std::ostream& out, const Vec3& v) { out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n'; }

}  // namespace

std::string cellVtkPath(const std::string& path) {
  const std::string ext = ".vtk";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
    return path.substr(0, path.size() - ext.size()) + ".cell.vtk";
  return path + ".cell.vtk";
}

void writeVtk(const std::string& path, const Mat3& h, const std::vector<Vec3>& positions,
              const std::vector<double>& radii, const std::vector<Vec3>& velocities) {
  const std::size_t n = positions.size();
  if (radii.size() != n)
    badInput("VTK export " + path + ": " + std::to_string(n) + " positions but " + std::to_string(radii.size()) + " radii");
  if (!velocities.empty() && velocities.size() != n)
    badInput("VTK export " + path + ": " + std::to_string(n) + " positions but " + std::to_string(velocities.size()) +
             " velocities");

  writeAtomically(cellVtkPath(path), [&](std::ostream& out) {
    out << "# vtk DataFile Version 3.0\nsgf-mc periodic cell\nASCII\nDATASET POLYDATA\nPOINTS 8 double\n";
    // Corner c has reduced coordinates (c&1, c>>1&1, c>>2&1); an edge joins corners one bit apart.
    for (int c = 0; c < 8; ++c) writeVec(out, h * Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1));
    out << "LINES 12 36\n";
    for (int c = 0; c < 8; ++c)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(c & bit)) out << "2 " << c << ' ' << (c | bit) << '\n';
  });

  writeAtomically(path, [&](std::ostream& out) {
    // The title line is limited to 256 characters, so it names no path.
    out << "# vtk DataFile Version 3.0\nsgf-mc sample: " << n
        << " spheres, radius [m] and velocity [m/s] as point data\nASCII\nDATASET POLYDATA\nPOINTS " << n
        << " double\n";
    for (const Vec3& x : positions) writeVec(out, x);
    // Vertices make the centres visible as points before any glyph is applied.
    out << "VERTICES " << n << ' ' << 2 * n << '\n';
    for (std::size_t i = 0; i < n; ++i) out << "1 " << i << '\n';
    out << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
    for (const double r : radii) out << r << '\n';
    if (!velocities.empty()) {
      out << "VECTORS velocity double\n";
      for (const Vec3& v : velocities) writeVec(out, v);
    }
  });
}

}  // namespace sgf
