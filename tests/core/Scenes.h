#pragma once
// Small scenes shared by the engine tests.
#include <cmath>
#include <vector>

#include "Engine.h"
#include "IsotropicCompression.h"
#include "RandomPacking.h"

namespace sgf::test {

/// A frictional law with every part switched on or off as asked, other values as core/README.md §2's defaults.
inline ContactParams law(bool rolling = true, double frictionDeg = 15) {
  ContactParams p;
  p.rolling = rolling;
  p.frictionDeg = frictionDeg;
  return p;
}

inline EngineSettings settings(double density = 1e13, double damping = 0.2) {
  EngineSettings s;
  s.density = density;
  s.damping = damping;
  return s;
}

/// A gas-like cloud of n spheres, radii log-uniform in [rMin, 3·rMin], at the given solid fraction.
inline Engine cloud(int n, double solidFraction, const Mat3& shape, const ContactParams& law,
                    const EngineSettings& settings, std::uint64_t seed = 7, double rMin = 5e-5) {
  RandomStream rng(seed);
  std::vector<double> radii(static_cast<std::size_t>(n));
  double solid = 0;
  for (double& r : radii) {
    r = rMin * std::pow(3.0, rng.uniform());
    solid += 4.0 / 3.0 * M_PI * r * r * r;
  }
  const double scale = std::cbrt(solid / solidFraction / shape.determinant());
  const PeriodicCell cell(shape * scale);
  const Cloud c = placeRandomCloud(radii, cell, rng);
  Engine e(cell, settings, law);
  for (std::size_t i = 0; i < c.radius.size(); ++i) e.addParticle(c.position[i], c.radius[i], 1000 + i);
  return e;
}

/// A cloud compressed isotropically to p ≈ σ0 = 100 kPa (loose tolerances: a test scene, not a sample).
inline Engine densePacking(int n, const Mat3& shape, const ContactParams& law, std::uint64_t seed = 7) {
  ContactParams compaction = law;
  compaction.frictionDeg = 10;
  Engine e = cloud(n, 0.3, shape, compaction, settings(), seed);
  CompressionOptions o;
  o.pressureTolerance = 0.05;
  o.unbalancedTolerance = 0.05;
  o.maxSteps = 200000;
  compressIsotropically(e, o);
  e.setContactParams(law);
  return e;
}

}  // namespace sgf::test
