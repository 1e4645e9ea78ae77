// Validation of the elastic material (see elastic/material.hpp).
#include "gsph/elastic/material.hpp"

#include <string>

#include "gsph/errors.hpp"
#include "gsph/parameters.hpp"

namespace gsph {

void validateMaterial(const ElasticMaterial& m, const char* prefix) {
  const std::string p(prefix);
  checkRange(p + ".rho0", m.rho0, 1e-300, 1e300);
  checkRange(p + ".E", m.E, 1e-300, 1e300);
  // nu = 0.5 is incompressible (K infinite), nu <= -1 unstable.
  if (!(m.nu > -1.0 && m.nu < 0.5))
    throw InvalidArgument(p + ".nu", "Poisson ratio " + std::to_string(m.nu) + " outside the allowed range (-1, 0.5)");
}

}  // namespace gsph
