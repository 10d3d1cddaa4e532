#pragma once
// Small fixed-size linear algebra for the hot loops: Eigen's fixed types inline to plain scalar code.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace sgf {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec3i = Eigen::Vector3i;
}  // namespace sgf
