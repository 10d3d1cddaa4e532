#pragma once
// Verlet neighbour list in compressed rows with the contact history beside it, remapped by
// particle-id pair after each rebuild.
// Row i holds the candidate partners j > i of particle i with the periodic shift n of j's image
// (l = x_j + H·n − x_i). A candidate is "active" while the spheres overlap; its history (shear force,
// rolling and twisting moments) lives in the same slot and is carried over a rebuild by matching
// (i, j, n), where n is corrected for the wrap of both particles into the cell.
#include <cstdint>
#include <vector>

#include "Particles.h"
#include "PeriodicCell.h"

namespace sgf {

struct ContactList {
  std::vector<std::int32_t> rowStart;  // size N+1
  std::vector<std::int32_t> partner;   // j of each candidate
  std::vector<std::uint8_t> shift;     // PeriodicCell::shiftCode of each candidate
  std::vector<std::uint8_t> active;    // 1 while overlapping
  std::vector<Vec3> shearForce;        // F_s on j [N]
  std::vector<Vec3> rollingMoment;     // M_r on j [N·m]; empty for a law without rolling
  std::vector<double> twistingMoment;  // M_tw on j along n [N·m]; empty for a law without twisting
  // Constants of each candidate pair under the engine's law: k_n [N/m], and 1/(2·k_t) and
  // 1/(2·k_t·r_i·r_j), which turn a slip's change of stored energy into its loss. Derived, not state:
  // a build or a renumbering leaves them empty, and the engine refreshes them before its next force
  // pass, so the law spends no division on them.
  std::vector<double> normalStiffness, shearCompliance, rotationCompliance;

  // Reference state of the last build, for the rebuild criterion.
  std::vector<Vec3> s0;
  Mat3 h0 = Mat3::Identity();
  Mat3 h0Inverse = Mat3::Identity();
  double skin = 0;         // [m]
  double cutoffMax = 0;    // 2·r_max + skin [m]
  std::uint64_t builds = 0;

  std::size_t candidates() const { return partner.size(); }
};

/// Wraps every particle into [0,1)³ and rebuilds the candidate list from a cell grid in reduced
/// coordinates, keeping the history of surviving contacts. Throws if the cell is thinner than one
/// contact range (2·r_max + skin) in some direction.
void rebuildContactList(ContactList& list, Particles& p, const PeriodicCell& cell, double skin, bool rolling,
                        bool twisting);

/// True when some pair may have approached by more than the skin since the last build:
/// 2·max|w_i| + |H·H0⁻¹ − I|·cutoff ≥ skin, with w_i = H·(s_i − s0_i) the fluctuating displacement
/// and the second term bounding the affine change of any branch vector in the list.
bool contactListExpired(const ContactList& list, const PeriodicCell& cell, double maxDisplacement);

}  // namespace sgf
