// The lanes of the corrected Godunov solid acceleration's pair sums
// (simd/solid_acceleration_lanes.hpp): the same bits on every instruction set this CPU supports
// (each forced through the dispatcher), and the documented order of summation reproduced bit for
// bit by a scalar loop of the scalar damping function (shearDampingAcceleration).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "gsph/elastic/corrected_gradient.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "gsph/simd/solid_acceleration_lanes.hpp"

namespace gsph {
namespace {

template <int D, int NC>
struct RandomPairsOfRow {
  std::vector<Vec<D>> x, dv;
  std::vector<Mat<D>> gradVel;
  std::vector<Eigen::Matrix<double, D, NC>> factor;
  std::vector<double> mass, rho, pressure, Pstar, gradientFactor;
};

template <int D, int NC>
RandomPairsOfRow<D, NC> randomPairs(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPairsOfRow<D, NC> P;
  for (std::size_t k = 0; k < n; ++k) {
    Vec<D> x, dv;
    for (int a = 0; a < D; ++a) x[a] = 0.03 * u(rng), dv[a] = u(rng);
    if (k == 3) x.setZero();  // coincident particles: no damping
    P.x.push_back(x), P.dv.push_back(dv);
    P.gradVel.push_back(Mat<D>::Random() * 50.0);
    P.factor.push_back(Eigen::Matrix<double, D, NC>::Random() * 1e4);
    P.mass.push_back(0.1 * (1.5 + u(rng))), P.rho.push_back(2700.0 * (1.0 + 0.01 * u(rng)));
    P.pressure.push_back(1e6 * u(rng)), P.Pstar.push_back(1e6 * u(rng));
    P.gradientFactor.push_back(-1e3 * (1.1 + u(rng)));
  }
  return P;
}

template <int D, int NC>
SolidAccelerationLaneSums laneSums(const RandomPairsOfRow<D, NC>& P, const SolidAccelerationRow& row) {
  SolidAccelerationLaneSums sums;
  clearSolidAccelerationSums(sums);
  SolidAccelerationBatch B{};
  for (std::size_t k = 0; k < P.mass.size(); ++k) {
    const std::size_t q = B.size++;
    for (int a = 0; a < D; ++a) B.x[a][q] = P.x[k][a], B.dv[a][q] = P.dv[k][a];
    B.r2[q] = P.x[k].squaredNorm();
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) B.gradVel[a * D + b][q] = P.gradVel[k](a, b);
    for (int f = 0; f < D * NC; ++f) B.factor[f][q] = P.factor[k].data()[f];
    B.mass[q] = P.mass[k], B.rho[q] = P.rho[k], B.pressure[q] = P.pressure[k];
    B.Pstar[q] = P.Pstar[k], B.gradientFactor[q] = P.gradientFactor[k];
    if (B.size == kSolidAccelerationBatch) accumulateSolidAccelerationBatch(B, D, NC, row, sums);
  }
  accumulateSolidAccelerationBatch(B, D, NC, row, sums);
  return sums;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D, int NC>
void checkRow(std::size_t n, double damping, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const RandomPairsOfRow<D, NC> P = randomPairs<D, NC>(n, rng);
  SolidAccelerationRow row;
  const Mat<D> Li = Mat<D>::Random() * 50.0;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) row.gradVel[a * D + b] = Li(a, b);
  row.rho = 2700.0, row.pressure = 3e5, row.shearModulus = 2.6e10, row.shearDamping = damping, row.invH = 1.0 / 0.0123;
  SolidAccelerationLaneSums first;
  bool haveFirst = false;
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    const SolidAccelerationLaneSums s = laneSums<D, NC>(P, row);
    if (!haveFirst)
      first = s, haveFirst = true;
    else
      EXPECT_EQ(std::memcmp(&s, &first, sizeof s), 0) << "target " << simdTargetName(target);
  }
  restrictSimdTo(0);
  // The documented order with the scalar functions: pair k into partial sum k mod kSolidLanes.
  constexpr BasisMonomials<D, NC> mono;
  double own[NC][kSolidLanes] = {}, nb[D][kSolidLanes] = {}, pr[D][kSolidLanes] = {}, dm[D][kSolidLanes] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t l = k % kSolidLanes;
    const Vec<D> r = -P.x[k];
    double phi[NC];
    for (int c = 0; c < NC; ++c)
      phi[c] = mono.second[c] < 0 ? r[mono.first[c]] * row.invH
                                  : r[mono.first[c]] * r[mono.second[c]] * row.invH * row.invH;
    const double w = -P.mass[k] * P.gradientFactor[k];
    for (int c = 0; c < NC; ++c) own[c][l] += w * phi[c];
    for (int a = 0; a < D; ++a) {
      double bphi = P.factor[k](a, 0) * phi[0];
      for (int c = 1; c < NC; ++c) bphi += P.factor[k](a, c) * phi[c];
      nb[a][l] += w * bphi;
    }
    const double pc = P.mass[k] * ((row.pressure + P.pressure[k] - 2.0 * P.Pstar[k]) * P.gradientFactor[k]);
    for (int a = 0; a < D; ++a) pr[a][l] += pc * P.x[k][a];
    if (damping > 0) {
      const Vec<D> vi = Vec<D>::Zero();
      const Vec<D> damp = shearDampingAcceleration<D>(vi, P.dv[k], Li, P.gradVel[k], P.x[k], P.gradientFactor[k],
                                                      0.5 * (row.rho + P.rho[k]), row.shearModulus, damping);
      for (int a = 0; a < D; ++a) dm[a][l] += P.mass[k] * damp[a];
    }
  }
  for (int c = 0; c < NC; ++c) EXPECT_TRUE(sameBits(solidLaneTotal(own[c]), solidLaneTotal(first.own[c]))) << c;
  for (int a = 0; a < D; ++a) {
    EXPECT_TRUE(sameBits(solidLaneTotal(nb[a]), solidLaneTotal(first.neighbour[a]))) << a;
    EXPECT_TRUE(sameBits(solidLaneTotal(pr[a]), solidLaneTotal(first.pressure[a]))) << a;
    EXPECT_TRUE(sameBits(solidLaneTotal(dm[a]), solidLaneTotal(first.damping[a]))) << a;
  }
}

TEST(SolidAccelerationLanes, SameBitsOnEveryTargetInTheDocumentedOrder2D) {
  for (std::size_t n : {1, 7, 64, 65, 301}) {
    checkRow<2, CorrectedGradient<2>::KB>(n, 5.0, 31 + n);
    checkRow<2, CorrectedGradient<2>::K>(n, 0.0, 32 + n);
  }
}

TEST(SolidAccelerationLanes, SameBitsOnEveryTargetInTheDocumentedOrder3D) {
  for (std::size_t n : {1, 9, 128, 333}) {
    checkRow<3, CorrectedGradient<3>::KB>(n, 5.0, 41 + n);
    checkRow<3, CorrectedGradient<3>::K>(n, 2.0, 42 + n);
  }
}

}  // namespace
}  // namespace gsph
