// Elastic solids: Hooke + Jaumann rate, material constants, tensor artificial stress, solid pair
// functions (docs/equations.md §5, §7), and the stress response of SPH bodies under prescribed motion.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "elastic/elastic_test_support.hpp"
#include "gsph/elastic/material.hpp"
#include "gsph/elastic/stress.hpp"
#include "gsph/errors.hpp"
#include "gsph/schemes/pair_forces.hpp"

namespace gsph {
namespace {

TEST(ElasticMaterial, ModuliSatisfyTheIsotropicIdentities) {
  const ElasticMaterial m{1000.0, 2e6, 0.3975};
  const double K = m.bulkModulus(), mu = m.shearModulus();
  // Independent identities of isotropic elasticity: E = 9 K mu / (3K + mu), nu = (3K - 2mu) / (2 (3K + mu)).
  EXPECT_NEAR(9 * K * mu / (3 * K + mu), m.E, 1e-9 * m.E);
  EXPECT_NEAR((3 * K - 2 * mu) / (2 * (3 * K + mu)), m.nu, 1e-12);
  EXPECT_NEAR(m.longitudinalSpeed() * m.longitudinalSpeed() * m.rho0, K + 4.0 * mu / 3.0, 1e-6);
  EXPECT_NEAR(m.bulkSoundSpeed(), std::sqrt(K / 1000.0), 1e-12);
  EXPECT_THROW(validateMaterial({1000.0, 2e6, 0.5}, "material"), InvalidArgument);
  EXPECT_THROW(validateMaterial({-1.0, 2e6, 0.3}, "material"), InvalidArgument);
  try {
    validateMaterial({1000.0, 2e6, 0.7}, "scene_parameters");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "scene_parameters.nu");
  }
}

// Under a rigid rotation the Jaumann rate makes S co-rotate: S(t) = R(t) S0 R(t)^T, i.e. the
// stress seen in the rotating frame stays S0. Integrated with RK4 over a quarter turn.
TEST(ElasticJaumann, RigidRotationCoRotatesTheStress) {
  Mat<3> S0;
  S0 << 2.0, 0.5, -0.3, 0.5, -1.5, 0.7, -0.3, 0.7, -0.5;
  const Vec<3> axis = Vec<3>(1.0, 2.0, -0.5).normalized();
  const double omega = 1.7;
  // v = omega axis x x: L = omega [axis]_x.
  Mat<3> L;
  L << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  L *= omega;
  EXPECT_NEAR(strainRate<3>(L).norm(), 0.0, 1e-15);
  const double mu = 3.0, T = 0.5 * M_PI / omega;
  const int steps = 400;
  const double dt = T / steps;
  Mat<3> S = S0;
  for (int n = 0; n < steps; ++n) {
    const Mat<3> k1 = jaumannStressRate<3>(L, S, mu);
    const Mat<3> k2 = jaumannStressRate<3>(L, Mat<3>(S + 0.5 * dt * k1), mu);
    const Mat<3> k3 = jaumannStressRate<3>(L, Mat<3>(S + 0.5 * dt * k2), mu);
    const Mat<3> k4 = jaumannStressRate<3>(L, Mat<3>(S + dt * k3), mu);
    S += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const Mat<3> R = Eigen::AngleAxisd(omega * T, axis).toRotationMatrix();
  EXPECT_LT((S - R * S0 * R.transpose()).norm(), 1e-9 * S0.norm());
  EXPECT_LT((R.transpose() * S * R - S0).norm(), 1e-9 * S0.norm());
}

TEST(ElasticJaumann, UniaxialStrainRateGivesTheDeviatoricHookeRate) {
  const double mu = 2.5, e = 0.01;
  Mat<3> L = Mat<3>::Zero();
  L(0, 0) = e;
  const Mat<3> r = jaumannStressRate<3>(L, Mat<3>::Zero(), mu);
  EXPECT_NEAR(r(0, 0), 2 * mu * e * 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(r(1, 1), -2 * mu * e / 3.0, 1e-15);
  EXPECT_NEAR(r(2, 2), -2 * mu * e / 3.0, 1e-15);
  EXPECT_NEAR(r.trace(), 0.0, 1e-15);
  // Simple shear v_x = g y: eps_dot_xy = g/2, so dS_xy/dt = mu g.
  Mat<2> G = Mat<2>::Zero();
  G(0, 1) = 0.2;
  EXPECT_NEAR((jaumannStressRate<2>(G, Mat<2>::Zero(), mu))(0, 1), mu * 0.2, 1e-15);
}

TEST(ElasticArtificialStress, TensorFormRepelsOnlyAlongTensilePrincipalAxes) {
  const double eps = 0.3, rho = 2.0;
  const Mat<3> Q = Eigen::AngleAxisd(0.7, Vec<3>(0.3, -1.0, 0.4).normalized()).toRotationMatrix();
  const Vec<3> principal(4.0, -2.0, 1.0);  // two tensile axes, one compressive
  const Mat<3> sigma = Q * principal.asDiagonal() * Q.transpose();
  const Mat<3> R = artificialStressTensor<3>(sigma, rho, eps);
  const Vec<3> expect(-eps * 4.0 / (rho * rho), 0.0, -eps * 1.0 / (rho * rho));
  EXPECT_LT((R - Q * expect.asDiagonal() * Q.transpose()).norm(), 1e-12);
  EXPECT_LT(artificialStressTensor<3>(Mat<3>(-Mat<3>::Identity()), rho, eps).norm(), 1e-15);
}

template <int D>
PairParticle<D> randomState(std::mt19937_64& rng, double Pscale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec<D> v = Vec<D>::NullaryExpr([&] { return u(rng); });
  const double rho = 1.0 + 0.05 * u(rng);
  const double P = Pscale * u(rng);
  const Vec<D> gradV = Vec<D>::NullaryExpr([&] { return 0.05 * u(rng); });
  const Mat<D> h = Mat<D>::NullaryExpr([&] { return 0.05 * u(rng); });
  return makePairParticle<D>(v, rho, P, gradV, Mat<D>(0.5 * (h + h.transpose())));
}
template <int D>
Mat<D> randomSymmetric(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat<D> a = Mat<D>::NullaryExpr([&] { return u(rng); });
  return 0.5 * (a + a.transpose());
}

// One symmetric pair call equals minus the swapped call (momentum conservation, design.md).
TEST(ElasticPairForces, SolidPairTermsAreAntisymmetric) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const LinearEos eos{1.3, 1.0};
  const GaussianKernel<3> W(1.0, 3.0), W2(std::sqrt(2.0), 3.0);
  int checked = 0;
  for (auto method : {Method::GodunovSPH, Method::StandardSPH, Method::ArtificialStressSPH})
    for (auto interp : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Quintic, InterpolationChoice::Auto})
      for (auto pstar : {InterfacePressure::Mean, InterfacePressure::Riemann})
        for (int trial = 0; trial < 20; ++trial) {
          SchemeOptions o;
          o.method = method;
          o.interpolation = interpolationRule(interp, paperSignRule(3));
          o.interfacePressure = pstar;
          o.artificialViscosity = trial % 2 == 0;
          o.artificialStressEpsilon = 0.3;
          o.initialSpacing = 1.0;
          const auto a = randomState<3>(rng, 0.5), b = randomState<3>(rng, 0.5);
          const Mat<3> Sa = randomSymmetric<3>(rng), Sb = randomSymmetric<3>(rng);
          const Mat<3> Ra = artificialStressTensor<3>(totalStress<3>(a.P, Sa), a.rho, 0.3);
          const Mat<3> Rb = artificialStressTensor<3>(totalStress<3>(b.P, Sb), b.rho, 0.3);
          const Vec<3> r = Vec<3>(u(rng), u(rng), u(rng)) * 1.5;
          SolidPairTerm<3> f, g;
          if (method == Method::GodunovSPH) {
            f = godunovSolidPair<3>(a, Sa, b, Sb, r, W2, 1.0, o, eos);
            g = godunovSolidPair<3>(b, Sb, a, Sa, Vec<3>(-r), W2, 1.0, o, eos);
          } else {
            f = standardSolidPair<3>(a, Sa, Ra, b, Sb, Rb, r, W, o, eos);
            g = standardSolidPair<3>(b, Sb, Rb, a, Sa, Ra, Vec<3>(-r), W, o, eos);
          }
          const double scale = f.acceleration.norm() + 1e-300;
          EXPECT_LT((f.acceleration + g.acceleration).norm(), 1e-12 * scale);
          EXPECT_LT((f.gradientWeight + g.gradientWeight).norm(), 1e-12 * (f.gradientWeight.norm() + 1e-300));
          EXPECT_GT(scale, 0.0);
          ++checked;
        }
  EXPECT_EQ(checked, 3 * 4 * 2 * 20);
}

// With S = 0 the solid forms reduce to the fluid ones (sigma = -P I).
TEST(ElasticPairForces, ZeroDeviatoricStressReducesToTheFluidForms) {
  std::mt19937_64 rng(11);
  const LinearEos eos{1.0, 1.0};
  const GaussianKernel<2> W(1.0, 3.0), W2(std::sqrt(2.0), 3.0);
  for (auto interp : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Quintic, InterpolationChoice::Auto})
    for (int trial = 0; trial < 10; ++trial) {
      SchemeOptions o;
      o.interpolation = interpolationRule(interp, paperSignRule(2));
      o.interfacePressure = trial % 2 ? InterfacePressure::Riemann : InterfacePressure::Mean;
      const auto a = randomState<2>(rng, 0.5), b = randomState<2>(rng, 0.5);
      const Vec<2> r(0.7 + 0.1 * trial, -0.4);
      const Vec<2> fluid = godunovPairAcceleration<2>(a, b, r, W2, 1.0, o, eos);
      const Vec<2> solid = godunovSolidPair<2>(a, Mat<2>::Zero(), b, Mat<2>::Zero(), r, W2, 1.0, o, eos).acceleration;
      EXPECT_LT((fluid - solid).norm(), 1e-14 * fluid.norm());
      o.method = Method::StandardSPH;
      const Vec<2> sf = standardPairAcceleration<2>(a, b, r, W, o, eos);
      const Vec<2> ss =
          standardSolidPair<2>(a, Mat<2>::Zero(), Mat<2>::Zero(), b, Mat<2>::Zero(), Mat<2>::Zero(), r, W, o, eos)
              .acceleration;
      EXPECT_LT((sf - ss).norm(), 1e-14 * sf.norm());
    }
}

