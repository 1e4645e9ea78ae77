// Clamp ghosts (elastic/clamp_ghosts.hpp): the bilinear interpolation weights alone, and the
// ghosts in the solid passes of ForceEvaluator on a block clamped over its x < 0 half.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "elastic/elastic_test_support.hpp"
#include "gsph/elastic/clamp_ghosts.hpp"
#include "gsph/elastic/stress.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {
namespace {

// One-sided samples (a jittered half lattice beside a corner, as at a clamp face next to a free
// surface): the weights reproduce 1, x, z and x z exactly at a point near the corner, not x^2.
TEST(ClampGhosts, BilinearWeightsAreExactForBilinearFieldsFromOneSidedSamples) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  std::vector<Vec<2>> samples;
  for (int a = 0; a < 6; ++a)
    for (int c = 0; c < 6; ++c) samples.push_back(Vec<2>(a + 0.5 + jitter(rng), -c - 0.5 + jitter(rng)));
  const GaussianKernel<2> W(1.0, 3.0);
  const Vec<2> y(0.5, -0.5);  // the corner sample's lattice site
  const std::vector<double> w = bilinearInterpolationWeights<2>(y, samples, W);
  ASSERT_EQ(w.size(), samples.size());
  auto interpolate = [&](auto f) {
    double s = 0;
    for (std::size_t j = 0; j < samples.size(); ++j) s += w[j] * f(samples[j]);
    return s;
  };
  EXPECT_NEAR(interpolate([](const Vec<2>&) { return 1.0; }), 1.0, 1e-12);
  EXPECT_NEAR(interpolate([](const Vec<2>& x) { return 2.0 * x[0] - 3.0 * x[1] + 0.7 * x[0] * x[1]; }),
              2.0 * y[0] - 3.0 * y[1] + 0.7 * y[0] * y[1], 1e-11);
  EXPECT_GT(std::abs(interpolate([](const Vec<2>& x) { return x[0] * x[0]; }) - y[0] * y[0]), 1e-3);
  // Too few samples for the bilinear fit (one row): linear fit along the row, then Shepard.
  const std::vector<Vec<2>> row = {Vec<2>(0.5, -0.5), Vec<2>(1.5, -0.5), Vec<2>(2.5, -0.5)};
  const std::vector<double> wr = bilinearInterpolationWeights<2>(y, row, W);
  double sum = 0;
  for (double x : wr) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_TRUE(bilinearInterpolationWeights<2>(y, {}, W).empty());
}

// A block of 10 x 10 particles clamped over x < 0, its clamped half ghosts of the mirrored free half.
struct ClampedBlock {
  SimulationSetup<2> s;
  ClampGhosts<2> ghosts;
};

ClampedBlock clampedBlock(const ElasticMaterial& mat) {
  ClampedBlock b{testing::elasticBlock<2>(10, mat, InterpolationChoice::Auto), {}};
  auto& p = b.s.particles;
  p.fixed.assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i][0] > 0) continue;
    p.fixed[i] = 1;
    for (std::size_t j = 0; j < p.size(); ++j)
      if ((p.x[j] - Vec<2>(-p.x[i][0], p.x[i][1])).norm() < 1e-9) {
        b.ghosts.ghost.push_back(static_cast<std::uint32_t>(i));
        b.ghosts.anchor.push_back(static_cast<std::uint32_t>(j));
        b.ghosts.mirrorPoint.push_back(p.x[j]);
      }
  }
  return b;
}

