// The SIMD Godunov pair state equals the scalar pair functions bit for bit, on every instruction
// set this CPU supports (each forced through the dispatcher, the portable baseline included),
// for random pairs from weak to extreme states, every interpolation: Newton's budget exceeded, expm1 and the shock
// curve beyond their Taylor ranges, the safeguard, the positivity fallback (3.11), both signs of P*,
// first- and second-order states (4.10).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <type_traits>
#include <random>

#include "gsph/kernel/gaussian.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"

namespace gsph {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int D>
struct RandomPairs {
  std::vector<PairParticle<D>> a, b;
  std::vector<Vec<D>> x;
  std::vector<Mat<D>> gradVelA, gradVelB;  // velocity gradients the states point to (second order)
};

// Pairs within the cut-off kappa sqrt2 h; `spread` scales velocity and log-density contrasts.
template <int D>
RandomPairs<D> randomPairs(std::size_t n, double spread, const LinearEos& eos, double h, double kappa,
                           std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPairs<D> out;
  auto state = [&] {
    Vec<D> v, g;
    Mat<D> hess;
    for (int k = 0; k < D; ++k) v[k] = spread * eos.Cs * u(rng), g[k] = 0.5 * u(rng) / h;
    for (int k = 0; k < D; ++k)
      for (int l = 0; l <= k; ++l) hess(k, l) = hess(l, k) = 0.3 * u(rng) / (h * h);
    const double rho = std::exp(std::min(spread, 8.0) * 0.3 * u(rng));
    return makePairParticle<D>(v, rho, eos.pressure(rho), g, hess);
  };
  const double rc = kappa * std::sqrt(2.0) * h;
  while (out.x.size() < n) {
    Vec<D> x;
    for (int k = 0; k < D; ++k) x[k] = rc * u(rng);
    const double r2 = x.squaredNorm();
    if (r2 == 0.0 || r2 > rc * rc * 1.02) continue;  // a few beyond the cut-off: W = 0 there
    out.x.push_back(x);
    out.a.push_back(state());
    out.b.push_back(state());
    Mat<D> La, Lb;
    for (int k = 0; k < D; ++k)
      for (int l = 0; l < D; ++l) La(k, l) = spread * eos.Cs * u(rng) / h, Lb(k, l) = spread * eos.Cs * u(rng) / h;
    out.gradVelA.push_back(La);
    out.gradVelB.push_back(Lb);
  }
  for (std::size_t q = 0; q < n; ++q) out.a[q].gradVel = &out.gradVelA[q], out.b[q].gradVel = &out.gradVelB[q];
  return out;
}

// Returns the pairs whose spline V went negative (linear used), so that callers can check the set
// exercised the positivity fallback (3.11).
template <int D>
std::size_t expectLanesEqualScalar(const SchemeOptions& o, double spread, std::uint64_t seed) {
  const LinearEos eos{1.3, 1.1};
  const double h = 0.7, kappa = 3.0;
  const GaussianKernel<D> W2(std::sqrt(2.0) * h, kappa);
  GodunovPairConstants c;
  c.dimension = D;
  c.h = h;
  c.invH2Sqrt2 = W2.invH2();
  c.cutoff2Sqrt2 = W2.cutoff2();
  c.normSqrt2 = W2.W0();
  c.Cs = eos.Cs;
  c.rho0 = eos.rho0;
  c.riemann = o.interfacePressure == InterfacePressure::Riemann;
  c.secondOrder = c.riemann && o.reconstruction != Reconstruction::First;
  c.reconstructionDt = o.reconstruction == Reconstruction::SecondCentred ? o.reconstructionDt : 0.0;
  c.positive = o.interpolation.positive;
  c.nonPositive = o.interpolation.nonPositive;
  c.safeguard = o.interpolation.safeguard;
  std::mt19937_64 rng(seed);
  const std::size_t n = 997;  // not a multiple of any lane count
  const RandomPairs<D> pairs = randomPairs<D>(n, spread, eos, h, kappa, rng);
  std::size_t negativeVolume = 0;
  for (const std::int64_t target : supportedSimdTargets()) {
    restrictSimdTo(target);
    EXPECT_EQ(simdTargetName(), simdTargetName(target));
    std::size_t mismatches = 0;
    negativeVolume = 0;
    for (std::size_t at = 0; at < n; at += kPairLanes) {
      const std::size_t m = std::min(kPairLanes, n - at);
      GodunovPairLanes L{};
      for (std::size_t q = 0; q < m; ++q) {
        const auto &a = pairs.a[at + q], &b = pairs.b[at + q];
        for (int k = 0; k < D; ++k) {
          L.x[k][q] = pairs.x[at + q][k];
          L.va[k][q] = a.v[k], L.vb[k][q] = b.v[k], L.gradVa[k][q] = a.gradV[k], L.gradVb[k][q] = b.gradV[k];
        }
        L.r2[q] = pairs.x[at + q].squaredNorm();
        L.rhoA[q] = a.rho, L.rhoB[q] = b.rho, L.Pa[q] = a.P, L.Pb[q] = b.P;
        L.logRhoA[q] = a.logRho, L.logRhoB[q] = b.logRho, L.Va[q] = a.V, L.Vb[q] = b.V;
        const Vec<D> e = pairs.x[at + q] * (1.0 / std::sqrt(L.r2[q]));
        L.d2Va[q] = e.dot(a.hessV * e);
        L.d2Vb[q] = e.dot(b.hessV * e);
        if (c.secondOrder) {  // the slopes, as the gather forms them (passes/godunov_pair_entries.hpp)
          L.dyA[q] = logDensitySlope<D>(a, e), L.duA[q] = velocitySlope<D>(a, e);
          L.dyB[q] = logDensitySlope<D>(b, e), L.duB[q] = velocitySlope<D>(b, e);
        }
      }
      computeGodunovPairLanes(L, m, c);
      for (std::size_t q = 0; q < m; ++q) {
        const double r2 = L.r2[q];
        const GodunovPairDetail ref = godunovPairState<D>(pairs.a[at + q], pairs.b[at + q], pairs.x[at + q], r2, h, o, eos);
        const double F = W2.gradFactor(r2);
        negativeVolume += ref.negativeVolume ? 1 : 0;
        if (!sameBits(ref.Pstar, L.Pstar[q]) || !sameBits(ref.V2, L.V2[q]) || !sameBits(F, L.F[q])) {
          if (++mismatches <= 3)
            ADD_FAILURE() << simdTargetName(target) << " D=" << D << " pair " << at + q << ": P* " << ref.Pstar
                          << " vs " << L.Pstar[q] << ", V2 " << ref.V2 << " vs " << L.V2[q] << ", F " << F << " vs "
                          << L.F[q];
        }
      }
    }
    EXPECT_EQ(mismatches, 0u) << simdTargetName(target);
  }
  restrictSimdTo(0);
  return negativeVolume;
}

SchemeOptions godunov(InterfacePressure p, Interpolation positive, Interpolation nonPositive, bool safeguard) {
  SchemeOptions o;
  o.method = Method::GodunovSPH;
  o.interfacePressure = p;
  o.interpolation = {positive, nonPositive, safeguard};
  return o;
}

TEST(GodunovPairLanes, CoversEveryGodunovScheme) {
  EXPECT_TRUE(godunovPairLanesCover(godunov(InterfacePressure::Riemann, Interpolation::Linear, Interpolation::Cubic, true)));
  EXPECT_TRUE(godunovPairLanesCover(godunov(InterfacePressure::Riemann, Interpolation::Linear, Interpolation::Quintic, true)));
  SchemeOptions second = godunov(InterfacePressure::Riemann, Interpolation::Linear, Interpolation::Cubic, true);
  second.reconstruction = Reconstruction::Second;
  EXPECT_TRUE(godunovPairLanesCover(second));
  second.interfacePressure = InterfacePressure::Mean;  // second order only changes the Riemann P*
  EXPECT_TRUE(godunovPairLanesCover(second));
  SchemeOptions standard;
  standard.method = Method::StandardSPH;
  EXPECT_FALSE(godunovPairLanesCover(standard));
}

TEST(GodunovPairLanes, BaselineTargetIsAlwaysSupported) {
  const auto targets = supportedSimdTargets();
  ASSERT_FALSE(targets.empty());
  restrictSimdToBaseline(true);
  EXPECT_EQ(simdTargetName(), simdTargetName(targets.back()));  // the lowest: highest bit
  restrictSimdToBaseline(false);
}

class GodunovPairLanesBits : public ::testing::TestWithParam<double> {};

TEST_P(GodunovPairLanesBits, EqualScalarOnEveryTarget) {
  const double spread = GetParam();
  const std::uint64_t seed = static_cast<std::uint64_t>(spread * 1000) + 17;
  for (const auto p : {InterfacePressure::Riemann, InterfacePressure::Mean})
    for (const bool safeguard : {true, false}) {
      const SchemeOptions autoRule = godunov(p, Interpolation::Linear, Interpolation::Cubic, safeguard);
      const SchemeOptions cubic = godunov(p, Interpolation::Cubic, Interpolation::Cubic, safeguard);
      const SchemeOptions linear = godunov(p, Interpolation::Linear, Interpolation::Linear, safeguard);
      const SchemeOptions quintic1d = godunov(p, Interpolation::Linear, Interpolation::Quintic, safeguard);
      const SchemeOptions mixed = godunov(p, Interpolation::Quintic, Interpolation::Cubic, safeguard);
      SchemeOptions second = quintic1d, centred = autoRule;
      second.reconstruction = Reconstruction::Second;
      centred.reconstruction = Reconstruction::SecondCentred;
      centred.reconstructionDt = 0.05;
      for (const SchemeOptions& o : {autoRule, cubic, linear, quintic1d, mixed, second, centred}) {
        const std::size_t negative = expectLanesEqualScalar<1>(o, spread, seed) +
                                     expectLanesEqualScalar<2>(o, spread, seed + 1) +
                                     expectLanesEqualScalar<3>(o, spread, seed + 2);
        // The random gradients (|grad V| up to 0.5/h over pairs up to 4.2 h) take some cubic
        // and quintic splines below zero: the fallback is compared too.
        if (&o == &cubic || &o == &mixed) {
          EXPECT_GT(negative, 0u);
        } else if (&o == &linear) {
          EXPECT_EQ(negative, 0u);
        }
      }
    }
}

// The random pairs of the second-order comparisons reach every branch of the reconstruction that
// the lanes repeat (schemes/second_order_states.hpp): first order in strong compression, slopes
// dropped for a sign, slopes scaled down (f < 1) and slopes kept whole.
TEST(GodunovPairLanes, SecondOrderComparisonsReachEveryBranch) {
  const LinearEos eos{1.3, 1.1};
  const double h = 0.7, kappa = 3.0;
  std::size_t compressed = 0, dropped = 0, scaled = 0, whole = 0;
  auto count = [&](auto dim, std::uint64_t seed) {
    constexpr int D = decltype(dim)::value;
    std::mt19937_64 rng(seed);
    const RandomPairs<D> pairs = randomPairs<D>(997, 1.0, eos, h, kappa, rng);
    for (std::size_t q = 0; q < pairs.x.size(); ++q) {
      const auto &a = pairs.a[q], &b = pairs.b[q];
      const Vec<D> e = pairs.x[q] * (1.0 / pairs.x[q].norm());
      if (3.0 * (b.v.dot(e) - a.v.dot(e)) >= eos.Cs) {
        ++compressed;
        continue;
      }
      const double si = logDensitySlope<D>(a, e), sj = logDensitySlope<D>(b, e), dQ = a.logRho - b.logRho;
      if (si * sj <= 0.0 || si * dQ <= 0.0) ++dropped;
      else if (std::abs(0.5 * (si + sj) * pairs.x[q].norm()) > std::abs(dQ)) ++scaled;
      else ++whole;
    }
  };
  count(std::integral_constant<int, 1>{}, 1017);  // the pairs of spread 1 above
  count(std::integral_constant<int, 2>{}, 1018);
  count(std::integral_constant<int, 3>{}, 1019);
  EXPECT_GT(compressed, 0u);
  EXPECT_GT(dropped, 0u);
  EXPECT_GT(scaled, 0u);
  EXPECT_GT(whole, 0u);
}

// 0.01 Cs: solids and sound waves (Taylor branches only); 1: shocks and strong rarefactions
// (expm1 and the shock curve beyond 1/16); 300: beyond Newton's budget (the robust solve).
INSTANTIATE_TEST_SUITE_P(Spreads, GodunovPairLanesBits, ::testing::Values(0.01, 1.0, 300.0));

}  // namespace
}  // namespace gsph