// A pre-stressed body in rigid rotation, moved kinematically: the SPH velocity gradient of §5
// has no strain rate, and integrating dS/dt keeps the interior stress equal to R S0 R^T.
TEST(ElasticJaumann, RotatingPreStressedBlockKeepsItsStressInTheRotatingFrame) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  for (auto method : {Method::GodunovSPH, Method::StandardSPH}) {
    auto s = testing::elasticBlock<2>(15, mat, InterpolationChoice::Auto, method);
    Mat<2> S0;
    S0 << 0.01, 0.004, 0.004, -0.01;
    for (auto& S : s.particles.S) S = S0;
    ForceEvaluator<2> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus());
    ParticleSet<2> p = s.particles;
    const std::vector<Vec<2>> x0 = p.x;
    const double omega = 0.3, theta = 0.6;
    const int steps = 60;
    const double dt = theta / omega / steps;
    const std::size_t c = testing::centreParticle(p);
    auto place = [&](double t) {
      const Eigen::Rotation2Dd R(omega * t);
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[i] = R * x0[i];
        p.v[i] = omega * Vec<2>(-p.x[i].y(), p.x[i].x());
      }
    };
    // Midpoint rule with the rate evaluated on the configuration at mid-step.
    for (int n = 0; n < steps; ++n) {
      place((n + 0.5) * dt);
      const std::vector<Mat<2>> S = p.S;
      fe.evaluate(p);
      if (n == 0) {
        // Interior: no strain rate, spin = the rigid rotation.
        EXPECT_LT(strainRate<2>(p.gradVel[c]).norm(), 1e-4 * omega);
        EXPECT_NEAR(spinTensor<2>(p.gradVel[c])(1, 0), omega, (method == Method::GodunovSPH ? 2e-3 : 1e-2) * omega);
      }
      // Second-order: predictor to the midpoint, then the full step with the midpoint rate.
      std::vector<Mat<2>> half(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) half[i] = S[i] + 0.5 * dt * p.dSdt[i];
      p.S = half;
      fe.evaluate(p);
      for (std::size_t i = 0; i < p.size(); ++i) p.S[i] = S[i] + dt * p.dSdt[i];
    }
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(theta).toRotationMatrix();
    const Mat<2> expect = R * S0 * R.transpose();
    // Standard SPH's gradient uses W(h) truncated at kappa h (truncation ~ 10 exp(-9) ~ 1e-3 per
    // sum, measured 3e-3 on the spin); Godunov's uses W(sqrt2 h) with V2 from the interpolant.
    const double tol = method == Method::GodunovSPH ? 2e-3 : 1e-2;
    EXPECT_LT((p.S[c] - expect).norm(), tol * S0.norm()) << toString(method);
    EXPECT_GT((S0 - expect).norm(), 0.5 * S0.norm());  // the rotation is large enough to matter
  }
}

