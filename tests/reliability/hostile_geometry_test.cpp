// Hostile geometry for the neighbour search: particles spread far apart on open axes (a blown-up
// run, or initial conditions from a user's file) must not make the cell grid follow the spread
// (2^60 cells for two particles 1e6 radii apart in 3-D), and the lists must still equal brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "gsph/neighbors/neighbor_list.hpp"

namespace gsph {
namespace {

template <int D>
void checkSpread(double spread, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec<D>> x;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> p;
    // Clusters at the two ends of the spread, so that pairs exist.
    for (int k = 0; k < D; ++k) p[k] = (i % 2 ? spread : 0.0) + 3.0 * u(rng);
    x.push_back(p);
  }
  Box<D> box;  // open axes
  NeighborList<D> list;
  list.build(x, box, 1.0);
  const auto brute = bruteForceNeighbors<D>(x, box, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> got(list.of(i).begin(), list.of(i).end()), want = brute[i];
    std::sort(want.begin(), want.end());
    ASSERT_EQ(got, want) << "particle " << i << ", spread " << spread;
  }
}

TEST(HostileGeometryIntegration, WidelySpreadParticlesKeepTheGridSmall) {
  for (double spread : {1e3, 1e6, 1e12, 1e300}) {
    checkSpread<1>(spread, 200, 1);
    checkSpread<2>(spread, 200, 2);
    checkSpread<3>(spread, 200, 3);
  }
}

}  // namespace
}  // namespace gsph
