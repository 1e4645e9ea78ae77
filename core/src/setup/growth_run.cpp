// The perturbed_lattice setup of a growth-rate run (see setup/growth_run.hpp).
#include "gsph/setup/growth_run.hpp"

#include "gsph/setup/setup.hpp"

namespace gsph {

RunSpec growthLatticeSpec(const GrowthRunSpec& g) {
  const StabilityMethod& m = checkGrowthRunSpec(g);
  RunSpec spec;
  spec.scene = "perturbed_lattice";
  spec.dimension = g.dimension;
  spec.sceneParameters = {{"n", g.n}, {"p0", g.sign * g.p0}, {"displacement", g.displacement}, {"eta", g.eta},
                          {"seed", static_cast<double>(g.seed)}};
  spec.method = m.method;
  spec.interpolation = m.interpolation;
  spec.interfacePressure = InterfacePressure::Mean;
  spec.kappa = g.kappa;
  spec.cfl = g.cfl;
  spec.tEnd = g.tMax;
  spec.allowUnstable = true;  // unstable cells are run on purpose
  return spec;
}

AnySetup growthLattice(const GrowthRunSpec& g) {
  AnySetup setup = buildSetup(growthLatticeSpec(g));
  // The godunov_paper row: auto with the seed's sign rule instead of the table's.
  if (checkGrowthRunSpec(g).rule == StabilityMethod::Rule::Paper)
    std::visit([]<int D>(SimulationSetup<D>& s) {
      s.scheme.interpolation = interpolationRule(InterpolationChoice::Auto, paperSignRule(D));
    }, setup);
  return setup;
}

}  // namespace gsph
