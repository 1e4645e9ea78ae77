// The scheme's solid pair term (standard SPH and the other pair-term schemes) seen from particle
// i (x_ij = x_i - x_j), evaluated with the lower index first so that f_ij = -f_ji bit for bit;
// shared by the rates and the force pass.
#pragma once
#include <array>

#include "gsph/passes/solid_forces.hpp"
#include "gsph/simd/solid_rate_lanes.hpp"

namespace gsph {

template <int D>
SolidPairTerm<D> solidPairTermFrom(const ParticleSet<D>& p, const PassContext<D>& ctx,
                                       const SolidPassInputs<D>& in, const PairKernels<D>& k, std::size_t i,
                                       std::uint32_t j, const Vec<D>& xij) {
  const auto& s = in.states;
  // R is filled only for Method::ArtificialStressSPH (fillArtificialStress); zero otherwise.
  auto R = [&](std::size_t k) { return in.artificialStress.empty() ? Mat<D>(Mat<D>::Zero()) : in.artificialStress[k]; };
  auto pair = [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    return in.solidPairTerm(s[a], p.S[a], R(a), s[b], p.S[b], R(b), r, k, ctx.scheme, ctx.eos);
  };
  if (i < j) return pair(i, j, xij);
  SolidPairTerm<D> t = pair(j, i, Vec<D>(-xij));
  t.acceleration = -t.acceleration;
  t.gradientWeight = -t.gradientWeight;
  return t;
}

// The columns of the weights Q_i that a correction order uses: for the bilinear order (4) its KB
// monomials (the squares' moments are not formed and their columns of Q are zero), else all K.
template <int D, int NC>
constexpr std::array<int, NC> usedCorrectionColumns() {
  using CG = CorrectedGradient<D>;
  static_assert(NC == CG::KB || NC == CG::K);
  std::array<int, NC> cols{};
  if constexpr (NC == CG::KB && CG::KB != CG::K) {
    cols = CG::bilinearIndex();
  } else {
    for (int c = 0; c < NC; ++c) cols[c] = c;
  }
  return cols;
}

// phi(x_j - x_i) on those columns, formed as CorrectedGradient<D>::basis forms them, from scalars
// (an Eigen temporary of -x_ij cost a store-forwarding stall per pair).
template <int D, int NC>
GSPH_ALWAYS_INLINE inline Eigen::Matrix<double, NC, 1> usedBasis(const Vec<D>& xij, double invH) {
  constexpr BasisMonomials<D, NC> mono;
  double r[D];
  for (int a = 0; a < D; ++a) r[a] = -xij[a];
  Eigen::Matrix<double, NC, 1> phi;
  for (int c = 0; c < NC; ++c)
    phi[c] = mono.second[c] < 0 ? r[mono.first[c]] * invH : r[mono.first[c]] * r[mono.second[c]] * invH * invH;
  return phi;
}

// L_i = rho_i sum m_j (v_j - v_i) g^T (Godunov, §5) or (1/rho_i) sum ... (standard, GMS01).
inline double gradientScale(bool godunov, double rho) { return godunov ? rho : 1.0 / rho; }

}  // namespace gsph
