#pragma once
// The periodic parallelepiped cell (core/README.md §3). Columns of H are the cell vectors; a point x has
// reduced coordinates s = H⁻¹·x, and its periodic images are x + H·n, n ∈ ℤ³.
// The cell moves by a velocity gradient L, dH/dt = L·H, integrated exactly: H ← exp(L·Δt)·H, so a
// traceless L keeps det(H) constant to round-off (no drift however many steps).
#include <array>

#include "Vec.h"

namespace sgf {

class PeriodicCell {
public:
  PeriodicCell() : PeriodicCell(Mat3::Identity()) {}
  explicit PeriodicCell(const Mat3& h) { setH(h); }
  static PeriodicCell cube(double edge) { return PeriodicCell(edge * Mat3::Identity()); }

  const Mat3& h() const { return h_; }
  const Mat3& hInverse() const { return hInv_; }
  double volume() const { return volume_; }

  void setH(const Mat3& h);

  /// Advances H by exp(L·dt). Diagonal L (every triaxial path) takes per-axis exponentials exactly.
  void deform(const Mat3& velocityGradient, double dt);

  /// Perpendicular width of the cell across reduced axis k [m]: the distance between the two faces s_k = 0, 1.
  double width(int k) const { return 1.0 / hInv_.row(k).norm(); }

  /// The 27 image shifts H·n, n ∈ {-1,0,1}³, indexed by shiftCode(n).
  const std::array<Vec3, 27>& shifts() const { return shifts_; }
  static int shiftCode(int nx, int ny, int nz) { return (nx + 1) * 9 + (ny + 1) * 3 + (nz + 1); }
  static Vec3i shiftOf(int code) { return Vec3i(code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1); }

private:
  Mat3 h_, hInv_;
  double volume_ = 1;
  std::array<Vec3, 27> shifts_;
};

/// exp(A) of a 3×3 matrix: exact per-axis exponentials for diagonal A, scaling and squaring of a
/// Taylor series otherwise (|A| = |L|·Δt is tiny in every DEM step, so two or three squarings suffice).
Mat3 matrixExponential(const Mat3& a);

}  // namespace sgf
