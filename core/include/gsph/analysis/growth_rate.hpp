// Theory against simulation (docs/equations.md §6): runs a perturbed lattice (tiny random
// displacements, P* = mean; the perturbed_lattice scene, built by the caller, e.g.
// setup/growth_run.hpp) and measures the exponential growth rate of the displacement from
// the lattice, for comparison with the largest rate sqrt(-min omega^2) that the dispersion
// relation predicts over every branch and every k the periodic box holds.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "gsph/any_setup.hpp"
#include "gsph/analysis/stability_table.hpp"

namespace gsph {

struct GrowthRunSpec {
  std::string method = "godunov_linear";  // a row of stabilityMethods()
  int dimension = 1;
  int sign = -1;            // sign of P0
  double p0 = 0.5;          // |P0| / (rho_bar Cs^2)
  int n = 32;               // particles per axis
  double eta = 1.0, kappa = 4.0;
  double displacement = 1e-6;  // initial random displacement, Delta x
  double tMax = 100.0;         // Delta x / Cs
  double saturation = 1e-2;    // stop when the RMS displacement reaches this (Delta x)
  double cfl = 0.3;
  unsigned seed = 1;
};

struct GrowthMeasurement {
  GrowthRunSpec spec;
  std::string interpolationUsed;
  double predictedRate = 0;       // max over every k of the box and every eigenvalue of the dynamical matrix, Cs/Delta x
  std::array<double, 3> predictedK{};  // where (k_a = 2 pi m_a / n, up to the lattice symmetry)
  double predictedOmega2 = 0;     // Re of that eigenvalue omega^2
  double predictedLineRate = 0;   // the same maximum along the table's branches only
  // Measured from the lattice Fourier modes xi_k of the displacement (k = 2 pi m / n):
  double measuredRate = 0;     // slope of ln |xi_k| of the dominant mode over its last 5 e-folds (0 if none grew)
  long dominantMode = 0;       // flat index m of that mode
  double lnGrowth = 0;         // max over k of ln(max_t |xi_k(t)| / |xi_k(0)|)
  double lnGrowthRms = 0;      // ln(max_t A(t) / A(0)) of the RMS displacement A
  double tEnd = 0;             // time reached
  double fitStart = 0, fitEnd = 0;
  bool growing = false;        // the run reached the fit window
  bool pass = false;
  std::string criterion;
  double seconds = 0;
  std::vector<double> t, amplitude;  // RMS displacement A(t) (every step)
};

// Pass criteria: where the predicted rate exceeds 0.05 Cs/Delta x, |measured/predicted - 1| <= 0.1;
// otherwise lnGrowth <= predicted rate * t_end + ln(kAmplitudeAllowance). (A stable linear mode
// started from rest keeps |xi_k(t)| <= |xi_k(0)| exactly, also under the leapfrog; the allowance
// covers round-off and the weakly non-linear terms.)
inline constexpr double kAmplitudeAllowance = 1.5;

// The stability-table row of spec.method; InvalidArgument naming method or sign.
const StabilityMethod& checkGrowthRunSpec(const GrowthRunSpec& spec);
// Runs `lattice`, the perturbed lattice of spec (n^D sites (i + 1/2) Delta x, Delta x = 1, P0 =
// sign p0, the scheme of spec.method with P* = mean), and compares with the prediction.
GrowthMeasurement measureGrowth(const GrowthRunSpec& spec, AnySetup lattice);

}  // namespace gsph
