#pragma once
// Samples for the eye: legacy ASCII VTK (POLYDATA) files that ParaView and VisIt open as they are.
//   <path>        the spheres: one point and one vertex per centre [m], point data "radius" [m] and,
//                 when given, "velocity" [m/s]. In ParaView: Glyph filter, glyph type Sphere, scale
//                 array "radius", scale factor 2 (ParaView's unit sphere has radius 0.5).
//   cellVtkPath(path)  the periodic cell: its 8 corners and 12 edges as lines.
// Each file is written under a temporary name and renamed, so a reader never sees half a file.
#include <string>
#include <vector>

#include "Vec.h"

namespace sgf {

/// "<stem>.cell.vtk" for "<stem>.vtk", else "<path>.cell.vtk".
std::string cellVtkPath(const std::string& path);

/// h: the cell matrix [m], its columns the cell vectors. velocities [m/s]: empty, or one per particle.
/// Throws ErrorKind::BadInput when array sizes disagree, ErrorKind::Runtime when a file cannot be written.
void writeVtk(const std::string& path, const Mat3& h, const std::vector<Vec3>& positions,
              const std::vector<double>& radii, const std::vector<Vec3>& velocities = {});

}  // namespace sgf
