// The scheme of an elastic-solid Godunov job judged by the solid stability table
// (analysis/solid_auto_rule.hpp; docs/solid_stability.md, "auto for solids"): its pressure range,
// the key of its analysed scheme, and the resolution of `auto` with the refusal of a scheme
// predicted unstable over that range.
#pragma once
#include "gsph/analysis/solid_auto_rule.hpp"
#include "gsph/any_setup.hpp"
#include "gsph/run_spec.hpp"

namespace gsph {

// Whether the solid analysis applies: elastic solid, Godunov SPH.
template <int D>
bool isJudgedSolid(const SimulationSetup<D>& s) {
  return s.particles.isSolid() && s.scheme.method == Method::GodunovSPH && s.material.has_value();
}

// The pressure range (elastic/pressure_range.hpp): the declared one (checked: two values in
// [-0.9, 0.9], low <= high; errors name `pressure_range`) or the derived one (one density pass).
template <int D>
SolidPressureRange solidPressureRangeOf(const SimulationSetup<D>& s, const std::vector<double>& declared);

template <int D>
SolidSchemeKey solidSchemeKeyOf(const SimulationSetup<D>& s);

// For a judged solid: records the range in s, resolves `auto` (interpolation rule and, where
// needed, gradient_correction) from the solid table, and refuses (InvalidArgument "interpolation")
// a scheme predicted unstable over the range unless spec.allowUnstable. fluidRule: the fluid
// table's sign rule. Returns the judgement (covered = false: not judged, the fluid rule stays).
template <int D>
SolidRuleResult resolveSolidScheme(SimulationSetup<D>& s, const RunSpec& spec, const SignRule& fluidRule);

// The judgement of a built setup's scheme as it is (for the verdict).
SolidRuleResult solidJudgementOf(const AnySetup& setup);

}  // namespace gsph
