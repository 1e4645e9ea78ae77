// The run health indicators (docs/equations.md §10) against hand-computed values: the density
// noise (10.1) of three particles, of a lattice zig-zag and of a long wave (its Taylor
// expansion), zero for a linear density on scattered points; bonds and their stretch (10.2) and
// the smallest pair distance (10.3) of a small square lattice; the same bits on any thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "gsph/diagnostics/bond_stretch.hpp"
#include "gsph/diagnostics/density_noise.hpp"

namespace gsph {
namespace {

Box<1> openLine(double length) {
  Box<1> b;
  b.length[0] = length;
  b.periodic[0] = false;
  return b;
}

Box<1> ring(double length) {
  Box<1> b;
  b.length[0] = length;
  b.periodic[0] = true;
  return b;
}

TEST(DensityNoise, ThreeParticlesByHand) {
  // x = 0, 1, 2, rho = 1, 2, 1, R = 1.5: particle 1 sees both at r = 1 with equal weights, slope
  // 0 by symmetry, residual mean(rho_j - rho_1) = -1, so n_1 = 1/2; the end particles see only
  // particle 1, through which the fitted line passes exactly, n = 0. RMS = sqrt(0.25 / 3).
  const std::vector<Vec<1>> x = {Vec<1>(0.0), Vec<1>(1.0), Vec<1>(2.0)};
  const std::vector<double> rho = {1, 2, 1};
  const Box<1> box = openLine(10);
  NeighborList<1> nl;
  nl.build(x, box, 1.6);
  const DensityNoise n = densityNoise<1>(x, rho, box, nl, 1.5);
  EXPECT_EQ(n.counted, 3u);
  EXPECT_NEAR(n.rms, std::sqrt(0.25 / 3.0), 1e-15);
}

TEST(DensityNoise, ZigZagOnALatticeByHand) {
  // rho_i = 1 + eps (-1)^i, Delta x = 1, R = 3: weights (1 - r^2/9)^2 are 64/81 at r = 1, 25/81
  // at r = 2; the r = 1 neighbours differ by -2 eps (-1)^i, the r = 2 ones by 0, the slope is 0,
  // so the residual is 2 (64/81)(-2 eps) / (2 (64 + 25)/81) = -(256/178) eps (-1)^i.
  const int N = 20;
  const double eps = 1e-3;
  std::vector<Vec<1>> x;
  std::vector<double> rho;
  for (int i = 0; i < N; ++i) {
    x.push_back(Vec<1>(i + 0.5));
    rho.push_back(1 + eps * (i % 2 == 0 ? 1 : -1));
  }
  const Box<1> box = ring(N);
  NeighborList<1> nl;
  nl.build(x, box, 3.5);
  const double r = 256.0 / 178.0 * eps;
  const double expected = r * std::sqrt(0.5 * (1 / ((1 + eps) * (1 + eps)) + 1 / ((1 - eps) * (1 - eps))));
  EXPECT_NEAR(densityNoise<1>(x, rho, box, nl, 3.0).rms, expected, 1e-12 * expected);
}

TEST(DensityNoise, LongWaveFollowsItsTaylorExpansion) {
  // rho = 1 + A cos(k x): the residual is (rho''/2) sum w r^2 / sum w + O(k^4) with
  // sum w r^2 / sum w = (2 * 64 + 2 * 25 * 4) / (2 * 89) for R = 3 Delta x, so the RMS is
  // (k^2 A / 2) (328 / 178) / sqrt(2), suppressed by (k Delta x)^2 against the zig-zag's.
  const int N = 100;
  const double A = 1e-3, k = 2 * M_PI / N;
  std::vector<Vec<1>> x;
  std::vector<double> rho;
  for (int i = 0; i < N; ++i) {
    x.push_back(Vec<1>(i + 0.5));
    rho.push_back(1 + A * std::cos(k * (i + 0.5)));
  }
  const Box<1> box = ring(N);
  NeighborList<1> nl;
  nl.build(x, box, 3.5);
  const double expected = 0.5 * k * k * A * (328.0 / 178.0) / std::sqrt(2.0);
  // Next order: relative k^2 Delta x^2 * O(1) ~ 4e-3, and the 1/rho factor ~ A.
  EXPECT_NEAR(densityNoise<1>(x, rho, box, nl, 3.0).rms, expected, 0.01 * expected);
}

TEST(DensityNoise, LinearDensityOnScatteredPointsHasNone) {
  // The local fit is exact for a linear density on any arrangement (10.1).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::vector<Vec<2>> x;
  std::vector<double> rho;
  for (int i = 0; i < 300; ++i) {
    x.push_back(Vec<2>(u(rng), u(rng)));
    rho.push_back(2 + 0.3 * x.back()[0] - 0.1 * x.back()[1]);
  }
  Box<2> box;
  box.length = Vec<2>(10, 10);
  box.periodic = {false, false};
  NeighborList<2> nl;
  nl.build(x, box, 1.5);
  const DensityNoise n = densityNoise<2>(x, rho, box, nl, 1.5);
  EXPECT_GT(n.counted, 290u);
  EXPECT_LT(n.rms, 1e-13);
}

// The noise and the smallest distance are computed over threads; the noise's squares are summed
// in particle order and a minimum is exact, so every thread count gives the one-thread bits.
TEST(DensityNoise, SameBitsOnAnyThreadCount) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 6.0), noise(-0.01, 0.01);
  std::vector<Vec<3>> x;
  std::vector<double> rho;
  for (int i = 0; i < 2000; ++i) {
    x.push_back(Vec<3>(u(rng), u(rng), u(rng)));
    rho.push_back(1 + 0.1 * x.back()[0] + noise(rng));
  }
  Box<3> box;
  box.length = Vec<3>(6, 6, 6);
  box.periodic = {true, true, false};
  NeighborList<3> nl;
  nl.build(x, box, 1.2);
  const int threadsBefore = omp_get_max_threads();
  omp_set_num_threads(1);
  const DensityNoise one = densityNoise<3>(x, rho, box, nl, 1.2);
  const double closestOne = minPairDistance<3>(x, box, nl);
  EXPECT_GT(one.counted, 1900u);
  EXPECT_GT(one.rms, 1e-3);
  for (int threads : {2, 3, 7}) {
    omp_set_num_threads(threads);
    const DensityNoise many = densityNoise<3>(x, rho, box, nl, 1.2);
    EXPECT_EQ(std::memcmp(&many.rms, &one.rms, sizeof one.rms), 0) << threads << " threads";
    EXPECT_EQ(many.counted, one.counted);
    const double closest = minPairDistance<3>(x, box, nl);
    EXPECT_EQ(std::memcmp(&closest, &closestOne, sizeof closest), 0) << threads << " threads";
  }
  omp_set_num_threads(threadsBefore);
}

