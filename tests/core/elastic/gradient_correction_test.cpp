// Corrected velocity gradient for free surfaces (ForceEvaluator gradientCorrection = 1-4;
// see computeSolidRates in force_evaluator.cpp): exact for linear (1), quadratic (2) and
// bilinear (4) fields at every particle, 3 choosing 2 where P > 0 and 1 elsewhere; force the adjoint of the gradient
// (stress power = minus the kinetic-energy rate), momentum conserved; and the extensional and
// flexural waves of a free strip against the exact plane-strain Rayleigh-Lamb modes.
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "elastic/elastic_test_support.hpp"
#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/elastic/stress.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {
namespace {

template <int D>
Mat<D> randomMatrix(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Mat<D> A;
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) A(a, b) = u(rng);
  return A;
}

// A linear velocity field v = A x (and for order 2 a quadratic one) on an open block: the
// corrected gradient is exact at every particle, corners included; the plain sum misses about
// half of it at the surface, and order 1 misses the quadratic part there.
template <int D>
void fieldsAreExact(int n) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  std::mt19937_64 rng(7);
  for (auto method : {Method::GodunovSPH, Method::StandardSPH})
    for (bool quadratic : {false, true}) {
      auto s = testing::elasticBlock<D>(n, mat, InterpolationChoice::Auto, method);
      const Mat<D> A = randomMatrix<D>(rng, 1e-3);
      std::array<Mat<D>, D> Hq;  // v^a = A x + x^T Hq[a] x / 2, Hq[a] symmetric
      for (auto& Hm : Hq) {
        const Mat<D> R = randomMatrix<D>(rng, 1e-4);
        Hm = quadratic ? Mat<D>(R + R.transpose()) : Mat<D>::Zero();
      }
      for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const Vec<D>& x = s.particles.x[i];
        Vec<D> v = A * x;
        for (int a = 0; a < D; ++a) v[a] += 0.5 * x.dot(Hq[a] * x);
        s.particles.v[i] = v;
      }
      std::array<double, 3> worst{};
      for (int correction : {0, 1, 2}) {
        ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
        ParticleSet<D> p = s.particles;
        fe.evaluate(p);
        for (std::size_t i = 0; i < p.size(); ++i) {
          Mat<D> exact = A;
          for (int a = 0; a < D; ++a) exact.row(a) += (Hq[a] * p.x[i]).transpose();
          worst[correction] = std::max(worst[correction], (p.gradVel[i] - exact).norm() / A.norm());
        }
      }
      const std::string what = std::string(toString(method)) + (quadratic ? " quadratic" : " linear");
      EXPECT_GT(worst[0], 0.3) << what;
      EXPECT_LT(worst[2], 1e-9) << what;
      if (quadratic) EXPECT_GT(worst[1], 0.05) << what;
      else EXPECT_LT(worst[1], 1e-10) << what;
      // Order 3 (sign-aware): quadratic-exact where P > 0, linear-exact where P <= 0.
      for (double compression : {+1e-3, -1e-3}) {
        ParticleSet<D> p = s.particles;
        for (auto& rho : p.rhoEvolved) rho = mat.rho0 * (1.0 + compression);
        ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), GradientCorrection::SignAware);
        fe.evaluate(p);
        double err = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
          Mat<D> exact = A;
          for (int a = 0; a < D; ++a) exact.row(a) += (Hq[a] * p.x[i]).transpose();
          err = std::max(err, (p.gradVel[i] - exact).norm() / A.norm());
        }
        if (compression > 0 || !quadratic) EXPECT_LT(err, 1e-9) << what << " order 3, P sign " << compression;
        else EXPECT_GT(err, 0.05) << what << " order 3 under tension";
      }
      // Order 4 (bilinear): exact for the field without its diagonal quadratic terms
      // (v^a = A x + sum_{b<c} H^a_bc x_b x_c), not for the full quadratic one.
      for (bool diagonal : {false, true}) {
        ParticleSet<D> p = s.particles;
        std::array<Mat<D>, D> Hb = Hq;
        if (!diagonal)
          for (auto& Hm : Hb) Hm.diagonal().setZero();
        for (std::size_t i = 0; i < p.size(); ++i) {
          Vec<D> v = A * p.x[i];
          for (int a = 0; a < D; ++a) v[a] += 0.5 * p.x[i].dot(Hb[a] * p.x[i]);
          p.v[i] = v;
        }
        ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), GradientCorrection::Bilinear);
        fe.evaluate(p);
        double err = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
          Mat<D> exact = A;
          for (int a = 0; a < D; ++a) exact.row(a) += (Hb[a] * p.x[i]).transpose();
          err = std::max(err, (p.gradVel[i] - exact).norm() / A.norm());
        }
        if (!diagonal || !quadratic) EXPECT_LT(err, 1e-9) << what << " order 4, bilinear part";
        else EXPECT_GT(err, 0.01) << what << " order 4 with diagonal quadratic terms";
      }
    }
}

