// Short-wavelength density noise (docs/equations.md (10.1)): the RMS over particles of the
// relative residual of rho_i against a local-linear kernel average of its neighbours' densities.
// A density linear in x has no residual on any particle arrangement, a long wave of wave number k
// one of order (k R)^2 / 10 of its amplitude, a lattice-scale zig-zag one of order its amplitude:
// a high-pass measure that smooth waves and fans hardly reach.
#pragma once
#include <cstddef>
#include <span>

#include "gsph/box.hpp"
#include "gsph/neighbors/neighbor_list.hpp"

namespace gsph {

struct DensityNoise {
  double rms = 0;             // sqrt(mean over the counted particles of n_i^2), (10.1)
  std::size_t counted = 0;    // particles with a well-posed local fit (D independent neighbours within R)
};

// n_i = (rho_i - rhoHat_i) / rho_i over the neighbours j of i (from the list) with r_ij < radius,
// weights w_ij = (1 - r_ij^2 / R^2)^2 (10.1). Particles without D linearly independent
// neighbours inside R are skipped (counted excludes them).
template <int D>
DensityNoise densityNoise(std::span<const Vec<D>> x, std::span<const double> rho, const Box<D>& box,
                          const NeighborList<D>& neighbors, double radius);

}  // namespace gsph
