// Gaussian kernel W(r, h) = (h sqrt(pi))^-d exp(-|r|^2/h^2), truncated at |r| <= kappa h
// (docs/equations.md §1; I02 eq. 2). The only kernel Godunov SPH is derived for.
#pragma once
#include <cmath>
#include <numbers>

#include "gsph/kernel/portable_exp.hpp"
#include "gsph/types.hpp"

namespace gsph {

template <int D>
class GaussianKernel {
 public:
  GaussianKernel(double h, double kappa)
      : h_(h), kappa_(kappa), invH2_(1.0 / (h * h)), cutoff2_(kappa * kappa * h * h),
        norm_(std::pow(h * std::sqrt(std::numbers::pi), -D)) {}

  double h() const { return h_; }
  double kappa() const { return kappa_; }
  double cutoff() const { return kappa_ * h_; }
  double cutoff2() const { return cutoff2_; }
  double W0() const { return norm_; }
  double invH2() const { return invH2_; }  // 1 / h^2

  // W as a function of r^2 (zero beyond the cut-off); exp from add and mul only (portable_exp.hpp).
  double W(double r2) const { return r2 > cutoff2_ ? 0.0 : norm_ * portableExp(-r2 * invH2_); }
  double W(const Vec<D>& r) const { return W(r.squaredNorm()); }

  // grad_r W = -2 r / h^2 W.
  Vec<D> gradW(const Vec<D>& r) const { return (-2.0 * invH2_ * W(r.squaredNorm())) * r; }

  // Scalar factor F with grad W = F r (saves work in pair loops), from r^2 or from W itself.
  double gradFactor(double r2) const { return gradFactorOfW(W(r2)); }
  double gradFactorOfW(double w) const { return -2.0 * invH2_ * w; }

  // Hessian: (4 r r^T / h^4 - 2 I / h^2) W; at r = 0 it is -2 W(0) / h^2 I (the self term of §2).
  Mat<D> hessW(const Vec<D>& r) const {
    const double w = W(r.squaredNorm());
    return (4.0 * invH2_ * invH2_ * w) * (r * r.transpose()) - (2.0 * invH2_ * w) * Mat<D>::Identity();
  }

 private:
  double h_, kappa_, invH2_, cutoff2_, norm_;
};

}  // namespace gsph
