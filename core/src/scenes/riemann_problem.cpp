// 1-D Riemann problem (shock tube, collision) in a periodic box of length 1 (docs/equations.md
// (9.5)): the left state on [0, 1/2), the right state on [1/2, 1). Periodicity puts a second
// discontinuity at the ends, the reversed problem (right state | left state); both are solved
// exactly (riemann/exact_solution.hpp) until the waves of one reach those of the other.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "gsph/errors.hpp"
#include "gsph/riemann/exact_solution.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {

namespace {
// Equal masses (spacing 1/rho) or equal spacing (masses rho dx).
constexpr double kEqualMasses = 0, kEqualSpacing = 1;
// Fewest particles on either half: the halves hold the two discontinuities apart.
constexpr int kMinimumPerSide = 8;

const std::vector<ParameterInfo>& riemannProblemParameters() {
  static const std::vector<ParameterInfo> p = {
      {"rho_l", 2.0, 0.01, 100, "rho0", "density of the left state (x < 1/2)"},
      {"u_l", 0.0, -10, 10, "Cs", "velocity of the left state"},
      {"rho_r", 1.0, 0.01, 100, "rho0", "density of the right state (x > 1/2)"},
      {"u_r", 0.0, -10, 10, "Cs", "velocity of the right state"},
      {"p0", 1.0, -10, 10, "rho0 Cs^2",
       "pressure at rho = rho0 (sets rho0_eos = (1 - p0) rho0; 1: P = Cs^2 rho, never in tension)"},
      {"n", 400, 2 * kMinimumPerSide, 1e7, "", "number of particles in the box (both halves)", true},
      {"spacing", kEqualMasses, kEqualMasses, kEqualSpacing, "",
       "0: equal masses, spacing matched to each density; 1: equal spacing, masses rho dx", true},
      {"eta", 1.0, 0.5, 4.0, "Delta x",
       "smoothing length h over the largest spacing of the solution, m / rho_min (rho_min the lowest of the states and "
       "the middle states)"},
      {"cs", 1.0, 1e-6, 1e6, "length/time", "sound speed Cs"},
      {"noise", 0.0, 0, 0.1, "Delta x", "random position noise, uniform in +-noise times the local spacing"},
      {"seed", 1, 0, 4294967295.0, "", "random seed of the noise", true},
      {"velocity_width", 0.0, 0.0, 100.0, "Delta x",
       "width w of a tanh profile of the velocity across both discontinuities (0: a sharp jump; the densities stay sharp)"},
  };
  return p;
}


// Particles of each half: equal masses give n_K proportional to rho_K.
struct HalfCounts {
  int left, right;
};
HalfCounts halfCounts(const ParameterValues& p) {
  const int n = static_cast<int>(p.at("n"));
  if (p.at("spacing") == kEqualSpacing) {
    if (n % 2 != 0) throw InvalidArgument("scene_parameters.n", "must be even with spacing = 1 (equal halves)");
    return {n / 2, n / 2};
  }
  const double rl = p.at("rho_l"), rr = p.at("rho_r");
  const int left = static_cast<int>(std::lround(n * rl / (rl + rr)));
  const HalfCounts h{left, n - left};
  if (std::min(h.left, h.right) < kMinimumPerSide)
    throw InvalidArgument("scene_parameters.n",
                          "gives " + std::to_string(std::min(h.left, h.right)) + " particles on the lighter half; at least " +
                              std::to_string(kMinimumPerSide) + " needed: n >= " +
                              std::to_string(static_cast<int>(std::ceil(kMinimumPerSide * (rl + rr) / std::min(rl, rr)))));
  return h;
}
}  // namespace

RiemannBoxSolution riemannProblemSolution(const ParameterValues& p) {
  const double c = p.at("cs");
  const RiemannState L{p.at("rho_l"), p.at("u_l") * c}, R{p.at("rho_r"), p.at("u_r") * c};
  return {solveRiemannWaves({L, R, c, 0.5}), solveRiemannWaves({R, L, c, 1.0})};
}

double RiemannBoxSolution::cleanTime() const {
  // The centre's right head meets the ends' left head at 1/2 + a t = 1 + b t, the centre's left
  // head the ends' right head at 1/2 + a t = b t. Both gaps close at more than 2 Cs (a shock
  // outruns the characteristic of its upstream state), so t < 1/(4 Cs).
  const double tRight = 0.5 / (centre.rightHead - ends.leftHead);
  const double tLeft = 0.5 / (ends.rightHead - centre.leftHead);
  return std::min(tRight, tLeft);
}

RiemannState RiemannBoxSolution::at(double x, double t) const {
  x -= std::floor(x);  // periodic: [0, 1)
  if (!(t > 0.0)) return x < 0.5 ? centre.problem.left : centre.problem.right;
  // Each half: the centre's waves as far as they reach, the ends' beyond (exact for t <=
  // cleanTime(), when the two patterns are still apart).
  const double xi = (x - 0.5) / t;
  if (x >= 0.5) return xi < centre.rightHead ? sampleRiemannWaves(centre, xi) : sampleRiemannWaves(ends, (x - 1.0) / t);
  return xi >= centre.leftHead ? sampleRiemannWaves(centre, xi) : sampleRiemannWaves(ends, x / t);
}

