// Why the sound_wave scene defaults to kappa = 5 (SceneInfo::defaultKappa): at kappa = 3 the
// cut-off lies on a lattice shell of the h = dx lattice, and the jumps of the kernel sums as
// neighbours cross it (largest in grad grad rho, ~36 m W(3h)/h^2) drive the spline
// interpolations away from the linear acoustic solution within a quarter period.
#include <gtest/gtest.h>

#include <cmath>

#include "engine_test_support.hpp"
#include "gsph/engine.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {
namespace {

// L2 error of rho/rho_mean - 1 against the linear solution, in units of the amplitude.
double waveError(double kappa, double tEnd) {
  const RunSpec spec = testing::soundWaveSpec({{"n", 100}, {"p0", -0.5}, {"amplitude", 1e-3}}, InterpolationChoice::Auto,
                                              InterfacePressure::Riemann, kappa);
  const ParameterValues params = testing::soundWaveParameters(spec);
  Simulation<1> sim(std::get<SimulationSetup<1>>(buildSetup(spec)));
  while (sim.time() < tEnd - 1e-12) sim.advance(tEnd - sim.time());
  const auto& p = sim.particles();
  double mean = 0;
  for (double r : p.rho) mean += r;
  mean /= p.size();
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = p.rho[i] / mean - 1 - soundWaveRelativeDensity(params, p.x[i][0], sim.time());
    sum += d * d;
  }
  return std::sqrt(sum / p.size()) / 1e-3;
}

TEST(SoundWaveKappa, DefaultKappaOfTheSceneIsFive) {
  RunSpec spec;
  spec.scene = "sound_wave";
  const auto setup = std::get<SimulationSetup<1>>(buildSetup(spec));
  EXPECT_EQ(setup.kernel.kappa, 5.0);
  spec.kappa = 3.5;  // an explicit value wins
  EXPECT_EQ(std::get<SimulationSetup<1>>(buildSetup(spec)).kernel.kappa, 3.5);
}

TEST(SoundWaveKappa, CutOffOnALatticeShellSpoilsTheNegativePressureWave) {
  const double e3 = waveError(3.0, 0.25), e4 = waveError(4.0, 0.25), e5 = waveError(5.0, 0.25);
  std::printf("P0 = -0.5 auto wave, L2 error / A at t = 0.25: kappa 3: %.3f, 4: %.3f, 5: %.3f\n", e3, e4, e5);
  EXPECT_GT(e3, 0.2);
  EXPECT_LT(e4, 0.06);
  // At amplitude 1e-3 kappa = 4 is already converged in kappa; the default is 5 because smaller
  // waves (1e-4) still feel the kappa = 4 shell (W(4h)/W(0) = 1.1e-7, times 64/h^2 in grad grad rho).
  EXPECT_NEAR(e4, e5, 0.1 * e5);
}

}  // namespace
}  // namespace gsph