TEST(GradientCorrection, LinearAndQuadraticFieldsGiveTheExactGradientAtEveryParticle2D) { fieldsAreExact<2>(9); }
TEST(GradientCorrection, LinearAndQuadraticFieldsGiveTheExactGradientAtEveryParticle3D) { fieldsAreExact<3>(6); }

// Random jittered block with random v, S and density: sum_i m_i v_i . a_i equals minus the
// stress power sum_i (m_i / rho_i) sigma_i : L_i (mean P*, no artificial terms), and the total
// force vanishes. Both hold for the plain scheme too, which checks the test itself.
template <int D>
void forceIsAdjoint(int n) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto method : {Method::GodunovSPH, Method::StandardSPH})
    for (auto interp : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Auto})
      for (int correction : {0, 1, 2, 3, 4}) {
        if (method == Method::StandardSPH && interp != InterpolationChoice::Linear) continue;
        auto s = testing::elasticBlock<D>(n, mat, interp, method);
        ParticleSet<D> p = s.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
          for (int k = 0; k < D; ++k) {
            p.x[i][k] += 0.1 * u(rng);
            p.v[i][k] = 1e-2 * u(rng);
          }
          const Mat<D> S = randomMatrix<D>(rng, 1e-2);
          p.S[i] = 0.5 * (S + S.transpose()) - (S.trace() / D) * Mat<D>::Identity();
          p.rhoEvolved[i] = mat.rho0 * (1.0 + 0.02 * u(rng));
        }
        ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
        fe.evaluate(p);
        double kinetic = 0, power = 0, scale = 0;
        Vec<D> momentum = Vec<D>::Zero();
        for (std::size_t i = 0; i < p.size(); ++i) {
          kinetic += p.m[i] * p.v[i].dot(p.a[i]);
          const Mat<D> sigma = totalStress<D>(p.P[i], p.S[i]);
          power += p.m[i] / p.rho[i] * (sigma.array() * p.gradVel[i].array()).sum();
          scale += std::abs(p.m[i] * p.v[i].dot(p.a[i]));
          momentum += p.m[i] * p.a[i];
        }
        double forceScale = 0;
        for (std::size_t i = 0; i < p.size(); ++i) forceScale += p.m[i] * p.a[i].norm();
        const std::string what = std::string(toString(method)) + " " + std::string(toString(interp)) + " correction " + std::to_string(correction);
        EXPECT_LT(std::abs(kinetic + power), 1e-12 * scale) << what;
        EXPECT_LT(momentum.norm(), 1e-12 * forceScale) << what;
      }
}

// Second-order Riemann states (4.10) on a solid: the acceleration pass's P* uses the rates pass's L
// as velocity slopes; each pair's P* is computed once and shared, so the total force still
// vanishes, and the states differ from first order (the slopes are used).
TEST(GradientCorrection, SecondOrderStatesConserveMomentum) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int correction : {0, 4}) {
    auto s = testing::elasticBlock<2>(8, mat, InterpolationChoice::Auto);
    s.scheme.interfacePressure = InterfacePressure::Riemann;
    ParticleSet<2> p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        p.x[i][k] += 0.1 * u(rng);
        p.v[i][k] = 1e-2 * u(rng);
      }
      p.rhoEvolved[i] = mat.rho0 * (1.0 + 0.02 * u(rng));
    }
    ParticleSet<2> q = p;
    ForceEvaluator<2> first(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
    first.evaluate(q);
    s.scheme.reconstruction = Reconstruction::Second;
    ForceEvaluator<2> second(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
    second.evaluate(p);
    Vec<2> momentum = Vec<2>::Zero();
    double forceScale = 0, change = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      momentum += p.m[i] * p.a[i];
      forceScale += p.m[i] * p.a[i].norm();
      change = std::max(change, (p.a[i] - q.a[i]).norm() / q.a[i].norm());
      EXPECT_EQ(p.gradVel[i], q.gradVel[i]);  // the rates pass keeps first-order states
    }
    EXPECT_LT(momentum.norm(), 1e-12 * forceScale) << "correction " << correction;
    EXPECT_GT(change, 1e-6) << "correction " << correction;
  }
}

