#include "PortableMath.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

// The reductions follow fdlibm's (Sun, 1993): exp and log by ln 2 with a split constant, sin and cos by
// π/2 in 33-bit pieces, atan by four breakpoints. The polynomials are Taylor series carried far enough
// that their truncation is below 0.05 ulp on the reduced range, so every coefficient is a quotient of two
// integers the compiler rounds once. Every constant below was checked against 80-digit values.
namespace sgf::portable {

namespace {

constexpr double fromBits(std::uint64_t b) { return std::bit_cast<double>(b); }
std::uint64_t bitsOf(double x) { return std::bit_cast<std::uint64_t>(x); }
int biasedExponent(double x) { return static_cast<int>((bitsOf(x) >> 52) & 0x7ff); }

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr double kLn2Hi = fromBits(0x3fe62e42fee00000);  // ln 2 to 32 bits: k·kLn2Hi is exact for |k| < 2^21
constexpr double kLn2Lo = fromBits(0x3dea39ef35793c76);  // ln 2 − kLn2Hi
constexpr double kInvLn2 = fromBits(0x3ff71547652b82fe);
constexpr double kSqrt2 = fromBits(0x3ff6a09e667f3bcd);

constexpr double kInvPio2 = fromBits(0x3fe45f306dc9c883);
constexpr double kPio2[3] = {fromBits(0x3ff921fb54400000), fromBits(0x3dd0b4611a600000),
                             fromBits(0x3ba3198a2e000000)};  // π/2 in three 33-bit pieces
constexpr double kPio2Tail[3] = {fromBits(0x3dd0b4611a626331), fromBits(0x3ba3198a2e037073),
                                 fromBits(0x397b839a252049c1)};  // π/2 minus the pieces up to k
constexpr double kPio4 = fromBits(0x3fe921fb54442d18);
constexpr double kReducibleLimit = 1647099.3291652855;  // 2^20·π/2: n·kPio2[k] stays exact below it

/// y·2^k rounded once, for 0.5 ≤ y < 2 and −1075 ≤ k ≤ 1024 (the range exp needs): a subnormal result
/// is scaled into the normal range first, exactly, so that only the last multiplication rounds.
double scaleByPowerOfTwo(double y, int k) {
  const auto power = [](int e) { return fromBits(static_cast<std::uint64_t>(e + 1023) << 52); };
  if (k > 1023) return y * power(1023) * power(k - 1023);
  if (k < -1022) return y * power(k + 54) * power(-54);
  return y * power(k);
}

/// sin(x + y) for |x| ≤ π/4 and |y| ≤ ulp(x)/2 (y the tail of a reduction, or 0).
double sinKernel(double x, double y) {
  constexpr double s1 = -1.0 / 6, s2 = 1.0 / 120, s3 = -1.0 / 5040, s4 = 1.0 / 362880, s5 = -1.0 / 39916800,
                   s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0, s8 = 1.0 / 355687428096000.0;
  const double z = x * x, v = z * x;
  const double r = s2 + z * (s3 + z * (s4 + z * (s5 + z * (s6 + z * (s7 + z * s8)))));
  if (y == 0) return x + v * (s1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * s1);
}

/// cos(x + y) on the same range: 1 − x²/2 is split so that its rounding error is carried.
double cosKernel(double x, double y) {
  constexpr double c1 = 1.0 / 24, c2 = -1.0 / 720, c3 = 1.0 / 40320, c4 = -1.0 / 3628800, c5 = 1.0 / 479001600,
                   c6 = -1.0 / 87178291200.0, c7 = 1.0 / 20922789888000.0, c8 = -1.0 / 6402373705728000.0;
  const double z = x * x;
  const double r = z * (c1 + z * (c2 + z * (c3 + z * (c4 + z * (c5 + z * (c6 + z * (c7 + z * c8)))))));
  const double hz = 0.5 * z, w = 1 - hz;
  return w + (((1 - w) - hz) + (z * r - x * y));
}

struct Reduced {
  int quadrant;  // n mod 4
  double hi, lo;  // x − n·π/2 = hi + lo, |hi| ≤ π/4 (a little more when n is rounded near a boundary)
};

/// x − n·π/2 with n the nearest integer to x·2/π, to about 118 bits where cancellation needs them.
/// Beyond kReducibleLimit x is first taken modulo the double nearest 2π (fmod is exact everywhere):
/// deterministic, but no longer accurate; nothing in sgf-mc gets there.
Reduced reduceByHalfPi(double x) {
  if (std::fabs(x) >= kReducibleLimit) x = std::fmod(x, 4 * kPio4 * 2);
  const double ax = std::fabs(x);
  const double fn = std::floor(ax * kInvPio2 + 0.5);
  double r = ax - fn * kPio2[0];  // exact: fn·kPio2[0] has at most 53 bits below kReducibleLimit
  double w = fn * kPio2Tail[0];
  double hi = r - w;
  const int ex = biasedExponent(ax);
  for (int k = 1; k < 3 && ex - biasedExponent(hi) > (k == 1 ? 16 : 49); ++k) {
    const double t = r;
    w = fn * kPio2[k];
    r = t - w;
    w = fn * kPio2Tail[k] - ((t - r) - w);
    hi = r - w;
  }
  double lo = (r - hi) - w;
  int n = static_cast<int>(static_cast<std::int64_t>(fn) & 3);
  if (x < 0) {
    hi = -hi;
    lo = -lo;
    n = (4 - n) & 3;
  }
  return {n, hi, lo};
}

}  // namespace

double sin(double x) {
  if (!std::isfinite(x)) return x - x;
  if (std::fabs(x) < 0x1p-26) return x;  // x³/6 is below half an ulp of x; keeps the sign of −0
  if (std::fabs(x) <= kPio4) return sinKernel(x, 0);
  const Reduced a = reduceByHalfPi(x);
  switch (a.quadrant) {
    case 0: return sinKernel(a.hi, a.lo);
    case 1: return cosKernel(a.hi, a.lo);
    case 2: return -sinKernel(a.hi, a.lo);
    default: return -cosKernel(a.hi, a.lo);
  }
}

double cos(double x) {
  if (!std::isfinite(x)) return x - x;
  if (std::fabs(x) <= kPio4) return cosKernel(x, 0);
  const Reduced a = reduceByHalfPi(x);
  switch (a.quadrant) {
    case 0: return cosKernel(a.hi, a.lo);
    case 1: return -sinKernel(a.hi, a.lo);
    case 2: return -cosKernel(a.hi, a.lo);
    default: return sinKernel(a.hi, a.lo);
  }
}

double tan(double x) {
  if (!std::isfinite(x)) return x - x;
  if (std::fabs(x) < 0x1p-27) return x;
  if (std::fabs(x) <= kPio4) return sinKernel(x, 0) / cosKernel(x, 0);
  const Reduced a = reduceByHalfPi(x);
  const double s = sinKernel(a.hi, a.lo), c = cosKernel(a.hi, a.lo);
  return (a.quadrant & 1) ? -c / s : s / c;
}

double atan(double x) {
  if (std::isnan(x)) return x;
  constexpr double kAtanHi[4] = {fromBits(0x3fddac670561bb4f), fromBits(0x3fe921fb54442d18),
                                 fromBits(0x3fef730bd281f69b), fromBits(0x3ff921fb54442d18)};  // atan 0.5, 1, 1.5, ∞
  constexpr double kAtanLo[4] = {fromBits(0x3c7a2b7f222f65e2), fromBits(0x3c81a62633145c07),
                                 fromBits(0x3c7007887af0cbbd), fromBits(0x3c91a62633145c07)};
  const double ax = std::fabs(x);
  if (ax < 0x1p-28) return x;
  int id;
  double t;
  if (ax < 7.0 / 16) { id = -1; t = ax; }
  else if (ax < 11.0 / 16) { id = 0; t = (2 * ax - 1) / (2 + ax); }
  else if (ax < 19.0 / 16) { id = 1; t = (ax - 1) / (ax + 1); }
  else if (ax < 39.0 / 16) { id = 2; t = (ax - 1.5) / (1 + 1.5 * ax); }
  else { id = 3; t = -1 / ax; }
  // atan t = t − t·z·q(z), q(z) = 1/3 − z/5 + z²/7 − …; |t| < 7/16 makes z < 0.192, and 26 terms leave
  // z^26/55 < 1e-20.
  const double z = t * t;
  double q = 0;
  for (int k = 26; k >= 1; --k) q = (k % 2 ? 1.0 : -1.0) / (2 * k + 1) + z * q;
  const double tail = t * z * q;
  const double a = id < 0 ? t - tail : kAtanHi[id] - ((tail - kAtanLo[id]) - t);
  return x < 0 ? -a : a;
}

double exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893383973096) return kInf;
  if (x < -745.13321910194110842) return 0;
  const double kd = x * kInvLn2;
  const double fk = std::floor(kd + 0.5);
  const double hi = x - fk * kLn2Hi, lo = fk * kLn2Lo;
  const double r = hi - lo;  // |r| ≤ ln2/2
  // e^r = 1 + r + r²·P(r), P the Taylor series to r^11 (truncation r^14/14! < 5e-18).
  constexpr double c[12] = {1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 720, 1.0 / 5040, 1.0 / 40320,
                            1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800.0};
  double p = c[11];
  for (int k = 10; k >= 0; --k) p = c[k] + r * p;
  // 1 + hi exactly as a sum and its error (|hi| < 1), so that only the last addition rounds at full weight.
  const double one = 1 + hi, oneError = (1 - one) + hi;
  const double y = one + (oneError - (lo - r * r * p));
  return scaleByPowerOfTwo(y, static_cast<int>(fk));
}

