// The sound wave's phase speed in a simulation equals the long-wave sound speed of the dispersion
// relation (docs/equations.md §6) at the same h / dx, kappa and P0, including its departure from Cs at
// h = dx: there the lattice sums of the Gaussian kernel alias (the unperturbed density is already
// 1.0001 rho_bar), the scheme's own sound speed differs from Cs by about 1e-3 whatever N, and this
// sets the floor of the wave's error against linear acoustics (docs/speed_accuracy.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Dense>

#include "engine_test_support.hpp"
#include "gsph/analysis/dispersion.hpp"
#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/engine.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {
namespace {

constexpr int kParticles = 400;
constexpr double kKappa = 5.0;

// Phase speed / Cs of a travelling wave of wavelength = box, from the phase of the fundamental
// sampled every 0.02 up to t = 1. The initial state (v = Cs A cos kx) is a travelling wave of Cs,
// not of the scheme's c, so a counter-propagating wave of relative amplitude ~ (c - Cs) / 2Cs
// rides along and modulates the phase by eps sin(2kct + phi); the fit carries those two terms:
// phase = a + k c t + b1 sin(2kt) + b2 cos(2kt) (Cs = 1), least squares.
double simulatedPhaseSpeed(double p0, double eta) {
  const RunSpec spec =
      testing::soundWaveSpec({{"n", kParticles}, {"p0", p0}, {"eta", eta}, {"amplitude", 1e-4}, {"noise", 0}},
                             InterpolationChoice::Quintic, InterfacePressure::Mean, kKappa);
  const ParameterValues params = testing::soundWaveParameters(spec);
  SimulationSetup<1> setup = std::get<SimulationSetup<1>>(buildSetup(spec));
  const double rhoBar = latticeDensity(1, setup.dx, setup.particles.m[0], setup.kernel.h, setup.kernel.kappa);
  Simulation<1> sim(std::move(setup));
  std::vector<double> ts, phases;
  for (int s = 0; s <= 50; ++s) {
    const double t = 0.02 * s;
    while (sim.time() < t - 1e-12) sim.advance(t - sim.time());
    ts.push_back(sim.time());
    phases.push_back(measureSoundWave(sim.particles(), params, rhoBar, sim.time()).phase);
  }
  const double k = 2.0 * std::numbers::pi;
  Eigen::MatrixXd A(ts.size(), 4);
  Eigen::VectorXd y(ts.size());
  double unwrapped = phases[0];
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (i > 0) unwrapped += std::remainder(phases[i] - phases[i - 1], 2.0 * std::numbers::pi);
    A.row(static_cast<Eigen::Index>(i)) << 1.0, k * ts[i], std::sin(2 * k * ts[i]), std::cos(2 * k * ts[i]);
    y[static_cast<Eigen::Index>(i)] = unwrapped;
  }
  return A.colPivHouseholderQr().solve(y)[1] / params.at("cs");
}

// omega / (Cs k) of the longitudinal branch at the wave's k = 2 pi / (N dx).
double predictedPhaseSpeed(double p0, double eta) {
  DispersionSpec s;
  s.dimension = 1;
  s.method = Method::GodunovSPH;
  s.interpolation = InterpolationChoice::Quintic;
  s.interfacePressure = InterfacePressure::Mean;
  s.p0 = p0;
  s.eta = eta;
  s.kappa = kKappa;
  const DispersionRelation rel(s);
  const double k = 2.0 * std::numbers::pi / kParticles;  // in 1/dx; omega in Cs/dx
  return std::sqrt(rel.omega2(findBranch(1, "L[1]"), k)) / k;
}

TEST(WavePhaseSpeedIntegration, SimulationMatchesTheDispersionRelationAtHEqualsDx) {
  for (double p0 : {-0.5, 0.0}) {
    const double sim = simulatedPhaseSpeed(p0, 1.0), pred = predictedPhaseSpeed(p0, 1.0);
    std::printf("h = dx, P0 = %.1f: phase speed / Cs - 1: simulation %.4e, dispersion relation %.4e\n", p0,
                sim - 1, pred - 1);
    // The departure from Cs is real (about 1e-3) and the simulation reproduces it to 5 %.
    EXPECT_GT(std::abs(pred - 1), 5e-4) << "P0 " << p0;
    EXPECT_NEAR(sim - 1, pred - 1, 0.05 * std::abs(pred - 1)) << "P0 " << p0;
  }
}

TEST(WavePhaseSpeedIntegration, DepartureFromCsShrinksWithWiderKernel) {
  // h = 1.2 dx: the aliasing falls like exp(-pi^2 h^2 / dx^2); what is left at N = 400 is the
  // (k h)^2 dispersion, about -1e-4.
  const double sim = simulatedPhaseSpeed(-0.5, 1.2), pred = predictedPhaseSpeed(-0.5, 1.2);
  const double simAtDx = simulatedPhaseSpeed(-0.5, 1.0);
  std::printf("h = 1.2 dx, P0 = -0.5: phase speed / Cs - 1: simulation %.4e, dispersion relation %.4e\n", sim - 1,
              pred - 1);
  EXPECT_NEAR(sim - 1, pred - 1, 0.05 * std::abs(pred - 1));
  EXPECT_LT(std::abs(sim - 1), 0.5 * std::abs(simAtDx - 1));
}

}  // namespace
}  // namespace gsph
