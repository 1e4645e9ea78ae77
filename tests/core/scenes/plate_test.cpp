// Plate scene (docs/equations.md §9; seed §4.2): geometry and initial state, a plate at rest with the
// continuity density, clamped particles, and a short run that bends the right way without a crack.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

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

// First bending period of a plane-strain cantilever of length L by Timoshenko's theory (shear
// deformation and rotary inertia; docs/equations.md §9 gives the thin-plate limit), per unit width:
//   S (w'' - psi') + m omega^2 w = 0,   D psi'' + S (w' - psi) + J omega^2 psi = 0,
// D = E H^3 / (12 (1 - nu^2)) (plane strain), S = k_s mu H, m = rho0 H, J = rho0 H^3 / 12, clamped
// (w = psi = 0) at x = 0, free (moment D psi' = 0, shear S (w' - psi) = 0) at x = L. Shooting: the
// two solutions that start clamped are integrated with RK4, and omega is the first root of the 2x2
// determinant of their free-end values (bisection). k_s = 5/6 (Cowper's 0.854 or Mindlin's pi^2/12
// change T by < 0.05 % here). shearCompliance scales 1/S and rotaryInertia J: 1e-6 and 0 give back
// the thin (Euler-Bernoulli) plate.
double timoshenkoPeriod(const ParameterValues& p, double L, double shearCompliance = 1.0, double rotaryInertia = 1.0) {
  const double E = p.at("youngs_modulus"), nu = p.at("poisson_ratio"), rho0 = p.at("rho0"), H = p.at("thickness");
  const double mu = E / (2 * (1 + nu)), D = E * H * H * H / (12 * (1 - nu * nu));
  const double invS = shearCompliance / (5.0 / 6.0 * mu * H), m = rho0 * H, J = rotaryInertia * rho0 * H * H * H / 12;
  using State = std::array<double, 4>;  // w, w', psi, psi'
  auto freeEnd = [&](double omega, State y) {
    const double w2 = omega * omega;
    auto f = [&](const State& s) -> State {
      const double shear = (s[1] - s[2]) / invS;  // S (w' - psi)
      return {s[1], s[3] - m * w2 * s[0] * invS, s[3], (-shear - J * w2 * s[2]) / D};
    };
    const int n = 2000;
    const double dx = L / n;
    for (int i = 0; i < n; ++i) {
      State k1 = f(y), y2, y3, y4;
      for (int q = 0; q < 4; ++q) y2[q] = y[q] + 0.5 * dx * k1[q];
      const State k2 = f(y2);
      for (int q = 0; q < 4; ++q) y3[q] = y[q] + 0.5 * dx * k2[q];
      const State k3 = f(y3);
      for (int q = 0; q < 4; ++q) y4[q] = y[q] + dx * k3[q];
      const State k4 = f(y4);
      for (int q = 0; q < 4; ++q) y[q] += dx / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
    }
    return std::array<double, 2>{y[3], y[1] - y[2]};  // moment / D, shear / S
  };
  auto det = [&](double omega) {
    const auto a = freeEnd(omega, {0, 1, 0, 0}), b = freeEnd(omega, {0, 0, 0, 1});
    return a[0] * b[1] - a[1] * b[0];
  };
  const double beta = 1.8751040687119611 / L;  // first root of 1 + cos(bL) cosh(bL) = 0
  const double omegaThin = std::sqrt(E * H * H * std::pow(beta, 4) / (12 * rho0 * (1 - nu * nu)));
  // The first mode is the only one in [0.5, 1.05] omega_thin (the second lies above 4 omega_thin).
  double lo = 0.5 * omegaThin, hi = 1.05 * omegaThin, flo = det(lo);
  if (!(flo * det(hi) < 0)) throw std::runtime_error("timoshenkoPeriod: no sign change of the determinant");
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi), fm = det(mid);
    if (flo * fm <= 0) hi = mid;
    else lo = mid, flo = fm;
  }
  return 4 * M_PI / (lo + hi);
}

TEST(PlateScene, TimoshenkoPeriodHasTheThinPlateLimit) {
  const ParameterValues p = resolveParameters(findScene("plate").info.parameters, {}, "p");
  const double thin = timoshenkoPeriod(p, 0.2, 1e-6, 0.0), full = timoshenkoPeriod(p, 0.2);
  // Thickness terms off: the thin plate of docs/equations.md §9 (the scene rounds beta L = 1.87510
  // to 1.875, 1.1e-4 in T).
  EXPECT_NEAR(thin / platePeriodPlaneStrain(p), 1.0, 2e-4);
  // Shear and rotary inertia each lengthen the period.
  EXPECT_GT(timoshenkoPeriod(p, 0.2, 1.0, 0.0), thin);
  EXPECT_GT(timoshenkoPeriod(p, 0.2, 1e-6, 1.0), thin);
  EXPECT_GT(full, timoshenkoPeriod(p, 0.2, 1.0, 0.0));
  // To lowest order T / T_thin - 1 grows as (H/L)^2: about 4 times more at L = 0.1 than at 0.2.
  const double c1 = full / thin - 1, c2 = timoshenkoPeriod(p, 0.1) / timoshenkoPeriod(p, 0.1, 1e-6, 0.0) - 1;
  EXPECT_GT(c1, 0.0);
  EXPECT_NEAR(c2 / c1, 4.0, 0.3);
}

