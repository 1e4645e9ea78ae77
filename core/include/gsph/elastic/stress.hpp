// Deviatoric stress of an elastic solid as free functions (docs/equations.md §5, §7; SI17 eqs. 2-4;
// Gray, Monaghan & Swift 2001, "GMS01").
//   Hooke's law with the Jaumann rate:  dS/dt = 2 mu (eps_dot - tr(eps_dot) I / 3) + S Omega^T + Omega S
//   eps_dot = sym(L), Omega = antisym(L), with L^{ab} = d v^a / d x^b, so that
//   Omega^{ab} = (d_b v^a - d_a v^b) / 2 as docs/equations.md §5 writes it.
//   Total stress sigma = -P I + S.
#pragma once
#include "gsph/eigen.hpp"  // first: Core under its pragmas

#include <Eigen/Eigenvalues>

#include "gsph/types.hpp"

namespace gsph {

template <int D>
Mat<D> strainRate(const Mat<D>& L) {
  return 0.5 * (L + L.transpose());
}
template <int D>
Mat<D> spinTensor(const Mat<D>& L) {
  return 0.5 * (L - L.transpose());
}

// dS/dt of docs/equations.md §5. In 2-D (plane strain) the out-of-plane strain rate is zero, so the
// trace is over the in-plane components, as in 3-D with eps_dot_zz = 0; the out-of-plane
// deviatoric component S_zz = -(S_xx + S_yy) is implied and not needed by the in-plane forces.
template <int D>
Mat<D> jaumannStressRate(const Mat<D>& L, const Mat<D>& S, double mu) {
  const Mat<D> e = strainRate<D>(L);
  const Mat<D> W = spinTensor<D>(L);
  const Mat<D> dev = e - (e.trace() / 3.0) * Mat<D>::Identity();
  return 2.0 * mu * dev + S * W.transpose() + W * S;
}

template <int D>
Mat<D> totalStress(double P, const Mat<D>& S) {
  return S - P * Mat<D>::Identity();
}

// Tensor artificial stress of GMS01 (docs/equations.md §7): in the principal frame of sigma,
// R'^{aa} = -eps sigma'^{aa} / rho^2 where sigma'^{aa} > 0 (tension), else 0; rotated back.
template <int D>
Mat<D> artificialStressTensor(const Mat<D>& sigma, double rho, double eps) {
  Eigen::SelfAdjointEigenSolver<Mat<D>> es(sigma);
  Vec<D> r = Vec<D>::Zero();
  for (int a = 0; a < D; ++a) {
    const double s = es.eigenvalues()[a];
    if (s > 0.0) r[a] = -eps * s / (rho * rho);
  }
  return es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace gsph
