// Gaussian kernel: normalisation, derivative identities and the convolution identity (docs/equations.md §1).
#include <gtest/gtest.h>

#include <cmath>

#include "gsph/kernel/gaussian.hpp"

namespace gsph {
namespace {

// Integral of f over the cube [-R, R]^D by the midpoint rule (Gaussian tails are negligible).
template <int D, class F>
double integrate(F&& f, double R, int n) {
  const double dx = 2 * R / n;
  double sum = 0;
  std::array<int, 3> idx{};
  const int total = static_cast<int>(std::pow(n, D));
  for (int q = 0; q < total; ++q) {
    int r = q;
    Vec<D> x;
    for (int k = 0; k < D; ++k) {
      idx[k] = r % n;
      r /= n;
      x[k] = -R + (idx[k] + 0.5) * dx;
    }
    sum += f(x);
  }
  return sum * std::pow(dx, D);
}

template <int D>
void checkNormalisation() {
  const double h = 0.7;
  GaussianKernel<D> W(h, 8.0);  // wide cut-off: the truncated mass is below 1e-27
  const int n = D == 3 ? 60 : 200;
  const double I = integrate<D>([&](const Vec<D>& x) { return W.W(x); }, 6 * h, n);
  EXPECT_NEAR(I, 1.0, 1e-10) << "D=" << D;
}

TEST(GaussianKernel, NormalisedInEveryDimension) {
  checkNormalisation<1>();
  checkNormalisation<2>();
  checkNormalisation<3>();
}

template <int D>
void checkDerivatives() {
  const double h = 0.9;
  GaussianKernel<D> W(h, 10.0);
  Vec<D> r;
  for (int k = 0; k < D; ++k) r[k] = 0.3 + 0.17 * k;
  const double eps = 1e-5;
  const Vec<D> g = W.gradW(r);
  const Mat<D> H = W.hessW(r);
  for (int k = 0; k < D; ++k) {
    Vec<D> dr = Vec<D>::Zero();
    dr[k] = eps;
    const double fd = (W.W(Vec<D>(r + dr)) - W.W(Vec<D>(r - dr))) / (2 * eps);
    EXPECT_NEAR(g[k], fd, 1e-9 * std::abs(W.W0()));
    const Vec<D> fdg = (W.gradW(Vec<D>(r + dr)) - W.gradW(Vec<D>(r - dr))) / (2 * eps);
    for (int l = 0; l < D; ++l) EXPECT_NEAR(H(l, k), fdg[l], 1e-8 * W.W0());
  }
  // Trace of the Hessian is the Laplacian: (4 r^2/h^4 - 2 D/h^2) W.
  EXPECT_NEAR(H.trace(), (4 * r.squaredNorm() / std::pow(h, 4) - 2.0 * D / (h * h)) * W.W(r), 1e-12);
  // Self term of the Hessian: -2 W(0)/h^2 I (docs/equations.md §2).
  const Mat<D> H0 = W.hessW(Vec<D>::Zero());
  EXPECT_TRUE(H0.isApprox(-2.0 * W.W0() / (h * h) * Mat<D>::Identity(), 1e-15));
  // Truncation: zero beyond kappa h.
  GaussianKernel<D> Wt(h, 3.0);
  Vec<D> far = Vec<D>::Zero();
  far[0] = 3.0 * h * (1 + 1e-12);
  EXPECT_EQ(Wt.W(far), 0.0);
  far[0] = 3.0 * h * (1 - 1e-12);
  EXPECT_GT(Wt.W(far), 0.0);
}

TEST(GaussianKernel, GradientAndHessianMatchFiniteDifferences) {
  checkDerivatives<1>();
  checkDerivatives<2>();
  checkDerivatives<3>();
}

TEST(GaussianKernel, ConvolutionIdentityGivesSqrt2h) {
  // int W(x - xi, h) W(x - xj, h) dx = W(xij, sqrt(2) h), in 2-D by quadrature.
  const double h = 1.0;
  GaussianKernel<2> W(h, 20.0), W2(std::sqrt(2.0) * h, 20.0);
  const Vec<2> xi(0.4, -0.2), xj(-0.3, 0.5);
  const double I = integrate<2>([&](const Vec<2>& x) { return W.W(Vec<2>(x - xi)) * W.W(Vec<2>(x - xj)); }, 8, 400);
  EXPECT_NEAR(I, W2.W(Vec<2>(xi - xj)), 1e-12);
}

}  // namespace
}  // namespace gsph
