// Plate scene (docs/equations.md §9; seed §4.2): geometry and initial state, a plate at rest with the
// continuity density, clamped particles, and a short run that bends the right way without a crack.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/engine.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {
namespace {

RunSpec plateSpec(int dimension, ParameterValues params) {
  RunSpec s;
  s.scene = "plate";
  s.dimension = dimension;
  s.sceneParameters = std::move(params);
  s.allowUnstable = true;  // the stability gate judges fluids at P0 > 0; the plate starts at P = 0
  return s;
}

TEST(PlateScene, DefaultIsAPeriodicStripWithTheFirstModeVelocity) {
  const RunSpec spec = plateSpec(0, {});
  const auto s = std::get<SimulationSetup<3>>(buildSetup(spec));
  const double dx = 0.002;
  EXPECT_NEAR(s.dx, dx, 1e-15);
  // 25 clamp + 100 free columns, 10 across the thickness, the narrowest strip: 2 kappa sqrt2 h -> 9.
  EXPECT_EQ(s.particles.size(), std::size_t(125 * 10 * 9));
  EXPECT_EQ(particleCount(spec), s.particles.size());
  EXPECT_TRUE(s.box.periodic[1]);
  EXPECT_FALSE(s.box.periodic[0] || s.box.periodic[2]);
  EXPECT_GE(s.box.length[1], 2 * 3 * std::sqrt(2.0) * dx);
  std::size_t fixed = 0;
  double vtip = 0;
  const ElasticMaterial mat{1000, 2e6, 0.3975};
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto& x = s.particles.x[i];
    fixed += s.particles.fixed[i];
    EXPECT_EQ(s.particles.fixed[i] != 0, x[0] < 0);
    EXPECT_EQ(s.particles.v[i][0], 0.0);
    EXPECT_EQ(s.particles.v[i][1], 0.0);
    if (x[0] < 0) {
      EXPECT_EQ(s.particles.v[i][2], 0.0);
    }
    vtip = std::max(vtip, s.particles.v[i][2]);
    EXPECT_EQ(s.particles.S[i].norm(), 0.0);
    EXPECT_EQ(s.particles.rhoEvolved[i], 1000.0);
    EXPECT_NEAR(s.particles.m[i], 1000.0 * dx * dx * dx, 1e-18);
  }
  EXPECT_EQ(fixed, std::size_t(25 * 10 * 9));
  // Tip particles sit at x = L - dx/2; F grows monotonically, so v there is just below V_f c0.
  EXPECT_LT(vtip, 0.05 * mat.bulkSoundSpeed());
  EXPECT_GT(vtip, 0.95 * 0.05 * mat.bulkSoundSpeed());
  ASSERT_TRUE(s.material.has_value());
  EXPECT_DOUBLE_EQ(s.signalSpeed, mat.longitudinalSpeed());
  EXPECT_DOUBLE_EQ(s.eos.Cs, mat.bulkSoundSpeed());
  // Thin-plate period of docs/equations.md §9 for the default parameters.
  EXPECT_NEAR(platePeriodPlaneStrain(resolveParameters(findScene("plate").info.parameters, {}, "p")), 0.254, 0.0005);
}

TEST(PlateScene, PlaneStrainAndFreeSidedLayouts) {
  const auto s2 = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, {{"n_thickness", 4}})));
  EXPECT_EQ(s2.particles.size(), std::size_t((10 + 40) * 4));
  const auto s3 = std::get<SimulationSetup<3>>(buildSetup(plateSpec(3, {{"n_thickness", 4}, {"free_sides", 1}, {"width", 0.05}})));
  EXPECT_EQ(s3.particles.size(), std::size_t((10 + 40) * 4 * 10));
  EXPECT_FALSE(s3.box.periodic[1]);
  EXPECT_THROW(buildSetup(plateSpec(3, {{"width", 0.004}})), InvalidArgument);
  EXPECT_THROW(buildSetup(plateSpec(1, {})), InvalidArgument);
  try {
    buildSetup(plateSpec(2, {{"poisson_ratio", 0.6}}));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "scene_parameters.poisson_ratio");
  }
}

