#include "PackingText.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>

#include "Error.h"

namespace sgf {

namespace {

// A packing file line by line, with the file and line in every complaint.
class LineReader {
public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) badInput(path + ": cannot open packing file");
  }
  /// The next line, split into words ('#' starts a comment unless `keepComments`); false at the end.
  bool next(std::vector<std::string>& words, bool keepComments = false) {
    if (!std::getline(in_, line_)) return false;
    ++lineNo_;
    std::string text = line_;
    if (!keepComments) text = text.substr(0, text.find('#'));
    std::istringstream is(text);
    words.clear();
    for (std::string w; is >> w;) words.push_back(w);
    return true;
  }
  [[noreturn]] void fail(const std::string& why) const { badInput(path_ + ":" + std::to_string(lineNo_) + ": " + why); }
  /// A finite number, or a complaint naming `what`.
  double number(const std::string& word, const std::string& what) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') fail(what + " '" + word + "' is not a number");
    if (!std::isfinite(v)) fail(what + " is " + word + ", not a finite number");
    return v;
  }
  /// Numbers words[from, from + n), named by `names` (one name per number, or one for all).
  void numbers(const std::vector<std::string>& words, std::size_t from, std::size_t n, double* out,
               const std::vector<std::string>& names) const {
    if (words.size() < from + n) fail("expected " + std::to_string(n) + " numbers (" + join(names) + ")");
    for (std::size_t k = 0; k < n; ++k) out[k] = number(words[from + k], names[names.size() == 1 ? 0 : k]);
  }
  /// A sphere centre and radius, checked.
  void sphere(const std::vector<std::string>& words, std::size_t from, Packing& p, double radiusScale = 1) const {
    double v[4];
    numbers(words, from, 4, v, radiusScale == 1 ? kSphere : kAtom);
    const double r = v[3] * radiusScale;
    if (!(r > 0)) fail(std::string(radiusScale == 1 ? "radius " : "diameter ") + words[from + 3] + " is not positive");
    p.position.emplace_back(v[0], v[1], v[2]);
    p.radius.push_back(r);
  }
  const std::string& path() const { return path_; }

private:
  static std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
    return s;
  }
  inline static const std::vector<std::string> kSphere = {"x", "y", "z", "r"};
  inline static const std::vector<std::string> kAtom = {"x", "y", "z", "diameter"};
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::size_t lineNo_ = 0;
};

Mat3 cellFrom(const LineReader& r, const double* v, std::size_t n) {
  Mat3 h = Mat3::Zero();
  if (n == 3) h.diagonal() << v[0], v[1], v[2];
  else
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) h(a, b) = v[3 * a + b];
  if (!(h.determinant() > 0)) r.fail("the cell matrix must have det H > 0");
  return h;
}

void writeAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error(ErrorKind::Runtime, "cannot write packing file " + path);
    out.precision(17);
    body(out);
    if (!out.flush()) throw Error(ErrorKind::Runtime, "writing packing file " + path + " failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw Error(ErrorKind::Runtime, "cannot move packing into " + path);
}

void writeSpheres(std::ostream& out, const Packing& p, const Mat3& rotation = Mat3::Identity(), bool lammps = false,
                  double density = 0) {
  for (std::size_t i = 0; i < p.radius.size(); ++i) {
    const Vec3 x = rotation == Mat3::Identity() ? p.position[i] : Vec3(rotation * p.position[i]);
    if (lammps) out << i + 1 << " 1 " << 2 * p.radius[i] << ' ' << density << ' ';
    out << x.x() << ' ' << x.y() << ' ' << x.z();
    if (!lammps) out << ' ' << p.radius[i];
    out << '\n';
  }
}

void writeRowMajor(std::ostream& out, const Mat3& h) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out << ' ' << h(a, b);
  out << '\n';
}

bool isInteger(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

}  // namespace

const char* toString(PackingFormat f) {
  switch (f) {
    case PackingFormat::Sgf: return "sgf";
    case PackingFormat::Yade: return "yade";
    case PackingFormat::Lammps: return "lammps";
    case PackingFormat::Auto: break;
  }
  return "auto";
}

// ---- sgf ---------------------------------------------------------------------------------------------

