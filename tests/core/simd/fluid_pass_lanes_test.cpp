// The fluid gather and the density pass's row sums in SIMD lanes (simd/fluid_gather_lanes.hpp,
// simd/density_lanes.hpp) against the scalar loops they replace, written here with Box and Eigen
// as the passes wrote them: bit for bit on every instruction set this CPU supports (each forced
// through the dispatcher), and the selection of a once-per-pair pass's entries and the neighbour
// search's test (simd/pair_selection_lanes.hpp) against the scalar scan and test, for rows of
// every length up to 41 (every remainder of every lane count) and three longer ones, periodic and open axes, entries
// beyond each cut-off and a coincident pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/simd/density_lanes.hpp"
#include "gsph/simd/fluid_gather_lanes.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "gsph/simd/pair_selection_lanes.hpp"

namespace gsph {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
struct RandomRows {
  Box<D> box;
  GaussianKernel<D> W{0.1, 3.0};
  double rc2 = 0;
  std::vector<Vec<D>> x, v;
  std::vector<double> m, rho;
  std::vector<std::vector<std::uint32_t>> nbrs;  // row i's entries, in list order
  std::vector<std::vector<double>> pairScalar, kernelValues;
};

// 60 particles in a box of side 1 (periodic on the first axis only in 2-D and 3-D, every axis in
// 1-D), h = 0.1, kappa = 3: the neighbours of row i are random, a third beyond the interaction
// radius kappa sqrt(2) h, some within kappa h; row i has i % 42 entries, one coincident, but the
// last three rows 256, 257 and 600 (longer than the density lanes' chunk of 256 entries).
template <int D>
RandomRows<D> randomRows(std::uint64_t seed) {
  RandomRows<D> R;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-1.0, 1.0);
  for (int k = 0; k < D; ++k) R.box.periodic[k] = k == 0;
  R.rc2 = 2.0 * R.W.cutoff2();
  const std::size_t n = 60;
  R.x.resize(n), R.v.resize(n), R.m.resize(n), R.rho.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < D; ++k) R.x[i][k] = u(rng), R.v[i][k] = s(rng);
    R.m[i] = 0.5 + u(rng), R.rho[i] = 0.8 + 0.4 * u(rng);
  }
  R.x[7] = R.x[6];  // coincident
  R.nbrs.resize(n), R.pairScalar.resize(n), R.kernelValues.resize(n);
  std::uniform_int_distribution<std::uint32_t> pick(0, n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t length = i + 3 < n ? i % 42 : std::size_t{256} + (i == n - 2 ? 1 : 0) + (i == n - 1 ? 344 : 0);
    for (std::size_t k = 0; k < length; ++k) {
      std::uint32_t j = pick(rng);
      if (j == i) j = (j + 1) % n;
      if (k == 0 && i == 6) j = 7;
      // Move j near i for most entries, so that the cut-offs and the periodic image are exercised.
      if (k % 3 != 2 && j != 7 && j != 6)
        for (int a = 0; a < D; ++a) {
          double y = R.x[i][a] + 0.3 * s(rng);
          if (R.box.periodic[a]) y -= std::floor(y);  // into [0, 1)
          R.x[j][a] = y;
        }
      R.nbrs[i].push_back(j);
      R.pairScalar[i].push_back(s(rng) * 10.0);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : R.nbrs[i]) R.kernelValues[i].push_back(R.W.W(squaredLength<D>(R.box.minimumImage(R.x[i] - R.x[j]))));
  return R;
}

