// Cell-list neighbours equal the brute-force O(N^2) search, periodic and open, each row sorted by
// j; mirror entries pair up; the same for 1, 2 and 3 threads and for a list rebuilt.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>

#include "gsph/neighbors/neighbor_list.hpp"

namespace gsph {
namespace {

template <int D>
std::vector<Vec<D>> randomPositions(int N, double L, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, L);
  std::vector<Vec<D>> x(N);
  for (auto& p : x)
    for (int k = 0; k < D; ++k) p[k] = U(rng);
  return x;
}

template <int D>
void compareWithBruteForce(bool periodic, int N, double L, double cutoff, unsigned seed) {
  std::vector<Vec<D>> x = randomPositions<D>(N, L, seed);
  Box<D> box;
  box.length = Vec<D>::Constant(L);
  box.periodic.fill(periodic);
  if (!periodic)  // open boundaries: some particles outside the nominal box
    for (int q = 0; q < N / 10; ++q) x[q] *= 1.3;
  const auto ref = bruteForceNeighbors<D>(x, box, cutoff);
  const int threadsBefore = omp_get_max_threads();
  // One list rebuilt for each thread count, first on other positions: a build reuses the last
  // one's per-thread blocks (and the thread count falls from 3 to 2 to 1).
  NeighborList<D> nl;
  omp_set_num_threads(3);
  nl.build(randomPositions<D>(N + 17, L, seed + 100), box, cutoff);
  for (int threads : {1, 3, 2, 1}) {
    omp_set_num_threads(threads);
    nl.build(x, box, cutoff);
    ASSERT_EQ(nl.size(), x.size());
    std::size_t total = 0;
    for (int i = 0; i < N; ++i) {
      const std::vector<std::uint32_t> got(nl.of(i).begin(), nl.of(i).end());  // sorted by j, as the brute force
      EXPECT_EQ(got, ref[i]) << "D=" << D << " periodic=" << periodic << " i=" << i << " threads " << threads;
      total += ref[i].size();
    }
    EXPECT_EQ(nl.totalPairs(), total);
    EXPECT_GT(total, 0u);
    // Every entry's mirror is the same pair seen from the other particle.
    for (int i = 0; i < N; ++i)
      for (std::size_t k = 0; k < nl.of(i).size(); ++k) {
        const std::size_t e = nl.offset(i) + k;
        const std::uint32_t j = nl.of(i)[k];
        const std::uint64_t m = nl.mirror(e);
        ASSERT_NE(m, NeighborList<D>::kNoMirror) << "i=" << i << " j=" << j;
        ASSERT_GE(m, nl.offset(j));
        ASSERT_LT(m, nl.offset(j) + nl.of(j).size());
        EXPECT_EQ(nl.of(j)[m - nl.offset(j)], std::uint32_t(i));
        EXPECT_EQ(nl.mirror(m), e);
      }
  }
  omp_set_num_threads(threadsBefore);
}

TEST(NeighborList, EqualsBruteForcePeriodic) {
  compareWithBruteForce<1>(true, 300, 10.0, 1.3, 1);
  compareWithBruteForce<2>(true, 600, 10.0, 1.3, 2);
  compareWithBruteForce<3>(true, 800, 6.0, 1.3, 3);
  compareWithBruteForce<3>(true, 4000, 6.0, 1.3, 8);  // some 170 neighbours: the rows' radix sort
  // Box of only two cells per axis: neighbouring cells coincide and must not be visited twice.
  compareWithBruteForce<2>(true, 200, 2.7, 1.3, 4);
}

TEST(NeighborList, EqualsBruteForceOpen) {
  compareWithBruteForce<1>(false, 300, 10.0, 1.3, 5);
  compareWithBruteForce<2>(false, 600, 10.0, 1.3, 6);
  compareWithBruteForce<3>(false, 800, 6.0, 1.3, 7);
}

// buildRows gives the listed rows exactly build()'s lists (same entries, same order) and the
// others empty, in periodic boxes down to two cut-offs across (several images within reach).
template <int D>
void rowsEqualBuild(int N, double L, double radius, unsigned seed) {
  const std::vector<Vec<D>> x = randomPositions<D>(N, L, seed);
  Box<D> box;
  box.length = Vec<D>::Constant(L);
  box.periodic.fill(true);
  NeighborList<D> all, some;
  all.build(x, box, radius);
  const std::vector<std::uint32_t> rows = {3, 0, static_cast<std::uint32_t>(N - 1), 7, 3};  // any order, repeats
  some.buildRows(x, box, radius, rows);
  for (int i = 0; i < N; ++i) {
    const bool listed = std::find(rows.begin(), rows.end(), static_cast<std::uint32_t>(i)) != rows.end();
    const std::vector<std::uint32_t> want = listed ? std::vector<std::uint32_t>(all.of(i).begin(), all.of(i).end())
                                                   : std::vector<std::uint32_t>{};
    const std::vector<std::uint32_t> got(some.of(i).begin(), some.of(i).end());
    EXPECT_EQ(got, want) << "D=" << D << " i=" << i;
  }
}

TEST(NeighborList, RowsEqualTheFullBuild) {
  rowsEqualBuild<1>(200, 10.0, 1.7, 11);
  rowsEqualBuild<2>(400, 5.0, 1.2, 12);
  rowsEqualBuild<3>(600, 4.0, 1.1, 13);
  rowsEqualBuild<3>(300, 2.3, 1.1, 14);  // L ~ 2 radius: images of one particle on both sides
}

}  // namespace
}  // namespace gsph
