#pragma once
// The elementary functions of every computation that decides a trajectory: the strain path's sine, the
// cell's stretch, the PSD's log-linear interpolation, the radii's draw, the friction's tangent, and the
// normal draw of the per-sieve perturbation (RandomStream::standardNormal) (core/README.md §6).
//
// Why not <cmath>: glibc picks its sin, cos, tan, atan, exp, log and pow at load time by the CPU (an
// FMA + AVX2 variant, an FMA4 one, an SSE2 one), and the variants differ in the last bit for some
// arguments. A chaotic DEM test turns one such bit into another N_U: the same binary gave N_U 18.415 on
// this machine and 18.421 with glibc's FMA variants masked (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA).
// A new glibc release may change them too. These are written with +, −, ×, ÷ and sqrt, which IEEE 754
// rounds the same everywhere (the build never contracts them, cmake/CompilerOptions.cmake), and exact
// operations (floor, fmod, moves of bits), so they give the same bits on every x86-64 CPU and with every
// libm. Each is within 1 ulp of the true value, tan within 2.2 (tests/core/test_portable_math.cc measures
// them against long double). Cost: sin 13 ns (glibc 16), exp 16 and log 11 (glibc 6); a cyclic step at
// 3000 particles calls five of them, 0.05 % of its 170 µs. None is used in the pair loop.
namespace sgf::portable {

double sin(double x);  // accurate for |x| < 1.6e6 rad; beyond that deterministic but not accurate
double cos(double x);  // as sin
double tan(double x);  // as sin, within 2.2 ulp (a quotient of two kernels)
double atan(double x);
double exp(double x);
double log(double x);  // NaN below 0, −inf at 0
double cbrt(double x);

}  // namespace sgf::portable
