// Solid jobs judged by the solid stability table (see setup/solid_scheme.hpp).
#include "gsph/setup/solid_scheme.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gsph/errors.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {
std::string fmt(double v) {
  return formatNumber("%.3g", v);
}
}  // namespace

template <int D>
SolidPressureRange solidPressureRangeOf(const SimulationSetup<D>& s, const std::vector<double>& declared) {
  SolidPressureRange r;
  if (!declared.empty()) {
    if (declared.size() != 2)
      throw InvalidArgument("pressure_range", "two values {low, high} of P / (rho Cs^2), got " +
                                                  std::to_string(declared.size()));
    checkRange("pressure_range", declared[0], -0.9, 0.9);
    checkRange("pressure_range", declared[1], -0.9, 0.9);
    if (declared[0] > declared[1])
      throw InvalidArgument("pressure_range", "low " + fmt(declared[0]) + " above high " + fmt(declared[1]));
    r.low = declared[0];
    r.high = declared[1];
    r.declared = true;
    return r;
  }
  const double cs2 = s.eos.Cs * s.eos.Cs;
  double lo = 1e300, hi = -1e300, vmax = 0;
  auto widen = [&](double rho, double P, const Vec<D>& v) {
    const double q = P / (rho * cs2);
    lo = std::min(lo, q);
    hi = std::max(hi, q);
    vmax = std::max(vmax, v.norm());
  };
  if (s.particles.evolvesDensity()) {
    // The continuity density is the state: rho_i and P_i = Cs^2 (rho_i - rho0_eos) as the density
    // pass sets them (§3, §5), without building neighbour lists (a 3-D job's start).
    const ParticleSet<D>& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) widen(p.rhoEvolved[i], s.eos.pressure(p.rhoEvolved[i]), p.v[i]);
  } else {
    const Simulation<D> sim(s);  // the density pass gives P_i from the kernel sum (§3)
    const ParticleSet<D>& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) widen(p.rho[i], p.P[i], p.v[i]);
  }
  const double cL = s.signalSpeed > 0 ? s.signalSpeed : s.eos.Cs;
  r.initialLow = lo;
  r.initialHigh = hi;
  r.amplitude = cL * vmax / cs2;
  r.low = lo - r.amplitude;
  r.high = hi + r.amplitude;
  return r;
}

template <int D>
SolidSchemeKey solidSchemeKeyOf(const SimulationSetup<D>& s) {
  SolidSchemeKey k;
  k.dimension = D;
  k.eta = std::round(s.kernel.h / s.dx * 1e9) / 1e9;  // as the fluid auto rule rounds it (setup.cpp)
  k.kappa = s.kernel.kappa;
  double rho = 0;
  if (!s.particles.rhoEvolved.empty()) {
    for (double r : s.particles.rhoEvolved) rho += r;
    rho /= static_cast<double>(s.particles.rhoEvolved.size());
  } else {
    rho = s.eos.rho0;
  }
  k.mu = s.material ? s.material->shearModulus() / (rho * s.eos.Cs * s.eos.Cs) : 0.0;
  k.shearDamping = s.scheme.shearDamping;
  k.interfacePressure = s.scheme.interfacePressure;
  k.reconstruction = s.scheme.reconstruction;
  return k;
}

template <int D>
SolidRuleResult resolveSolidScheme(SimulationSetup<D>& s, const RunSpec& spec, const SignRule& fluidRule) {
  const SolidSchemeKey key = solidSchemeKeyOf(s);
  SolidRuleResult r;
  if (const std::string why = solidRuleCoverage(key, SolidPressureRange{}); !why.empty()) {
    r.covered = false;  // not judged (h/dx or kappa outside the analysis): the fluid rule stays
    r.note = why;
    return r;
  }
  s.solidPressureRange = solidPressureRangeOf(s, spec.pressureRange);
  // An explicit interpolation run with allow_unstable is neither chosen nor refused here: its
  // judgement (solidJudgementOf, the job's verdict) is computed where it is reported.
  if (spec.interpolation != InterpolationChoice::Auto && spec.allowUnstable) {
    r.covered = false;
    r.note = "explicit interpolation with allow_unstable: judged by the verdict";
    return r;
  }
  if (spec.interpolation == InterpolationChoice::Auto) {
    // Order 0 only where nothing needs a corrected gradient (damping, clamp ghosts).
    const bool plainAllowed = key.shearDamping == 0 && s.clampGhosts.ghost.empty();
    // An order the spec names is the user's (scene_parameters.gradient_correction); auto keeps it,
    // and keeps it for bodies with a free surface, which the periodic lattice of the table does not
    // represent (a plate switched to order 3 gained energy, docs/elastic.md).
    const bool orderFixed = spec.sceneParameters.count("gradient_correction") > 0 || !s.box.periodicEverywhere();
    r = solidAutoRule(key, s.velocityGradientCorrection, *s.solidPressureRange, fluidRule, plainAllowed, orderFixed);
    if (r.covered) {
      s.scheme.interpolation = interpolationRule(InterpolationChoice::Auto, r.rule);
      s.velocityGradientCorrection = r.correction;
    }
  } else {
    r = judgeSolidRule(key, s.velocityGradientCorrection,
                       {s.scheme.interpolation.positive, s.scheme.interpolation.nonPositive}, *s.solidPressureRange);
  }
  if (!r.acceptable() && !spec.allowUnstable)
    throw InvalidArgument("interpolation", "the elastic solid is predicted unstable over its pressure range: " +
                                               r.explanation() +
                                               "; choose another interpolation or gradient_correction, declare "
                                               "pressure_range, or set allow_unstable to run anyway");
  return r;
}

SolidRuleResult solidJudgementOf(const AnySetup& setup) {
  return std::visit(
      [](const auto& s) {
        const SolidSchemeKey key = solidSchemeKeyOf(s);
        if (const std::string why = solidRuleCoverage(key, SolidPressureRange{}); !why.empty()) {
          SolidRuleResult r;
          r.covered = false;
          r.note = why;
          return r;
        }
        const SolidPressureRange range = s.solidPressureRange ? *s.solidPressureRange : solidPressureRangeOf(s, {});
        return judgeSolidRule(key, s.velocityGradientCorrection,
                              {s.scheme.interpolation.positive, s.scheme.interpolation.nonPositive}, range);
      },
      setup);
}

#define GSPH_SOLID_SCHEME(D)                                                                              \
  template SolidPressureRange solidPressureRangeOf<D>(const SimulationSetup<D>&, const std::vector<double>&); \
  template SolidSchemeKey solidSchemeKeyOf<D>(const SimulationSetup<D>&);                                 \
  template SolidRuleResult resolveSolidScheme<D>(SimulationSetup<D>&, const RunSpec&, const SignRule&);
GSPH_SOLID_SCHEME(1)
GSPH_SOLID_SCHEME(2)
GSPH_SOLID_SCHEME(3)
#undef GSPH_SOLID_SCHEME

}  // namespace gsph
