// The range of the isotropic pressure an elastic-solid job can meet, in P / (rho Cs^2) (the solid
// stability analysis' P0 = 1 - rho0_eos / rho): declared (RunSpec::pressureRange), or the initial
// pressures widened on both sides by the amplitude c_L max|v(0)| / Cs^2, the pressure jump
// rho c_L |v| of a longitudinal wave that carries the largest initial velocity
// (docs/solid_stability.md, "auto for solids"). Set by the setup (setup/solid_scheme.hpp).
#pragma once

namespace gsph {

struct SolidPressureRange {
  double low = 0, high = 0;
  bool declared = false;
  double initialLow = 0, initialHigh = 0, amplitude = 0;  // of the derived range
};

}  // namespace gsph
