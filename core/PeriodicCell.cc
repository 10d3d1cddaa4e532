#include "PeriodicCell.h"

#include <cmath>
#include <limits>

#include "Error.h"
#include "PortableMath.h"

namespace sgf {

void PeriodicCell::setH(const Mat3& h) {
  volume_ = h.determinant();
  if (!(volume_ > 0) || !std::isfinite(volume_))
    throw Error(ErrorKind::Numerical, "periodic cell degenerated (det H = " + std::to_string(volume_) + ")");
  h_ = h;
  hInv_ = h.inverse();
  for (int c = 0; c < 27; ++c) shifts_[c] = h_ * shiftOf(c).cast<double>();
}

void PeriodicCell::deform(const Mat3& l, double dt) {
  if (l.isZero(0.0)) return;
  setH(matrixExponential(l * dt) * h_);
}

Mat3 matrixExponential(const Mat3& a) {
  const bool diagonal = a(0, 1) == 0 && a(0, 2) == 0 && a(1, 0) == 0 && a(1, 2) == 0 && a(2, 0) == 0 &&
                        a(2, 1) == 0;
  if (diagonal) {
    Mat3 e = Mat3::Zero();
    for (int k = 0; k < 3; ++k) e(k, k) = portable::exp(a(k, k));
    return e;
  }
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return Mat3::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN in, NaN out
  int squarings = 0;
  double scale = 1;  // 2^squarings ≥ norm/0.5, counted exactly rather than through libm's log2
  for (double n = norm; n > 0.5; n *= 0.5) {
    ++squarings;
    scale *= 2;
  }
  const Mat3 b = a / scale;
  Mat3 term = Mat3::Identity(), sum = Mat3::Identity();
  for (int k = 1; k <= 18; ++k) {  // |b| ≤ 0.5: 0.5^18/18! is far below round-off
    term = term * b / k;
    sum += term;
  }
  for (int s = 0; s < squarings; ++s) sum = sum * sum;
  return sum;
}

}  // namespace sgf