// The density slope of second-order states on a solid: grad ln rho of the continuity density with
// the weights of L, exact for a linear density field at every particle of an open block (corners
// included) for the corrected orders; the kernel sum's -rho grad V, the summation density's slope,
// is far off at the surface, where the sum loses half its neighbours.
template <int D>
void densityGradientIsExact(int n) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  auto s = testing::elasticBlock<D>(n, mat, InterpolationChoice::Auto);
  s.scheme.interfacePressure = InterfacePressure::Riemann;
  s.scheme.reconstruction = Reconstruction::Second;
  Vec<D> c;
  for (int k = 0; k < D; ++k) c[k] = 1e-3 * (k + 1);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    s.particles.rhoEvolved[i] = mat.rho0 * (1.0 + c.dot(s.particles.x[i]));
  for (int correction : {1, 2, 4}) {
    ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
    ParticleSet<D> p = s.particles;
    fe.evaluate(p);
    ASSERT_EQ(fe.logDensityGradient().size(), p.size());
    double err = 0, kernelSumErr = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec<D> exact = (mat.rho0 / p.rho[i]) * c;
      err = std::max(err, (fe.logDensityGradient()[i] - exact).norm() / c.norm());
      kernelSumErr = std::max(kernelSumErr, (Vec<D>(-p.rho[i] * p.gradV[i]) - exact).norm() / c.norm());
    }
    EXPECT_LT(err, 1e-9) << "correction " << correction;
    EXPECT_GT(kernelSumErr, 100.0) << "correction " << correction;
  }
  s.scheme.reconstruction = Reconstruction::First;  // first-order states need no density slope
  ForceEvaluator<D> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), GradientCorrection::Bilinear);
  ParticleSet<D> p = s.particles;
  fe.evaluate(p);
  EXPECT_TRUE(fe.logDensityGradient().empty());
}
TEST(GradientCorrection, SecondOrderDensitySlopeIsExactForLinearDensity2D) { densityGradientIsExact<2>(9); }
TEST(GradientCorrection, SecondOrderDensitySlopeIsExactForLinearDensity3D) { densityGradientIsExact<3>(6); }

// Two particles at the same point (a user's initial conditions can have them) have no pair axis:
// they get no weight, and every rate and force stays finite, for Godunov with the Riemann P*.
TEST(GradientCorrection, CoincidentParticlesGiveFiniteRatesAndForces) {
  const ElasticMaterial mat{1.0, 1.0, 0.3};
  for (int correction : {0, 1, 2, 3, 4}) {
    auto s = testing::elasticBlock<2>(6, mat, InterpolationChoice::Auto);
    s.scheme.interfacePressure = InterfacePressure::Riemann;
    ParticleSet<2> p = s.particles;
    p.x[7] = p.x[8];
    for (std::size_t i = 0; i < p.size(); ++i) p.v[i] = Vec<2>(1e-3 * double(i % 3), -1e-3 * double(i % 2));
    ForceEvaluator<2> fe(s.box, s.kernel, s.eos, s.scheme, mat.shearModulus(), static_cast<GradientCorrection>(correction));
    fe.evaluate(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_TRUE(p.a[i].allFinite()) << "correction " << correction << " particle " << i;
      EXPECT_TRUE(p.gradVel[i].allFinite()) << "correction " << correction << " particle " << i;
    }
  }
}

TEST(GradientCorrection, ForceIsTheAdjointOfTheGradient2D) { forceIsAdjoint<2>(8); }
TEST(GradientCorrection, ForceIsTheAdjointOfTheGradient3D) { forceIsAdjoint<3>(5); }


