// The cell decomposition of the distributed run (core/mpi): the bisection against exact
// balances, the halo cells against a brute-force search, the grid's clamping, and the particle
// records against the fields they were read from. No MPI is started here.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "gsph/mpi/cell_decomposition.hpp"
#include "gsph/mpi/particle_records.hpp"

namespace gsph::mpi {
namespace {

DecompositionGrid<2> grid2(int nx, int ny, bool px, bool py) {
  Box<2> box;
  box.length = Vec<2>(nx, ny);
  box.periodic = {px, py};
  return makeGrid<2>(box, Vec<2>(0, 0), Vec<2>(nx, ny), 1.0, 1 << 20);
}

TEST(CellDecomposition, UniformWeightsSplitExactlyWhereTheCellsAllow) {
  const auto g = grid2(12, 12, true, true);
  ASSERT_EQ(g.count(), 144u);
  const std::vector<std::uint64_t> w(g.count(), 5);
  for (int ranks : {1, 2, 3, 4, 6}) {
    const std::vector<int> owner = bisectCells<2>(g, w, ranks);
    std::vector<int> cells(ranks, 0);
    for (int o : owner) {
      ASSERT_GE(o, 0);
      ASSERT_LT(o, ranks);
      ++cells[o];
    }
    for (int r = 0; r < ranks; ++r) EXPECT_EQ(cells[r], 144 / ranks) << ranks << " ranks, rank " << r;
  }
}

TEST(CellDecomposition, ConcentratedWeightIsSplitToo) {
  // All weight in the columns 8..11 of a 16 x 4 grid: two ranks cut at column 10.
  const auto g = grid2(16, 4, false, false);
  std::vector<std::uint64_t> w(g.count(), 0);
  for (int y = 0; y < 4; ++y)
    for (int x = 8; x < 12; ++x) w[g.flat({x, y})] = 1;
  const std::vector<int> owner = bisectCells<2>(g, w, 2);
  std::uint64_t left = 0, right = 0;
  for (std::size_t c = 0; c < g.count(); ++c) (owner[c] == 0 ? left : right) += w[c];
  EXPECT_EQ(left, 8u);
  EXPECT_EQ(right, 8u);
}

TEST(CellDecomposition, WorkWeightsMoveTheCutsAndTheLoadsAddUp) {
  // A 1-D row of 90 cells: the first 40 weigh 8 (a dense half's particles and neighbours), the
  // rest 1. By particle-like unit weights 2 ranks cut at cell 45; by these weights the loads of
  // the cut they pick differ by at most one cell's weight (8), and rankLoads sums each rank's cells.
  Box<1> box;
  box.length = Vec<1>(90);
  const auto g = makeGrid<1>(box, Vec<1>(0), Vec<1>(90), 1.0, 1 << 20);
  ASSERT_EQ(g.count(), 90u);
  std::vector<std::uint64_t> work(90), unit(90, 1);
  for (int c = 0; c < 90; ++c) work[c] = c < 40 ? 8 : 1;
  for (int ranks : {2, 3}) {
    const std::vector<int> byCount = bisectCells<1>(g, unit, ranks), byWork = bisectCells<1>(g, work, ranks);
    const std::vector<std::uint64_t> load = rankLoads(byWork, work, ranks), countLoad = rankLoads(byCount, work, ranks);
    std::vector<std::uint64_t> brute(ranks, 0);
    for (int c = 0; c < 90; ++c) brute[byWork[c]] += work[c];
    EXPECT_EQ(load, brute);
    EXPECT_EQ(load[0] + load[1] + (ranks == 3 ? load[2] : 0), 40u * 8 + 50u);
    const auto busiest = *std::max_element(load.begin(), load.end());
    EXPECT_LE(busiest * ranks, 40u * 8 + 50u + 8u * ranks) << ranks;
    EXPECT_GT(*std::max_element(countLoad.begin(), countLoad.end()), busiest + 8) << ranks;
  }
}

TEST(CellDecomposition, HaloCellsAreThoseWithinReachOfOwnedCells) {
  std::mt19937 rng(7);
  for (bool periodic : {false, true}) {
    const auto g = grid2(9, 7, periodic, !periodic);
    std::vector<int> owner(g.count());
    for (auto& o : owner) o = static_cast<int>(rng() % 3);
    const std::array<int, 2> reach{2, 1};
    const std::vector<std::uint8_t> mask = haloCells<2>(g, owner, 1, reach);
    auto axisDistance = [&](int a, int b, int k) {
      const int d = std::abs(a - b);
      return g.periodic[k] ? std::min(d, g.n[k] - d) : d;
    };
    for (std::size_t c = 0; c < g.count(); ++c) {
      bool near = false;
      const auto cc = g.unflat(c);
      for (std::size_t o = 0; o < g.count(); ++o) {
        if (owner[o] != 1) continue;
        const auto oc = g.unflat(o);
        near = near || (axisDistance(cc[0], oc[0], 0) <= reach[0] && axisDistance(cc[1], oc[1], 1) <= reach[1]);
      }
      EXPECT_EQ(mask[c] != 0, near) << "cell " << cc[0] << "," << cc[1] << " periodic " << periodic;
    }
  }
}

TEST(CellDecomposition, PointsWithinOneCellSideLandInAdjacentCellsEvenOutsideTheGrid) {
  Box<3> box;
  box.periodic = {false, false, false};
  const auto g = makeGrid<3>(box, Vec<3>(0, 0, 0), Vec<3>(4, 4, 4), 0.7, 1 << 20);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 7.0), d(-1.0, 1.0);
  for (int t = 0; t < 2000; ++t) {
    const Vec<3> a(u(rng), u(rng), u(rng));
    const Vec<3> b = a + g.cell.cwiseProduct(Vec<3>(d(rng), d(rng), d(rng)));
    const auto ca = g.coords(a), cb = g.coords(b);
    for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(ca[k] - cb[k]), 1);
  }
}

