// Equation of state P = Cs^2 (rho - rho0) (seed eq. 7; docs/equations.md §3).
#pragma once

namespace gsph {

struct LinearEos {
  double Cs = 1.0;    // sound speed
  double rho0 = 1.0;  // reference density rho0_eos (sets the sign of the background pressure)

  double pressure(double rho) const { return Cs * Cs * (rho - rho0); }
  double density(double P) const { return rho0 + P / (Cs * Cs); }
};

}  // namespace gsph
