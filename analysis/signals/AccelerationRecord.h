#pragma once
// A ground-motion acceleration time history at a constant time step, the common currency of the
// AT2 reader, the synthetic generator and the site response (analysis/seismic/README.md), with the few operations
// every source needs: PGA, scaling to a target PGA, integration and drift (baseline) correction.
#include <string>
#include <vector>

namespace sgf {

inline constexpr double kStandardGravity = 9.80665;  // g [m/s²], for records given in g

struct AccelerationRecord {
  double dt = 0;               // time step [s], > 0
  std::vector<double> accel;   // ground acceleration [m/s²], sample k at t = k·dt
  std::string name;            // e.g. the AT2 file's stem or "synthetic-short-seed42"
  std::string description;     // free text (the AT2 event/station line), may be empty

  std::size_t size() const { return accel.size(); }
  double duration() const { return accel.empty() ? 0.0 : dt * static_cast<double>(accel.size() - 1); }  // [s]
  /// Peak ground acceleration max|a| [m/s²].
  double pga() const;
};

/// A copy scaled by targetPga/pga() so its PGA is targetPga [m/s²] (e.g. 0.25·kStandardGravity).
/// Throws sgf::Error(BadInput) for targetPga < 0 or a record of zero PGA with targetPga > 0.
AccelerationRecord scaledToPga(const AccelerationRecord& record, double targetPga);

/// Cumulative trapezoidal integral, y[0] = initial: velocity [m/s] from acceleration, displacement [m]
/// from velocity, both with the record's dt [s].
std::vector<double> integrateTrapezoid(const std::vector<double>& rate, double dt, double initial = 0.0);

/// Removes drift: subtracts w(t)·(c0 + c1·t) from the acceleration, with c0, c1 chosen so that the
/// trapezoidal velocity and displacement at the last sample are both zero (to round-off), starting
/// from rest. weight empty → w ≡ 1 (a linear acceleration baseline); otherwise one weight per sample
/// (the synthetic generator passes its envelope so the correction vanishes where the motion does).
/// Throws sgf::Error(BadInput) for fewer than 3 samples or a weight of the wrong size.
void removeDrift(AccelerationRecord& record, const std::vector<double>& weight = {});

}  // namespace sgf
