// Box::minimumImage and squaredLength (core/include/gsph/box.hpp) against their definitions.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "gsph/box.hpp"

namespace gsph {
namespace {

template <int D>
void expectSquaredLengthIsSquaredNorm() {
  std::mt19937_64 rng(7 + D);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-30.0, 30.0);
  for (int t = 0; t < 100000; ++t) {
    Vec<D> d;
    for (int k = 0; k < D; ++k) d[k] = u(rng) * std::exp2(e(rng));  // components of any relative size
    ASSERT_EQ(std::bit_cast<std::uint64_t>(squaredLength<D>(d)), std::bit_cast<std::uint64_t>(d.squaredNorm()))
        << d.transpose();
  }
}

TEST(Box, SquaredLengthHasTheBitsOfSquaredNorm) {
  expectSquaredLengthIsSquaredNorm<1>();
  expectSquaredLengthIsSquaredNorm<2>();
  expectSquaredLengthIsSquaredNorm<3>();
}

// The nearest image: |component| <= L/2 on periodic axes (ties at exactly L/2 kept), unchanged on
// open ones, and minimumImage(-d) = -minimumImage(d) bit for bit (the pair loops rely on it).
TEST(Box, MinimumImageIsTheNearestImageAndOdd) {
  Box<3> box;
  box.lower = Vec<3>(-0.3, 0.0, 1.0);
  box.length = Vec<3>(2.0, 0.7, 5.0);
  box.periodic = {true, false, true};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 100000; ++t) {
    const Vec<3> d(u(rng) * 2.0, u(rng) * 0.7, u(rng) * 5.0);  // a difference of two positions in the box
    const Vec<3> m = box.minimumImage(d), n = box.minimumImage(Vec<3>(-d));
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(n[k]), std::bit_cast<std::uint64_t>(-m[k]));
      if (!box.periodic[k]) {
        EXPECT_EQ(m[k], d[k]);
        continue;
      }
      EXPECT_LE(std::abs(m[k]), 0.5 * box.length[k]);
      const double shift = d[k] - m[k];  // 0 or +-L
      EXPECT_TRUE(shift == 0.0 || std::abs(std::abs(shift) - box.length[k]) <= 1e-15 * box.length[k]) << shift;
    }
  }
  EXPECT_EQ(box.minimumImage(Vec<3>(1.0, 0.0, 2.5))[0], 1.0);  // exactly L/2: kept
  EXPECT_EQ(box.minimumImage(Vec<3>(1.0, 0.0, 2.5))[2], 2.5);
  EXPECT_EQ(box.minimumImage(Vec<3>(1.5, 0.0, -3.0))[0], 1.5 - 2.0);
  EXPECT_EQ(box.minimumImage(Vec<3>(1.5, 0.0, -3.0))[2], -3.0 + 5.0);
}

}  // namespace
}  // namespace gsph
