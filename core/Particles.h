#pragma once
// Particles as a structure of arrays (one array per property), spheres only.
// `id` is stable: storage may be reordered (spatial sort, METIS order) without changing meaning.
#include <cstdint>
#include <utility>
#include <vector>

#include "Vec.h"

namespace sgf {

struct Particles {
  std::vector<std::uint64_t> id;
  std::vector<Vec3> s;        // reduced (cell) coordinates; x = H·s. Wrapped into [0,1) at each list rebuild.
  std::vector<Vec3> x;        // Cartesian position [m], derived: H·s, refreshed every step
  std::vector<Vec3> v;        // fluctuating velocity [m/s]: absolute velocity minus the homogeneous flow L·x
  std::vector<Vec3> omega;    // angular velocity [rad/s]
  std::vector<Vec3> force;    // [N]
  std::vector<Vec3> torque;   // [N·m]
  std::vector<double> radius;       // [m]
  std::vector<double> mass;         // [kg]
  std::vector<double> inertia;      // [kg·m²], 2/5·m·r²
  std::vector<double> stiffness;    // per-particle spring k_i [N/m] of the contact law (core/README.md §2)
  // Derived from mass and inertia (refreshInverse), so the integrator multiplies instead of dividing;
  // 1/m is the same double wherever it is computed, so the trajectory is bit-identical either way.
  // One per component, so the velocity update is one elementwise loop over v (or ω) and these.
  std::vector<Vec3> inverseMass, inverseInertia;

  std::size_t size() const { return radius.size(); }

  /// Reorders every array so that new index k holds the particle at old index order[k].
  void permute(const std::vector<std::size_t>& order);
  void refreshInverse(std::size_t i) {
    inverseMass[i] = Vec3::Constant(1.0 / mass[i]);
    inverseInertia[i] = Vec3::Constant(1.0 / inertia[i]);
  }

  void resize(std::size_t n) {
    id.resize(n); s.resize(n); x.resize(n); v.resize(n); omega.resize(n); force.resize(n);
    torque.resize(n); radius.resize(n); mass.resize(n); inertia.resize(n); stiffness.resize(n);
    inverseMass.resize(n); inverseInertia.resize(n);
  }
};

namespace detail {
template <class T>
void permuteArray(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a = std::move(out);
}
}  // namespace detail

inline void Particles::permute(const std::vector<std::size_t>& order) {
  using detail::permuteArray;
  permuteArray(id, order); permuteArray(s, order); permuteArray(x, order); permuteArray(v, order);
  permuteArray(omega, order); permuteArray(force, order); permuteArray(torque, order);
  permuteArray(radius, order); permuteArray(mass, order); permuteArray(inertia, order);
  permuteArray(stiffness, order); permuteArray(inverseMass, order); permuteArray(inverseInertia, order);
}

}  // namespace sgf
