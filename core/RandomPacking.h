#pragma once
// Gas-like clouds: random sequential placement of spheres in a periodic cell without overlap
// (periodic images included), largest first (core/README.md §1, "Placement").
#include <vector>

#include "PeriodicCell.h"
#include "RandomStream.h"

namespace sgf {

/// Positions for spheres of the given radii [m], in the given order after sorting largest first:
/// returns the radii sorted and the positions aligned with them. Throws ErrorKind::Physical naming
/// the solid fraction reached when a sphere finds no free place in `attemptsPerSphere` tries.
struct Cloud {
  std::vector<double> radius;
  std::vector<Vec3> position;
};
Cloud placeRandomCloud(std::vector<double> radii, const PeriodicCell& cell, const RandomStream& rng,
                       int attemptsPerSphere = 5000);

}  // namespace sgf
