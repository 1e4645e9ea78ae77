// Isotropic linear-elastic material (docs/equations.md §5; SI17 §2): density rho0, Young's modulus E,
// Poisson ratio nu give the bulk modulus K = E / (3 (1 - 2 nu)), the shear modulus
// mu = E / (2 (1 + nu)), the bulk sound speed Cs = sqrt(K / rho0) of the EoS P = Cs^2 (rho - rho0)
// and the longitudinal wave speed sqrt((K + 4 mu / 3) / rho0) that sets the time step (§8).
#pragma once
#include <cmath>

namespace gsph {

struct ElasticMaterial {
  double rho0 = 1.0;  // reference density (P = 0 there)
  double E = 1.0;     // Young's modulus
  double nu = 0.25;   // Poisson ratio, in (-1, 0.5)

  double bulkModulus() const { return E / (3.0 * (1.0 - 2.0 * nu)); }
  double shearModulus() const { return E / (2.0 * (1.0 + nu)); }
  double bulkSoundSpeed() const { return std::sqrt(bulkModulus() / rho0); }
  double longitudinalSpeed() const { return std::sqrt((bulkModulus() + 4.0 * shearModulus() / 3.0) / rho0); }
  double shearSpeed() const { return std::sqrt(shearModulus() / rho0); }
};

// Checks rho0 > 0, E > 0 and -1 < nu < 0.5; throws InvalidArgument naming `prefix`.<field>.
void validateMaterial(const ElasticMaterial& m, const char* prefix);

}  // namespace gsph