// The scalar gather of passes/fluid_forces.cpp before the lanes.
template <int D>
FluidGatherRowSums scalarGather(const RandomRows<D>& R, std::size_t i) {
  Vec<D> acc = Vec<D>::Zero();
  double div = 0.0, dmin2 = std::numeric_limits<double>::infinity();
  std::uint64_t pairs = 0;
  for (std::size_t k = 0; k < R.nbrs[i].size(); ++k) {
    const std::uint32_t j = R.nbrs[i][k];
    const Vec<D> r = R.box.minimumImage(R.x[i] - R.x[j]);
    const double r2 = squaredLength<D>(r);
    if (r2 > R.rc2) continue;
    ++pairs;
    dmin2 = std::min(dmin2, r2);
    const double c = R.pairScalar[i][k];
    if (i < j) {
      const Vec<D> f = c * r;
      acc += R.m[j] * f;
    } else {
      const Vec<D> f = c * Vec<D>(-r);
      acc -= R.m[j] * f;
    }
    if (r2 <= R.W.cutoff2()) div += R.m[j] / R.rho[j] * R.W.gradFactorOfW(R.kernelValues[i][k]) * (R.v[j] - R.v[i]).dot(r);
  }
  FluidGatherRowSums out;
  for (int k = 0; k < D; ++k) out.acc[k] = acc[k];
  out.div = div, out.minR2 = dmin2, out.pairs = pairs;
  return out;
}

// The scalar sums of densityAt (passes/density.cpp), without the Hessian.
template <int D>
DensityRowSums scalarDensity(const RandomRows<D>& R, std::size_t i, std::vector<double>& kernelValues) {
  const double invH2 = 1.0 / (R.W.h() * R.W.h());
  DensityRowSums out;
  double rho = R.m[i] * R.W.W0();
  Vec<D> gradRho = Vec<D>::Zero();
  Mat<D> sumL = Mat<D>::Zero();
  kernelValues.clear();
  for (std::uint32_t j : R.nbrs[i]) {
    const Vec<D> r = R.box.minimumImage(R.x[i] - R.x[j]);
    const double r2 = squaredLength<D>(r);
    kernelValues.push_back(R.W.W(r2));
    if (r2 > R.W.cutoff2()) continue;
    const double mw = R.m[j] * kernelValues.back();
    rho += mw;
    gradRho += (-2.0 * invH2 * mw) * r;
    sumL += (R.v[j] - R.v[i]) * ((-2.0 * invH2 * mw) * r).transpose();
  }
  out.rho = rho;
  for (int a = 0; a < D; ++a) {
    out.gradRho[a] = gradRho[a];
    for (int b = 0; b < D; ++b) out.sumL[a * D + b] = sumL(a, b);
  }
  return out;
}

template <int D>
void expectGatherLanesEqualScalar(std::uint64_t seed) {
  const RandomRows<D> R = randomRows<D>(seed);
  FluidGatherArrays a;
  a.x = R.x.data()->data(), a.v = R.v.data()->data(), a.m = R.m.data(), a.rho = R.rho.data();
  a.box = laneBoxOf(R.box);
  a.rc2 = R.rc2, a.kernelCutoff2 = R.W.cutoff2(), a.gradientFactor = -2.0 * R.W.invH2();
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    std::size_t mismatches = 0, pairs = 0, outside = 0;
    for (std::size_t i = 0; i < R.x.size(); ++i) {
      a.pairScalar = R.pairScalar[i].data(), a.kernelValues = R.kernelValues[i].data();
      FluidGatherRowSums lanes;
      gatherFluidRow(D, a, i, R.nbrs[i].data(), R.nbrs[i].size(), 0, lanes);
      const FluidGatherRowSums ref = scalarGather(R, i);
      bool same = sameBits(lanes.div, ref.div) && sameBits(lanes.minR2, ref.minR2) && lanes.pairs == ref.pairs;
      for (int k = 0; k < D; ++k) same = same && sameBits(lanes.acc[k], ref.acc[k]);
      if (!same && ++mismatches <= 3)
        ADD_FAILURE() << simdTargetName(target) << " row " << i << ": acc[0] " << lanes.acc[0] << " vs " << ref.acc[0]
                      << ", div " << lanes.div << " vs " << ref.div << ", pairs " << lanes.pairs << " vs " << ref.pairs;
      pairs += ref.pairs;
      outside += R.nbrs[i].size() - ref.pairs;
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
    EXPECT_GT(pairs, 100u);   // entries that count
    EXPECT_GT(outside, 50u);  // and entries in the skin
  }
  restrictSimdTo(0);
}

