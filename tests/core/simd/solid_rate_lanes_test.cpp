// The lanes of the corrected solid gradient's pair sums (simd/solid_rate_lanes.hpp): the same bits on
// every instruction set this CPU supports (each forced through the dispatcher), the documented
// order of summation reproduced bit for bit by a scalar loop, and the sums within the rounding
// bound of a sum in long double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "gsph/elastic/corrected_gradient.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "gsph/simd/solid_rate_lanes.hpp"

namespace gsph {
namespace {

struct RandomRow {
  std::vector<double> x[3], dv[3], weight, divWeight, rhoDiff;
};

RandomRow randomRow(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomRow row;
  for (std::size_t k = 0; k < n; ++k) {
    for (int a = 0; a < 3; ++a) row.x[a].push_back(0.03 * u(rng)), row.dv[a].push_back(u(rng));
    row.weight.push_back(1e3 * std::exp(2.0 * u(rng)));
    row.divWeight.push_back(k % 5 == 0 ? 0.0 : 1e-2 * u(rng));  // some pairs beyond W(h)'s cut-off
    row.rhoDiff.push_back(10.0 * u(rng));
  }
  return row;
}

SolidRateLaneSums laneSums(const RandomRow& row, int D, int NC, double invH, bool withRho) {
  SolidRateLaneSums sums;
  clearSolidRateSums(sums);
  SolidRateBatch B{};
  for (std::size_t k = 0; k < row.weight.size(); ++k) {
    const std::size_t q = B.size++;
    for (int a = 0; a < D; ++a) B.x[a][q] = row.x[a][k], B.dv[a][q] = row.dv[a][k];
    B.weight[q] = row.weight[k], B.divWeight[q] = row.divWeight[k], B.rhoDiff[q] = row.rhoDiff[k];
    if (B.size == kSolidRateBatch) accumulateSolidRateBatch(B, D, NC, invH, withRho, sums);
  }
  accumulateSolidRateBatch(B, D, NC, invH, withRho, sums);
  return sums;
}

// phi(r) on the used columns, as CorrectedGradient<D>::basis forms it (T = double or long double).
template <class T, int D>
std::vector<T> basisOf(const RandomRow& row, std::size_t k, int NC, T invH) {
  using CG = CorrectedGradient<D>;
  Vec<D> r;
  for (int a = 0; a < D; ++a) r[a] = -row.x[a][k];
  std::vector<T> phi;
  const bool bilinear = NC == CG::KB;
  for (int a = 0; a < D; ++a) phi.push_back(T(r[a]) * invH);
  for (int a = 0; a < D; ++a)
    for (int b = a; b < D; ++b)
      if (!bilinear || a != b) phi.push_back(T(r[a]) * T(r[b]) * invH * invH);
  return phi;
}

// Every output of the row as a list: terms[o][k] is pair k's term of output o, in the order of
// SolidRateLaneSums (moments' packed triangle, Y by row, Yrho, div).
template <class T, int D>
std::vector<std::vector<T>> terms(const RandomRow& row, int NC, T invH) {
  std::vector<std::vector<T>> out;
  const std::size_t n = row.weight.size();
  const int NP = NC * (NC + 1) / 2;
  out.assign(NP + D * NC + NC + 1, std::vector<T>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<T> phi = basisOf<T, D>(row, k, NC, invH);
    std::vector<T> wphi(NC);
    for (int c = 0; c < NC; ++c) wphi[c] = T(row.weight[k]) * phi[c];
    int o = 0;
    for (int a = 0; a < NC; ++a)
      for (int c = a; c < NC; ++c) out[o++][k] = wphi[a] * phi[c];
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < NC; ++c) out[o++][k] = T(row.dv[a][k]) * wphi[c];
    for (int c = 0; c < NC; ++c) out[o++][k] = T(row.rhoDiff[k]) * wphi[c];
    T dot = T(row.dv[0][k]) * T(row.x[0][k]);
    for (int a = 1; a < D; ++a) dot += T(row.dv[a][k]) * T(row.x[a][k]);
    out[o][k] = T(row.divWeight[k]) * dot;
  }
  return out;
}

// The lane sums of output o reduced in lane order.
std::vector<double> reduced(const SolidRateLaneSums& S, int D, int NC) {
  std::vector<const double*> lanes;
  for (int q = 0; q < NC * (NC + 1) / 2; ++q) lanes.push_back(S.moments[q]);
  for (int a = 0; a < D; ++a)
    for (int c = 0; c < NC; ++c) lanes.push_back(S.Y[a][c]);
  for (int c = 0; c < NC; ++c) lanes.push_back(S.Yrho[c]);
  lanes.push_back(S.div);
  std::vector<double> out;
  for (const double* l : lanes) {
    double t = l[0];
    for (std::size_t k = 1; k < kSolidLanes; ++k) t += l[k];
    out.push_back(t);
  }
  return out;
}

template <int D>
void checkRow(int NC, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const RandomRow row = randomRow(n, rng);
  const double invH = 1.0 / 0.0123;
  SolidRateLaneSums first;
  bool haveFirst = false;
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    const SolidRateLaneSums s = laneSums(row, D, NC, invH, true);
    if (!haveFirst) {
      first = s, haveFirst = true;
    } else {
      EXPECT_EQ(std::memcmp(&s, &first, sizeof s), 0) << "target " << simdTargetName(target);
    }
  }
  restrictSimdTo(0);
  const std::vector<double> got = reduced(first, D, NC);
  // The documented order: pair k into partial sum k mod kSolidLanes, the partial sums added in order.
  const std::vector<std::vector<double>> t = terms<double, D>(row, NC, invH);
  const std::vector<std::vector<long double>> tl = terms<long double, D>(row, NC, 1.0L / 0.0123L);
  for (std::size_t o = 0; o < got.size(); ++o) {
    double lane[kSolidLanes] = {};
    for (std::size_t k = 0; k < n; ++k) lane[k % kSolidLanes] += t[o][k];
    double ordered = lane[0];
    for (std::size_t l = 1; l < kSolidLanes; ++l) ordered += lane[l];
    EXPECT_EQ(std::memcmp(&ordered, &got[o], sizeof ordered), 0) << "output " << o;
    // Rounding bound of the double sum (each term <= 6 roundings, depth n / 8 + 8 of the sum).
    long double exact = 0, magnitude = 0;
    for (std::size_t k = 0; k < n; ++k) exact += tl[o][k], magnitude += std::fabs(tl[o][k]);
    const long double u = std::ldexp(1.0L, -53);
    EXPECT_LE(std::fabs(got[o] - exact), (n / kSolidLanes + 16) * u * magnitude) << "output " << o;
  }
}

TEST(SolidRateLanes, SameBitsOnEveryTargetInTheDocumentedOrder2D) {
  for (std::size_t n : {1, 7, 64, 65, 301}) {
    checkRow<2>(CorrectedGradient<2>::KB, n, 11 + n);
    checkRow<2>(CorrectedGradient<2>::K, n, 12 + n);
  }
}

TEST(SolidRateLanes, SameBitsOnEveryTargetInTheDocumentedOrder3D) {
  for (std::size_t n : {1, 9, 128, 333}) {
    checkRow<3>(CorrectedGradient<3>::KB, n, 21 + n);
    checkRow<3>(CorrectedGradient<3>::K, n, 22 + n);
  }
}

}  // namespace
}  // namespace gsph
