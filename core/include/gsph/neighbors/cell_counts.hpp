// Cell counts of a grid bounded in size: the neighbour search's grid and the MPI decomposition's
// both keep at most a given number of cells, coarsening the axis with the most cells first.
#pragma once
#include <array>
#include <cstddef>

namespace gsph {

// Halves (rounding up) the axis with the most cells until the grid has at most maxCells cells
// or every axis has one.
template <int D>
void coarsenCellCounts(std::array<int, D>& n, std::size_t maxCells) {
  auto count = [&n] {
    std::size_t c = 1;
    for (int k = 0; k < D; ++k) c *= static_cast<std::size_t>(n[k]);
    return c;
  };
  while (count() > maxCells) {
    int widest = 0;
    for (int k = 1; k < D; ++k)
      if (n[k] > n[widest]) widest = k;
    if (n[widest] == 1) return;
    n[widest] = (n[widest] + 1) / 2;
  }
}

}  // namespace gsph
