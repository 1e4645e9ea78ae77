// portableExp (kernel/portable_exp.hpp) against expl in long double: within 2 units in the last
// place over its range, exact at 0, and std::exp outside it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "gsph/kernel/portable_exp.hpp"

namespace gsph {
namespace {

// |a - b| in units of the last place of b (b in long double, rounded to double's spacing).
double ulpError(double a, long double b) {
  const double bd = static_cast<double>(b);
  const double ulp = std::nextafter(std::fabs(bd), std::numeric_limits<double>::infinity()) - std::fabs(bd);
  return static_cast<double>(std::fabs(static_cast<long double>(a) - b) / ulp);
}

TEST(PortableExp, WithinTwoUlpOfLongDouble) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> kernelRange(-40.0, 0.0), wide(-708.0, 709.0);
  double worst = 0;
  for (int k = 0; k < 1000000; ++k) {
    const double x = k % 2 ? kernelRange(rng) : wide(rng);
    worst = std::max(worst, ulpError(portableExp(x), std::exp(static_cast<long double>(x))));
  }
  EXPECT_LE(worst, 2.0);
  // Near the reduction's ties and small arguments.
  for (int n = -50; n <= 50; ++n)
    for (double dx : {-1e-9, 0.0, 1e-9}) {
      const double x = (n + 0.5) * std::log(2.0) + dx;
      EXPECT_LE(ulpError(portableExp(x), std::exp(static_cast<long double>(x))), 2.0) << x;
    }
  EXPECT_EQ(portableExp(0.0), 1.0);
  EXPECT_LE(ulpError(portableExp(1e-300), 1.0L), 0.5);
}

TEST(PortableExp, OutsideItsRangeIsStdExp) {
  for (double x : {-745.0, -709.5, 709.9, 800.0})
    EXPECT_EQ(portableExp(x), std::exp(x)) << x;
  EXPECT_TRUE(std::isnan(portableExp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(portableExp(-std::numeric_limits<double>::infinity()), 0.0);
}

}  // namespace
}  // namespace gsph
