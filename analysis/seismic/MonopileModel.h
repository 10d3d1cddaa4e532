#pragma once
// The monopile wind turbine as a beam on nonlinear Winkler springs (analysis/seismic/README.md), built from a
// TurbineSpec (geometry, masses, steel), a SoilSpec (API sand, G, ρ) and a StructureSpec (mesh,
// damping, gravity) of io/SeismicConfig.h.
//
// Mesh: nodes at the pile tip, the mudline, the pile's wall breakpoint, sea level, the pile top (=
// tower base) and the tower top, each interval split into equal elements no longer than the target
// lengths (structure.element_length_embedded_m below the mudline: the spring spacing). Each element's
// section is that of its midpoint, diameter and wall interpolated linearly along its component.
// Mass per length: steel density × area × outfitting factor; the tower's instead scaled so that it
// weighs tower.mass_t when given (the report's mass; a linear taper of the wall is only an
// approximation of the real can-by-can walls). Between the mudline and sea level the displaced water
// is added, C_a·ρ_w·πD²/4 (and the internal water πD_i²/4·ρ_w when asked).
// Point masses: the transition piece at the pile top; the RNA at the tower top with its rotary
// inertia about the tower top and its centre of mass rna_cm_above_tower_top_m above it.
// Geometric stiffness: each element carries the weight of what is above its midpoint (steel and point
// masses, not the added water); below the mudline the axial force falls linearly to zero at the tip
// (shaft friction taken uniform).
// Springs (foundation springs): one per embedded node, mudline to tip; the API p_u and k·z are
// integrated over the node's tributary length (half the adjacent elements; Gauss–Legendre), so the
// mudline node, where p_u and k·z vanish, still gets a spring. Radiation dashpot per length
// c = 2·D·ρ·V_s·(1 + 3.4/(π(1 − ν))) (Lysmer's analogue velocity; after Gazetas & Dobry 1984), V_s = √(G/ρ).
// Fixed foundation: no embedded part; the structure is clamped at the mudline.
#include <cstddef>
#include <string>
#include <vector>

#include "BeamModel.h"
#include "PySpring.h"
#include "SeismicConfig.h"

namespace sgf {

struct SoilSpringSite {
  std::size_t node = 0;
  double depth = 0;             // below the mudline [m]
  double tributaryLength = 0;   // [m]
  PySpringParams spring;        // P [N], K [N/m] over the tributary length
  double dashpot = 0;           // [N·s/m] over the tributary length
  double apiStiffness = 0;      // k·z at the node [N/m²] (per unit length), for reports
  double vesicStiffness = 0;    // Vesić's k_h from G [N/m²] (per unit length), for reports
};

struct MonopileModel {
  BeamModel beam;
  Foundation foundation = Foundation::Springs;
  std::size_t mudlineNode = 0, pileTopNode = 0, towerTopNode = 0;
  std::vector<SoilSpringSite> springs;  // mudline first, then down to the tip
  double towerMassScale = 1;     // factor on steel density × area of the tower [-]
  double steelMass = 0;          // tower + pile steel incl. outfitting [kg]
  double addedWaterMass = 0;     // [kg]
  double weight = 0;             // total weight above the mudline [N] (the mudline's axial force)
  double effectiveUnitWeight = 0;// γ′ [N/m³]
  double subgradeModulus = 0;    // k [N/m³] used
  double shearWaveSpeed = 0;     // V_s [m/s]

  /// The DOFs clamped for a fixed foundation's modal analysis (empty for springs).
  std::vector<std::size_t> fixedDofs() const;
  /// K of the beam (with geometric stiffness when `gravity`) plus the springs' initial stiffness
  /// (springs foundation) — the small-amplitude tangent.
  BandedMatrix initialStiffness(bool gravity) const;
};

MonopileModel buildMonopileModel(const TurbineSpec& turbine, const SoilSpec& soil, const StructureSpec& structure);

/// A few lines on the model: nodes, masses, the API k·z against Vesić's modulus from G along the pile.
std::string describeModel(const MonopileModel& model, const SoilSpec& soil);

}  // namespace sgf
