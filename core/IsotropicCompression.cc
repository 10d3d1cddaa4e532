#include "IsotropicCompression.h"

#include <algorithm>
#include <cmath>

#include "Error.h"

namespace sgf {

CompressionResult compressIsotropically(Engine& engine, const CompressionOptions& o) {
  CompressionResult result;
  const std::uint64_t start = engine.stepCount();
  const std::uint64_t refresh = std::max<std::uint64_t>(1, o.checkInterval / 10);
  double stiffness = 0;
  for (std::uint64_t k = 0; k < o.maxSteps; ++k) {
    if (k % refresh == 0) stiffness = engine.isotropicStiffness();
    if (k % o.checkInterval == 0) pollStop(o.stopRequested);
    const Mat3 sigma = engine.stress();
    Mat3 l = Mat3::Zero();
    bool within = true;
    for (int a = 0; a < 3; ++a) {
      const double error = sigma(a, a) - o.targetPressure;  // > 0: too much stress, expand
      within = within && std::abs(error) <= o.pressureTolerance * o.targetPressure;
      const double strain = stiffness > 0 ? o.gain * error / stiffness : -o.maxStrainPerStep;
      l(a, a) = std::clamp(strain, -o.maxStrainPerStep, o.maxStrainPerStep) / engine.timeStep();
    }
    if (o.stopAtVoidRatio > 0 && engine.voidRatio() <= o.stopAtVoidRatio) {
      result.reachedVoidRatio = true;
      break;
    }
    if (within && k % o.checkInterval == 0 && engine.unbalancedForceRatio() <= o.unbalancedTolerance) {
      result.converged = true;
      break;
    }
    engine.setVelocityGradient(l);
    engine.step();
  }
  engine.setVelocityGradient(Mat3::Zero());
  result.steps = engine.stepCount() - start;
  result.pressure = engine.meanStress();
  result.voidRatio = engine.voidRatio();
  result.unbalanced = engine.unbalancedForceRatio();
  return result;
}

}  // namespace sgf
