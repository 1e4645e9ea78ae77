// Scenes: named initial conditions, each declaring its dimensions and parameters; one table
// lists them (scene_table.cpp). A scene builds a SimulationSetup for the requested dimension;
// validating a spec and completing its setup is the setup module's (setup/setup.hpp).
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "gsph/any_setup.hpp"
#include "gsph/parameters.hpp"
#include "gsph/run_spec.hpp"

namespace gsph {

struct SceneInfo {
  std::string_view name;
  std::string_view doc;
  std::vector<int> dimensions;  // allowed; the first is the default
  std::vector<ParameterInfo> parameters;
  double defaultTEnd;
  // Kernel truncation used when the spec leaves kappa at 0. 3 (docs/equations.md §1) except where the
  // scene's accuracy needs more: on an h = dx lattice the cut-off 3h lies on a lattice shell, and
  // neighbours crossing it make the kernel sums of rho, grad rho and grad grad rho jump by
  // m W(3h) times (1, 6/h, 34/h^2) (W' = -2r/h^2 W, W'' = (4r^2/h^4 - 2/h^2) W at r = 3h): for
  // grad grad rho that is far above the signal of a 1e-3 sound wave, which the quintic
  // interpolation then follows (scene test SoundWaveKappa).
  double defaultKappa = 3.0;
  // C_cfl used when the spec leaves cfl at 0 (§8).
  double defaultCfl = 0.3;
  // Per entry of dimensions (or empty): what the scene models in that dimension, where its
  // dimensions differ in more than the number of axes.
  std::vector<std::string_view> dimensionDocs{};
};

struct SceneEntry {
  SceneInfo info;
  // Number of particles the scene would create (for limits, without building); spec with the
  // scene's defaults filled in (withSceneDefaults).
  std::function<std::size_t(const RunSpec&, const ParameterValues&, int dimension)> particleCount;
  // Builds the setup; parameters are already validated against info.parameters.
  std::function<AnySetup(const RunSpec&, const ParameterValues&, int dimension)> build;
};

const std::vector<SceneEntry>& sceneTable();
const SceneEntry& findScene(std::string_view name);  // throws InvalidArgument("scene", ...)

// Scene helpers shared by the scene files.
template <int D>
SchemeOptions schemeFromSpec(const RunSpec& spec, double dx);
// Why a solid's grid-scale shear damping alpha_s (SchemeOptions::shearDamping) cannot run, or ""
// if it can: the explicit limit alpha_s C_cfl c_T / c_L <= 2.2, and for Godunov SPH a
// surface-corrected velocity gradient (gradientCorrection > 0). Shared by plate and initial_conditions.
std::string shearDampingProblem(const SchemeOptions& scheme, GradientCorrection gradientCorrection, double cfl,
                                const ElasticMaterial& material);
// SPH density sum at a site of the unperturbed periodic lattice of spacing dx, mass m.
double latticeDensity(int dimension, double dx, double mass, double h, double kappa);

}  // namespace gsph
