// The kernel's values in SIMD lanes equal GaussianKernel::W bit for bit on every instruction set
// this CPU supports (each forced through the dispatcher), for rows of any length, entries beyond
// the cut-off (zero) and arguments below the lanes' exp range (the scalar path).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "gsph/kernel/gaussian.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "gsph/simd/kernel_value_lanes.hpp"

namespace gsph {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
void expectLanesEqualW(double h, double kappa, std::uint64_t seed) {
  const GaussianKernel<D> W(h, kappa);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.1);  // a tenth of the entries beyond the cut-off
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    std::size_t compared = 0, beyond = 0, mismatches = 0;
    for (std::size_t n = 0; n <= 41; ++n) {  // every remainder of every lane count
      std::vector<double> r2(n), out(n, -1.0);
      for (double& x : r2) x = u(rng) * W.cutoff2();
      if (n > 3) r2[1] = W.cutoff2(), r2[2] = 0.0;  // on the cut-off; coincident
      gaussianKernelValues(r2.data(), n, W.cutoff2(), W.invH2(), W.W0(), out.data());
      for (std::size_t k = 0; k < n; ++k, ++compared) {
        beyond += r2[k] > W.cutoff2() ? 1 : 0;
        if (!sameBits(out[k], W.W(r2[k])) && ++mismatches <= 3)
          ADD_FAILURE() << simdTargetName(target) << " r2 " << r2[k] << ": " << out[k] << " vs " << W.W(r2[k]);
      }
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
    EXPECT_GT(beyond, 0u);
    EXPECT_GT(compared, 800u);
  }
  restrictSimdTo(0);
}

TEST(KernelValueLanes, EqualScalarKernelOnEveryTarget) {
  expectLanesEqualW<1>(0.01, 3.0, 1);
  expectLanesEqualW<2>(0.7, 4.0, 2);
  expectLanesEqualW<3>(2.0, 5.0, 3);
}

TEST(KernelValueLanes, ArgumentsBelowTheExpRangeTakeTheScalarPath) {
  // kappa = 40: exp(-r2 / h^2) down to exp(-1600), below the lanes' range of -708.
  expectLanesEqualW<2>(1.0, 40.0, 4);
}

}  // namespace
}  // namespace gsph