TEST(CellDecomposition, RecordsCarryEveryPresentFieldBitForBit) {
  ParticleSet<2> p;
  const std::size_t n = 5;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  p.x.resize(n), p.v.resize(n), p.m.resize(n), p.id.resize(n), p.S.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = Vec<2>(u(rng), u(rng)), p.v[i] = Vec<2>(u(rng), u(rng)), p.m[i] = u(rng);
    p.id[i] = std::int64_t(100 + i), p.S[i] = Mat<2>::Random();
  }
  p.resizeDerived();
  for (std::size_t i = 0; i < n; ++i) p.rho[i] = u(rng), p.hessV[i] = Mat<2>::Random(), p.dSdt[i] = Mat<2>::Random();
  std::vector<char> bytes;
  for (std::size_t i = n; i-- > 0;) appendRecord(p, i, Fields::All, bytes);
  // x v m id S | a rho P gradV hessV divV dSdt gradVel (fixed, rhoEvolved, drhodt empty)
  EXPECT_EQ(recordBytes(p, Fields::All), (2 + 2 + 1 + 1 + 4 + 2 + 1 + 1 + 2 + 4 + 1 + 4 + 4) * 8u);
  ASSERT_EQ(bytes.size(), n * recordBytes(p, Fields::All));
  ParticleSet<2> q;
  resizeLike(q, p, n);
  EXPECT_TRUE(q.fixed.empty());
  EXPECT_TRUE(q.rhoEvolved.empty());
  const char* at = bytes.data();
  for (std::size_t i = n; i-- > 0;) at = readRecord(q, i, Fields::All, at);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(q.x[i], p.x[i]);
    EXPECT_EQ(q.v[i], p.v[i]);
    EXPECT_EQ(q.m[i], p.m[i]);
    EXPECT_EQ(q.id[i], p.id[i]);
    EXPECT_EQ(q.S[i], p.S[i]);
    EXPECT_EQ(q.rho[i], p.rho[i]);
    EXPECT_EQ(q.hessV[i], p.hessV[i]);
    EXPECT_EQ(q.dSdt[i], p.dSdt[i]);
  }
  EXPECT_EQ(recordBytes(p, Fields::Motion), (2 + 2 + 4) * 8u);
  EXPECT_EQ(recordBytes(p, Fields::Evolved), 4 * 8u);
}

}  // namespace
}  // namespace gsph::mpi