void writePackingText(const std::string& path, const Packing& p) {
  writeAtomically(path, [&](std::ostream& out) {
    out << "# sgf-mc packing 1\ncell";
    writeRowMajor(out, p.cell);
    out << "n " << p.radius.size() << "\n";
    writeSpheres(out, p);
  });
}

Packing readPackingText(const std::string& path) {
  LineReader in(path);
  Packing p;
  std::size_t expected = 0;
  bool haveCell = false, haveCount = false;
  for (std::vector<std::string> w; in.next(w);) {
    if (w.empty()) continue;
    if (!haveCell) {
      if (w[0] != "cell" || w.size() != 10) in.fail("expected 'cell' followed by the 9 entries of H");
      double v[9];
      in.numbers(w, 1, 9, v, {"H"});
      p.cell = cellFrom(in, v, 9);
      haveCell = true;
    } else if (!haveCount) {
      if (w.size() != 2 || w[0] != "n" || !isInteger(w[1])) in.fail("expected 'n' followed by the particle count");
      expected = std::stoull(w[1]);
      p.position.reserve(expected);
      p.radius.reserve(expected);
      haveCount = true;
    } else {
      in.sphere(w, 0, p);
    }
  }
  if (!haveCell || !haveCount) badInput(path + ": not a packing file (missing 'cell' or 'n' line)");
  if (p.radius.size() != expected)
    badInput(path + ": header says " + std::to_string(expected) + " particles, file has " + std::to_string(p.radius.size()));
  return p;
}

// ---- YADE text ---------------------------------------------------------------------------------------

void writeYadeText(const std::string& path, const Packing& p) {
  writeAtomically(path, [&](std::ostream& out) {
    out << "# YADE text (x y z r [m], one sphere a line) written by sgf-mc\n# hSize";
    writeRowMajor(out, p.cell);
    writeSpheres(out, p);
  });
}

Packing readYadeText(const std::string& path, const std::optional<Mat3>& cell, bool* cellFromFile) {
  LineReader in(path);
  Packing p;
  bool haveCell = false;
  for (std::vector<std::string> w; in.next(w, true);) {
    if (w.empty()) continue;
    if (w[0][0] == '#') {
      // "# hSize ..." or "#hSize ..." (and "cell"): the header's cell.
      if (w[0].size() > 1) w[0] = w[0].substr(1);
      else w.erase(w.begin());
      if (w.empty() || (w[0] != "hSize" && w[0] != "cell")) continue;
      if (w.size() != 10 && !(w[0] == "cell" && w.size() == 4))
        in.fail("the header's " + w[0] + " needs " + (w[0] == "cell" ? "3 edges or " : "") + "9 numbers");
      double v[9];
      in.numbers(w, 1, w.size() - 1, v, {"cell entry"});
      p.cell = cellFrom(in, v, w.size() - 1);
      haveCell = true;
      continue;
    }
    in.sphere(w, 0, p);
  }
  if (haveCell && cell && !cell->isApprox(p.cell, 1e-12))
    badInput(path + ": the file's header gives a periodic cell and so does the campaign (sample.packing_cell_mm), "
                    "and they differ; accepted: one of the two");
  if (!haveCell) {
    if (!cell)
      badInput(path + ": YADE text without a '# hSize' (or '# cell') header line; accepted: the cell in the header, "
                      "or sample.packing_cell_mm in the campaign");
    p.cell = *cell;
  }
  if (cellFromFile) *cellFromFile = haveCell;
  return p;
}

// ---- LAMMPS data -------------------------------------------------------------------------------------