double riemannProblemCleanTime(const ParameterValues& p) { return riemannProblemSolution(p).cleanTime(); }

RiemannState riemannProblemExactState(const ParameterValues& p, double x, double t) {
  return riemannProblemSolution(p).at(x, t);
}

SceneEntry riemannProblemScene() {
  SceneEntry e;
  // t_end 0.15: below the clean time of the default shock tube (0.21 Cs^-1; docs/equations.md (9.5)).
  e.info = {"riemann_problem", "1-D Riemann problem (shock tube, collision) in a periodic box, with its exact solution",
            {1}, riemannProblemParameters(), 0.15};
  // kappa = 5 as for the sound wave (SceneInfo::defaultKappa): at kappa = 3 the cut-off 3h lies on
  // a lattice shell of both halves (h = dx on the coarser, 2 dx on the denser of a 2:1 tube), and
  // round-off decides whether those neighbours count, which made rho on a uniform half vary by
  // 1.4e-4 and broke the mirror symmetry of a collision at that level from the first step.
  e.info.defaultKappa = 5.0;
  e.particleCount = [](const RunSpec&, const ParameterValues& p, int) { return static_cast<std::size_t>(p.at("n")); };
  e.build = [](const RunSpec& spec, const ParameterValues& p, int) -> AnySetup {
    const HalfCounts n = halfCounts(p);
    const RiemannBoxSolution problems = riemannProblemSolution(p);  // validates the states (rho* a finite double)
    SimulationSetup<1> s;
    const double dxL = 0.5 / n.left, dxR = 0.5 / n.right;
    // The engine's h is one for all particles, and where particles spread beyond ~h apart the SPH
    // sum falls to the self term m W(0) instead of rho (a collision's reversed problem, two
    // rarefactions to rho* = e^-1, read 0.57 at h = the initial spacing). So h is set from the
    // largest spacing the exact solution reaches: that of the heaviest particle at the lowest
    // density of the states, rho_min; on a 2:1 shock tube that is the lighter half's spacing.
    const RiemannState& L = problems.centre.problem.left;
    const RiemannState& R = problems.centre.problem.right;
    const double rhoMin = std::min({L.rho, R.rho, problems.centre.rhoStar, problems.ends.rhoStar});
    const double dx = std::max(L.rho * dxL, R.rho * dxR) / rhoMin;
    s.kernel = {p.at("eta") * dx, spec.kappa};
    s.box.lower[0] = 0;
    s.box.length[0] = 1.0;
    s.box.periodic[0] = true;
    const double p0 = p.at("p0");
    s.eos = {p.at("cs"), 1.0 - p0};  // P = Cs^2 (rho - (1 - p0)): P(rho0 = 1) = p0 Cs^2
    // Position noise (0 by default: no draw, the lattice exactly) seeds short-wavelength modes,
    // as in the sound wave (9.1).
    const double noise = p.at("noise");
    std::mt19937_64 rng(static_cast<std::uint64_t>(p.at("seed")));
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    // Masses from the SPH sum of a uniform lattice, so that each half's density is its state's
    // exactly away from the discontinuities.
    // Velocity across the jumps at 1/2 and at the ends: the right state's weight
    // sigma((x - 1/2)/w) - sigma((x - 1)/w) + 1 - sigma(x/w), sigma(z) = (1 + tanh z)/2.
    const double width = p.at("velocity_width") * dx;
    auto velocityAt = [&](double x, const RiemannState& state) {
      if (width == 0.0) return state.u;
      auto sigma = [&](double z) { return 0.5 * (1.0 + std::tanh(z / width)); };
      const double right = sigma(x - 0.5) - sigma(x - 1.0) + 1.0 - sigma(x);
      return L.u + (R.u - L.u) * right;
    };
    auto addHalf = [&](int count, double x0, double spacing, const RiemannState& state) {
      const double m = state.rho / latticeDensity(1, spacing, 1.0, s.kernel.h, s.kernel.kappa);
      for (int i = 0; i < count; ++i) {
        const double jitter = noise > 0.0 ? noise * spacing * unit(rng) : 0.0;
        s.particles.x.push_back(Vec<1>(x0 + (i + 0.5) * spacing + jitter));
        s.particles.v.push_back(Vec<1>(velocityAt(s.particles.x.back()[0], state)));
        s.particles.m.push_back(m);
        s.particles.id.push_back(static_cast<std::int64_t>(s.particles.id.size()));
      }
    };
    addHalf(n.left, 0.0, dxL, L);
    addHalf(n.right, 0.5, dxR, R);
    s.scheme = schemeFromSpec<1>(spec, dx);
    s.dx = dx;
    s.cfl = spec.cfl;
    return s;
  };
  return e;
}

}  // namespace gsph