TEST(PlateScene, DefaultDimensionIsPlaneStrain) {
  const AnySetup s = buildSetup(plateSpec(0, {}));
  EXPECT_EQ(dimensionOf(s), 2);
  EXPECT_EQ(std::get<SimulationSetup<2>>(s).particles.size(), 125u * 10u);  // 25 clamp + 100 free columns, 10 across H
}

TEST(PlateScene, ThreeDIsAPeriodicStripWithTheFirstModeVelocity) {
  const RunSpec spec = plateSpec(3, {});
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

// Bounds on the period of the discrete plate from theory: the Timoshenko period of the plate
// (timoshenkoPeriod) with the plate's length uncertain by one particle spacing. The lattice puts the
// last clamped layer at -dx/2 and the first free one at +dx/2, and the tip layer at L - dx/2 with the
// body's end at L, so the clamp face and the free end that the particles realise are each known only
// to within dx/2: the effective length is L +- dx, and T, which scales as L^2 in thin-plate theory,
// lies within T(L - dx) ... T(L + dx) (at n = 4 across H, dx = H/4: (1 -+ 0.025)^2 - 1 = -4.9 %,
// +5.1 % for L = 0.2; -9.8 %, +10.3 % for L = 0.1). With the ghost clamp the mirrored field puts the
// clamp on the face, so that is the margin; with the clamp at rest the root strain is smeared over the
// free particles within the Godunov cut-off r_c = kappa sqrt2 h of the face (docs/elastic.md,
// "Clamp"), so the clamp may sit up to r_c inside the root: T(L - dx) ... T(L + r_c). The geometric
// non-linearity is second order in tip / L <= 6 % here: (0.06)^2 = 0.4 % times a coefficient well
// below 1 (about 0.07 from the +2 % that docs/elastic.md finds at tip / L = 55 %), so it is left out.
struct PeriodBounds {
  double lo, hi;
};
PeriodBounds periodBounds(const ParameterValues& p, double dx, double clampReach) {
  return {timoshenkoPeriod(p, p.at("length") - dx), timoshenkoPeriod(p, p.at("length") + clampReach)};
}

// About one period of the coarse plane-strain plate with the sign-aware switch: the tip first
// moves along +y (the sign of the initial velocity), turns back at a quarter period, crosses zero
// at half a period and turns again; the bonds stay intact. With the defaults the first zero
// crossing must lie within half the period bounds above, and the turning point within a quarter
// of them (plus one sampling interval, T0/100). This short plate (L/H = 5) is where the thickness
// terms matter (Timoshenko: +3.8 %). The plain gradient (gradient_correction = 0, which runs
// without the shear damping and the ghost clamp) misses the bending field at the surfaces
// (docs/elastic.md): it must come out longer than the default.
TEST(PlateSceneIntegration, ShortPlateRunOscillatesWithTheRightSignAndNoCrack) {
  std::map<int, double> crossing;
  for (int correction : {0, 4}) {
    ParameterValues params{{"n_thickness", 4}, {"vf", 0.01}, {"length", 0.1}, {"clamp", 0.02}};
    if (correction == 0) params["gradient_correction"] = 0, params["shear_damping"] = 0, params["clamp_ghosts"] = 0;
    const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, params)));
    const ParameterValues resolved = resolveParameters(findScene("plate").info.parameters, params, "p");
    const double T0 = platePeriodPlaneStrain(resolved);
    const PeriodBounds T = periodBounds(resolved, s.dx, s.dx);  // the default, ghost clamp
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
    crossing[correction] = tcross;
    std::printf("short plate, %s: first zero crossing %.5f s, turning point %.5f s; bounds T/2 %.5f..%.5f, T/4 %.5f..%.5f\n",
                what.c_str(), tcross, tmax, T.lo / 2, T.hi / 2, T.lo / 4, T.hi / 4);
    if (correction == 4) {
      EXPECT_GT(tcross, T.lo / 2) << what;
      EXPECT_LT(tcross, T.hi / 2) << what;
      EXPECT_GT(tmax, T.lo / 4 - T0 / 100) << what;
      EXPECT_LT(tmax, T.hi / 4 + T0 / 100) << what;
    }
    EXPECT_NEAR(tcross / tmax, 2.0, 0.3) << what;
    // Amplitude ~ v_tip / omega with omega = pi / (2 tmax) (within the mode-shape factor).
    const double vtip = 0.01 * s.eos.Cs, omega = M_PI / (2 * tmax);
    EXPECT_NEAR(ymax, vtip / omega, 0.3 * vtip / omega) << what;
    EXPECT_LT(ymin, -0.8 * ymax) << what;  // the swing to the other side, little damped
    EXPECT_LT(bond, 1.3) << what;
  }
  EXPECT_LT(crossing[4], crossing[0]);  // the corrected gradient is stiffer
}

