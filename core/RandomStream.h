#pragma once
// GSL random streams keyed by (campaign seed, stream name, COV value, realization index) (core/README.md §6).
// Every stream name of the project is listed here, in one place, so that two purposes can never
// share a stream by accident.
#include <gsl/gsl_rng.h>

#include <cstdint>
#include <memory>
#include <string_view>

namespace sgf {

namespace stream {
inline constexpr std::string_view kPsd = "psd";              // per-sieve fluctuation w_i
inline constexpr std::string_view kRadii = "radii";          // particle sizes
inline constexpr std::string_view kPlacement = "placement";  // positions of the gas-like cloud
inline constexpr std::string_view kBench = "bench";          // benchmark packings
inline constexpr std::string_view kMorrisDesign = "morris_design";        // x*, D*, P* of every Morris candidate
inline constexpr std::string_view kMorrisBootstrap = "morris_bootstrap";  // bootstrap resamples of μ*
}  // namespace stream

/// SplitMix64-finalised FNV-1a over the key: a strong, portable 64-bit mix (no std::hash).
std::uint64_t streamSeed(std::uint64_t campaignSeed, std::string_view name, double covValue,
                         std::uint64_t realization);

/// An owning GSL generator (mt19937), seeded from streamSeed().
class RandomStream {
public:
  explicit RandomStream(std::uint64_t seed);
  RandomStream(std::uint64_t campaignSeed, std::string_view name, double covValue, std::uint64_t realization)
      : RandomStream(streamSeed(campaignSeed, name, covValue, realization)) {}
  gsl_rng* get() const { return rng_.get(); }
  double uniform() const { return gsl_rng_uniform(rng_.get()); }  // [0, 1)
  /// A standard normal deviate by the polar (Marsaglia) method. It takes the uniforms GSL's
  /// gsl_ran_ugaussian takes, two per try, so the stream is GSL's except for the last bit of a log;
  /// the log is portable::log, so the draw is the same on every CPU (core/PortableMath.h).
  double standardNormal() const;

private:
  struct Free {
    void operator()(gsl_rng* r) const { gsl_rng_free(r); }
  };
  std::unique_ptr<gsl_rng, Free> rng_;
};

}  // namespace sgf
