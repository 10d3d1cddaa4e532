#pragma once
// The integrator's two loops over particle components, written once: core/Engine.cc compiles them into
// its AVX-512, AVX2 and baseline clones, and tests/core/test_integrator_clones.cc into its own three, to
// check that every clone gives the baseline's bits (as test_contact_batch.cc does for the law).
#include <cmath>
#include <cstddef>

#include "ContactBatch.h"

namespace sgf::integrate {

// v += Δt·(f + F_d)/m per component, F_d = −λ·|f|·sign(v + Δt/2·f/m), over n components; returns the
// work the damping took, −Σ F_d·(v + v')/2, as four partial sums in a fixed order (the same sums on
// either instruction set).
__attribute__((always_inline)) inline double dampedUpdate(double* __restrict vel, const double* __restrict f,
                                                          const double* __restrict invM, std::size_t n, double lambda,
                                                          double dt) {
  const double halfDt = 0.5 * dt;
  // Blocks of components: the update (no sum in it, so every clone vectorises it at full width), then
  // the block's work terms added to the four lanes, component k to lane k mod 4 in order.
  constexpr std::size_t kBlock = 256;
  double term[kBlock];
  batch::Lanes work = {0, 0, 0, 0};
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t size = n - start < kBlock ? n - start : kBlock;
    double* __restrict vb = vel + start;
    const double* __restrict fb = f + start;
    const double* __restrict mb = invM + start;
    for (std::size_t k = 0; k < size; ++k) {
      const double v0 = vb[k], fk = fb[k], im = mb[k];
      const double fd = -std::copysign(lambda * std::abs(fk), std::fma(halfDt * fk, im, v0));
      const double next = std::fma(dt * (fk + fd), im, v0);
      term[k] = fd * (v0 + next);
      vb[k] = next;
    }
    std::size_t k = 0;
    for (batch::Lanes t; k + 4 <= size; k += 4) {
      batch::loadLanes(t, term + k);
      work -= t;
    }
    for (; k < size; ++k) work[0] -= term[k];  // the tail (n mod 4 components) all in lane 0, as before
  }
  return batch::combine(work) * halfDt;
}

// The position update in a cell whose H is diagonal (every triaxial test and isotropic compression):
// the same products as the matrix form without its terms of zero, so the same doubles (up to the sign
// of a zero), over the particles' components in one loop the compiler vectorises.
__attribute__((always_inline)) inline void advanceDiagonal(double* __restrict s, double* __restrict x,
                                                           double* __restrict disp2, const double* __restrict v,
                                                           const double* __restrict s0, std::size_t n,
                                                           const double* h, const double* hInv, double dt) {
  const double h0 = h[0], h1 = h[1], h2 = h[2], g0 = hInv[0], g1 = hInv[1], g2 = hInv[2];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = 3 * i;
    const double sx = std::fma(g0, v[k] * dt, s[k]), sy = std::fma(g1, v[k + 1] * dt, s[k + 1]),
                 sz = std::fma(g2, v[k + 2] * dt, s[k + 2]);
    s[k] = sx;
    s[k + 1] = sy;
    s[k + 2] = sz;
    x[k] = h0 * sx;
    x[k + 1] = h1 * sy;
    x[k + 2] = h2 * sz;
    // Displacement since the list was built, in the current cell (the Verlet criterion).
    const double dx = h0 * (sx - s0[k]), dy = h1 * (sy - s0[k + 1]), dz = h2 * (sz - s0[k + 2]);
    disp2[i] = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
  }
}
}  // namespace sgf::integrate