double log(double x) {
  if (std::isnan(x)) return x;
  if (x < 0) return kNaN;
  if (x == 0) return -kInf;
  if (x == kInf) return x;
  int e = 0;
  if (biasedExponent(x) == 0) {  // subnormal
    x *= 0x1p54;
    e = -54;
  }
  const std::uint64_t b = bitsOf(x);
  e += biasedExponent(x) - 1023;
  double m = fromBits((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  if (m > kSqrt2) {
    m *= 0.5;
    ++e;
  }
  // log m = log(1 + f) = f − hfsq + s·(hfsq + R), s = f/(2 + f), R = Σ 2 s^{2i}/(2i + 1): that is
  // 2 atanh s with the leading 2s written as f − s·f so that f, exact, carries the result.
  const double f = m - 1;
  const double hfsq = 0.5 * f * f, s = f / (2 + f), z = s * s;
  double poly = 2.0 / 21;
  for (int i = 9; i >= 1; --i) poly = 2.0 / (2 * i + 1) + z * poly;
  const double rs = z * poly;
  const double dk = e;
  return dk * kLn2Hi - ((hfsq - (s * (hfsq + rs) + dk * kLn2Lo)) - f);
}

double cbrt(double x) {
  if (x == 0 || !std::isfinite(x)) return x;
  const double ax = std::fabs(x);
  double y = exp(log(ax) / 3);
  y -= (y - ax / (y * y)) / 3;  // one Newton step from a guess within a few ulp
  return x < 0 ? -y : y;
}

}  // namespace sgf::portable