// docs/equations.md §5: with the continuity density a plate at rest stays at rest with P = 0 everywhere,
// surface layers included; the summation density would put its surface under tension.
TEST(PlateScene, PlateAtRestStaysAtRestWithContinuityDensity) {
  for (int D : {2, 3}) {
    Engine e = Engine::fromSpec(plateSpec(D, {{"n_thickness", 4}, {"vf", 0.0}, {"length", 0.04}, {"clamp", 0.01}}));
    e.visit([&](auto& sim) {
      for (int n = 0; n < (D == 2 ? 200 : 20); ++n) sim.advance();
      double vmax = 0, pmax = 0;
      for (std::size_t i = 0; i < sim.particles().size(); ++i) {
        vmax = std::max(vmax, sim.particles().v[i].norm());
        pmax = std::max(pmax, std::abs(sim.particles().P[i]));
      }
      // Zero up to the round-off of the Riemann solver's rho* for equal states (P ~ K * 1e-16).
      EXPECT_LT(vmax, 1e-9) << D;
      EXPECT_LT(pmax, 1e-12 * 3.25e6) << D;
    });
  }
  // Control: the summation density at the surface is far below rho0 (P < 0 there).
  const auto s = std::get<SimulationSetup<2>>(
      buildSetup(plateSpec(2, {{"n_thickness", 4}, {"vf", 0.0}, {"continuity_density", 0}})));
  Simulation<2> sim(s);
  double pmin = 0;
  for (double P : sim.particles().P) pmin = std::min(pmin, P);
  const ElasticMaterial mat{1000, 2e6, 0.3975};
  EXPECT_LT(pmin, -0.1 * mat.bulkModulus());
}

TEST(PlateScene, ClampedParticlesNeverMove) {
  const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, {{"n_thickness", 4}})));
  Simulation<2> sim(s);
  for (int n = 0; n < 300; ++n) sim.advance();
  const auto& p = sim.particles();
  double moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) {
      EXPECT_EQ(p.x[i], s.particles.x[i]);
      EXPECT_EQ(p.v[i], Vec<2>::Zero());
    } else {
      moved = std::max(moved, (p.x[i] - s.particles.x[i]).norm());
    }
  }
  EXPECT_GT(moved, 1e-3);  // the free part did move (300 steps ~ 7 ms at ~2.8 m/s at the tip)
}

// About one period of the coarse plane-strain plate with the sign-aware switch: the tip first
// moves along +y (the sign of the initial velocity), turns back near a quarter period, crosses
// zero near half a period and turns again; the bonds stay intact. The crossing is compared with
// half the thin-plate period (docs/equations.md §9) of this short plate (L/H = 5, where shear, the
// clamp and the coarse thickness lengthen the period a lot at 4 particles across; the
// convergence is in docs/elastic.md), and the default surface-corrected gradient must be stiffer
// than the plain one (gradient_correction = 0, which runs without the shear damping and the ghost clamp).
TEST(PlateSceneIntegration, ShortPlateRunOscillatesWithTheRightSignAndNoCrack) {
  std::map<int, double> crossing;
  for (int correction : {0, 4}) {
    ParameterValues params{{"n_thickness", 4}, {"vf", 0.01}, {"length", 0.1}, {"clamp", 0.02}};
    if (correction == 0) params["gradient_correction"] = 0, params["shear_damping"] = 0, params["clamp_ghosts"] = 0;
    const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, params)));
    const double T0 = platePeriodPlaneStrain(resolveParameters(findScene("plate").info.parameters, params, "p"));
    Simulation<2> sim(s);
    PlateProbe<2> probe(sim.particles(), sim.setup().box, sim.setup().dx);
    std::vector<double> t{0}, y{0};
    double ymax = 0, tmax = 0, bond = 1;
    while (sim.time() < 1.6 * T0) {
      sim.run(sim.time() + T0 / 100, 0.0, {}, {});
      t.push_back(sim.time());
      y.push_back(probe.tipDisplacement(sim.particles()));
      if (y.back() > ymax) ymax = y.back(), tmax = sim.time();
      bond = std::max(bond, probe.bondStretch(sim.particles()));
    }
    const std::string what = "gradient_correction " + std::to_string(correction);
    EXPECT_GT(y[1], 0.0) << what;
    double tcross = -1, ymin = 0;
    for (std::size_t i = 1; i < y.size(); ++i) {
      if (tcross < 0 && y[i - 1] > 0 && y[i] <= 0) tcross = t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]);
      ymin = std::min(ymin, y[i]);
    }
    ASSERT_GT(tcross, 0.0) << what;
    crossing[correction] = tcross / (0.5 * T0);
    EXPECT_NEAR(tcross / tmax, 2.0, 0.3) << what;
    // Amplitude ~ v_tip / omega with omega = pi / (2 tmax) (within the mode-shape factor).
    const double vtip = 0.01 * s.eos.Cs, omega = M_PI / (2 * tmax);
    EXPECT_NEAR(ymax, vtip / omega, 0.3 * vtip / omega) << what;
    EXPECT_LT(ymin, -0.8 * ymax) << what;  // the swing to the other side, little damped
    EXPECT_LT(bond, 1.3) << what;
  }
  // Never shorter than thin-plate theory (which neglects shear); the correction is stiffer.
  // Measured crossing / (T0 / 2): 1.056 with the defaults (bilinear correction, alpha_s = 5, ghost
  // clamp), 1.696 with the plain gradient (undamped, plain clamp).
  EXPECT_GT(crossing[4], 1.0);
  EXPECT_LT(crossing[4], crossing[0]);
}