void writeLammpsData(const std::string& path, const Packing& p, double density) {
  // LAMMPS's cell is a = (lx,0,0), b = (xy,ly,0), c = (xz,yz,lz): rotate H's columns into that form
  // (Gram–Schmidt; an H already in it is kept exactly).
  const Mat3& h = p.cell;
  Mat3 rotation = Mat3::Identity(), r = h;
  if (h(1, 0) != 0 || h(2, 0) != 0 || h(2, 1) != 0) {
    const Vec3 a = h.col(0), b = h.col(1);
    const Vec3 ex = a.normalized();
    const Vec3 ey = (b - b.dot(ex) * ex).normalized();
    const Vec3 ez = ex.cross(ey);
    rotation.row(0) = ex.transpose();
    rotation.row(1) = ey.transpose();
    rotation.row(2) = ez.transpose();
    r = rotation * h;
    r(1, 0) = r(2, 0) = r(2, 1) = 0;
  }
  writeAtomically(path, [&](std::ostream& out) {
    out << "LAMMPS data file written by sgf-mc (atom_style sphere, units si)\n\n"
        << p.radius.size() << " atoms\n1 atom types\n\n"
        << "0 " << r(0, 0) << " xlo xhi\n0 " << r(1, 1) << " ylo yhi\n0 " << r(2, 2) << " zlo zhi\n";
    if (r(0, 1) != 0 || r(0, 2) != 0 || r(1, 2) != 0)
      out << r(0, 1) << ' ' << r(0, 2) << ' ' << r(1, 2) << " xy xz yz\n";
    out << "\nAtoms # sphere\n\n";
    writeSpheres(out, p, rotation, true, density);
  });
}

Packing readLammpsData(const std::string& path) {
  LineReader in(path);
  Packing p;
  std::vector<std::string> w;
  if (!in.next(w)) badInput(path + ": the file is empty");  // LAMMPS: the first line is a title
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, tilt[3] = {0, 0, 0};
  bool bounds[3] = {false, false, false};
  long long atoms = -1;
  std::string section;
  std::vector<std::array<long long, 3>> images;
  const char* const axis[3] = {"x", "y", "z"};
  while (in.next(w, true)) {
    std::string comment;
    for (std::size_t k = 0; k < w.size(); ++k)
      if (w[k][0] == '#') {
        for (std::size_t j = k; j < w.size(); ++j) comment += (j > k ? " " : "") + w[j];
        w.resize(k);
        break;
      }
    if (w.empty()) continue;
    const bool numeric = std::isdigit(static_cast<unsigned char>(w[0][0])) || w[0][0] == '-' || w[0][0] == '+' || w[0][0] == '.';
    if (!numeric) {
      section = w[0];
      if (section == "Atoms" && !comment.empty() && comment.find("sphere") == std::string::npos)
        in.fail("the Atoms section is '" + comment + "'; accepted: atom_style sphere (id type diameter density x y z)");
      continue;
    }
    if (section.empty()) {  // the header
      const std::string last = w.back();
      if (w.size() == 2 && last == "atoms") {
        if (!isInteger(w[0])) in.fail("the atom count '" + w[0] + "' is not a whole number");
        atoms = std::stoll(w[0]);
      }
      for (int k = 0; k < 3; ++k)
        if (w.size() == 4 && w[2] == std::string(axis[k]) + "lo" && w[3] == std::string(axis[k]) + "hi") {
          lo[k] = in.number(w[0], w[2]);
          hi[k] = in.number(w[1], w[3]);
          if (!(hi[k] > lo[k])) in.fail(w[3] + " must be larger than " + w[2]);
          bounds[k] = true;
        }
      if (w.size() == 6 && w[3] == "xy") in.numbers(w, 0, 3, tilt, {"xy", "xz", "yz"});
      continue;
    }
    if (section != "Atoms") continue;
    if (w.size() != 7 && w.size() != 10)
      in.fail("expected 'id type diameter density x y z' and optionally 3 image flags (atom_style sphere)");
    // Columns: id type diameter density x y z → the sphere reader wants x y z d.
    std::vector<std::string> s = {w[4], w[5], w[6], w[2]};
    in.sphere(s, 0, p, 0.5);
    in.number(w[3], "density");
    std::array<long long, 3> image = {0, 0, 0};
    if (w.size() == 10)
      for (int k = 0; k < 3; ++k) image[k] = static_cast<long long>(in.number(w[7 + k], "image flag"));
    images.push_back(image);
  }
  if (atoms < 0) badInput(path + ": no 'N atoms' line in the header; accepted: a LAMMPS data file (atom_style sphere)");
  for (int k = 0; k < 3; ++k)
    if (!bounds[k])
      badInput(path + ": no '" + axis[k] + "lo " + axis[k] + "hi' line in the header; accepted: a LAMMPS data file");
  if (p.radius.size() != static_cast<std::size_t>(atoms))
    badInput(path + ": header says " + std::to_string(atoms) + " atoms, the Atoms section has " +
             std::to_string(p.radius.size()));
  p.cell << hi[0] - lo[0], tilt[0], tilt[1], 0, hi[1] - lo[1], tilt[2], 0, 0, hi[2] - lo[2];
  const Vec3 origin(lo[0], lo[1], lo[2]);
  for (std::size_t i = 0; i < p.radius.size(); ++i) {
    p.position[i] -= origin;
    for (int k = 0; k < 3; ++k)
      if (images[i][k] != 0) p.position[i] += static_cast<double>(images[i][k]) * p.cell.col(k);
  }
  return p;
}

