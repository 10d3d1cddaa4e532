#include "ContactList.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "Error.h"

namespace sgf {

namespace {

std::uint32_t key(std::int32_t j, std::uint8_t shift) { return static_cast<std::uint32_t>(j) * 32u + shift; }

// Wraps s into [0,1) and returns the integer image it came from; guards the rounding of s + 1 to 1.0.
int wrapUnit(double& s) {
  double m = std::floor(s);
  s -= m;
  if (s >= 1.0) {
    s = 0.0;
    m += 1;
  }
  return static_cast<int>(m);
}

}  // namespace

void rebuildContactList(ContactList& list, Particles& p, const PeriodicCell& cell, double skin, bool rolling,
                        bool twisting) {
  const std::size_t n = p.size();
  const Mat3& h = cell.h();

  std::vector<Vec3i> image(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) image[i][k] = wrapUnit(p.s[i][k]);
    p.x[i] = h * p.s[i];
  }

  const double rMax = n ? *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
  const double cutoffMax = 2 * rMax + skin;
  // Bins at least one contact range wide in every direction, so partners are in the 27 neighbouring
  // bins. With fewer than 3 bins along an axis the neighbours wrap onto the same bin under different
  // image shifts, which are then different candidates (j, n): still exact, so a cell only has to be
  // one contact range wide.
  int bins[3];
  for (int k = 0; k < 3; ++k) {
    bins[k] = static_cast<int>(std::floor(cell.width(k) / cutoffMax));
    if (bins[k] < 1 || cell.width(k) <= 2 * rMax)
      throw Error(ErrorKind::BadInput,
                  "periodic cell too small for its particles: width " + std::to_string(cell.width(k)) +
                      " m across axis " + std::to_string(k) + " is less than one contact range of " +
                      std::to_string(cutoffMax) + " m (2·r_max + skin); use more particles or a larger cell");
    bins[k] = std::min(bins[k], 1024);
  }
  const std::size_t nBins = static_cast<std::size_t>(bins[0]) * bins[1] * bins[2];

  // Counting sort of particles into bins of the reduced coordinates.
  std::vector<std::int32_t> binOf(n), binStart(nBins + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::min(static_cast<int>(p.s[i][k] * bins[k]), bins[k] - 1);
    binOf[i] = c[0] + bins[0] * (c[1] + bins[1] * c[2]);
    ++binStart[binOf[i] + 1];
  }
  std::partial_sum(binStart.begin(), binStart.end(), binStart.begin());
  {
    std::vector<std::int32_t> fill(binStart.begin(), binStart.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[binOf[i]]++] = static_cast<std::int32_t>(i);
  }

  ContactList next;
  next.rowStart.assign(n + 1, 0);
  next.partner.reserve(list.partner.size() + n);
  next.shift.reserve(list.partner.size() + n);
  const auto& shifts = cell.shifts();
  std::vector<std::pair<std::uint32_t, std::int32_t>> row;  // (key, j) for sorting

  for (std::size_t i = 0; i < n; ++i) {
    const int b = binOf[i];
    const int c0 = b % bins[0], c1 = (b / bins[0]) % bins[1], c2 = b / (bins[0] * bins[1]);
    row.clear();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int cc[3] = {c0 + dx, c1 + dy, c2 + dz}, sh[3] = {0, 0, 0};
          for (int k = 0; k < 3; ++k) {
            if (cc[k] < 0) { cc[k] += bins[k]; sh[k] = -1; }
            else if (cc[k] >= bins[k]) { cc[k] -= bins[k]; sh[k] = 1; }
          }
          const int nb = cc[0] + bins[0] * (cc[1] + bins[1] * cc[2]);
          const auto code = static_cast<std::uint8_t>(PeriodicCell::shiftCode(sh[0], sh[1], sh[2]));
          for (std::int32_t q = binStart[nb]; q < binStart[nb + 1]; ++q) {
            const std::int32_t j = order[q];
            if (j <= static_cast<std::int32_t>(i)) continue;
            const double reach = p.radius[i] + p.radius[j] + skin;
            if ((p.x[j] + shifts[code] - p.x[i]).squaredNorm() < reach * reach) row.emplace_back(key(j, code), j);
          }
        }
    std::sort(row.begin(), row.end());
    for (const auto& [k, j] : row) {
      next.partner.push_back(j);
      next.shift.push_back(static_cast<std::uint8_t>(k % 32u));
    }
    next.rowStart[i + 1] = static_cast<std::int32_t>(next.partner.size());
  }

  // Carry the history of every surviving candidate over, matched by (i, j, n) before the wrap.
  const std::size_t m = next.partner.size();
  next.active.assign(m, 0);
  next.shearForce.assign(m, Vec3::Zero());
  if (rolling) next.rollingMoment.assign(m, Vec3::Zero());
  if (twisting) next.twistingMoment.assign(m, 0.0);
  const bool haveOld = list.rowStart.size() == n + 1;
  if (haveOld) {
    std::vector<std::uint32_t> oldKeys(list.partner.size());
    for (std::size_t c = 0; c < oldKeys.size(); ++c) oldKeys[c] = key(list.partner[c], list.shift[c]);
    for (std::size_t i = 0; i < n; ++i) {
      const auto first = oldKeys.begin() + list.rowStart[i], last = oldKeys.begin() + list.rowStart[i + 1];
      if (first == last) continue;
      for (std::int32_t c = next.rowStart[i]; c < next.rowStart[i + 1]; ++c) {
        const std::int32_t j = next.partner[c];
        const Vec3i shiftNew = PeriodicCell::shiftOf(next.shift[c]);
        const Vec3i shiftOld = shiftNew - image[j] + image[i];
        if (shiftOld.cwiseAbs().maxCoeff() > 1) continue;
        const auto code = static_cast<std::uint8_t>(PeriodicCell::shiftCode(shiftOld[0], shiftOld[1], shiftOld[2]));
        const auto it = std::lower_bound(first, last, key(j, code));
        if (it == last || *it != key(j, code)) continue;
        const std::size_t o = static_cast<std::size_t>(it - oldKeys.begin());
        if (!list.active[o]) continue;
        next.active[c] = 1;
        next.shearForce[c] = list.shearForce[o];
        if (rolling && !list.rollingMoment.empty()) next.rollingMoment[c] = list.rollingMoment[o];
        if (twisting && !list.twistingMoment.empty()) next.twistingMoment[c] = list.twistingMoment[o];
      }
    }
  }

  next.s0 = p.s;
  next.h0 = h;
  next.h0Inverse = cell.hInverse();
  next.skin = skin;
  next.cutoffMax = cutoffMax;
  next.builds = list.builds + 1;
  list = std::move(next);
}

bool contactListExpired(const ContactList& list, const PeriodicCell& cell, double maxDisplacement) {
  const Mat3 strain = cell.h() * list.h0Inverse - Mat3::Identity();
  return 2 * maxDisplacement + strain.norm() * list.cutoffMax >= list.skin;
}

}  // namespace sgf
