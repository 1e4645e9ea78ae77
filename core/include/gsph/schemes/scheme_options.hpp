// Run-time choice of the equation of motion and its options (docs/equations.md §3, §4, §7).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "gsph/schemes/godunov_pair.hpp"

namespace gsph {

enum class Method {
  StandardSPH,          // docs/equations.md §7, a_i = -sum m_j (P_i/rho_i^2 + P_j/rho_j^2) grad W(h)
  ArtificialStressSPH,  // standard SPH + Monaghan (2000) artificial stress
  GodunovSPH,           // I02; docs/equations.md §3
};

enum class InterfacePressure { Mean, Riemann };

// Interpolation used for pairs with positive / non-positive pair pressure (the sign-aware rule).
struct SignRule {
  Interpolation positive = Interpolation::Linear;
  Interpolation nonPositive = Interpolation::Cubic;
};

// The rule the seed's author uses (docs/equations.md §3): 1-D cubic/quintic, 2-D and 3-D linear/cubic.
inline SignRule paperSignRule(int dimension) {
  if (dimension == 1) return {Interpolation::Cubic, Interpolation::Quintic};
  return {Interpolation::Linear, Interpolation::Cubic};
}

struct SchemeOptions {
  Method method = Method::GodunovSPH;
  Interpolation interpolation = Interpolation::Auto;
  InterfacePressure interfacePressure = InterfacePressure::Riemann;
  SignRule autoRule{};            // used when interpolation == Auto
  bool autoSafeguard = true;      // Auto falls back to linear when V2 > 10 / rho_bar^2 (§3)
  bool artificialViscosity = false;  // Monaghan viscosity for the standard schemes
  double viscosityAlpha = 1.0, viscosityBeta = 2.0;
  double artificialStressEpsilon = 0.2;  // fluid form, docs/equations.md §7
  int artificialStressExponent = 4;
  double initialSpacing = 0.0;  // Delta p for f_ij = W(r)/W(Delta p); set by the scene
  // Solids, Godunov SPH: factor alpha_s of the grid-scale shear damping (shearDampingAcceleration;
  // 0 off, 1 the acoustic shear impedance).
  double shearDamping = 0.0;
};

struct KernelParams {
  double h = 1.0;      // smoothing length
  double kappa = 3.0;  // truncation radius in units of h (kappa sqrt(2) h for W(., sqrt 2 h))
};

// Names used in specs, tables and the CLI.
struct NamedMethod {
  std::string_view name;
  Method method;
  std::string_view doc;
};
const std::vector<NamedMethod>& methodTable();
struct NamedInterpolation {
  std::string_view name;
  Interpolation interpolation;
  std::string_view doc;
};
const std::vector<NamedInterpolation>& interpolationTable();
struct NamedInterfacePressure {
  std::string_view name;
  InterfacePressure value;
  std::string_view doc;
};
const std::vector<NamedInterfacePressure>& interfacePressureTable();

// Name -> value; throw InvalidArgument naming `field` and listing the allowed names.
Method parseMethod(std::string_view name, std::string_view field = "method");
Interpolation parseInterpolation(std::string_view name, std::string_view field = "interpolation");
InterfacePressure parseInterfacePressure(std::string_view name, std::string_view field = "interface_pressure");

std::string_view toString(Method m);
std::string_view toString(Interpolation i);
std::string_view toString(InterfacePressure p);

}  // namespace gsph