template <int D>
void expectDensityLanesEqualScalar(std::uint64_t seed) {
  const RandomRows<D> R = randomRows<D>(seed);
  DensityRowArrays a;
  a.x = R.x.data()->data(), a.v = R.v.data()->data(), a.m = R.m.data();
  a.box = laneBoxOf(R.box);
  a.cutoff2 = R.W.cutoff2(), a.invH2 = R.W.invH2(), a.norm = R.W.W0();
  std::vector<double> refValues;
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    std::size_t mismatches = 0, inside = 0;
    for (std::size_t i = 0; i < R.x.size(); ++i) {
      const DensityRowSums ref = scalarDensity(R, i, refValues);
      for (const DensityRowWanted wanted : {DensityRowWanted{true, true, true}, DensityRowWanted{true, true, false},
                                            DensityRowWanted{false, false, false}}) {
        DensityRowSums lanes;
        lanes.rho = R.m[i] * R.W.W0();
        std::vector<double> values(R.nbrs[i].size(), -1.0);
        densityRow(D, a, i, R.nbrs[i].data(), R.nbrs[i].size(), wanted, values.data(), lanes);
        bool same = sameBits(lanes.rho, wanted.sums ? ref.rho : R.m[i] * R.W.W0());
        for (std::size_t k = 0; k < values.size(); ++k) same = same && sameBits(values[k], refValues[k]);
        for (int c = 0; c < D; ++c) same = same && sameBits(lanes.gradRho[c], wanted.gradient ? ref.gradRho[c] : 0.0);
        for (int e = 0; e < D * D; ++e)
          same = same && sameBits(lanes.sumL[e], wanted.velocityGradient ? ref.sumL[e] : 0.0);
        if (!same && ++mismatches <= 3)
          ADD_FAILURE() << simdTargetName(target) << " row " << i << ": rho " << lanes.rho << " vs " << ref.rho;
      }
      for (double w : refValues) inside += w > 0.0 ? 1 : 0;
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
    EXPECT_GT(inside, 100u);
  }
  restrictSimdTo(0);
}

TEST(FluidGatherLanes, EqualTheScalarGatherOnEveryTarget) {
  expectGatherLanesEqualScalar<1>(11);
  expectGatherLanesEqualScalar<2>(12);
  expectGatherLanesEqualScalar<3>(13);
}

TEST(DensityLanes, EqualTheScalarDensitySumsOnEveryTarget) {
  expectDensityLanesEqualScalar<1>(21);
  expectDensityLanesEqualScalar<2>(22);
  expectDensityLanesEqualScalar<3>(23);
}

// The scan of fillGodunovPairEntries (passes/godunov_pair_entries.hpp) before the lanes: the
// entries written from row i, with x_ab (lower index first) and r2.
template <int D>
void expectSelectionEqualsScalarScan(std::uint64_t seed) {
  RandomRows<D> R = randomRows<D>(seed);
  std::mt19937_64 rng(seed + 100);
  std::vector<std::vector<std::uint64_t>> mirrors(R.x.size());
  std::size_t noMirror = 0;
  for (std::size_t i = 0; i < R.x.size(); ++i)
    for (std::size_t k = 0; k < R.nbrs[i].size(); ++k) {  // an entry in ten without a mirror
      const bool none = rng() % 10 == 0;
      noMirror += none ? 1 : 0;
      mirrors[i].push_back(none ? ~std::uint64_t(0) : rng() % 1000);
    }
  PairSelectionArrays a;
  a.x = R.x.data()->data();
  a.box = laneBoxOf(R.box);
  a.rc2 = R.rc2;
  std::size_t longest = 0;
  for (const auto& row : R.nbrs) longest = std::max(longest, row.size());
  std::vector<std::int64_t> ks(longest + kPairSelectionSlack);
  std::vector<double> xs[3], r2s(longest + kPairSelectionSlack);
  for (auto& x : xs) x.resize(longest + kPairSelectionSlack);
  PairSelection sel;
  sel.k = ks.data(), sel.r2 = r2s.data();
  for (int k = 0; k < 3; ++k) sel.x[k] = xs[k].data();
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    std::size_t mismatches = 0, selected = 0, passed = 0;
    for (std::size_t i = 0; i < R.x.size(); ++i) {
      std::vector<std::int64_t> refK;
      std::vector<Vec<D>> refX;
      std::vector<double> refR2;
      for (std::size_t k = 0; k < R.nbrs[i].size(); ++k) {
        const std::uint32_t j = R.nbrs[i][k];
        if (j < i && mirrors[i][k] != ~std::uint64_t(0)) continue;
        const Vec<D> xij = R.box.minimumImage(R.x[i] - R.x[j]);
        const double r2 = squaredLength<D>(xij);
        if (r2 > R.rc2) continue;
        refK.push_back(static_cast<std::int64_t>(k)), refX.push_back(i < j ? xij : Vec<D>(-xij)), refR2.push_back(r2);
      }
      const std::size_t count = selectRowPairs(D, a, i, R.nbrs[i].data(), mirrors[i].data(), R.nbrs[i].size(), sel);
      bool same = count == refK.size();
      for (std::size_t q = 0; same && q < count; ++q) {
        same = ks[q] == refK[q] && sameBits(r2s[q], refR2[q]);
        for (int c = 0; c < D; ++c) same = same && sameBits(xs[c][q], refX[q][c]);
      }
      if (!same && ++mismatches <= 3)
        ADD_FAILURE() << simdTargetName(target) << " row " << i << ": " << count << " selected, " << refK.size()
                      << " by the scalar scan";
      selected += refK.size();
      passed += R.nbrs[i].size() - refK.size();
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
    EXPECT_GT(selected, 100u);
    EXPECT_GT(passed, 100u);
  }
  EXPECT_GT(noMirror, 20u);
  restrictSimdTo(0);
}

