// Bonds of the initial nearest neighbours and their stretch (docs/equations.md (10.2)), and the
// smallest pair distance (10.3): the fracture and clumping indicators of a run's health.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/neighbors/neighbor_list.hpp"

namespace gsph {

struct Bond {
  std::uint32_t i = 0, j = 0;  // i < j
  double length = 0;           // |x_ij| when the bond was recorded
};

// Relative slack of "nearest": j is a nearest neighbour of i when r_ij <= (1 + slack) min_k r_ik.
// 5 % takes a lattice's first shell with position noise up to about 2 % of Delta x, and never its
// second shell (sqrt 2 or more farther on the engine's square, cubic and line lattices).
inline constexpr double kNearestSlack = 0.05;

// The pairs (i < j) each of which is a nearest neighbour of i or of j (10.2), from the list.
template <int D>
std::vector<Bond> nearestNeighbourBonds(std::span<const Vec<D>> x, const Box<D>& box, const NeighborList<D>& neighbors);

// max over the bonds of |x_ij| / length (10.2); 0 when there are none.
template <int D>
double maxBondStretch(std::span<const Vec<D>> x, const Box<D>& box, std::span<const Bond> bonds);

// min over the listed pairs of |x_ij| (10.3); +infinity when the list holds none.
template <int D>
double minPairDistance(std::span<const Vec<D>> x, const Box<D>& box, const NeighborList<D>& neighbors);

}  // namespace gsph
