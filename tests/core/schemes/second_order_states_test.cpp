// Second-order Riemann states (docs/equations.md (4.10)): the reconstruction of a linear field is
// exact at the characteristic feet, slopes of opposite sign and strong compression fall back to
// first order, s* equals the generic Gaussian moments of the linear interpolant, and the default
// sound wave keeps its amplitude over one crossing of the box where first-order states lose 15 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "engine_test_support.hpp"
#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/errors.hpp"
#include "gsph/schemes/godunov_pair.hpp"
#include "gsph/schemes/second_order_states.hpp"

namespace gsph {
namespace {

TEST(SecondOrderStates, LinearFieldIsExactAtTheCharacteristicFeet) {
  // Q(s) = a + b s for y and c + d s for u; i at +ds/2, j at -ds/2.
  const double a = 0.1, b = 0.3, c = -0.05, d = 0.02, ds = 0.9, sStar = 0.07, Cs = 1.3, dt = 0.2;
  const AxisFlowState i{a + b * 0.5 * ds, c + d * 0.5 * ds, b, d}, j{a - b * 0.5 * ds, c - d * 0.5 * ds, b, d};
  const RiemannStates s = secondOrderStates(i, j, ds, sStar, Cs, dt);
  EXPECT_NEAR(s.yR, a + b * (sStar + 0.5 * Cs * dt), 1e-15);
  EXPECT_NEAR(s.yL, a + b * (sStar - 0.5 * Cs * dt), 1e-15);
  EXPECT_NEAR(s.uR, c + d * (sStar + 0.5 * Cs * dt), 1e-15);
  EXPECT_NEAR(s.uL, c + d * (sStar - 0.5 * Cs * dt), 1e-15);
}

TEST(SecondOrderStates, OppositeSlopesAndStrongCompressionAreFirstOrder) {
  const AxisFlowState i{0.2, 0.0, 0.5, -0.1}, j{0.1, 0.0, -0.5, 0.3};
  RiemannStates s = secondOrderStates(i, j, 1.0, 0.0, 1.0, 0.1);
  EXPECT_EQ(s.yR, i.y);
  EXPECT_EQ(s.yL, j.y);
  EXPECT_EQ(s.uR, i.u);
  EXPECT_EQ(s.uL, j.u);
  const AxisFlowState ic{0.2, -0.2, 0.5, 0.1}, jc{0.1, 0.2, 0.5, 0.1};  // 3 (u_L - u_R) = 1.2 >= Cs = 1
  s = secondOrderStates(ic, jc, 1.0, 0.0, 1.0, 0.1);
  EXPECT_EQ(s.yR, ic.y);
  EXPECT_EQ(s.uL, jc.u);
}

TEST(SecondOrderStates, ParabolaKeepsItsSlopes) {
  // Q(s) = a + b s + c s^2 with its exact slopes at s = +-ds/2: (Q'_i + Q'_j) ds/2 = b ds = Q_i - Q_j,
  // so the limiter leaves both slopes whole.
  const double a = 0.2, b = 0.4, c = 0.1, ds = 0.8, sStar = 0.05, Cs = 1.0;
  auto Q = [&](double x) { return a + b * x + c * x * x; };
  auto dQ = [&](double x) { return b + 2 * c * x; };
  const AxisFlowState i{Q(0.5 * ds), 0.0, dQ(0.5 * ds), 0.0}, j{Q(-0.5 * ds), 0.0, dQ(-0.5 * ds), 0.0};
  const RiemannStates s = secondOrderStates(i, j, ds, sStar, Cs, 0.0);
  EXPECT_NEAR(s.yR, i.y + i.dy * (sStar - 0.5 * ds), 1e-15);
  EXPECT_NEAR(s.yL, j.y + j.dy * (sStar + 0.5 * ds), 1e-15);
}

TEST(SecondOrderStates, StatesStayBetweenTheParticlesAndDoNotCross) {
  // Random values and slopes, states at the midpoint (s* = 0, no time-centring): each state within
  // [min, max] of the two particles' values and Q_R - Q_L of the sign of Q_i - Q_j (or zero).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int limited = 0;
  for (int t = 0; t < 100000; ++t) {
    const double ds = 0.5 + U(rng) * 0.4;
    const AxisFlowState i{U(rng), 0.0, 3 * U(rng), 0.0}, j{U(rng), 0.0, 3 * U(rng), 0.0};
    const RiemannStates s = secondOrderStates(i, j, ds, 0.0, 1.0, 0.0);
    const double lo = std::min(i.y, j.y), hi = std::max(i.y, j.y), tol = 1e-15;
    ASSERT_GE(s.yR, lo - tol) << t;
    ASSERT_LE(s.yR, hi + tol) << t;
    ASSERT_GE(s.yL, lo - tol) << t;
    ASSERT_LE(s.yL, hi + tol) << t;
    ASSERT_GE((s.yR - s.yL) * (i.y - j.y), -tol) << t;
    if (i.dy * j.dy > 0 && i.dy * (i.y - j.y) > 0 && std::abs(0.5 * (i.dy + j.dy) * ds) > std::abs(i.y - j.y)) ++limited;
  }
  EXPECT_GT(limited, 1000);  // the sample exercises the scaling
}

TEST(SecondOrderStates, InterfacePositionIsTheGaussianMomentRatio) {
  for (double Vi : {0.8, 1.0, 1.3})
    for (double Vj : {0.7, 1.0, 1.6}) {
      const double ds = 0.9, h = 1.1;
      EXPECT_NEAR(linearInterfacePosition(Vi, Vj, ds, h), interfacePosition(linearInterpolant(Vi, Vj, ds), h), 1e-14);
    }
}

// Fundamental amplitude after one crossing (t = L / Cs) over its initial value: the default wave
// (N = 100, P0 = -0.5, auto, Riemann P*, kappa 5).
double amplitudeAfterOneCrossing(Reconstruction reconstruction, int n) {
  RunSpec spec = testing::soundWaveSpec({{"n", n}}, InterpolationChoice::Auto, InterfacePressure::Riemann, 0.0);
  spec.reconstruction = reconstruction;
  const ParameterValues params = testing::soundWaveParameters(spec);
  SimulationSetup<1> setup = std::get<SimulationSetup<1>>(buildSetup(withSceneDefaults(spec)));
  const double rhoBar = latticeDensity(1, setup.dx, setup.particles.m[0], setup.kernel.h, setup.kernel.kappa);
  Simulation<1> sim(std::move(setup));
  const double a0 = measureSoundWave(sim.particles(), params, rhoBar, 0.0).fundamentalAmplitude;
  const double t = 1.0 / params.at("cs");
  while (sim.time() < t - 1e-12) sim.advance(t - sim.time());
  return measureSoundWave(sim.particles(), params, rhoBar, sim.time()).fundamentalAmplitude / a0;
}

TEST(SecondOrderStatesIntegration, DefaultSoundWaveKeepsItsAmplitude) {
  const double first = amplitudeAfterOneCrossing(Reconstruction::First, 100);
  const double second = amplitudeAfterOneCrossing(Reconstruction::Second, 100);
  const double centred = amplitudeAfterOneCrossing(Reconstruction::SecondCentred, 100);
  std::printf("amplitude after one crossing, N = 100: first %.4f, second %.4f, second_centred %.4f\n", first,
              second, centred);
  // The time-centred states keep a jump Q' Cs dt between them, whose dissipation (4.6) remains.
  EXPECT_GT(centred, first);
  EXPECT_LT(centred, second);
  EXPECT_LT(first, 0.9);    // the first-order dissipation this option removes (docs/equations.md (4.6))
  EXPECT_GE(second, 0.99);  // target of the second-order states
  EXPECT_LE(second, 1.01);  // and no spurious growth
}

// Second-order states belong to the Godunov Riemann P* (fluids and solids): other schemes and the
// mean P* are refused naming scheme.reconstruction; names parse, unknown ones list the allowed.
TEST(SecondOrderStates, RefusedWhereTheyDoNotApply) {
  auto expectRefused = [](RunSpec spec) {
    spec.reconstruction = Reconstruction::Second;
    try {
      (void)buildSetup(withSceneDefaults(spec));
      ADD_FAILURE() << "accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.field(), "scheme.reconstruction") << e.what();
    }
  };
  RunSpec mean = testing::soundWaveSpec({{"n", 100}}, InterpolationChoice::Auto, InterfacePressure::Mean, 0.0);
  expectRefused(mean);
  RunSpec standard = mean;
  standard.method = Method::StandardSPH;
  expectRefused(standard);
  RunSpec plate = testing::smallPlateSpec(0.2, 0.02);
  plate.method = Method::StandardSPH;
  expectRefused(plate);
  // A solid with a free surface takes them when asked, without allow_unstable (their density
  // slope is the continuity density's, GradientCorrection.SecondOrderDensitySlope*); the service's
  // default (not given) is first for solids.
  plate.method = Method::GodunovSPH;
  plate.reconstruction = Reconstruction::Second;
  plate.allowUnstable = false;
  const AnySetup solid = buildSetup(withSceneDefaults(plate));
  EXPECT_EQ(std::get<SimulationSetup<2>>(solid).scheme.reconstruction, Reconstruction::Second);
  plate.reconstructionGiven = false;
  const AnySetup byDefault = buildSetup(withSceneDefaults(plate));
  EXPECT_EQ(std::get<SimulationSetup<2>>(byDefault).scheme.reconstruction, Reconstruction::First);
  EXPECT_EQ(parseReconstruction("second_centred"), Reconstruction::SecondCentred);
  try {
    parseReconstruction("third", "scheme.reconstruction");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("first, second, second_centred"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gsph
