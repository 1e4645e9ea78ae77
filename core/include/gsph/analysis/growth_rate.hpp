// Theory against simulation (physics.md §6): runs the perturbed_lattice scene (tiny random
// displacements, P* = mean) and measures the exponential growth rate of the displacement from
// the lattice, for comparison with the largest rate sqrt(-min omega^2) that the dispersion
// relation predicts over every branch and every k the periodic box holds.
#pragma once
#include <string>
#include <vector>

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
  double saturation = 1e-3;    // stop when the RMS displacement reaches this (Delta x)
  double cfl = 0.3;
  unsigned seed = 1;
};

struct GrowthMeasurement {
  GrowthRunSpec spec;
  std::string interpolationUsed;
  double predictedRate = 0;    // max over branches and box k of sqrt(max(0, -omega^2)), Cs/Delta x
  std::string predictedBranch;
  double predictedK = 0;
  double measuredRate = 0;     // slope of ln A(t) over the exponential window (0 if none)
  double lnGrowth = 0;         // ln(max_t A(t) / A(0)) over the run
  double tEnd = 0;             // time reached
  double fitStart = 0, fitEnd = 0;
  bool growing = false;        // the run reached the fit window
  bool pass = false;
  std::string criterion;
  double seconds = 0;
  std::vector<double> t, amplitude;  // RMS displacement history (every step)
};

// Pass criteria: where the predicted rate exceeds 0.05 Cs/Delta x, |measured/predicted - 1| <= 0.1;
// otherwise ln(max A / A0) <= predicted rate * t_end + ln(kAmplitudeAllowance).
inline constexpr double kAmplitudeAllowance = 1.5;

GrowthMeasurement measureGrowth(const GrowthRunSpec& spec);

}  // namespace gsph
