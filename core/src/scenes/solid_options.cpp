// Declarations of the solid options (see scenes/solid_options.hpp).
#include "gsph/scenes/solid_options.hpp"

#include <sstream>

#include "gsph/errors.hpp"

namespace gsph {

namespace {
std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

// Strings are built by appending: "literal" + std::string gives a false -Wrestrict of GCC 12 at -O3.
std::string SolidOption::allowed() const {
  std::string s;
  if (values.empty()) {
    s += '[';
    s += fmt(min);
    s += ", ";
    s += fmt(max);
    s += ']';
    return s;
  }
  for (const OptionValue& v : values) {
    if (!s.empty()) s += ", ";
    s += v.name;
    s += " (";
    s += std::to_string(v.number);
    s += ')';
  }
  return s;
}

ParameterInfo SolidOption::parameter() const {
  if (values.empty()) return {std::string(name), defaultValue, min, max, "", std::string(help)};
  std::string doc(help);
  for (const OptionValue& v : values) {
    doc += "; ";
    doc += std::to_string(v.number);
    doc += " (";
    doc += v.name;
    doc += "): ";
    doc += v.doc;
  }
  return {std::string(name), defaultValue, double(values.front().number), double(values.back().number), "", doc, true};
}

double SolidOption::fromNumber(double v, const std::string& field) const {
  if (values.empty()) {
    if (!(v >= min && v <= max)) throw InvalidArgument(field, "got " + fmt(v) + ", allowed " + allowed());
    return v;
  }
  for (const OptionValue& o : values)
    if (v == o.number) return v;
  throw InvalidArgument(field, "got " + fmt(v) + ", allowed " + allowed());
}

double SolidOption::fromName(std::string_view n, const std::string& field) const {
  for (const OptionValue& o : values)
    if (n == o.name) return o.number;
  throw InvalidArgument(field, "got '" + std::string(n) + "', allowed " + allowed());
}

const SolidOption& gradientCorrectionOption() {
  static const SolidOption o{
      "gradient_correction", 4,
      "velocity gradient at free surfaces (docs/equations.md §5); the force is its adjoint",
      {{"plain", 0, "the plain SPH sum"},
       {"linear", 1, "exact for linear fields"},
       {"quadratic", 2, "exact for quadratic fields"},
       {"sign_aware", 3, "quadratic where P > 0, linear where P <= 0"},
       {"bilinear", 4, "exact for linear fields plus the products x_a x_b, a != b (bending)"}}};
  return o;
}

const SolidOption& clampGhostsOption() {
  static const SolidOption o{
      "clamp_ghosts", -1,
      "the clamp layers within the cut-off as seen by the free particles' velocity gradients "
      "(docs/elastic.md); clamped particles never move and carry the stress their moving neighbours give "
      "them; on needs gradient_correction 1-4",
      {{"auto", -1, "on for Godunov SPH, off for the standard methods (standard_as cracks with on)"},
       {"off", 0, "clamped particles at rest"},
       {"on", 1, "ghosts of the velocity field mirrored across the clamp face"}}};
  return o;
}

const SolidOption& shearDampingOption() {
  static const SolidOption o{"shear_damping", 5.0,
                             "Godunov SPH: factor alpha_s of the grid-scale shear damping (1 = the acoustic shear "
                             "impedance, 0 off); explicit steps need alpha_s C_cfl c_T / c_L <= 2.2; must be 0 with "
                             "gradient_correction = 0",
                             {},
                             0.0,
                             10.0};
  return o;
}

std::string_view toString(GradientCorrection g) {
  for (const OptionValue& v : gradientCorrectionOption().values)
    if (v.number == static_cast<int>(g)) return v.name;
  return "?";
}

}  // namespace gsph