TEST(PairSelectionLanes, EqualTheScalarScanOnEveryTarget) {
  expectSelectionEqualsScalarScan<1>(31);
  expectSelectionEqualsScalarScan<2>(32);
  expectSelectionEqualsScalarScan<3>(33);
}

// NeighborList::build's test of a cell's candidates: j != i and |minimumImage(x_i - x_j)|^2 <= r^2,
// in the candidates' order (candidatesWithin), against the scalar test, on every target.
template <int D>
void expectCandidatesEqualScalarTest(std::uint64_t seed) {
  const RandomRows<D> R = randomRows<D>(seed);
  PairSelectionArrays a;
  a.x = R.x.data()->data();
  a.box = laneBoxOf(R.box);
  a.rc2 = R.rc2;
  std::vector<std::int64_t> found;
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    std::size_t mismatches = 0, within = 0, beyond = 0;
    for (std::size_t i = 0; i < R.x.size(); ++i) {
      std::vector<std::uint32_t> candidates = R.nbrs[i];
      candidates.push_back(static_cast<std::uint32_t>(i));  // itself: never within
      std::vector<std::int64_t> ref;
      for (std::uint32_t j : candidates)
        if (j != i && squaredLength<D>(R.box.minimumImage(R.x[i] - R.x[j])) <= R.rc2) ref.push_back(j);
      std::vector<double> positions[3];  // the candidates' positions axis by axis, padded
      CandidatePositions xc;
      for (int k = 0; k < D; ++k) {
        positions[k].assign(candidates.size() + kCandidatePadding, std::nan(""));
        for (std::size_t q = 0; q < candidates.size(); ++q) positions[k][q] = R.x[candidates[q]][k];
        xc.x[k] = positions[k].data();
      }
      found.resize(candidates.size() + kPairSelectionSlack);
      const std::size_t count = candidatesWithin(D, a, i, candidates.data(), xc, candidates.size(), found.data());
      const bool same = count == ref.size() && std::equal(ref.begin(), ref.end(), found.begin());
      if (!same && ++mismatches <= 3)
        ADD_FAILURE() << simdTargetName(target) << " particle " << i << ": " << count << " within, " << ref.size()
                      << " by the scalar test";
      within += ref.size(), beyond += candidates.size() - ref.size();
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
    EXPECT_GT(within, 100u);
    EXPECT_GT(beyond, 100u);
  }
  restrictSimdTo(0);
}

TEST(PairSelectionLanes, CandidatesWithinEqualTheScalarTestOnEveryTarget) {
  expectCandidatesEqualScalarTest<1>(41);
  expectCandidatesEqualScalarTest<2>(42);
  expectCandidatesEqualScalarTest<3>(43);
}

}  // namespace
}  // namespace gsph
