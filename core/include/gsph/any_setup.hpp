// A simulation setup of run-time dimension: what a scene builds (scenes/), the setup module
// validates and completes (setup/), and an Engine runs (engine.hpp).
#pragma once
#include <variant>

#include "gsph/simulation.hpp"

namespace gsph {

using AnySetup = std::variant<SimulationSetup<1>, SimulationSetup<2>, SimulationSetup<3>>;

inline int dimensionOf(const AnySetup& setup) { return static_cast<int>(setup.index()) + 1; }

}  // namespace gsph
