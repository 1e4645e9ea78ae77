// Pull-apart into tension (riemann_problem, n = 500 and 2000, rho_L = rho_R = 1, u_L = -u_R = -u Cs, P0 = 0;
// docs/riemann_study.md): the exact solution (4.9) is two rarefactions with a uniform middle state
// at rest, rho* = e^-u, P* = Cs^2 (e^-u - 1) < 0. Measured against it: the short-wavelength noise of
// that middle state (riemannPlateauNoise: spacing irregularity of the particles at least 3 h inside
// the fans' tails, 0 on a uniformly stretched lattice) over the noise of the initial lattice, and the
// gap of the two particles that start at the centre, in middle-state spacings 1/(n rho*) (1 where
// the middle state holds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "engine_test_support.hpp"
#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {
namespace {

struct PullApartRun {
  double noiseMax = 0;  // largest plateau noise over the initial level, from 16 plateau particles on
  double noiseEnd = 0;  // the same at the end
  double gapEnd = 0;    // central gap at the end in middle-state spacings
  double rhoPlateau = 0;  // median density of the plateau particles at the end
};

RunSpec pullApartSpec(int n, double u, Method method, Reconstruction reconstruction, bool viscosity,
                      double velocityWidth = 0.0) {
  RunSpec spec;
  spec.scene = "riemann_problem";
  spec.sceneParameters = {{"n", n},   {"rho_l", 1.0}, {"u_l", -u},           {"u_r", u},
                          {"p0", 0.0}, {"noise", 1e-3}, {"velocity_width", velocityWidth}};
  spec.method = method;
  spec.reconstruction = reconstruction;
  spec.artificialViscosity = viscosity;
  return spec;
}

// To t = 100 dx/Cs (dx = 1/n the initial spacing), the noise measured after every step.
PullApartRun runPullApart(const RunSpec& spec) {
  const ParameterValues params =
      resolveParameters(findScene("riemann_problem").info.parameters, spec.sceneParameters, "scene_parameters");
  const int n = static_cast<int>(params.at("n"));
  SimulationSetup<1> setup = std::get<SimulationSetup<1>>(buildSetup(withSceneDefaults(spec)));
  std::vector<std::size_t> all(setup.particles.size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  const double noise0 = spacingNoise(setup.particles, all), margin = 3.0 * setup.kernel.h;
  Simulation<1> sim(std::move(setup));
  PullApartRun r;
  const double tEnd = 100.0 / (n * params.at("cs"));
  // Before the waves of the ends' collision (the periodic box's second jump) reach the centre's.
  EXPECT_LE(tEnd, riemannProblemCleanTime(params)) << "n too small for 100 dx/Cs in the unit box";
  while (sim.time() < tEnd - 1e-12) {
    sim.advance(std::min(tEnd - sim.time(), 0.5 / n));
    const PlateauNoise v = riemannPlateauNoise(sim.particles(), params, sim.time(), margin);
    if (v.count >= 16) r.noiseMax = std::max(r.noiseMax, v.noise / noise0);
    r.noiseEnd = v.noise / noise0;
  }
  const ParticleSet<1>& p = sim.particles();
  const double spacing = 1.0 / (n * std::exp(-params.at("u_r")));
  // Particle ids follow the initial order: n/2 - 1 and n/2 straddle the centre (equal halves).
  r.gapEnd = (p.x[n / 2][0] - p.x[n / 2 - 1][0]) / spacing;
  std::vector<double> plateau;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.x[i][0] - 0.5) < sim.time() - margin) plateau.push_back(p.rho[i]);
  std::nth_element(plateau.begin(), plateau.begin() + plateau.size() / 2, plateau.end());
  r.rhoPlateau = plateau[plateau.size() / 2];
  std::printf("noise/initial max %.3g, end %.3g; central gap %.3g spacings; plateau rho %.4f (exact %.4f)\n", r.noiseMax,
              r.noiseEnd, r.gapEnd, r.rhoPlateau, std::exp(-params.at("u_r")));
  return r;
}