// Exact plane-strain Rayleigh-Lamb modes of a free layer of thickness H (half-thickness b) for
// wavenumber k: the lowest root of the antisymmetric (flexural, A0) or symmetric (extensional,
// S0) equation, found by bisection after a scan (Graff, Wave Motion in Elastic Solids, §8.1).
double lambMode(bool flexural, double k, double H, double cL, double cT) {
  const double b = 0.5 * H;
  auto f = [&](double w) {
    const double P = std::sqrt(k * k - w * w / (cL * cL));  // p = i P (w < cL k)
    if (flexural) {  // w < cT k: q = i Q
      const double Q = std::sqrt(k * k - w * w / (cT * cT));
      return std::tanh(Q * b) / std::tanh(P * b) - std::pow(Q * Q + k * k, 2) / (4 * k * k * P * Q);
    }
    const double q = std::sqrt(w * w / (cT * cT) - k * k);  // cT k < w < cL k
    return std::tan(q * b) * std::pow(q * q - k * k, 2) - 4 * k * k * P * q * std::tanh(P * b);
  };
  const double lo = flexural ? 1e-6 * cT * k : cT * k * (1 + 1e-9), hi = flexural ? cT * k * (1 - 1e-9) : cL * k * (1 - 1e-9);
  const int n = 4000;
  double a = lo, fa = f(lo);
  for (int i = 1; i <= n; ++i) {
    const double w = lo + (hi - lo) * i / n, fw = f(w);
    if (fa * fw < 0) {
      double x0 = a, x1 = w;
      for (int it = 0; it < 200; ++it) {
        const double m = 0.5 * (x0 + x1);
        if (f(x0) * f(m) <= 0) x1 = m;
        else x0 = m;
      }
      return 0.5 * (x0 + x1);
    }
    a = w;
    fa = fw;
  }
  return NAN;
}

// Strip of n particles across H = 0.02 m, periodic along x over one wavelength, free faces at
// y = +-H/2; the plate material of docs/equations.md §9; Godunov auto, Riemann P*, continuity density;
// started in a standing wave v = 1e-3 m/s sin(kx) e_x (extensional) or e_y (flexural).
SimulationSetup<2> strip(int n, double wavelength, bool flexural, int correction) {
  const ElasticMaterial mat{1000.0, 2e6, 0.3975};
  const double H = 0.02, dx = H / n;
  SimulationSetup<2> s;
  s.kernel = {dx, 3.0};
  s.eos = {mat.bulkSoundSpeed(), mat.rho0};
  s.material = mat;
  s.signalSpeed = mat.longitudinalSpeed();
  s.scheme.method = Method::GodunovSPH;
  s.scheme.interpolation = interpolationRule(InterpolationChoice::Auto, paperSignRule(2));
  s.scheme.interfacePressure = InterfacePressure::Riemann;
  s.scheme.initialSpacing = dx;
  s.velocityGradientCorrection = static_cast<GradientCorrection>(correction);
  s.dx = dx;
  const int nx = static_cast<int>(std::lround(wavelength / dx));
  s.box.lower = Vec<2>(0.0, -0.5 * H);
  s.box.length = Vec<2>(nx * dx, H);
  s.box.periodic = {true, false};
  const double k = 2 * M_PI / (nx * dx);
  for (int a = 0; a < nx; ++a)
    for (int c = 0; c < n; ++c) {
      const Vec<2> x((a + 0.5) * dx, (c + 0.5) * dx - 0.5 * H);
      s.particles.x.push_back(x);
      const double v = 1e-3 * std::sin(k * x[0]);
      s.particles.v.push_back(flexural ? Vec<2>(0.0, v) : Vec<2>(v, 0.0));
      s.particles.m.push_back(mat.rho0 * dx * dx);
      s.particles.id.push_back(static_cast<std::int64_t>(s.particles.id.size()));
      s.particles.S.push_back(Mat<2>::Zero());
      s.particles.rhoEvolved.push_back(mat.rho0);
    }
  return s;
}

// Period of the standing wave from the zero crossings of its modal velocity sum_i v_i sin(k x_i).
double stripPeriod(SimulationSetup<2> s, bool flexural, double tEnd, double sample) {
  const double k = 2 * M_PI / s.box.length[0];
  Simulation<2> sim(std::move(s));
  std::vector<double> t{0.0}, q;
  auto modal = [&] {
    double m = 0;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) m += p.v[i][flexural ? 1 : 0] * std::sin(k * p.x[i][0]);
    return m;
  };
  q.push_back(modal());
  while (sim.time() < tEnd) {
    sim.run(sim.time() + sample, 0.0, {}, {});
    t.push_back(sim.time());
    q.push_back(modal());
  }
  // Crossings of the modal velocity are half a period apart.
  std::vector<double> crossings;
  for (std::size_t i = 1; i < q.size(); ++i)
    if ((q[i - 1] > 0) != (q[i] > 0)) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * q[i - 1] / (q[i - 1] - q[i]));
  if (crossings.size() < 2) return NAN;
  return 2.0 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

