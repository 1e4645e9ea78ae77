// The spec -> setup factory (see setup/setup.hpp).
#include "gsph/setup/setup.hpp"

#include <cmath>
#include <string>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/setup/solid_scheme.hpp"

namespace gsph {

namespace {
int resolveDimension(const SceneEntry& scene, int requested) {
  if (requested == 0) return scene.info.dimensions.front();
  for (int d : scene.info.dimensions)
    if (d == requested) return d;
  std::string allowed;
  for (int d : scene.info.dimensions) allowed += (allowed.empty() ? "" : ", ") + std::to_string(d);
  throw InvalidArgument("dimension", "scene " + std::string(scene.info.name) + " runs in dimension " + allowed +
                                         ", got " + std::to_string(requested));
}

void checkNumerics(const RunSpec& spec) {
  checkRange("kappa", spec.kappa, NumericLimits::kappaMin, NumericLimits::kappaMax);
  checkRange("cfl", spec.cfl, NumericLimits::cflMin, NumericLimits::cflMax);
  checkRange("t_end", spec.tEnd, NumericLimits::tEndMin, NumericLimits::tEndMax);
  checkRange("output_interval", spec.outputInterval, 0.0, NumericLimits::tEndMax);
  checkHealthThresholds(spec.healthThresholds);
}

// Periodic axes must hold at least twice the cut-off (minimum-image convention).
template <int D>
void checkBox(const SimulationSetup<D>& s) {
  const double rc = ForceEvaluator<D>(s.box, s.kernel, s.eos, s.scheme).cutoff();
  for (int k = 0; k < D; ++k) {
    if (s.box.periodic[k] && s.box.length[k] < 2.0 * rc) {
      throw InvalidArgument("scene", "periodic box length " + std::to_string(s.box.length[k]) + " along axis " +
                                         std::to_string(k) + " is below twice the cut-off " + std::to_string(2 * rc) +
                                         "; use more particles or a smaller kappa");
    }
  }
  if (!(s.kernel.h > 0)) throw InvalidArgument("h", "smoothing length must be > 0");
  if (!(s.eos.Cs > 0)) throw InvalidArgument("cs", "sound speed must be > 0");
}

// The interpolation rule of the run (docs/equations.md §3): a fixed choice as it is; auto the sign
// rule from the stability table for the run's dimension, h/dx and kappa (analysis/stability_table.hpp,
// §6), computed once per process for each such triple. A run for which some pressure sign has no
// acceptable interpolation is refused, unless allow_unstable (then that sign keeps the paper's choice).
template <int D>
InterpolationRule resolveInterpolationRule(const SimulationSetup<D>& s, const RunSpec& spec) {
  SignRule rule = paperSignRule(D);
  if (s.scheme.method != Method::GodunovSPH || spec.interpolation != InterpolationChoice::Auto)
    return interpolationRule(spec.interpolation, rule);
  const double eta = std::round(s.kernel.h / s.dx * 1e9) / 1e9, kappa = s.kernel.kappa;
  if (isJudgedSolid(s) && solidRuleCoverage(solidSchemeKeyOf(s), SolidPressureRange{}).empty()) {
    // The solid table decides (resolveSolidScheme); the fluid rule is only its first candidate.
    const AutoRuleResult r = stableSignRule(D, eta, kappa);
    if (r.positiveStable) rule.positive = r.rule.positive;
    if (r.nonPositiveStable) rule.nonPositive = r.rule.nonPositive;
    return interpolationRule(InterpolationChoice::Auto, rule);
  }
  if (eta < DispersionLimits::etaMin || eta > DispersionLimits::etaMax || kappa < DispersionLimits::kappaMin ||
      kappa > DispersionLimits::kappaMax) {
    if (spec.allowUnstable) return interpolationRule(InterpolationChoice::Auto, rule);
    throw InvalidArgument("interpolation", "auto takes its sign rule from the stability table, which covers h/dx in [" +
                                               std::to_string(DispersionLimits::etaMin) + ", " +
                                               std::to_string(DispersionLimits::etaMax) + "]; got h/dx = " +
                                               std::to_string(eta) + "; choose linear, cubic or quintic, or set allow_unstable");
  }
  const AutoRuleResult r = stableSignRule(D, eta, kappa);
  if (!(r.positiveStable && r.nonPositiveStable) && !spec.allowUnstable)
    throw InvalidArgument("interpolation", r.explanation + "; change h/dx (eta) or kappa, or set allow_unstable to run anyway");
  if (r.positiveStable) rule.positive = r.rule.positive;
  if (r.nonPositiveStable) rule.nonPositive = r.rule.nonPositive;
  return interpolationRule(InterpolationChoice::Auto, rule);
}

// Second-order states (docs/equations.md (4.10)) are those of the Godunov Riemann P* (fluids and
// solids; a solid's rates pass keeps first-order states, schemes/force_evaluator.cpp). The default
// (not given) is first for solids: on the 2-D plate second-order states give the same period and
// less damping at 1.2x the cost (docs/equations.md (4.10)).
template <int D>
void resolveReconstruction(SimulationSetup<D>& s, const RunSpec& spec) {
  if (!spec.reconstructionGiven && s.particles.isSolid()) s.scheme.reconstruction = Reconstruction::First;
  if (s.scheme.reconstruction == Reconstruction::First) return;
  if (spec.method != Method::GodunovSPH || spec.interfacePressure != InterfacePressure::Riemann)
    throw InvalidArgument("scheme.reconstruction", "second-order states apply to method godunov with interface_pressure "
                                                   "riemann only; allowed here: first");
}

ParameterValues sceneParameters(const SceneEntry& scene, const RunSpec& spec) {
  return resolveParameters(scene.info.parameters, spec.sceneParameters, "scene_parameters");
}
}  // namespace

RunSpec withSceneDefaults(const RunSpec& given) {
  RunSpec spec = given;
  const SceneEntry& scene = findScene(spec.scene);
  if (spec.kappa == 0.0) spec.kappa = scene.info.defaultKappa;
  if (spec.cfl == 0.0) spec.cfl = scene.info.defaultCfl;
  return spec;
}

std::size_t particleCount(const RunSpec& given) {
  const RunSpec spec = withSceneDefaults(given);
  const SceneEntry& scene = findScene(spec.scene);
  const int d = resolveDimension(scene, spec.dimension);
  return scene.particleCount(spec, sceneParameters(scene, spec), d);
}

AnySetup buildSetup(const RunSpec& given) {
  const RunSpec spec = withSceneDefaults(given);
  const SceneEntry& scene = findScene(spec.scene);
  const int d = resolveDimension(scene, spec.dimension);
  checkNumerics(spec);
  AnySetup setup = scene.build(spec, sceneParameters(scene, spec), d);
  std::visit([](const auto& s) { checkBox(s); }, setup);
  std::visit(
      [&](auto& s) {
        resolveReconstruction(s, spec);
        s.scheme.interpolation = resolveInterpolationRule(s, spec);
        // Godunov solids: the solid table over the job's pressure range (setup/solid_scheme.hpp).
        if (isJudgedSolid(s))
          resolveSolidScheme(s, spec, {s.scheme.interpolation.positive, s.scheme.interpolation.nonPositive});
      },
      setup);
  return setup;
}

std::vector<ResolvedParameter> resolvedSceneParameters(const RunSpec& spec) {
  const SceneEntry& scene = findScene(spec.scene);
  const ParameterValues values = sceneParameters(scene, spec);
  std::vector<ResolvedParameter> out;
  for (const ParameterInfo& info : scene.info.parameters) out.push_back({info.name, values.at(info.name), info.unit});
  return out;
}

}  // namespace gsph
