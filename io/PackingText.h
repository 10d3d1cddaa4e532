#pragma once
// Plain-text packings, for exchange with YADE, LIGGGHTS, LAMMPS or a lab's own generator. SI units
// throughout (positions, radii, diameters and cell in m, density in kg/m³). Three formats:
//
//  sgf (sgf-mc's own):
//   # sgf-mc packing 1
//   cell Hxx Hxy Hxz Hyx Hyy Hyz Hzx Hzy Hzz      (H row by row; its columns are the cell vectors)
//   n N
//   x y z r                                        (N lines, Cartesian centres and radii [m])
//  yade (as YADE's export.text / ymport.text): one sphere `x y z r` per line, '#' comments; extra
//   columns are ignored. The periodic cell is a header comment, `# hSize` + 9 numbers (YADE's
//   O.cell.hSize row by row) or `# cell` + 3 edges or 9 numbers; without one the campaign gives it
//   (sample.packing_cell_mm).
//  lammps: a LAMMPS data file, atom_style sphere, units si: `N atoms`, `xlo xhi`, `ylo yhi`,
//   `zlo zhi` and optionally `xy xz yz` (triclinic tilt) in the header, then `Atoms # sphere` with
//   `id type diameter density x y z [ix iy iz]` lines (image flags unwrapped). Other sections are skipped.
//   Its cell vectors are a = (lx,0,0), b = (xy,ly,0), c = (xz,yz,lz); the writer rotates any other H into
//   that form. The density column is written as 2650 kg/m³ and ignored on import (the engine's density
//   is numerics.density_kg_m3, density scaling included); types are written as 1 and ignored.
//
// Numbers are written with 17 significant digits, so export → import → export is identical in every
// format. Readers throw ErrorKind::BadInput naming file and line (NaN, negative radius, a short line).
// readPacking() also checks the whole packing: no particles, or a cell narrower than its largest
// grain's contact range (2·r_max) are refused; centres outside the cell are wrapped into it (periodic
// images are the same packing), and the count of wrapped grains is reported.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "Vec.h"

namespace sgf {

struct Packing {
  Mat3 cell = Mat3::Identity();
  std::vector<Vec3> position;
  std::vector<double> radius;
};

enum class PackingFormat { Auto, Sgf, Yade, Lammps };
const char* toString(PackingFormat f);  // "auto", "sgf", "yade", "lammps"
inline const std::vector<std::string> kPackingFormatNames = {"auto", "sgf", "yade", "lammps"};

/// The format of a file by its content: the sgf header or a `cell` line, LAMMPS's `atoms` count line,
/// else YADE text. Throws BadInput if the file cannot be opened.
PackingFormat detectPackingFormat(const std::string& path);

struct PackingRead {
  Packing packing;
  PackingFormat format = PackingFormat::Auto;  // the format used (detected under Auto)
  bool cellFromFile = true;                    // false: the cell came from `cell` (YADE text without header)
  std::size_t wrapped = 0;                     // centres moved into the cell by a lattice vector
};

/// Reads, checks and wraps a packing. `cell` is used when the file has none (YADE text) and is refused
/// when it has one that differs.
PackingRead readPacking(const std::string& path, PackingFormat format = PackingFormat::Auto,
                        const std::optional<Mat3>& cell = std::nullopt);
void writePacking(const std::string& path, const Packing& packing, PackingFormat format);

void writePackingText(const std::string& path, const Packing& packing);
Packing readPackingText(const std::string& path);  // throws ErrorKind::BadInput naming file and line
void writeYadeText(const std::string& path, const Packing& packing);
/// The cell from the header, else `cell`, else BadInput; `cellFromFile` says which.
Packing readYadeText(const std::string& path, const std::optional<Mat3>& cell = std::nullopt,
                     bool* cellFromFile = nullptr);
void writeLammpsData(const std::string& path, const Packing& packing, double density = 2650);
Packing readLammpsData(const std::string& path);

/// A fingerprint of the file's bytes (FNV-1a, 64 bits, 16 hex digits): a store remembers its campaign's
/// packings by it, so a resume refuses files that changed.
std::string packingFingerprint(const std::string& path);

/// Void ratio (V − ΣV_i)/ΣV_i of the packing, overlaps ignored [-].
double voidRatio(const Packing& packing);
/// The mass-weighted median diameter [m] (d50 as a sieve would measure it).
double massMedianDiameter(const Packing& packing);

}  // namespace sgf