// u = 0.25 Cs, P* = -0.22 rho0 Cs^2. Godunov SPH `auto` with second-order states holds the middle
// state (its density within 1 % of e^-u, the central pair one spacing apart) with the noise below
// 10x the initial level throughout; with first-order states the start-up irregularity of the
// central particles exceeds that at first and is below it by the end. Standard SPH, with and without
// viscosity, opens a gap at the centre (the tensile instability: the pair beyond the kernel's
// inflection point attracts less the further apart it is) and the middle state is lost.
void expectGodunovHoldsAndStandardBreaks(int n) {
  const double u = 0.25, rhoStar = std::exp(-u);
  const PullApartRun second = runPullApart(pullApartSpec(n, u, Method::GodunovSPH, Reconstruction::Second, false));
  EXPECT_LT(second.noiseMax, 10.0);
  EXPECT_LT(std::abs(second.gapEnd - 1.0), 0.1);
  EXPECT_NEAR(second.rhoPlateau, rhoStar, 0.01 * rhoStar);
  const PullApartRun first = runPullApart(pullApartSpec(n, u, Method::GodunovSPH, Reconstruction::First, false));
  EXPECT_LT(first.noiseEnd, 10.0);
  EXPECT_LT(std::abs(first.gapEnd - 1.0), 0.1);
  EXPECT_NEAR(first.rhoPlateau, rhoStar, 0.01 * rhoStar);
  for (bool viscosity : {true, false}) {
    const PullApartRun standard = runPullApart(pullApartSpec(n, u, Method::StandardSPH, Reconstruction::First, viscosity));
    EXPECT_GT(standard.noiseEnd, 10.0) << "viscosity " << viscosity;
    EXPECT_GT(standard.gapEnd, 2.0) << "viscosity " << viscosity;  // the centre broke: no longer one spacing
  }
}

// n = 500: the smallest round n for which 100 dx/Cs = 0.2 lies within the clean time (0.24 at u = 0.25).
TEST(PullApartIntegration, GodunovHoldsTheTensionStandardSphBreaksAtTheCentre) { expectGodunovHoldsAndStandardBreaks(500); }

TEST(PullApartSlow, GodunovHoldsTheTensionStandardSphBreaksAtTheCentreN2000) { expectGodunovHoldsAndStandardBreaks(2000); }

// u = 0.5 Cs, P* = -0.39 rho0 Cs^2, with the velocity jumps smoothed by a tanh of width 2 dx. With a
// sharp jump the central pair separates at Cs at once and every method breaks open at the centre
// (docs/riemann_study.md); smoothed, the stretch starts over a few particles and Godunov SPH holds
// the middle state, with first- and second-order states below 10x throughout, while standard SPH
// still breaks open.
TEST(PullApartIntegration, SmoothedJumpAtHalfCsGodunovHoldsStandardSphBreaks) {
  const int n = 500;
  const double u = 0.5, rhoStar = std::exp(-u);
  for (Reconstruction states : {Reconstruction::Second, Reconstruction::First}) {
    const PullApartRun g = runPullApart(pullApartSpec(n, u, Method::GodunovSPH, states, false, 2.0));
    EXPECT_LT(g.noiseMax, 10.0);
    EXPECT_LT(std::abs(g.gapEnd - 1.0), 0.1);
    EXPECT_NEAR(g.rhoPlateau, rhoStar, 0.01 * rhoStar);
  }
  for (bool viscosity : {true, false}) {
    const PullApartRun standard = runPullApart(pullApartSpec(n, u, Method::StandardSPH, Reconstruction::First, viscosity, 2.0));
    EXPECT_GT(standard.noiseEnd, 10.0) << "viscosity " << viscosity;
    EXPECT_GT(standard.gapEnd, 2.0) << "viscosity " << viscosity;
  }
}

// The plateau's measure on lattices whose answer is known: 0 on a uniformly stretched lattice in
// the middle state, and nothing counted before the middle state exists (t = 0).
TEST(PullApart, PlateauNoiseOfAStretchedLatticeIsZero) {
  const ParameterValues params = resolveParameters(findScene("riemann_problem").info.parameters,
                                                   {{"rho_l", 1.0}, {"u_l", -0.25}, {"u_r", 0.25}, {"p0", 0.0}}, "p");
  ParticleSet<1> p;
  for (int i = 0; i < 200; ++i) p.x.push_back(Vec<1>(0.3 + 0.004 * i));
  const PlateauNoise atZero = riemannPlateauNoise(p, params, 0.0, 0.01);
  EXPECT_EQ(atZero.count, 0u);
  const PlateauNoise later = riemannPlateauNoise(p, params, 0.15, 0.011);  // tails at 0.5 -+ 0.15
  EXPECT_EQ(later.count, 69u);  // 0.361 < x < 0.639: x = 0.364 ... 0.636 on the 0.004 lattice
  EXPECT_NEAR(later.noise, 0.0, 1e-12);
}

}  // namespace
}  // namespace gsph
