// FixedFullPivLU gives Eigen's FullPivLU bits: the same rank, and where the rank is full the same
// rcond() and every entry of inverse() (memcmp), for 10^5 matrices of each size 2 to 8: random,
// moment-like (sums of w v v^T with few points: near-singular), low rank plus noise, small
// integers (exact zeros, pivot ties), lattice moments (many equal entries) and wide exponents.
#include "gsph/elastic/fixed_full_piv_lu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace gsph {
namespace {

template <int N>
using Matrix = Eigen::Matrix<double, N, N>;

// Moments of lattice points in [-2, 2]^3, the basis [x, y, z, xy, xz, yz, x^2, y^2] cut to N.
template <int N>
Matrix<N> latticeMoments(std::mt19937_64& rng) {
  Matrix<N> A = Matrix<N>::Zero();
  for (int x = -2; x <= 2; ++x)
    for (int y = -2; y <= 2; ++y)
      for (int z = -2; z <= 2; ++z) {
        if (rng() % 4 == 0) continue;
        const double monomials[8] = {double(x),     double(y),     double(z),     double(x * y),
                                     double(x * z), double(y * z), double(x * x), double(y * y)};
        const Eigen::Map<const Eigen::Matrix<double, N, 1>> phi(monomials);
        A += ((rng() % 2 ? 1.0 : 0.5) * phi) * phi.transpose();
      }
  return A;
}

template <int N>
Matrix<N> testMatrix(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix<N> A = Matrix<N>::Zero();
  switch (kind) {
    case 0:
      for (int i = 0; i < N * N; ++i) A.data()[i] = u(rng);
      break;
    case 1:
      for (int point = 0, points = 1 + int(rng() % (2 * N)); point < points; ++point) {
        Eigen::Matrix<double, N, 1> v;
        for (int i = 0; i < N; ++i) v[i] = u(rng);
        A += (std::abs(u(rng)) * v) * v.transpose();
      }
      break;
    case 2: {
      const int rank = 1 + int(rng() % N);
      Eigen::MatrixXd B(N, rank), C(N, rank);
      for (int i = 0; i < N * rank; ++i) {
        B.data()[i] = u(rng);
        C.data()[i] = u(rng);
      }
      A = B * C.transpose();
      for (int i = 0; i < N * N; ++i) A.data()[i] += 1e-12 * u(rng);
      break;
    }
    case 3:
      for (int i = 0; i < N * N; ++i) A.data()[i] = double(int(rng() % 5)) - 2.0;
      break;
    case 4:
      A = latticeMoments<N>(rng);
      break;
    default:
      for (int i = 0; i < N * N; ++i) A.data()[i] = u(rng) * std::pow(10.0, int(rng() % 13) - 6);
  }
  return A;
}

template <int N>
void expectEigenBits() {
  constexpr int kCases = 100000, kKinds = 6;
  std::mt19937_64 rng(N);
  int fullRank = 0, mismatches = 0;
  for (int t = 0; t < kCases; ++t) {
    const Matrix<N> A = testMatrix<N>(rng, t % kKinds);
    const Eigen::FullPivLU<Matrix<N>> eigen(A);
    const FixedFullPivLU<N> fixed(A);
    if (eigen.rank() != fixed.rank()) {
      ++mismatches;
      continue;
    }
    if (fixed.rank() != N) continue;
    ++fullRank;
    const double eigenRcond = eigen.rcond(), fixedRcond = fixed.rcond();
    const Matrix<N> eigenInverse = eigen.inverse(), fixedInverse = fixed.inverse();
    mismatches += std::memcmp(&eigenRcond, &fixedRcond, sizeof(double)) != 0 ||
                  std::memcmp(eigenInverse.data(), fixedInverse.data(), sizeof(double) * N * N) != 0;
  }
  EXPECT_EQ(mismatches, 0) << "N = " << N;
  EXPECT_GT(fullRank, kCases / 2);
  EXPECT_LT(fullRank, kCases);
}

TEST(FixedFullPivLU, MatchesEigenBitForBit2) { expectEigenBits<2>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit3) { expectEigenBits<3>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit4) { expectEigenBits<4>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit5) { expectEigenBits<5>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit6) { expectEigenBits<6>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit7) { expectEigenBits<7>(); }
TEST(FixedFullPivLU, MatchesEigenBitForBit8) { expectEigenBits<8>(); }

}  // namespace
}  // namespace gsph
