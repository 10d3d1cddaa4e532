#pragma once
// Graph partitioning of a packing for the threaded pair loop (core/README.md §3): METIS k-way on the Verlet
// candidate graph, and the particle order that makes every part one contiguous index range.
//
// The engine's results depend on the parts (they fix the order in which forces are summed), never on
// how many threads share them out; so the part count is a function of the scene only.
#include <cstdint>
#include <vector>

#include "ContactList.h"
#include "Particles.h"

namespace sgf {

/// The parts of the candidate graph of `list` (rows of the half list, j > i): vertex weight
/// 1 + candidates of the row (the pair loop's work), unit edge weights, duplicate (i, j) pairs under
/// different image shifts merged. Deterministic (fixed METIS seed). More parts than particles, or a
/// graph METIS leaves a part empty in, give empty parts; one part needs no METIS.
std::vector<std::int32_t> partitionCandidateGraph(const ContactList& list, std::size_t particles, int parts);

/// The order (new index k holds old index order[k]) that groups particles by part, in the order of
/// localityKey within a part; `partStart` (size parts + 1) receives the index ranges.
std::vector<std::size_t> partitionOrder(const std::vector<std::int32_t>& part, const Particles& p, int parts,
                                        std::vector<std::int32_t>& partStart);

/// The Morton key (10 bits per axis) of a reduced position, wrapped into [0, 1)³.
std::uint32_t mortonKey(const Vec3& s);

/// Scenes of at least this many particles outgrow the 1 MB L2 cache (about 300 bytes of particle data
/// and candidates each): they are ordered in slabs instead of along the Morton curve, and the pair
/// loop prefetches partners' data (core/Engine.cc).
constexpr std::size_t kLargeSceneParticles = 20000;

/// The key that orders the particles of a scene of n particles for memory locality: below
/// kLargeSceneParticles the Morton key; from there on the slab key, the cell of a grid of about one
/// particle per cell (m = ⌊n^(1/3)⌋ cells per axis) numbered x fastest, then y, then z. In slab order
/// every partner of a particle lies within about m² indices of it (one layer), so the pair loop's
/// working set is two layers; along the Morton curve some neighbours are half the scene away.
std::uint32_t localityKey(const Vec3& s, std::size_t n);

/// Renumbers the candidate list for the particle order `order` (as Particles::permute): rows stay
/// sorted, a pair whose ends swap rank is flipped (partner and row exchanged, shift negated, the
/// shear force and rolling moment on the new partner negated; the twisting scalar is along the flipped
/// normal, so it stays), and the reference positions follow the particles. The list stays exactly as
/// valid as before: nothing moved.
void permuteContactList(ContactList& list, const std::vector<std::size_t>& order);

}  // namespace sgf
