#include "RandomStream.h"

#include <cmath>
#include <cstring>

#include "PortableMath.h"

namespace sgf {

namespace {
std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  return h;
}
}  // namespace

std::uint64_t streamSeed(std::uint64_t campaignSeed, std::string_view name, double covValue,
                         std::uint64_t realization) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  h = fnv(h, &campaignSeed, sizeof campaignSeed);
  h = fnv(h, name.data(), name.size());
  std::uint64_t covBits = 0;
  const double cov = covValue == 0 ? 0.0 : covValue;  // −0 and +0 are the same COV
  std::memcpy(&covBits, &cov, sizeof cov);
  h = fnv(h, &covBits, sizeof covBits);
  h = fnv(h, &realization, sizeof realization);
  return splitmix(h);
}

RandomStream::RandomStream(std::uint64_t seed) : rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
  // mt19937 in GSL takes an unsigned long seed; 0 selects GSL's default, so fold the 64 bits to non-zero.
  unsigned long s = static_cast<unsigned long>(seed ^ (seed >> 32));
  gsl_rng_set(rng_.get(), s == 0 ? 1 : s);
}

double RandomStream::standardNormal() const {
  double x, y, r2;
  do {
    x = -1 + 2 * gsl_rng_uniform_pos(rng_.get());
    y = -1 + 2 * gsl_rng_uniform_pos(rng_.get());
    r2 = x * x + y * y;
  } while (r2 > 1.0 || r2 == 0);
  return y * std::sqrt(-2.0 * portable::log(r2) / r2);
}

}  // namespace sgf
