// The pairs whose spline V(s) = 1/rho(s) went negative between the two particles, so that the
// Godunov pair state took linear V instead (docs/equations.md §3, "Positivity"): counted at the
// health cadence from the pair states of the last force evaluation, with the pair function the
// passes call, so the count is that of the step, not an estimate.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

// Each pair once (lower index first, as the passes evaluate it), within `cutoff`, at r > 0.
// rows: only the pairs whose lower-index particle has rows[i] != 0 (a distributed run's owned
// particles, so that the ranks' counts add up to the single-process one); nullptr: all.
template <int D>
std::uint64_t countNegativeVolumePairs(const std::vector<PairParticle<D>>& states, const std::vector<Vec<D>>& x,
                                       const Box<D>& box, const NeighborList<D>& neighbors, double cutoff, double h,
                                       const SchemeOptions& scheme, const LinearEos& eos,
                                       const std::uint8_t* rows = nullptr);

}  // namespace gsph
