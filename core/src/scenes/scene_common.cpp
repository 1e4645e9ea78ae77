// Spec validation shared by every scene and the scene table lookup.
#include <cmath>
#include <string>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/scenes/scene.hpp"

namespace gsph {

const SceneEntry& findScene(std::string_view name) {
  for (const auto& s : sceneTable())
    if (s.info.name == name) return s;
  std::string allowed;
  for (const auto& s : sceneTable()) allowed += (allowed.empty() ? "" : ", ") + std::string(s.info.name);
  throw InvalidArgument("scene", "unknown scene '" + std::string(name) + "'; allowed: " + allowed);
}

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

// Interpolation::Auto: the sign rule comes from the stability table for the run's dimension,
// h/dx and kappa (analysis/stability_table.hpp, docs/equations.md §3 and §6), computed once per
// process for each such triple. A run for which some pressure sign has no acceptable
// interpolation is refused, unless allow_unstable (then that sign keeps the paper's choice).
template <int D>
void resolveAutoRule(SimulationSetup<D>& s, const RunSpec& spec) {
  if (s.scheme.method != Method::GodunovSPH || s.scheme.interpolation != Interpolation::Auto) return;
  const double eta = std::round(s.kernel.h / s.dx * 1e9) / 1e9, kappa = s.kernel.kappa;
  if (eta < DispersionLimits::etaMin || eta > DispersionLimits::etaMax || kappa < DispersionLimits::kappaMin ||
      kappa > DispersionLimits::kappaMax) {
    if (spec.allowUnstable) return;
    throw InvalidArgument("interpolation", "auto takes its sign rule from the stability table, which covers h/dx in [" +
                                               std::to_string(DispersionLimits::etaMin) + ", " +
                                               std::to_string(DispersionLimits::etaMax) + "]; got h/dx = " +
                                               std::to_string(eta) + "; choose linear, cubic or quintic, or set allow_unstable");
  }
  const AutoRuleResult r = stableSignRule(D, eta, kappa);
  if (!(r.positiveStable && r.nonPositiveStable) && !spec.allowUnstable)
    throw InvalidArgument("interpolation", r.explanation + "; change h/dx (eta) or kappa, or set allow_unstable to run anyway");
  if (r.positiveStable) s.scheme.autoRule.positive = r.rule.positive;
  if (r.nonPositiveStable) s.scheme.autoRule.nonPositive = r.rule.nonPositive;
}
}  // namespace

std::size_t particleCount(const RunSpec& spec) {
  const SceneEntry& scene = findScene(spec.scene);
  const int d = resolveDimension(scene, spec.dimension);
  return scene.particleCount(resolveParameters(scene.info.parameters, spec.sceneParameters, "scene_parameters"), d);
}

RunSpec withSceneDefaults(const RunSpec& given) {
  RunSpec spec = given;
  if (spec.kappa == 0.0) spec.kappa = findScene(spec.scene).info.defaultKappa;
  if (spec.cfl == 0.0) spec.cfl = findScene(spec.scene).info.defaultCfl;
  return spec;
}

AnySetup buildSetup(const RunSpec& given) {
  const RunSpec spec = withSceneDefaults(given);
  const SceneEntry& scene = findScene(spec.scene);
  const int d = resolveDimension(scene, spec.dimension);
  checkNumerics(spec);
  const ParameterValues params = resolveParameters(scene.info.parameters, spec.sceneParameters, "scene_parameters");
  AnySetup setup = scene.build(spec, params, d);
  std::visit([](const auto& s) { checkBox(s); }, setup);
  std::visit([&](auto& s) { resolveAutoRule(s, spec); }, setup);
  return setup;
}

std::string shearDampingProblem(const SchemeOptions& scheme, GradientCorrection gradientCorrection, double cfl,
                                const ElasticMaterial& material) {
  // Integrated explicitly: on the 2-D plate (n = 6, V_f = 0.05) alpha_s C_cfl c_T / c_L = 2.07 ran
  // and 2.48 blew up within 3 ms; refuse what is beyond 2.2.
  const double speedRatio = material.shearSpeed() / material.longitudinalSpeed();
  const double dampingNumber = scheme.shearDamping * cfl * speedRatio;
  if (dampingNumber > 2.2)
    return "alpha_s C_cfl c_T / c_L = " + std::to_string(dampingNumber) +
           " exceeds 2.2 (the explicit limit); allowed shear_damping <= " + std::to_string(2.2 / (cfl * speedRatio)) +
           " at cfl " + std::to_string(cfl);
  // The damping removes the pair's velocity jump beyond the gradient's field; the plain sum gets
  // that field wrong at the surfaces (bending), so there it damps the oscillation itself (the
  // coarse plate of plate_test.cpp never crosses zero at alpha_s = 5).
  if (scheme.method == Method::GodunovSPH && scheme.shearDamping > 0 && !isCorrected(gradientCorrection))
    return "must be 0 with gradient_correction = 0 (the damping needs a surface-corrected gradient, "
           "gradient_correction 1-4)";
  return "";
}

template <int D>
SchemeOptions schemeFromSpec(const RunSpec& spec, double dx) {
  SchemeOptions o;
  o.method = spec.method;
  o.interpolation = spec.interpolation;
  o.interfacePressure = spec.interfacePressure;
  o.artificialViscosity = spec.artificialViscosity;
  // Placeholder: buildSetup replaces the rule of Interpolation::Auto by the one found from the
  // stability table, which needs h/dx and is known once the scene has set its kernel.
  o.autoRule = paperSignRule(D);
  o.initialSpacing = dx;
  return o;
}
template SchemeOptions schemeFromSpec<1>(const RunSpec&, double);
template SchemeOptions schemeFromSpec<2>(const RunSpec&, double);
template SchemeOptions schemeFromSpec<3>(const RunSpec&, double);

double latticeDensity(int dimension, double dx, double mass, double h, double kappa) {
  // Direct sum over lattice sites within kappa h (separable Gaussian, truncated radially).
  const int n = static_cast<int>(std::ceil(kappa * h / dx)) + 1;
  const double norm = std::pow(h * std::sqrt(M_PI), -dimension);
  double sum = 0;
  const int ny = dimension >= 2 ? n : 0, nz = dimension >= 3 ? n : 0;
  for (int a = -n; a <= n; ++a)
    for (int b = -ny; b <= ny; ++b)
      for (int c = -nz; c <= nz; ++c) {
        const double r2 = dx * dx * (a * a + b * b + c * c);
        if (r2 <= kappa * kappa * h * h) sum += std::exp(-r2 / (h * h));
      }
  return mass * norm * sum;
}

}  // namespace gsph
