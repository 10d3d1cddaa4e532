#pragma once
// Where the energy of a run went (all in J). The balance
//   initial + boundaryWork + parameterJumps = elastic + kinetic + friction + rolling + damping
// closes to the integrator's O(Δt²) error; Engine::energyImbalance() measures it.
namespace sgf {

struct EnergyLedger {
  double initial = 0;               // elastic + kinetic energy when the ledger was started
  double boundaryWork = 0;          // work done on the sample by the deforming cell, −∫ V σ:L dt
  double parameterJumps = 0;        // jumps of stored elastic energy when contact parameters change
  double frictionDissipation = 0;   // Coulomb sliding
  double rollingDissipation = 0;    // rolling and twisting moment caps
  double dampingDissipation = 0;    // local non-viscous damping
};

}  // namespace sgf
