// The bilinear order's moment accumulation (CorrectedGradient::accumulateMoments) fills the
// entries weights() reads exactly as the full outer product does, so Q_i, and the solid rates,
// are unchanged bit for bit; the other orders keep the full product.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "gsph/elastic/corrected_gradient.hpp"

namespace gsph {
namespace {

template <int D>
void expectBilinearSubBlockEqualsFullProduct() {
  using CG = CorrectedGradient<D>;
  std::mt19937_64 rng(7 + D);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  typename CG::Moments full = CG::Moments::Zero(), sub = CG::Moments::Zero();
  for (int pair = 0; pair < 400; ++pair) {
    Vec<D> r;
    for (int k = 0; k < D; ++k) r[k] = 3.0 * u(rng);
    const typename CG::Basis phi = CG::basis(r, 0.8);
    const double w = 5.0 * u(rng);
    full.noalias() += w * (phi * phi.transpose());
    CG::accumulateMoments(sub, w, phi, GradientCorrection::Bilinear);
  }
  for (int r : CG::bilinearIndex())
    for (int c : CG::bilinearIndex()) EXPECT_EQ(std::memcmp(&full(r, c), &sub(r, c), sizeof(double)), 0) << r << "," << c;
  const auto Qfull = CG::weights(full, GradientCorrection::Bilinear, -0.3, 1.1, 0.8);
  const auto Qsub = CG::weights(sub, GradientCorrection::Bilinear, -0.3, 1.1, 0.8);
  EXPECT_EQ(std::memcmp(Qfull.data(), Qsub.data(), sizeof(double) * Qfull.size()), 0);
  // Every other order accumulates the whole matrix.
  typename CG::Moments quadratic = CG::Moments::Zero();
  const typename CG::Basis phi = CG::basis(Vec<D>::Constant(0.7), 0.8);
  CG::accumulateMoments(quadratic, 2.0, phi, GradientCorrection::Quadratic);
  EXPECT_EQ(quadratic, (2.0 * (phi * phi.transpose())).eval());
}

TEST(MomentAccumulation, BilinearSubBlockEqualsFullProduct1D) { expectBilinearSubBlockEqualsFullProduct<1>(); }
TEST(MomentAccumulation, BilinearSubBlockEqualsFullProduct2D) { expectBilinearSubBlockEqualsFullProduct<2>(); }
TEST(MomentAccumulation, BilinearSubBlockEqualsFullProduct3D) { expectBilinearSubBlockEqualsFullProduct<3>(); }

}  // namespace
}  // namespace gsph