// A field that vanishes on the clamp face and is bilinear, v = x (c + d z), continues through
// the ghosts: with the bilinear-exact weights (gradient_correction 4) every free particle gets
// the exact gradient, those next to the face included; with the clamped particles at rest the
// face particles do not. The clamped particles themselves stay at rest and keep the gradient
// (and so the stress rate) of plain clamped particles.
TEST(ClampGhosts, FieldVanishingOnTheFaceContinuesThroughTheGhosts) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  const Vec<2> c(2e-3, -1e-3), d(5e-4, 7e-4);
  double worst[2] = {0, 0};
  std::vector<Mat<2>> clampGradient[2];
  for (int withGhosts : {0, 1}) {
    ClampedBlock b = clampedBlock(mat);
    ParticleSet<2> p = b.s.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.isFixed(i)) p.v[i] = p.x[i][0] * (c + d * p.x[i][1]);
    ForceEvaluator<2> fe(b.s.box, b.s.kernel, b.s.eos, b.s.scheme, mat.shearModulus(), GradientCorrection::Bilinear);
    if (withGhosts) fe.setClampGhosts(b.ghosts);
    fe.evaluate(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.isFixed(i)) {
        EXPECT_EQ(p.v[i], Vec<2>::Zero());
        clampGradient[withGhosts].push_back(p.gradVel[i]);
        continue;
      }
      Mat<2> exact;
      exact.col(0) = c + d * p.x[i][1];
      exact.col(1) = p.x[i][0] * d;
      worst[withGhosts] = std::max(worst[withGhosts], (p.gradVel[i] - exact).norm() / c.norm());
    }
  }
  EXPECT_LT(worst[1], 1e-9);
  EXPECT_GT(worst[0], 0.1);
  EXPECT_EQ(clampGradient[0], clampGradient[1]);
  double clampMax = 0;
  for (const auto& L : clampGradient[0]) clampMax = std::max(clampMax, L.norm());
  EXPECT_GT(clampMax, 0.1 * c.norm());  // the clamp's own gradient is not trivially zero
  // Ghosts need the corrected gradient, whose force separates into the two stresses.
  ClampedBlock b = clampedBlock(mat);
  ForceEvaluator<2> plain(b.s.box, b.s.kernel, b.s.eos, b.s.scheme, mat.shearModulus(), GradientCorrection::Plain);
  EXPECT_THROW(plain.setClampGhosts(b.ghosts), std::invalid_argument);
}

// Random v on the free half, random S and density everywhere (the clamped particles at rest):
// the force is the adjoint of the gradients, sum_free m v . a = -sum_all V sigma : L (mean P*, no
// damping), since the ghost views are linear in the free velocities and the force on them acts
// through the transposed weights; the Riemann P* and the shear damping only take energy out.
TEST(ClampGhosts, GhostForcesKeepTheStressPowerBalance) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto method : {Method::GodunovSPH, Method::StandardSPH})
    for (int correction : {1, 4})
      for (bool dissipative : {false, true}) {
        if (method == Method::StandardSPH && dissipative) continue;
        ClampedBlock b = clampedBlock(mat);
        ParticleSet<2> p = b.s.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (!p.isFixed(i)) p.v[i] = Vec<2>(1e-2 * u(rng), 1e-2 * u(rng));
          const double sxx = 1e-2 * u(rng), sxz = 1e-2 * u(rng);
          p.S[i] << sxx, sxz, sxz, -sxx;  // symmetric, traceless
          p.rhoEvolved[i] = mat.rho0 * (1.0 + 0.02 * u(rng));
        }
        SchemeOptions scheme = b.s.scheme;
        scheme.method = method;
        if (dissipative) {
          scheme.interfacePressure = InterfacePressure::Riemann;
          scheme.shearDamping = 1.0;
        }
        ForceEvaluator<2> fe(b.s.box, b.s.kernel, b.s.eos, scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
        fe.setClampGhosts(b.ghosts);
        fe.evaluate(p);
        double kinetic = 0, power = 0, scale = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
          kinetic += p.m[i] * p.v[i].dot(p.a[i]);
          power += p.m[i] / p.rho[i] * (totalStress<2>(p.P[i], p.S[i]).array() * p.gradVel[i].array()).sum();
          scale += std::abs(p.m[i] * p.v[i].dot(p.a[i]));
        }
        const std::string what = std::string(toString(method)) + " correction " + std::to_string(correction) +
                                 (dissipative ? " Riemann + damping" : " mean");
        if (dissipative) EXPECT_LT(kinetic + power, -1e-6 * scale) << what;
        else EXPECT_LT(std::abs(kinetic + power), 1e-12 * scale) << what;
      }
}

}  // namespace
}  // namespace gsph
