// Sorting a row of a neighbour list (NeighborList::build), the same result as std::sort: short rows
// as a concatenation of ascending runs (each cell's candidates come in increasing index), the runs
// found at their descents and merged pairwise, bottom up, with a branch-free merge; long rows
// (3-D: some 420 entries in 27 runs, where the merge's five levels cost more) by a
// least-significant-digit radix sort on bytes, as many passes as the largest index has bytes.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gsph {

// out = the merge of the ascending ranges [a, aEnd) and [b, bEnd); returns out's end.
inline std::uint32_t* mergeAscendingRuns(const std::uint32_t* a, const std::uint32_t* aEnd, const std::uint32_t* b,
                                         const std::uint32_t* bEnd, std::uint32_t* out) {
  while (a != aEnd && b != bEnd) {
    const bool takeB = *b < *a;
    *out++ = takeB ? *b : *a;
    a += !takeB;
    b += takeB;
  }
  out = std::copy(a, aEnd, out);
  return std::copy(b, bEnd, out);
}

// Sorts [first, first + n) ascending. runStarts and scratch are reusable work space.
inline void sortAscendingRuns(std::uint32_t* first, std::size_t n, std::vector<std::size_t>& runStarts,
                              std::vector<std::uint32_t>& scratch) {
  runStarts.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (k == 0 || first[k] < first[k - 1]) runStarts.push_back(k);
  if (runStarts.size() <= 1) return;
  runStarts.push_back(n);
  if (scratch.size() < n) scratch.resize(n);
  std::uint32_t* from = first;
  std::uint32_t* to = scratch.data();
  while (runStarts.size() > 2) {  // runStarts holds the boundaries, the last one n
    std::size_t kept = 0;
    for (std::size_t r = 0; r + 1 < runStarts.size(); r += 2) {
      const std::size_t lo = runStarts[r], mid = runStarts[r + 1];
      const std::size_t hi = r + 2 < runStarts.size() ? runStarts[r + 2] : mid;
      mergeAscendingRuns(from + lo, from + mid, from + mid, from + hi, to + lo);
      runStarts[kept++] = lo;
    }
    runStarts[kept++] = n;
    runStarts.resize(kept);
    std::swap(from, to);
  }
  if (from != first) std::copy(from, from + n, first);
}

// Work space of sortNeighbourIndices, reused from row to row.
struct IndexSortWork {
  std::vector<std::size_t> runStarts;
  std::vector<std::uint32_t> scratch;
};

// Sorts [first, first + n) ascending; every value <= maxValue.
inline void radixSortIndices(std::uint32_t* first, std::size_t n, std::uint32_t maxValue,
                             std::vector<std::uint32_t>& scratch) {
  int passes = 1;
  while (passes < 4 && (maxValue >> (8 * passes)) != 0) ++passes;
  std::uint32_t count[4][256] = {};
  for (std::size_t k = 0; k < n; ++k)
    for (int p = 0; p < passes; ++p) ++count[p][(first[k] >> (8 * p)) & 255u];
  if (scratch.size() < n) scratch.resize(n);
  std::uint32_t* from = first;
  std::uint32_t* to = scratch.data();
  for (int p = 0; p < passes; ++p) {
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count[p]) {
      const std::uint32_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t k = 0; k < n; ++k) to[count[p][(from[k] >> (8 * p)) & 255u]++] = from[k];
    std::swap(from, to);
  }
  if (from != first) std::copy(from, from + n, first);
}

inline constexpr std::size_t kRadixSortFrom = 128;  // entries; shorter rows merge their runs

inline void sortNeighbourIndices(std::uint32_t* first, std::size_t n, std::uint32_t maxValue, IndexSortWork& work) {
  if (n >= kRadixSortFrom)
    radixSortIndices(first, n, maxValue, work.scratch);
  else
    sortAscendingRuns(first, n, work.runStarts, work.scratch);
}

}  // namespace gsph
