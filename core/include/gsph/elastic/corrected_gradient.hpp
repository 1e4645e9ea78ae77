// Moving-least-squares weights of the surface-corrected velocity gradient of solids
// (docs/equations.md §5; GradientCorrection in elastic/gradient_correction.hpp). With the pair
// weight gamma_ij of the plain gradient, the corrected weights are u_ij = gamma_ij Q_i phi(r),
// phi = [r; upper triangle of r r^T] in units of h, r = x_j - x_i, and
// Q_i = E (sum_j m_j gamma_ij phi phi^T)^-1 / (s_i h), E the first D rows, s_i the gradient's
// scale (rho_i for Godunov SPH, 1/rho_i for standard SPH). Linear (order 1), quadratic (2) or
// bilinear (4: linear plus r_a r_b, a != b) velocity fields then give the exact gradient at every
// particle, also where a free surface cuts the kernel support.
#pragma once
#include <array>

#include "gsph/eigen.hpp"

#include "gsph/elastic/gradient_correction.hpp"
#include "gsph/types.hpp"

namespace gsph {

template <int D>
struct CorrectedGradient {
  static constexpr int K = D + D * (D + 1) / 2;  // monomials: r / h and r_a r_b / h^2 (a <= b)
  using Basis = Eigen::Matrix<double, K, 1>;
  using Moments = Eigen::Matrix<double, K, K>;
  using Weights = Eigen::Matrix<double, D, K>;

  static Basis basis(const Vec<D>& r, double invH) {
    Basis phi;
    int q = D;
    for (int a = 0; a < D; ++a) phi[a] = r[a] * invH;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b) phi[q++] = r[a] * r[b] * invH * invH;
    return phi;
  }

  // The monomials of the bilinear order (4): r_a and r_a r_b (a < b), as indices into phi.
  static constexpr int KB = D + D * (D - 1) / 2;
  static constexpr std::array<int, KB> bilinearIndex() {
    std::array<int, KB> index{};
    int q = D, n = 0;
    for (int a = 0; a < D; ++a) index[n++] = a;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b, ++q)
        if (a != b) index[n++] = q;
    return index;
  }

  // M += w phi phi^T, each entry as Eigen's outer product forms it, (w phi_r) phi_c; for the
  // bilinear order only the entries weights() reads (its sub-matrix: 9 of 25 in 2-D, 36 of 81 in
  // 3-D), the others stay as they are.
  static void accumulateMoments(Moments& M, double w, const Basis& phi, GradientCorrection order) {
    if (order != GradientCorrection::Bilinear) {
      M.noalias() += w * (phi * phi.transpose());
      return;
    }
    constexpr std::array<int, KB> index = bilinearIndex();
    for (int c : index) {
      const double pc = phi[c];
      for (int r : index) M(r, c) += (w * phi[r]) * pc;
    }
  }

  // Q_i from the moments M = sum_j m_j gamma_ij phi phi^T of particle i with pressure P_i.
  // Order 3 is order 2 where P_i > 0 and order 1 where P_i <= 0. Where the moments are
  // near-singular (reciprocal condition <= 1e-4: too few neighbour layers) the order falls back
  // to 1, and where even the linear moments are near-singular to the plain weights u = gamma r;
  // `used` (if given) receives the order the weights have (Plain, Linear, Quadratic, Bilinear).
  static Weights weights(const Moments& M, GradientCorrection order, double pressure, double s, double h,
                         GradientCorrection* used = nullptr);
  // The order weights() aims at for a particle with pressure P (order 3 resolved by the sign of P).
  static GradientCorrection intendedOrder(GradientCorrection order, double pressure) {
    if (order != GradientCorrection::SignAware) return order;
    return pressure > 0.0 ? GradientCorrection::Quadratic : GradientCorrection::Linear;
  }
};

}  // namespace gsph
