#include "DegradationModel.h"

#include <algorithm>
#include <cmath>

namespace sgf {

double alloteyElNaggarDelta(double damage, double theta, double deltaFailure) {
  const double d = std::clamp(damage, 0.0, 1.0);
  const double shape = std::pow(1.0 - std::pow(1.0 - d, theta), 1.0 / theta);
  return 1.0 + (deltaFailure - 1.0) * shape;
}

double cyclesToFailure(double csr, double ks, double s1) { return std::pow(10.0, (s1 - csr) / ks); }

}  // namespace sgf
