// Periodic square/cubic lattice with tiny random displacements, under background pressure P0:
// the configuration of the linear stability analysis (docs/equations.md §6), run as a simulation.
#include <cmath>
#include <random>

#include "gsph/scenes/scenes.hpp"

namespace gsph {

namespace {
const std::vector<ParameterInfo>& latticeParameters() {
  static const std::vector<ParameterInfo> p = {
      {"n", 16, 4, 1000, "", "particles per axis", true},
      {"p0", -0.5, -0.95, 10, "rho Cs^2", "background pressure P0 (sets rho0_eos)"},
      {"displacement", 1e-6, 0, 0.1, "Delta x", "random displacement amplitude"},
      {"eta", 1.0, 0.5, 4.0, "Delta x", "smoothing length h / Delta x"},
      {"cs", 1.0, 1e-6, 1e6, "length/time", "sound speed Cs"},
      {"seed", 1, 0, 4294967295.0, "", "random seed", true},
  };
  return p;
}

template <int D>
SimulationSetup<D> buildLattice(const RunSpec& spec, const ParameterValues& p) {
  SimulationSetup<D> s;
  const int n = static_cast<int>(p.at("n"));
  const double dx = 1.0, m = std::pow(dx, D);
  s.kernel = {p.at("eta") * dx, spec.kappa};
  for (int k = 0; k < D; ++k) {
    s.box.lower[k] = 0;
    s.box.length[k] = n * dx;
    s.box.periodic[k] = true;
  }
  const double rhoBar = latticeDensity(D, dx, m, s.kernel.h, s.kernel.kappa);
  s.eos = {p.at("cs"), rhoBar - p.at("p0") * rhoBar};
  std::mt19937_64 rng(static_cast<std::uint64_t>(p.at("seed")));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) total *= n;
  for (std::size_t q = 0; q < total; ++q) {
    Vec<D> x;
    std::size_t r = q;
    for (int k = 0; k < D; ++k) {
      x[k] = (static_cast<double>(r % n) + 0.5) * dx;
      r /= n;
    }
    for (int k = 0; k < D; ++k) x[k] += p.at("displacement") * dx * u(rng);
    s.particles.x.push_back(x);
    s.particles.v.push_back(Vec<D>::Zero());
    s.particles.m.push_back(m);
    s.particles.id.push_back(static_cast<std::int64_t>(q));
  }
  s.scheme = schemeFromSpec<D>(spec, dx);
  s.dx = dx;
  s.cfl = spec.cfl;
  return s;
}
}  // namespace

SceneEntry perturbedLatticeScene() {
  SceneEntry e;
  e.info = {"perturbed_lattice", "periodic lattice with tiny random displacements (stability checks, §6)",
            {3, 1, 2}, latticeParameters(), 100.0};
  e.particleCount = [](const RunSpec&, const ParameterValues& p, int d) {
    return static_cast<std::size_t>(std::pow(p.at("n"), d));
  };
  e.build = [](const RunSpec& spec, const ParameterValues& p, int d) -> AnySetup {
    if (d == 1) return buildLattice<1>(spec, p);
    if (d == 2) return buildLattice<2>(spec, p);
    return buildLattice<3>(spec, p);
  };
  return e;
}

}  // namespace gsph
