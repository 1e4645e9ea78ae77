// The scheme registry (see schemes/scheme_registry.hpp).
#include "gsph/schemes/scheme_registry.hpp"

#include <string>

#include "gsph/errors.hpp"

namespace gsph {

const std::vector<SchemeInfo>& schemeRegistry() {
  static const std::vector<SchemeInfo> table = {
      {"standard", {}, Method::StandardSPH,
       "standard SPH: pressure terms P/rho^2 with grad W(h) (tensile-unstable at P<0)", CutoffRule::KappaH, false,
       "standard", {"artificial_viscosity"}},
      {"standard_as", {"artificial_stress"}, Method::ArtificialStressSPH,
       "standard SPH with Monaghan (2000) artificial stress", CutoffRule::KappaH, false, "artificial_stress",
       {"artificial_viscosity", "scene_parameters.artificial_stress_eps (plate)"}},
      {"godunov", {}, Method::GodunovSPH,
       "Godunov SPH (Inutsuka 2002): interface pressure P*, V^2_ij, grad W(sqrt(2) h)", CutoffRule::KappaSqrt2H, true,
       "godunov", {"interpolation", "interface_pressure", "scene_parameters.shear_damping (solids)"}},
  };
  return table;
}

const SchemeInfo& findScheme(std::string_view name, std::string_view field) {
  std::string allowed;
  for (const SchemeInfo& s : schemeRegistry()) {
    if (s.name == name) return s;
    for (std::string_view a : s.aliases)
      if (a == name) return s;
    allowed += (allowed.empty() ? "" : ", ") + std::string(s.name);
  }
  throw InvalidArgument(std::string(field), "unknown value '" + std::string(name) + "'; allowed: " + allowed);
}

const SchemeInfo& schemeInfo(Method method) {
  for (const SchemeInfo& s : schemeRegistry())
    if (s.method == method) return s;
  throw InvalidArgument("method", "scheme not in the registry");
}

std::string_view toString(CutoffRule rule) { return rule == CutoffRule::KappaSqrt2H ? "kappa sqrt(2) h" : "kappa h"; }

}  // namespace gsph
