#include "Partition.h"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "Error.h"
#include "PeriodicCell.h"

namespace sgf {

namespace {

// Spreads the low 10 bits of v so that two zero bits separate each (for a 30-bit Morton key).
std::uint32_t spreadBits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

// Parts as contiguous blocks of the current order: for graphs METIS cannot or need not cut.
std::vector<std::int32_t> blockParts(std::size_t n, int parts) {
  std::vector<std::int32_t> part(n);
  for (std::size_t i = 0; i < n; ++i) part[i] = static_cast<std::int32_t>(i * static_cast<std::size_t>(parts) / n);
  return part;
}

}  // namespace

std::uint32_t mortonKey(const Vec3& s) {
  std::uint32_t c[3];
  for (int k = 0; k < 3; ++k) {
    const double u = s[k] - std::floor(s[k]);
    c[k] = std::min<std::uint32_t>(1023u, static_cast<std::uint32_t>(u * 1024));
  }
  return spreadBits(c[0]) | (spreadBits(c[1]) << 1) | (spreadBits(c[2]) << 2);
}

std::uint32_t localityKey(const Vec3& s, std::size_t n) {
  if (n < kLargeSceneParticles) return mortonKey(s);
  std::uint32_t m = 1;  // ⌊∛n⌋, in integers
  while (std::uint64_t{m + 1} * (m + 1) * (m + 1) <= n) ++m;
  std::uint32_t c[3];
  for (int k = 0; k < 3; ++k) {
    const double u = s[k] - std::floor(s[k]);
    c[k] = std::min<std::uint32_t>(m - 1, static_cast<std::uint32_t>(u * m));
  }
  return (c[2] * m + c[1]) * m + c[0];
}

std::vector<std::int32_t> partitionCandidateGraph(const ContactList& list, std::size_t n, int parts) {
  if (parts < 1) badInput("partition: the number of parts must be at least 1");
  if (n == 0) return {};
  if (parts == 1) return std::vector<std::int32_t>(n, 0);
  if (static_cast<std::size_t>(parts) >= n) {  // one particle per part, the rest empty
    std::vector<std::int32_t> part(n);
    std::iota(part.begin(), part.end(), 0);
    return part;
  }
  if (list.rowStart.size() != n + 1) badInput("partition: the candidate list does not match the particles");

  // Symmetric adjacency without duplicates (a pair can be a candidate under two image shifts in a
  // cell only a few contact ranges wide).
  std::vector<idx_t> degree(n, 0);
  std::vector<std::pair<idx_t, idx_t>> edges;
  edges.reserve(list.partner.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t c = list.rowStart[i]; c < list.rowStart[i + 1]; ++c)
      edges.emplace_back(static_cast<idx_t>(i), list.partner[c]);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return blockParts(n, parts);
  for (const auto& [a, b] : edges) {
    ++degree[a];
    ++degree[b];
  }
  std::vector<idx_t> xadj(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) xadj[i + 1] = xadj[i] + degree[i];
  std::vector<idx_t> adjncy(static_cast<std::size_t>(xadj[n]));
  std::vector<idx_t> fill(xadj.begin(), xadj.end() - 1);
  for (const auto& [a, b] : edges) {
    adjncy[fill[a]++] = b;
    adjncy[fill[b]++] = a;
  }
  std::vector<idx_t> vwgt(n);
  for (std::size_t i = 0; i < n; ++i) vwgt[i] = 1 + (list.rowStart[i + 1] - list.rowStart[i]);

  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 20261213;
  options[METIS_OPTION_NUMBERING] = 0;
  idx_t nvtxs = static_cast<idx_t>(n), ncon = 1, nparts = parts, objval = 0;
  std::vector<idx_t> part(n, 0);
  const int status = METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                                         &nparts, nullptr, nullptr, options, &objval, part.data());
  if (status != METIS_OK)
    throw Error(ErrorKind::Runtime, "METIS_PartGraphKway failed (status " + std::to_string(status) + ") on " +
                                        std::to_string(n) + " particles into " + std::to_string(parts) + " parts");
  return std::vector<std::int32_t>(part.begin(), part.end());
}

