#include "RandomPacking.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "Error.h"

namespace sgf {

Cloud placeRandomCloud(std::vector<double> radii, const PeriodicCell& cell, const RandomStream& rng,
                       int attemptsPerSphere) {
  std::sort(radii.begin(), radii.end(), std::greater<>());
  Cloud cloud;
  if (radii.empty()) return cloud;
  const double rMax = radii.front();
  int bins[3];
  for (int k = 0; k < 3; ++k) bins[k] = std::max(1, static_cast<int>(std::floor(cell.width(k) / (2 * rMax))));
  const bool grid = bins[0] >= 3 && bins[1] >= 3 && bins[2] >= 3;
  if (!grid) bins[0] = bins[1] = bins[2] = 1;
  std::vector<std::vector<int>> members(static_cast<std::size_t>(bins[0]) * bins[1] * bins[2]);
  std::vector<Vec3> reduced;
  cloud.radius.reserve(radii.size());
  cloud.position.reserve(radii.size());
  reduced.reserve(radii.size());

  const Mat3& h = cell.h();
  double placedVolume = 0;
  for (const double r : radii) {
    bool placed = false;
    for (int attempt = 0; attempt < attemptsPerSphere && !placed; ++attempt) {
      const Vec3 s(rng.uniform(), rng.uniform(), rng.uniform());
      int c[3];
      for (int k = 0; k < 3; ++k) c[k] = std::min(static_cast<int>(s[k] * bins[k]), bins[k] - 1);
      bool free = true;
      const int span = grid ? 1 : 0;
      for (int dz = -span; dz <= span && free; ++dz)
        for (int dy = -span; dy <= span && free; ++dy)
          for (int dx = -span; dx <= span && free; ++dx) {
            const int bx = (c[0] + dx + bins[0]) % bins[0], by = (c[1] + dy + bins[1]) % bins[1],
                      bz = (c[2] + dz + bins[2]) % bins[2];
            for (const int j : members[bx + bins[0] * (by + bins[1] * bz)]) {
              Vec3 ds = reduced[j] - s;
              for (int k = 0; k < 3; ++k) ds[k] -= std::round(ds[k]);  // nearest image
              const double reach = r + cloud.radius[j];
              if ((h * ds).squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      members[c[0] + bins[0] * (c[1] + bins[1] * c[2])].push_back(static_cast<int>(reduced.size()));
      reduced.push_back(s);
      cloud.radius.push_back(r);
      cloud.position.push_back(h * s);
      placedVolume += 4.0 / 3.0 * M_PI * r * r * r;
      placed = true;
    }
    if (!placed) {
      std::ostringstream os;
      os << "cannot place sphere " << cloud.radius.size() + 1 << " of " << radii.size() << " (radius " << r
         << " m) without overlap after " << attemptsPerSphere << " tries: the cloud jammed at solid fraction "
         << placedVolume / cell.volume() << "; use a larger cell or fewer particles";
      throw Error(ErrorKind::Physical, os.str());
    }
  }
  return cloud;
}

}  // namespace sgf
