// The spec -> setup factory, above scenes/ and analysis/: looks the scene up, validates every field
// of the spec (naming the field and its range), lets the scene build its particles and completes
// the setup with what needs more than the scene (the sign rule of `auto` from the stability
// table). The service builds each job's setup once, at submission, and runs that setup.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "gsph/any_setup.hpp"
#include "gsph/run_spec.hpp"

namespace gsph {

// The spec with the scene's defaults filled in (kappa = 0 -> SceneInfo::defaultKappa,
// cfl = 0 -> SceneInfo::defaultCfl).
RunSpec withSceneDefaults(const RunSpec& spec);
// Validates every field of the spec (naming field and range) and builds the setup.
AnySetup buildSetup(const RunSpec& spec);
// Particle count the spec would create, after validation of the scene fields (0 where the scene
// knows it only once built: initial_conditions).
std::size_t particleCount(const RunSpec& spec);

// The scene parameters of the spec with the scene's defaults filled in, in the scene's order.
struct ResolvedParameter {
  std::string name;
  double value = 0;
  std::string unit;
};
std::vector<ResolvedParameter> resolvedSceneParameters(const RunSpec& spec);

}  // namespace gsph
