// Cantilever plate vibration (docs/equations.md §9; seed §4.2; Gray, Monaghan & Swift 2001 §6.2).
// A plate of length L along x and thickness H along the last axis (y in 2-D, z in 3-D) is clamped
// over a root region x in [-clamp, 0) of fixed particles and started with the first bending
// mode's velocity profile v(x) = V_f c0 F(x) / F(L), c0 = sqrt(K / rho0) the bulk sound speed,
// k = 1.875 / L, F(x) = (cos kL + cosh kL)(cosh kx - cos kx) + (sin kL - sinh kL)(sinh kx - sin kx).
// Layouts: 3-D periodic strip along y (default; plane strain), 3-D plate of finite width with
// free sides, 2-D plane strain. Particles on a cubic lattice, Delta x = H / (particles across H).
// The clamp layers within reach are, for the free particles' velocity gradients, ghosts of the
// velocity field mirrored across the clamp face (clamp_ghosts = on, elastic/clamp_ghosts.hpp).
#include <cmath>

#include "gsph/elastic/material.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "gsph/scenes/solid_options.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph {

namespace {
const std::vector<ParameterInfo>& plateParameters() {
  static const std::vector<ParameterInfo> p = {
      {"length", 0.2, 1e-6, 1e6, "m", "plate length L (free part, beyond the clamp)"},
      {"thickness", 0.02, 1e-7, 1e6, "m", "plate thickness H"},
      {"clamp", 0.05, 0.0, 1e6, "m", "depth of the clamped root region (fixed particles)"},
      {"n_thickness", 10, 2, 200, "", "particles across the thickness (Delta x = H / n)", true},
      {"rho0", 1000, 1e-6, 1e9, "kg/m^3", "reference density rho0"},
      {"youngs_modulus", 2e6, 1e-6, 1e15, "Pa", "Young's modulus E"},
      {"poisson_ratio", 0.3975, -0.99, 0.49, "", "Poisson ratio nu"},
      {"vf", 0.05, 0.0, 10.0, "", "tip velocity V_f in units of c0 = sqrt(K / rho0)"},
      {"eta", 1.0, 0.5, 4.0, "Delta x", "smoothing length h / Delta x"},
      {"free_sides", 0, 0, 1, "", "3-D only. 0: periodic strip along y, 1: finite width with free sides", true},
      {"width", 0.0, 0.0, 1e6, "m",
       "3-D only. Width along y; 0: the narrowest periodic strip the cut-off allows (free_sides = 0) or L (free_sides = 1)"},
      {"continuity_density", 1, 0, 1, "", "1: rho by the continuity equation from rho0 (§5), 0: by summation", true},
      gradientCorrectionOption().parameter(),  // scenes/solid_options.hpp
      shearDampingOption().parameter(),
      clampGhostsOption().parameter(),
      {"artificial_stress_eps", 0.3, 0.0, 10.0, "", "epsilon of the tensor artificial stress (method standard_as)"},
  };
  return p;
}

struct PlateGeometry {
  double dx;
  int nLength, nClamp, nThick, nWidth;  // nWidth = 1 in 2-D
  bool periodicWidth;
};

PlateGeometry plateGeometry(const ParameterValues& p, int D, double kappa) {
  PlateGeometry g;
  g.nThick = static_cast<int>(p.at("n_thickness"));
  g.dx = p.at("thickness") / g.nThick;
  g.nLength = static_cast<int>(std::lround(p.at("length") / g.dx));
  g.nClamp = static_cast<int>(std::lround(p.at("clamp") / g.dx));
  g.nWidth = 1;
  g.periodicWidth = false;
  if (g.nLength < 1) throw InvalidArgument("scene_parameters.length", "plate shorter than one particle spacing H / n");
  if (D == 3) {
    g.periodicWidth = p.at("free_sides") == 0;
    double w = p.at("width");
    if (g.periodicWidth) {
      // The periodic axis must hold twice the Godunov cut-off kappa sqrt(2) h (minimum image), the
      // widest of the schemes, whichever runs.
      const int minimum =
          static_cast<int>(std::ceil(2.0 * cutoffRadius(CutoffRule::KappaSqrt2H, p.at("eta"), kappa) - 1e-9));
      g.nWidth = w > 0 ? static_cast<int>(std::lround(w / g.dx)) : minimum;
      if (g.nWidth < minimum)
        throw InvalidArgument("scene_parameters.width", "periodic strip of " + std::to_string(g.nWidth) +
                                                            " particles is narrower than twice the cut-off (" +
                                                            std::to_string(minimum) + " particles)");
    } else {
      if (w == 0) w = p.at("length");
      g.nWidth = std::max(1, static_cast<int>(std::lround(w / g.dx)));
    }
  }
  return g;
}

template <int D>
SimulationSetup<D> buildPlate(const RunSpec& spec, const ParameterValues& p) {
  const PlateGeometry g = plateGeometry(p, D, spec.kappa);
  ElasticMaterial mat{p.at("rho0"), p.at("youngs_modulus"), p.at("poisson_ratio")};
  validateMaterial(mat, "scene_parameters");
  SimulationSetup<D> s;
  const double dx = g.dx, L = g.nLength * dx, H = g.nThick * dx;
  s.kernel = {p.at("eta") * dx, spec.kappa};
  s.eos = {mat.bulkSoundSpeed(), mat.rho0};  // P = K (rho / rho0 - 1)
  s.material = mat;
  s.signalSpeed = mat.longitudinalSpeed();  // §8: the time step follows the longitudinal speed
  const int thick = D - 1;
  // Box: open along x and the thickness; along y (3-D) periodic for the strip.
  s.box.lower[0] = -g.nClamp * dx;
  s.box.length[0] = (g.nClamp + g.nLength) * dx;
  s.box.lower[thick] = -0.5 * H;
  s.box.length[thick] = H;
  if constexpr (D == 3) {
    s.box.lower[1] = 0.0;
    s.box.length[1] = g.nWidth * dx;
    s.box.periodic[1] = g.periodicWidth;
  }
  // First bending mode (Gray et al. 2001 eq. 36).
  const double k = 1.875 / L, c0 = mat.bulkSoundSpeed(), vf = p.at("vf");
  auto F = [k, L](double x) {
    return (std::cos(k * L) + std::cosh(k * L)) * (std::cosh(k * x) - std::cos(k * x)) +
           (std::sin(k * L) - std::sinh(k * L)) * (std::sinh(k * x) - std::sin(k * x));
  };
  const double FL = F(L);
  const double m = mat.rho0 * std::pow(dx, D);
  const bool continuity = p.at("continuity_density") != 0;
  std::int64_t id = 0;
  for (int a = -g.nClamp; a < g.nLength; ++a)
    for (int w = 0; w < g.nWidth; ++w)
      for (int c = 0; c < g.nThick; ++c) {
        Vec<D> x = Vec<D>::Zero();
        x[0] = (a + 0.5) * dx;
        x[thick] = (c + 0.5) * dx - 0.5 * H;
        if constexpr (D == 3) x[1] = (w + 0.5) * dx;
        Vec<D> v = Vec<D>::Zero();
        if (a >= 0) v[thick] = vf * c0 * F(x[0]) / FL;
        s.particles.x.push_back(x);
        s.particles.v.push_back(v);
        s.particles.m.push_back(m);
        s.particles.id.push_back(id++);
        s.particles.fixed.push_back(a < 0 ? 1 : 0);
        s.particles.S.push_back(Mat<D>::Zero());
        if (continuity) s.particles.rhoEvolved.push_back(mat.rho0);
      }
  s.scheme = schemeFromSpec<D>(spec, dx);
  s.scheme.artificialStressEpsilon = p.at("artificial_stress_eps");
  s.scheme.shearDamping = p.at("shear_damping");
  s.velocityGradientCorrection = toGradientCorrection(p.at("gradient_correction"));
  if (const std::string why = shearDampingProblem(s.scheme, s.velocityGradientCorrection, spec.cfl, mat); !why.empty())
    throw InvalidArgument("scene_parameters.shear_damping", why);
  const ClampGhostMode clampGhosts = toClampGhostMode(p.at("clamp_ghosts"));
  if (clampGhosts == ClampGhostMode::On ||
      (clampGhosts == ClampGhostMode::Auto && s.scheme.method == Method::GodunovSPH)) {
    if (!isCorrected(s.velocityGradientCorrection))
      throw InvalidArgument("scene_parameters.clamp_ghosts",
                            "must be off (0) with gradient_correction = plain (0) (the default auto (-1) means on for "
                            "Godunov SPH; the ghosts need a corrected gradient, gradient_correction 1-4)");
    // Ghosts in the clamp layers within reach of the free part (the Godunov cut-off kappa sqrt2 h
    // plus one spacing); layer a < 0 mirrors layer -a - 1, whose particles start at the mirror points.
    // Particle (a, w, c) has index ((a + nClamp) nWidth + w) nThick + c.
    auto index = [&g](int a, int w, int c) {
      return static_cast<std::uint32_t>((static_cast<std::int64_t>(a + g.nClamp) * g.nWidth + w) * g.nThick + c);
    };
    const double reach = cutoffRadius(CutoffRule::KappaSqrt2H, s.kernel.h, spec.kappa) + dx;
    for (int a = -g.nClamp; a < 0; ++a) {
      if (-a - 1 >= g.nLength || (-a - 0.5) * dx > reach) continue;
      for (int w = 0; w < g.nWidth; ++w)
        for (int c = 0; c < g.nThick; ++c) {
          const std::uint32_t ghost = index(a, w, c), anchor = index(-a - 1, w, c);
          s.clampGhosts.ghost.push_back(ghost);
          s.clampGhosts.anchor.push_back(anchor);
          s.clampGhosts.mirrorPoint.push_back(s.particles.x[anchor]);
        }
    }
  }
  s.dx = dx;
  s.cfl = spec.cfl;
  return s;
}
}  // namespace