constexpr double kRho0 = 1000.0, kE = 2e6, kNu = 0.3975;
double cL() { return ElasticMaterial{kRho0, kE, kNu}.longitudinalSpeed(); }
double cT() { return ElasticMaterial{kRho0, kE, kNu}.shearSpeed(); }

// Extensional wave, 4 particles across H, lambda = 0.4 m (80 particles per wavelength): the
// plain gradient misses the surface layers' strain, so the period is too long by more than 10 %;
// with either correction the S0 period is met to 1 %. (At lambda = 0.2 m the discretisation
// error along x adds about 1 %.)
TEST(GradientCorrectionIntegration, ExtensionalStripWaveHasTheRayleighLambPeriod) {
  const double lambda = 0.4, k = 2 * M_PI / lambda;
  const double Texact = 2 * M_PI / lambMode(false, k, 0.02, cL(), cT());
  for (int correction : {0, 1, 2}) {
    const double T = stripPeriod(strip(4, lambda, false, correction), false, 2.2 * Texact, Texact / 50);
    if (correction == 0) EXPECT_GT(T / Texact - 1, 0.1) << "plain";
    else EXPECT_NEAR(T / Texact, 1.0, 0.01) << "correction " << correction;
  }
}

// Flexural wave, 4 particles across H, lambda = 0.4 m (kH = 0.31, where the exact A0 period is
// 1.9 % above the thin-plate value): only the quadratic correction gets the bending stiffness of
// the outer layers. Measured: plain +53 %, order 2 +4.6 % (+2.1 % at n = 6, docs/elastic.md).
TEST(GradientCorrectionIntegration, FlexuralStripWaveHasTheRayleighLambPeriodWithQuadraticCorrection) {
  const double lambda = 0.4, k = 2 * M_PI / lambda;
  const double Texact = 2 * M_PI / lambMode(true, k, 0.02, cL(), cT());
  const double Ep = kE / (1 - kNu * kNu), Tthin = 2 * M_PI / (k * k * 0.02 * std::sqrt(Ep / (12 * kRho0)));
  EXPECT_NEAR(Texact / Tthin, 1.019, 0.002);  // the reference itself: A0 is below thin-plate theory
  std::array<double, 5> ratio{};
  for (int correction : {0, 2, 4}) {
    ratio[correction] = stripPeriod(strip(4, lambda, true, correction), true, 1.6 * Texact, Texact / 50) / Texact;
  }
  std::cout << "flexural strip period / exact: plain " << ratio[0] << ", quadratic " << ratio[2] << ", bilinear "
            << ratio[4] << "\n";
  EXPECT_GT(ratio[0], 1.3);
  EXPECT_NEAR(ratio[2], 1.0, 0.06);
  EXPECT_NEAR(ratio[4], 1.0, 0.06);
}

// Stress update (Simulation::advance) with the corrected gradient: without the Riemann
// solver's dissipation (mean P*) the flexural strip stays bounded, as the force is the adjoint
// of the gradient and drho/dt = -rho tr L. Kicking S like v with rates from two half steps grew
// every mode by (1 + (omega dt)^4 / 4)^(1/2) per step (measured: max |v| 2.2x the initial by
// t = 0.023 on this strip). The plain gradient (correction 0) still grows here under the
// Stoermer-Verlet update (max |v| 0.13 m/s by t = 0.06): its continuity rate of docs/equations.md §5
// uses W(h), its force W(sqrt2 h), so the two are not adjoint (docs/elastic.md). The
// sign-aware order 3 switches weights when P changes sign and with the mean P* drifts up slowly
// (max |v| 1.11e-3 by t = 0.06, 1.22e-3 by t = 0.24); with the Riemann P* it is damped.
TEST(GradientCorrectionIntegration, MeanInterfacePressureStripStaysBounded) {
  for (int correction : {1, 2, 4}) {
    SimulationSetup<2> s = strip(4, 0.4, true, correction);
    s.scheme.interfacePressure = InterfacePressure::Mean;
    s.scheme.interpolation = interpolationRule(InterpolationChoice::Linear, {});
    Simulation<2> sim(std::move(s));
    double vmax = 0;
    while (sim.time() < 0.06) {
      sim.run(sim.time() + 0.002, 0.0, {}, {});
      for (const auto& v : sim.particles().v) vmax = std::max(vmax, v.norm());
    }
    EXPECT_LT(vmax, 1.05e-3) << "gradient_correction " << correction;  // initial peak 1e-3 m/s
  }
}

}  // namespace
}  // namespace gsph
