// Domain decomposition over a cell grid (docs/scaling.md): cells of side >= a given length over
// the box (open axes: over a given extent, positions outside clamped into the edge cells), an
// orthogonal recursive bisection of the cells balanced by a weight per cell (the particles' work or their count), and
// the halo region of a rank: the cells within a given distance of its own cells. No MPI here; every
// rank computes the same decomposition from the same counts.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/types.hpp"

namespace gsph::mpi {

template <int D>
struct DecompositionGrid {
  std::array<int, D> n{};
  Vec<D> origin = Vec<D>::Zero(), cell = Vec<D>::Ones();
  std::array<bool, D> periodic{};

  // Cell coordinates of x, clamped to the grid (a monotone map: points within one cell side of
  // each other land in cells at most one apart along each axis).
  std::array<int, D> coords(const Vec<D>& x) const;
  std::size_t flat(const std::array<int, D>& c) const;
  std::array<int, D> unflat(std::size_t f) const;
  std::size_t cellOf(const Vec<D>& x) const { return flat(coords(x)); }
  std::size_t count() const;
};

// Cells of side >= minSide (periodic axes: an integer number of cells over the box; open axes:
// over [lo, hi]), coarsened along the widest axis while there are more than maxCells.
template <int D>
DecompositionGrid<D> makeGrid(const Box<D>& box, const Vec<D>& lo, const Vec<D>& hi, double minSide,
                              std::size_t maxCells);

// Owner rank of every cell: orthogonal recursive bisection of the grid into `ranks` parts, each
// cut along the axis with the most cells at the cell plane that splits the weight closest to the
// ranks' proportion. Deterministic; a part of one cell's width goes whole to its first rank.
template <int D>
std::vector<int> bisectCells(const DecompositionGrid<D>& g, std::span<const std::uint64_t> weight, int ranks);

// Sum of the weights of each rank's cells (owner[c] in [0, ranks)).
std::vector<std::uint64_t> rankLoads(std::span<const int> owner, std::span<const std::uint64_t> weight, int ranks);

// haloCells[c] = 1 where cell c lies within reach[k] cells along every axis k (periodic axes
// wrapped) of a cell owned by `rank` (its own cells included).
template <int D>
std::vector<std::uint8_t> haloCells(const DecompositionGrid<D>& g, std::span<const int> owner, int rank,
                                    const std::array<int, D>& reach);

}  // namespace gsph::mpi