std::vector<std::size_t> partitionOrder(const std::vector<std::int32_t>& part, const Particles& p, int parts,
                                        std::vector<std::int32_t>& partStart) {
  const std::size_t n = p.size();
  if (part.size() != n) badInput("partition: one part per particle expected");
  std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
  partStart.assign(static_cast<std::size_t>(parts) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (part[i] < 0 || part[i] >= parts) badInput("partition: part index out of range");
    keys[i] = {(static_cast<std::uint64_t>(part[i]) << 32) | localityKey(p.s[i], n), i};
    ++partStart[static_cast<std::size_t>(part[i]) + 1];
  }
  std::partial_sum(partStart.begin(), partStart.end(), partStart.begin());
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keys[k].second;
  return order;
}

void permuteContactList(ContactList& list, const std::vector<std::size_t>& order) {
  const std::size_t n = order.size();
  if (list.rowStart.size() != n + 1) return;  // no list yet: the next build makes one
  std::vector<std::int32_t> newOf(n);
  for (std::size_t k = 0; k < n; ++k) newOf[order[k]] = static_cast<std::int32_t>(k);
  const bool rolling = !list.rollingMoment.empty(), twisting = !list.twistingMoment.empty();

  struct Entry {
    std::int32_t row, partner;
    std::uint8_t shift, active;
    std::int32_t old;   // the slot it came from
    bool flipped;
  };
  std::vector<Entry> entries;
  entries.reserve(list.partner.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t c = list.rowStart[i]; c < list.rowStart[i + 1]; ++c) {
      std::int32_t a = newOf[i], b = newOf[list.partner[c]];
      std::uint8_t code = list.shift[c];
      const bool flip = a > b;
      if (flip) {
        std::swap(a, b);
        const Vec3i s = PeriodicCell::shiftOf(code);
        code = static_cast<std::uint8_t>(PeriodicCell::shiftCode(-s[0], -s[1], -s[2]));
      }
      entries.push_back({a, b, code, list.active[c], c, flip});
    }
  // Rows in order, each sorted as a fresh build sorts it: by partner, then shift code.
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    if (x.row != y.row) return x.row < y.row;
    if (x.partner != y.partner) return x.partner < y.partner;
    return x.shift < y.shift;
  });

  ContactList next;
  next.rowStart.assign(n + 1, 0);
  const std::size_t m = entries.size();
  next.partner.resize(m);
  next.shift.resize(m);
  next.active.resize(m);
  next.shearForce.resize(m);
  if (rolling) next.rollingMoment.resize(m);
  if (twisting) next.twistingMoment.resize(m);
  for (std::size_t c = 0; c < m; ++c) {
    const Entry& e = entries[c];
    ++next.rowStart[static_cast<std::size_t>(e.row) + 1];
    next.partner[c] = e.partner;
    next.shift[c] = e.shift;
    next.active[c] = e.active;
    const double sign = e.flipped ? -1.0 : 1.0;
    next.shearForce[c] = sign * list.shearForce[e.old];
    if (rolling) next.rollingMoment[c] = sign * list.rollingMoment[e.old];
    if (twisting) next.twistingMoment[c] = list.twistingMoment[e.old];
  }
  std::partial_sum(next.rowStart.begin(), next.rowStart.end(), next.rowStart.begin());
  next.s0.resize(n);
  for (std::size_t k = 0; k < n; ++k) next.s0[k] = list.s0[order[k]];
  next.h0 = list.h0;
  next.h0Inverse = list.h0Inverse;
  next.skin = list.skin;
  next.cutoffMax = list.cutoffMax;
  next.builds = list.builds;
  list = std::move(next);
}

}  // namespace sgf
