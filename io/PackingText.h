#pragma once
// Plain-text packings, for exchange with YADE, LIGGGHTS, LAMMPS or a lab's own generator (SI units):
//   # sgf-mc packing 1
//   cell Hxx Hxy Hxz Hyx Hyy Hyz Hzx Hzy Hzz      (H row by row; its columns are the cell vectors)
//   n N
//   x y z r                                        (N lines, Cartesian centres and radii [m])
// Numbers are written with 17 significant digits, so export → import → export is identical.
#include <string>
#include <vector>

#include "Vec.h"

namespace sgf {

struct Packing {
  Mat3 cell = Mat3::Identity();
  std::vector<Vec3> position;
  std::vector<double> radius;
};

void writePackingText(const std::string& path, const Packing& packing);
Packing readPackingText(const std::string& path);  // throws ErrorKind::BadInput naming file and line

}  // namespace sgf