// Second-order states (4.10) on the plate (free surfaces, V_f = 0.001, n = 6): the Riemann P* and
// the shear damping only dissipate and the kick-drift-kick step conserves energy to O(dt^2), so
// the kinetic plus elastic energy sum m v^2 / 2 + (m / rho) (P^2 / (2 K) + S:S / (4 mu)) (linear
// elasticity, equations.md §5) must not grow; with the kernel sum's density slope it grew x3.3 per
// period at this n (docs/equations.md (4.10)); to t = 0.02, a twelfth of the period.
TEST(PlateSceneIntegration, SecondOrderStatesKeepThePlateEnergy) {
  const ParameterValues params{{"n_thickness", 6}, {"vf", 0.001}};
  RunSpec spec = plateSpec(2, params);
  spec.interfacePressure = InterfacePressure::Riemann;
  spec.reconstruction = Reconstruction::Second;
  spec.reconstructionGiven = true;
  const auto s = std::get<SimulationSetup<2>>(buildSetup(spec));
  ASSERT_EQ(s.scheme.reconstruction, Reconstruction::Second);
  Simulation<2> sim(s);
  PlateProbe<2> probe(sim.particles(), sim.setup().box, sim.setup().dx);
  const double K = s.eos.rho0 * s.eos.Cs * s.eos.Cs, mu = s.material->shearModulus();
  auto energy = [&](const ParticleSet<2>& p) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      e += 0.5 * p.m[i] * p.v[i].squaredNorm() +
           p.m[i] / p.rho[i] * (p.P[i] * p.P[i] / (2.0 * K) + p.S[i].cwiseProduct(p.S[i]).sum() / (4.0 * mu));
    return e;
  };
  const double e0 = energy(sim.particles());
  double largest = e0, bond = 1;
  while (sim.time() < 0.02 - 1e-12) {
    sim.run(std::min(0.02, sim.time() + 0.002), 0.0, {}, {});
    largest = std::max(largest, energy(sim.particles()));
    bond = std::max(bond, probe.bondStretch(sim.particles()));
  }
  const double end = energy(sim.particles());
  std::printf("plate n = 6, second-order states: energy at t = 0.02 / t = 0: %.6f, largest %.6f, bonds %.4f\n",
              end / e0, largest / e0, bond);
  EXPECT_LT(largest, e0 * (1.0 + 1e-3));
  EXPECT_LT(end, e0);
  EXPECT_LT(bond, 1.05);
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

// The coarse plane-strain plate (4 across H, V_f = 0.001, to t = 0.3, about one period): its period
// lies within the bounds above, T(L - dx) ... T(L + dx) with the ghost clamp (the default) and
// T(L - dx) ... T(L + r_c) with the clamp at rest, and the ghost clamp is the closer to theory.
TEST(PlateSceneIntegration, GhostClampBringsTheCoarsePlatePeriodCloseToPlaneStrain) {
  std::map<int, double> period;
  for (int ghosts : {0, 1}) {
    const ParameterValues params{{"n_thickness", 4}, {"vf", 0.001}, {"clamp_ghosts", double(ghosts)}};
    const auto s = std::get<SimulationSetup<2>>(buildSetup(plateSpec(2, params)));
    const ParameterValues resolved = resolveParameters(findScene("plate").info.parameters, params, "p");
    const double T0 = platePeriodPlaneStrain(resolved);
    const double reach = ghosts ? s.dx : s.kernel.kappa * std::sqrt(2.0) * s.kernel.h;
    const PeriodBounds T = periodBounds(resolved, s.dx, reach);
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
    period[ghosts] = periodFromZeroCrossings(t, y);
    std::printf("coarse plate, clamp_ghosts %d: period %.5f s, bounds %.5f..%.5f s (thin plate %.5f s)\n", ghosts,
                period[ghosts], T.lo, T.hi, T0);
    EXPECT_GT(period[ghosts], T.lo) << "clamp_ghosts " << ghosts;
    EXPECT_LT(period[ghosts], T.hi) << "clamp_ghosts " << ghosts;
    EXPECT_LT(bond, 1.05) << "clamp_ghosts " << ghosts;
  }
  const ParameterValues p = resolveParameters(findScene("plate").info.parameters, {}, "p");
  const double theory = timoshenkoPeriod(p, p.at("length"));
  EXPECT_LT(std::abs(period[1] - theory), std::abs(period[0] - theory));
}

}  // namespace
}  // namespace gsph
