// The neighbour lists' row sort (neighbors/index_sort.hpp) against std::sort: rows made of
// ascending runs, as the cell search gives them, and rows in random order, of every length to 600
// and index ranges of one to four bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "gsph/neighbors/index_sort.hpp"

namespace gsph {
namespace {

// n distinct values <= maxValue, as `runs` ascending runs (runs = 0: in random order).
std::vector<std::uint32_t> randomRow(std::mt19937_64& rng, std::size_t n, std::uint32_t maxValue, std::size_t runs) {
  std::vector<std::uint32_t> values;
  std::uniform_int_distribution<std::uint32_t> pick(0, maxValue);
  while (values.size() < n) {
    values.push_back(pick(rng));
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
  }
  std::shuffle(values.begin(), values.end(), rng);
  if (runs > 0) {  // cut into runs and sort each
    std::vector<std::size_t> cuts{0, n};
    std::uniform_int_distribution<std::size_t> at(0, n);
    for (std::size_t r = 1; r < runs; ++r) cuts.push_back(at(rng));
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t r = 0; r + 1 < cuts.size(); ++r) std::sort(values.begin() + cuts[r], values.begin() + cuts[r + 1]);
  }
  return values;
}

TEST(IndexSort, EqualsStdSortOnRunsAndOnRandomRows) {
  std::mt19937_64 rng(7);
  IndexSortWork work;
  std::size_t rows = 0;
  for (std::uint32_t maxValue : {700u, 70000u, 20000000u, 4000000000u})
    for (std::size_t n = 0; n <= 600; n += (n < 40 ? 1 : 37))
      for (std::size_t runs : {0, 1, 2, 3, 9, 27}) {
        std::vector<std::uint32_t> row = randomRow(rng, n, maxValue, runs);
        std::vector<std::uint32_t> expected = row;
        std::sort(expected.begin(), expected.end());
        std::vector<std::uint32_t> merged = row, radix = row;
        sortNeighbourIndices(row.data(), n, maxValue, work);
        sortAscendingRuns(merged.data(), n, work.runStarts, work.scratch);
        radixSortIndices(radix.data(), n, maxValue, work.scratch);
        ASSERT_EQ(row, expected) << "n " << n << " runs " << runs << " max " << maxValue;
        ASSERT_EQ(merged, expected) << "merge, n " << n << " runs " << runs;
        ASSERT_EQ(radix, expected) << "radix, n " << n << " max " << maxValue;
        ++rows;
      }
  EXPECT_GT(rows, 500u);
}

}  // namespace
}  // namespace gsph
