// Clamp ghosts (docs/elastic.md, "The ghost clamp"): clamped particles whose velocity, as the
// free particles' velocity gradients see it, is that of the field mirrored across the clamp face,
// as a no-slip wall's ghosts: ghost g at x_g shows v_g = -v~(y_g), y_g = x_g reflected across the
// face, v~ the bilinear moving-least-squares interpolant of the free particles near y_g. A field
// that vanishes on the face and is bilinear in the distance to it (bending near a clamp,
// v_x = -z x theta') then continues through the face without a kink. For its own gradient and
// stress a ghost stays a plain clamped particle (at rest, the stress its moving neighbours give
// it). The force that the free particles' stresses put on the ghost views acts on the free
// particles they were interpolated from, with the weights transposed and the opposite sign, so
// that the force stays the adjoint of the gradients: the stress power is sum_i V_i sigma_i : L_i
// over all particles (ForceEvaluator).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/eigen.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/types.hpp"

namespace gsph {

template <int D>
struct ClampGhosts {
  std::vector<std::uint32_t> ghost;   // index of each ghost (a fixed particle)
  std::vector<std::uint32_t> anchor;  // free particle that started at the mirror point: its neighbours are searched
  std::vector<Vec<D>> mirrorPoint;    // y_g, fixed in space
  bool empty() const { return ghost.empty(); }
};

// Weights w_j with sum_j w_j f(x_j) = f(y) exactly for every f in span{1, d_a, d_a d_b (a < b)},
// d = x - y (the bilinear basis of gradient_correction 4), from the least-squares fit with the
// kernel weights W(|x_j - y|, h). Falls back to the linear basis, then to Shepard weights
// W / sum W, where the samples do not determine the fit (reciprocal condition below 1e-6).
// Empty samples give empty weights.
template <int D>
std::vector<double> bilinearInterpolationWeights(const Vec<D>& y, std::span<const Vec<D>> samples,
                                                 const GaussianKernel<D>& kernel) {
  constexpr int K = 1 + D + D * (D - 1) / 2;
  using Basis = Eigen::Matrix<double, K, 1>;
  const std::size_t n = samples.size();
  std::vector<double> w(n, 0.0), kw(n);
  if (n == 0) return w;
  const double invH = 1.0 / kernel.h();
  auto basis = [&](const Vec<D>& x) {
    const Vec<D> d = (x - y) * invH;
    Basis phi;
    phi[0] = 1.0;
    int q = 1;
    for (int a = 0; a < D; ++a) phi[q++] = d[a];
    for (int a = 0; a < D; ++a)
      for (int b = a + 1; b < D; ++b) phi[q++] = d[a] * d[b];
    return phi;
  };
  Eigen::Matrix<double, K, K> M = Eigen::Matrix<double, K, K>::Zero();
  double sumW = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    kw[j] = kernel.W(samples[j] - y);
    sumW += kw[j];
    const Basis phi = basis(samples[j]);
    M.noalias() += kw[j] * (phi * phi.transpose());
  }
  if (!(sumW > 0.0)) return w;
  // Value at y: e_0^T M^-1 sum_j W_j phi_j f_j, so w_j = W_j (M^-1 e_0) . phi_j (M symmetric).
  auto solve = [&](int k) -> bool {
    const Eigen::MatrixXd Mk = M.topLeftCorner(k, k);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Mk);
    if (lu.rank() < k || lu.rcond() < 1e-6) return false;
    const Eigen::VectorXd c = lu.solve(Eigen::VectorXd::Unit(k, 0));
    for (std::size_t j = 0; j < n; ++j) w[j] = kw[j] * c.dot(basis(samples[j]).head(k));
    return true;
  };
  if (solve(K) || solve(1 + D)) return w;
  for (std::size_t j = 0; j < n; ++j) w[j] = kw[j] / sumW;
  return w;
}

}  // namespace gsph
