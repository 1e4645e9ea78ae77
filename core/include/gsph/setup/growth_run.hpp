// The perturbed_lattice setup of a growth-rate run (analysis/growth_rate.hpp) and the
// measurement on it: the analysis gets the lattice from here instead of building scenes by name.
#pragma once
#include "gsph/analysis/growth_rate.hpp"
#include "gsph/run_spec.hpp"

namespace gsph {

// The spec of the perturbed_lattice run that g describes (allow_unstable: unstable cells are run
// on purpose).
RunSpec growthLatticeSpec(const GrowthRunSpec& g);
AnySetup growthLattice(const GrowthRunSpec& g);
inline GrowthMeasurement measureGrowth(const GrowthRunSpec& g) { return measureGrowth(g, growthLattice(g)); }

}  // namespace gsph
