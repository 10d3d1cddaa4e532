// Prints a hash of glibc's sin, cos, exp, log, tan, atan and pow over a million arguments: two runs
// differ when GLIBC_TUNABLES has made glibc pick other variants of them (libm_variants_test.sh).
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>

int main() {
  std::uint64_t state = 88172645463325252ULL, hash = 0xcbf29ce484222325ULL;
  for (int i = 0; i < 1000000; ++i) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    const double x = (static_cast<double>(state >> 11) * 0x1p-53 - 0.5) * 40;
    const double y = std::fabs(x) + 1e-3;
    for (const double r : {std::sin(x), std::cos(x), std::exp(x), std::log(y), std::tan(x), std::atan(x),
                           std::pow(y, 0.1 * x)})
      hash = (hash ^ std::bit_cast<std::uint64_t>(r)) * 0x100000001b3ULL;
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(hash));
}