// A 3 x 3 square lattice of spacing 1 (index i = 3 row + column).
std::vector<Vec<2>> square3() {
  std::vector<Vec<2>> x;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) x.push_back(Vec<2>(c, r));
  return x;
}

Box<2> openSquare() {
  Box<2> b;
  b.lower = Vec<2>(-5, -5);
  b.length = Vec<2>(10, 10);
  b.periodic = {false, false};
  return b;
}

TEST(BondStretch, SquareLatticeBondsAndStretchByHand) {
  std::vector<Vec<2>> x = square3();
  const Box<2> box = openSquare();
  NeighborList<2> nl;
  nl.build(x, box, 2.5);
  const std::vector<Bond> bonds = nearestNeighbourBonds<2>(x, box, nl);
  // 2 bonds per row and per column, 3 rows and 3 columns; the diagonals (sqrt 2) are not bonds.
  ASSERT_EQ(bonds.size(), 12u);
  for (const Bond& b : bonds) EXPECT_DOUBLE_EQ(b.length, 1.0);
  EXPECT_DOUBLE_EQ(maxBondStretch<2>(x, box, bonds), 1.0);
  // The corner 8 at (2, 2) moves to (3, 2): bond 7-8 becomes 2 long, bond 5-8 sqrt(2).
  x[8] = Vec<2>(3, 2);
  EXPECT_DOUBLE_EQ(maxBondStretch<2>(x, box, bonds), 2.0);
}

TEST(BondStretch, SmallestPairDistanceByHand) {
  std::vector<Vec<2>> x = square3();
  const Box<2> box = openSquare();
  NeighborList<2> nl;
  nl.build(x, box, 2.5);
  EXPECT_DOUBLE_EQ(minPairDistance<2>(x, box, nl), 1.0);
  x[1] = Vec<2>(1, 0.75);  // 0.25 from particle 4 at (1, 1)
  nl.build(x, box, 2.5);
  EXPECT_NEAR(minPairDistance<2>(x, box, nl), 0.25, 1e-15);
}

TEST(BondStretch, PeriodicBondsUseTheMinimumImage) {
  // Four particles on a ring of length 4: the bond 3-0 crosses the boundary and is 1 long.
  const std::vector<Vec<1>> x = {Vec<1>(0.5), Vec<1>(1.5), Vec<1>(2.5), Vec<1>(3.5)};
  const Box<1> box = ring(4);
  NeighborList<1> nl;
  nl.build(x, box, 1.2);
  const std::vector<Bond> bonds = nearestNeighbourBonds<1>(x, box, nl);
  ASSERT_EQ(bonds.size(), 4u);
  std::vector<Vec<1>> moved = x;
  moved[0] = Vec<1>(0.0);  // bond 0-1 becomes 1.5, bond 3-0 (through the boundary) 0.5
  EXPECT_DOUBLE_EQ(maxBondStretch<1>(moved, box, bonds), 1.5);
}

}  // namespace
}  // namespace gsph