double platePeriodPlaneStrain(const ParameterValues& p) {
  const double E = p.at("youngs_modulus"), nu = p.at("poisson_ratio"), rho0 = p.at("rho0");
  const double H = p.at("thickness"), k = 1.875 / p.at("length");
  const double omega2 = E * H * H * k * k * k * k / (12.0 * rho0 * (1.0 - nu * nu));  // docs/equations.md §9
  return 2.0 * M_PI / std::sqrt(omega2);
}

SceneEntry plateScene() {
  SceneEntry e;
  e.info = {"plate",
            "cantilever elastic plate started in its first bending mode (seed §4.2)",
            {2, 3},
            plateParameters(),
            0.6};
  // Stoermer-Verlet with the Riemann P* is stable on this plate up to C_cfl between 0.7 and 0.8
  // (2-D, 6 across H, G = 3: 0.7 runs a period with the period unchanged to 1e-5, 0.8 fails
  // within 30 steps); 0.5 keeps a margin of 1.4 and every method of the study runs a period at it.
  e.info.defaultCfl = 0.5;
  // docs/speed_accuracy.md: the periodic strip's period errors equal the 2-D plate's at the same n,
  // at 63-94 times the CPU time.
  e.info.dimensionDocs = {
      "plane strain along x (length) and z (thickness); the default: the 3-D strip's periods at 1/60 to "
      "1/90 of its CPU time",
      "adds the width direction y: a periodic strip (free_sides = 0; plane strain again, 9 particles wide at "
      "kappa = 3) or a finite width with free sides (free_sides = 1, width), where the plate also contracts "
      "sideways (Poisson) and can twist"};
  e.particleCount = [](const RunSpec& spec, const ParameterValues& p, int d) {
    const PlateGeometry g = plateGeometry(p, d, spec.kappa);
    return static_cast<std::size_t>(g.nClamp + g.nLength) * g.nThick * g.nWidth;
  };
  e.build = [](const RunSpec& spec, const ParameterValues& p, int d) -> AnySetup {
    if (d == 2) return buildPlate<2>(spec, p);
    return buildPlate<3>(spec, p);
  };
  return e;
}

}  // namespace gsph
