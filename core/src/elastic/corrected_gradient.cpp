// Weights of the surface-corrected velocity gradient (see elastic/corrected_gradient.hpp).
#include "gsph/elastic/corrected_gradient.hpp"

#include <array>
#include <cmath>
#include <type_traits>

#include "gsph/elastic/fixed_full_piv_lu.hpp"

namespace gsph {
namespace {

// Eigen's FullPivLU, or for sizes 2 to 8 its fixed-size mirror with the same bits and no
// dynamic-size triangular kernels.
template <int N>
using MomentLU =
    std::conditional_t<(N >= 2 && N <= 8), FixedFullPivLU<N>, Eigen::FullPivLU<Eigen::Matrix<double, N, N>>>;

// Whether lu.rcond() > threshold for the full-rank A, answered from A's inverse (which the caller
// needs when it is) where that decides: rcond() = 1 / (||A||_1 est) with est <= ||A^-1||_1
// (Higham's estimator takes norms of A^-1 v, ||v||_1 = 1), so rcond() is at least the reciprocal
// condition number 1 / (||A||_1 ||A^-1||_1). Where that exceeds the threshold by a relative 1e-6,
// far above the rounding of either (about cond(A) * eps < 1e-11 there), so does rcond(), which is
// then not computed: the same decisions, and the estimator's cost (5 % of a 2-D plate's step)
// only near the threshold.
template <int N, class LU>
bool rcondAbove(const LU& lu, const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, N>& inverse,
                double threshold) {
  const double normA = A.cwiseAbs().colwise().sum().maxCoeff();
  const double normInverse = inverse.cwiseAbs().colwise().sum().maxCoeff();
  if (normA > 0.0 && normInverse > 0.0 && 1.0 / (normA * normInverse) > threshold * (1.0 + 1e-6)) return true;
  return lu.rcond() > threshold;
}

}  // namespace

template <int D>
typename CorrectedGradient<D>::Weights CorrectedGradient<D>::weights(const Moments& M, GradientCorrection order,
                                                                     double pressure, double s, double h,
                                                                     GradientCorrection* used) {
  auto report = [used](GradientCorrection g) {
    if (used) *used = g;
  };
  Weights Q = Weights::Zero();
  Q.template leftCols<D>() = Mat<D>::Identity() * h;  // plain weights: u = gamma r = g
  // Order 4 (bilinear): the fit on the basis [r, r_a r_b (a < b)] only, exact for
  // v = v0 + B r + sum_{a<b} c_ab r_a r_b; its moments are the sub-matrix of M on those
  // monomials (D + D(D-1)/2 of them: 3 in 2-D, 6 in 3-D), and the diagonal monomials get no weight.
  if (order == GradientCorrection::Bilinear) {
    constexpr std::array<int, KB> index = bilinearIndex();
    Eigen::Matrix<double, KB, KB> MB;
    for (int r = 0; r < KB; ++r)
      for (int c = 0; c < KB; ++c) MB(r, c) = M(index[r], index[c]);
    const MomentLU<KB> lu(MB);
    if (lu.rank() == KB) {
      const Eigen::Matrix<double, KB, KB> inverse = lu.inverse();
      if (rcondAbove<KB>(lu, MB, inverse, 1e-4)) {  // threshold as for order 2 below
        const Eigen::Matrix<double, D, KB> QB = inverse.template topRows<D>() / (s * h);
        Q.setZero();
        for (int c = 0; c < KB; ++c) Q.col(index[c]) = QB.col(c);
        report(GradientCorrection::Bilinear);
        return Q;
      }
    }
  } else if (order == GradientCorrection::Quadratic || (order == GradientCorrection::SignAware && pressure > 0.0)) {
    const MomentLU<K> lu(M);
    // The quadratic fit needs three layers of neighbours along every axis: the estimated
    // reciprocal condition number of the (h-scaled) moments is 5e-3 to 9e-3 in plates of 3 or
    // more layers and 1e-15 with 2 layers, where it grows to spurious values once the layers
    // deform; 1e-4 separates the two.
    if (lu.rank() == K) {
      const Moments inverse = lu.inverse();
      if (rcondAbove<K>(lu, M, inverse, 1e-4)) {
        report(GradientCorrection::Quadratic);
        return inverse.template topRows<D>() / (s * h);
      }
    }
  }
  const Mat<D> M1 = M.template topLeftCorner<D, D>();
  if (std::abs(M1.determinant()) > 1e-2 * std::pow(std::abs(M1.trace()) / D, D)) {
    Q.template leftCols<D>() = M1.inverse() / (s * h);
    report(GradientCorrection::Linear);
  } else {
    report(GradientCorrection::Plain);
  }
  return Q;
}

template struct CorrectedGradient<1>;
template struct CorrectedGradient<2>;
template struct CorrectedGradient<3>;

}  // namespace gsph