// clamp_ghosts = 1: the clamp layers within the Godunov cut-off (plus one spacing) of the free
// part become ghosts of the mirrored free layers (elastic/clamp_ghosts.hpp), deeper ones stay
// plain clamped particles.
TEST(PlateScene, GhostClampMirrorsTheLayersWithinReach) {
  const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, {{"n_thickness", 4}, {"clamp_ghosts", 1}})));
  const double dx = 0.005, reach = std::sqrt(2.0) * 3.0 * dx + dx;  // kappa = 3, h = dx
  std::size_t expected = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (s.particles.x[i][0] < 0 && -s.particles.x[i][0] <= reach) ++expected;
  ASSERT_EQ(s.clampGhosts.ghost.size(), expected);
  EXPECT_EQ(expected, std::size_t(5 * 4));  // layers at -0.5 ... -4.5 dx
  for (std::size_t q = 0; q < expected; ++q) {
    const Vec<2>& xg = s.particles.x[s.clampGhosts.ghost[q]];
    EXPECT_TRUE(s.particles.isFixed(s.clampGhosts.ghost[q]));
    EXPECT_FALSE(s.particles.isFixed(s.clampGhosts.anchor[q]));
    EXPECT_EQ(s.clampGhosts.mirrorPoint[q], Vec<2>(-xg[0], xg[1]));
    EXPECT_EQ(s.particles.x[s.clampGhosts.anchor[q]], s.clampGhosts.mirrorPoint[q]);
  }
  // The default (-1): ghosts for Godunov SPH, the clamp at rest for the standard methods.
  EXPECT_EQ(std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, {{"n_thickness", 4}}))).clampGhosts.ghost.size(),
            expected);
  EXPECT_TRUE(std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, {{"n_thickness", 4}, {"clamp_ghosts", 0}})))
                  .clampGhosts.empty());
  for (Method m : {Method::StandardSPH, Method::ArtificialStressSPH}) {
    RunSpec spec = plateSpec(2, {{"n_thickness", 4}});
    spec.method = m;
    EXPECT_TRUE(std::get<SimulationSetup<2>>(buildSetup(spec)).clampGhosts.empty()) << toString(m);
  }
  // The ghosts need the corrected gradient.
  try {
    buildSetup(plateSpec(2, {{"n_thickness", 4}, {"gradient_correction", 0}, {"shear_damping", 0}}));
    FAIL() << "clamp ghosts with gradient_correction 0 must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scene_parameters.clamp_ghosts"), std::string::npos) << e.what();
  }
}

// The coarse plane-strain plate (4 across H, V_f = 0.001, to t = 0.3, about one period) against
// the thin-plate period 2 pi / omega of docs/equations.md §9: the plain clamp's smeared root makes it
// long (measured +9.73 %), the ghost clamp (the default) removes most of that (measured +3.60 %); Timoshenko's
// shear correction alone is about +0.6 %, so neither may come out short.
TEST(PlateSceneIntegration, GhostClampBringsTheCoarsePlatePeriodCloseToPlaneStrain) {
  std::map<int, double> error;
  for (int ghosts : {0, 1}) {
    const ParameterValues params{{"n_thickness", 4}, {"vf", 0.001}, {"clamp_ghosts", double(ghosts)}};
    const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, params)));
    const double T0 = platePeriodPlaneStrain(resolveParameters(findScene("plate").info.parameters, params, "p"));
    Simulation<2> sim(s);
    PlateProbe<2> probe(sim.particles(), sim.setup().box, sim.setup().dx);
    std::vector<double> t{0}, y{0};
    double bond = 1;
    while (sim.time() < 0.3 - 1e-12) {
      sim.run(std::min(0.3, sim.time() + T0 / 200), 0.0, {}, {});
      t.push_back(sim.time());
      y.push_back(probe.tipDisplacement(sim.particles()));
      bond = std::max(bond, probe.bondStretch(sim.particles()));
    }
    error[ghosts] = periodFromZeroCrossings(t, y) / T0 - 1.0;
    EXPECT_LT(bond, 1.05) << "clamp_ghosts " << ghosts;
  }
  EXPECT_GT(error[0], 0.08);
  EXPECT_GT(error[1], 0.006);
  EXPECT_LT(error[1], 0.05);
}

}  // namespace
}  // namespace gsph