// Uniaxial strain: a free block started with v = edot x e_x. Until the waves from its surfaces
// arrive, the centre is in homogeneous uniaxial strain e = edot t, so (true strain ln(1 + e))
//   sigma_xx = K (1 - 1/(1+e)) + (4 mu / 3) ln(1+e),  sigma_yy = K (1 - 1/(1+e)) - (2 mu / 3) ln(1+e).
TEST(ElasticStretch, UniaxialStrainGivesTheElasticStressAtTheCentre) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  const double K = mat.bulkModulus(), mu = mat.shearModulus();
  for (auto method : {Method::GodunovSPH, Method::StandardSPH}) {
    auto s = testing::elasticBlock<2>(31, mat, InterpolationChoice::Auto, method);
    const double edot = 0.004;
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.v[i] = Vec<2>(edot * s.particles.x[i].x(), 0.0);
    s.cfl = 0.2;
    Simulation<2> sim(s);
    const std::size_t c = testing::centreParticle(sim.particles());
    // Disturbances start within the kernel reach (4.3 dx) of the surface, 15 dx away, and travel at c_L.
    const double tEnd = 4.0 / mat.longitudinalSpeed();
    sim.run(tEnd, 0.0, {}, {});
    const auto& p = sim.particles();
    const double e = edot * sim.time();
    const double Pexp = K * (1.0 / (1.0 + e) - 1.0);
    const double sxx = -Pexp + 4.0 * mu / 3.0 * std::log1p(e), syy = -Pexp - 2.0 * mu / 3.0 * std::log1p(e);
    const Mat<2> sigma = totalStress<2>(p.P[c], p.S[c]);
    // Tolerance: the lattice sums of the SPH gradients with h = dx differ from the integrals by
    // aliasing ~ pi^2 exp(-pi^2) ~ 1e-3 and truncation at kappa = 3 by ~ 10 exp(-9) ~ 1e-3
    // (measured 2e-3 at kappa >= 4, 5e-3 at kappa = 3).
    const double tol = 1e-2;
    EXPECT_NEAR(sigma(0, 0), sxx, tol * std::abs(sxx)) << toString(method);
    EXPECT_NEAR(sigma(1, 1), syy, tol * std::abs(syy)) << toString(method);
    EXPECT_NEAR(sigma(0, 1), 0.0, 1e-6 * std::abs(sxx)) << toString(method);
    EXPECT_NEAR(p.rho[c], mat.rho0 / (1.0 + e), tol * mat.rho0 * e) << toString(method);
    // The linearised response (sigma_yy = lambda e) is 1.7 % off at this strain: the test sees the
    // finite-strain terms of the Jaumann / continuity updates.
    EXPECT_GT(std::abs(syy - (K - 2.0 * mu / 3.0) * e), 0.015 * std::abs(syy));
  }
}

}  // namespace
}  // namespace gsph