// ---- any format --------------------------------------------------------------------------------------

PackingFormat detectPackingFormat(const std::string& path) {
  LineReader in(path);
  std::vector<std::string> w;
  bool blank = true;
  for (int k = 0; k < 200 && in.next(w, true); ++k) {
    if (w.empty()) continue;
    blank = false;
    if (k == 0 && w.size() >= 3 && w[0] == "#" && w[1] == "sgf-mc" && w[2] == "packing") return PackingFormat::Sgf;
    if (w[0] == "cell" && w.size() == 10) return PackingFormat::Sgf;
    if (w.size() >= 2 && isInteger(w[0]) && w[1] == "atoms") return PackingFormat::Lammps;
  }
  if (blank) badInput(path + ": the packing file is empty");
  return PackingFormat::Yade;
}

PackingRead readPacking(const std::string& path, PackingFormat format, const std::optional<Mat3>& cell) {
  PackingRead r;
  // Detection also refuses an empty file, whatever the format.
  const PackingFormat detected = detectPackingFormat(path);
  r.format = format == PackingFormat::Auto ? detected : format;
  switch (r.format) {
    case PackingFormat::Sgf: r.packing = readPackingText(path); break;
    case PackingFormat::Lammps: r.packing = readLammpsData(path); break;
    default: r.packing = readYadeText(path, cell, &r.cellFromFile); break;
  }
  if (r.format != PackingFormat::Yade && cell)
    badInput(path + ": a " + std::string(toString(r.format)) +
             " file carries its own periodic cell; accepted: no sample.packing_cell_mm for it");
  Packing& p = r.packing;
  if (p.radius.empty()) badInput(path + ": has no particles (" + toString(r.format) + " format)");
  const double rMax = *std::max_element(p.radius.begin(), p.radius.end());
  const Mat3 inverse = p.cell.inverse();
  for (int k = 0; k < 3; ++k) {
    const double width = 1.0 / inverse.row(k).norm();
    if (!(width > 2 * rMax)) {
      char text[200];
      std::snprintf(text, sizeof text,
                    ": periodic cell too small for its largest grain: width %.6g m across cell axis %d is not above "
                    "its diameter 2·r_max = %.6g m",
                    width, k, 2 * rMax);
      badInput(path + text);
    }
  }
  // Periodic images are the same packing: centres outside [0, 1)³ in reduced coordinates are wrapped.
  for (Vec3& x : p.position) {
    const Vec3 s = inverse * x;
    const Vec3 shift(std::floor(s.x()), std::floor(s.y()), std::floor(s.z()));
    if (shift.isZero()) continue;
    x -= p.cell * shift;
    ++r.wrapped;
  }
  return r;
}

void writePacking(const std::string& path, const Packing& packing, PackingFormat format) {
  switch (format) {
    case PackingFormat::Yade: writeYadeText(path, packing); break;
    case PackingFormat::Lammps: writeLammpsData(path, packing); break;
    default: writePackingText(path, packing); break;
  }
}

std::string packingFingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) badInput(path + ": cannot open packing file");
  std::uint64_t h = 0xcbf29ce484222325ull;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[i]);
      h *= 0x100000001b3ull;
    }
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

double voidRatio(const Packing& p) {
  double solid = 0;
  for (double r : p.radius) solid += 4.0 / 3.0 * M_PI * r * r * r;
  return (std::abs(p.cell.determinant()) - solid) / solid;
}

double massMedianDiameter(const Packing& p) {
  if (p.radius.empty()) return 0;
  std::vector<double> r = p.radius;
  std::sort(r.begin(), r.end());
  double total = 0;
  for (double x : r) total += x * x * x;
  double sum = 0;
  for (double x : r) {
    sum += x * x * x;
    if (sum >= 0.5 * total) return 2 * x;
  }
  return 2 * r.back();
}

}  // namespace sgf
