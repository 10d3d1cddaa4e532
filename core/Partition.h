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

/// The order (new index k holds old index order[k]) that groups particles by part, in Morton order of
/// their reduced coordinates within a part; `partStart` (size parts + 1) receives the index ranges.
std::vector<std::size_t> partitionOrder(const std::vector<std::int32_t>& part, const Particles& p, int parts,
                                        std::vector<std::int32_t>& partStart);

/// The Morton key (10 bits per axis) of a reduced position, wrapped into [0, 1)³.
std::uint32_t mortonKey(const Vec3& s);

/// Renumbers the candidate list for the particle order `order` (as Particles::permute): rows stay
/// sorted, a pair whose ends swap rank is flipped (partner and row exchanged, shift negated, the
/// shear force and rolling moment on the new partner negated; the twisting scalar is along the flipped
/// normal, so it stays), and the reference positions follow the particles. The list stays exactly as
/// valid as before: nothing moved.
void permuteContactList(ContactList& list, const std::vector<std::size_t>& order);

}  // namespace sgf
