// The entries of one row that a once-per-pair pass evaluates (passes/godunov_pair_entries.hpp),
// chosen in SIMD lanes at run time (core/src/simd/pair_selection_lanes.cpp): entry k = (i, j) of
// the row, x_ij = minimumImage(x_i - x_j) (Box::component's operations) and r2 = |x_ij|^2 (left to
// right, as squaredLength), is selected where
//   (j >= i or mirror[k] == kNoMirror)   the pair is written from this row (pair_entries.hpp), and
//   r2 <= rc2                            not in the Verlet skin;
// for each, in list order: k, x_ab with the lower index a first (x_ij if i < j, else -x_ij), r2.
// Blocks of entries all below i with mirrors are passed over without reading the particles. The
// neighbour search's candidates are tested the same way (candidatesWithin).
#pragma once
#include <cstddef>
#include <cstdint>

#include "gsph/simd/lane_box.hpp"

namespace gsph {

// Whether the row passes take their per-entry work in SIMD lanes (simd/fluid_gather_lanes.hpp,
// density_lanes.hpp; here the pair selection and the neighbour search's test) or in the scalar
// loops, which give the same bits: the lanes where rows are long (3-D: some 320 neighbours within kappa sqrt(2) h at h = Delta x);
// with the 8 (1-D) or 57 (2-D) of the other dimensions the scalar loops were faster
// (docs/performance.md, "Row passes in lanes").
template <int D>
inline constexpr bool kRowPassesInLanes = D == 3;

struct PairSelectionArrays {
  const double* x = nullptr;  // D doubles per particle
  LaneBox box;
  double rc2 = 0;
};

// Outputs, each with room for n + kPairSelectionSlack values (the lanes store whole vectors).
inline constexpr std::size_t kPairSelectionSlack = 16;
struct PairSelection {
  std::int64_t* k = nullptr;
  double* x[3] = {nullptr, nullptr, nullptr};
  double* r2 = nullptr;
};

// The number of entries selected from row i's entries nbrs[0, n) with their mirrors.
std::size_t selectRowPairs(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* nbrs,
                           const std::uint64_t* mirror, std::size_t n, const PairSelection& out);

// The positions of the candidates, axis by axis: x[c][q] is component c of candidate q's position,
// readable to q < n + kCandidatePadding (the lanes load whole vectors; the padding's values are
// never selected).
inline constexpr std::size_t kCandidatePadding = 16;
struct CandidatePositions {
  const double* x[3] = {nullptr, nullptr, nullptr};
};

// The candidates j of particle i's neighbour search (NeighborList::build) with j != i and
// r2 = |minimumImage(x_i - x_j)|^2 <= a.rc2, the same test as the scalar search's: of
// candidates[0, n) with their positions xc (contiguous, so loaded as vectors), appended to out in
// their order (room for n + kPairSelectionSlack); returns how many.
std::size_t candidatesWithin(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* candidates,
                             const CandidatePositions& xc, std::size_t n, std::int64_t* out);

}  // namespace gsph
