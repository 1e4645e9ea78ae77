// Sound wave in a 1-D periodic box of length 1 under background pressure P0 (docs/equations.md §9;
// seed §4.1). A travelling (or standing) wave of relative amplitude A and wavelength = box,
// plus random position noise of `noise` Delta x to seed short-wavelength modes.
#include <cmath>
#include <random>

#include "gsph/scenes/scenes.hpp"

namespace gsph {

namespace {
const std::vector<ParameterInfo>& soundWaveParameters() {
  static const std::vector<ParameterInfo> p = {
      {"n", 100, 16, 1e7, "", "number of particles", true},
      {"amplitude", 1e-3, 0, 0.1, "", "relative density amplitude of the wave"},
      {"p0", -0.5, -0.95, 10, "rho Cs^2", "background pressure P0 (sets rho0_eos)"},
      {"noise", 1e-6, 0, 0.1, "Delta x", "random position noise"},
      {"eta", 1.0, 0.5, 4.0, "Delta x", "smoothing length h / Delta x"},
      {"cs", 1.0, 1e-6, 1e6, "length/time", "sound speed Cs"},
      {"standing", 0, 0, 1, "", "1: standing wave (v = 0), 0: travelling to +x", true},
      {"seed", 1, 0, 4294967295.0, "", "random seed of the noise", true},
  };
  return p;
}
}  // namespace

double soundWaveRelativeDensity(const ParameterValues& p, double x, double t) {
  const double k = 2.0 * M_PI, A = p.at("amplitude"), c = p.at("cs");
  if (p.at("standing") != 0) return A * std::cos(k * x) * std::cos(k * c * t);
  return A * std::cos(k * (x - c * t));
}

SceneEntry soundWaveScene() {
  SceneEntry e;
  e.info = {"sound_wave", "1-D periodic sound wave under background pressure P0 (seed §4.1)", {1},
            soundWaveParameters(), 10.0};
  e.info.defaultKappa = 5.0;  // see SceneInfo::defaultKappa: kappa = 3 puts the cut-off on a lattice shell
  e.particleCount = [](const RunSpec&, const ParameterValues& p, int) { return static_cast<std::size_t>(p.at("n")); };
  e.build = [](const RunSpec& spec, const ParameterValues& p, int) -> AnySetup {
    SimulationSetup<1> s;
    const int N = static_cast<int>(p.at("n"));
    const double L = 1.0, dx = L / N, m = dx * 1.0;  // lattice density 1
    const double A = p.at("amplitude"), c = p.at("cs"), k = 2.0 * M_PI / L;
    s.kernel = {p.at("eta") * dx, spec.kappa};
    s.box.lower[0] = 0;
    s.box.length[0] = L;
    s.box.periodic[0] = true;
    // rho0_eos from the SPH lattice density so that P0 is exact on the unperturbed lattice.
    const double rhoBar = latticeDensity(1, dx, m, s.kernel.h, s.kernel.kappa);
    s.eos = {c, rhoBar - p.at("p0") * rhoBar};  // P0 = p0 rho_bar Cs^2 (Cs^2 factored out)
    std::mt19937_64 rng(static_cast<std::uint64_t>(p.at("seed")));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < N; ++i) {
      const double x0 = (i + 0.5) * dx;
      // Displacement xi = -(A/k) sin(k x0) gives delta rho / rho = A cos(k x0).
      double x = x0 - A / k * std::sin(k * x0) + p.at("noise") * dx * u(rng);
      const double v = p.at("standing") != 0 ? 0.0 : c * A * std::cos(k * x0);
      s.particles.x.push_back(Vec<1>(x));
      s.particles.v.push_back(Vec<1>(v));
      s.particles.m.push_back(m);
      s.particles.id.push_back(i);
    }
    s.scheme = schemeFromSpec<1>(spec, dx);
    s.dx = dx;
    s.cfl = spec.cfl;
    return s;
  };
  return e;
}

}  // namespace gsph
