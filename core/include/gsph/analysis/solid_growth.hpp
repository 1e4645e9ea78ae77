// Theory against simulation for solids (docs/stability.md, "Solids"): a periodic solid lattice
// under the pre-stress P0, with tiny random displacements, run by the engine's own time
// integration (Simulation::advance, Stormer-Verlet with x, S, rho as coordinates); the growth
// rate of the dominant lattice Fourier mode of the displacement is compared with the largest
// Re lambda of the solid Bloch matrix (analysis/solid_dispersion.hpp) over every wave vector of the box.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "gsph/analysis/solid_dispersion.hpp"

namespace gsph {

struct SolidGrowthSpec {
  SolidDispersionSpec scheme;  // dimension, interpolation, P*, G, alpha_s, mu, p0, s0, eta; kappa see below
  int n = 16;                  // particles per axis
  double displacement = 1e-6;  // random initial displacement, Delta x
  double tMax = 100.0;         // Delta x / Cs
  double saturation = 1e-2;    // stop when the RMS displacement reaches this (Delta x)
  double cfl = 0.3;
  unsigned seed = 1;
};

struct SolidGrowthMeasurement {
  SolidGrowthSpec spec;
  double predictedRate = 0;              // max Re lambda over the box's wave vectors, Cs / Delta x
  std::array<double, 3> predictedK{};    // where (up to the lattice symmetry)
  std::string predictedKind;
  double measuredRate = 0;  // slope of ln |xi_k| of the dominant mode over its last 5 e-folds (0 if none grew)
  double lnGrowth = 0;      // max over k of ln(max_t |xi_k(t)| / |xi_k(0)|)
  std::array<double, 3> dominantK{};  // wave vector of the dominant measured mode
  double predictedAtDominant = 0;      // max Re lambda of the Bloch matrix there
  double lnLateGrowth = 0;  // ln(max over the second half of the run / max over the first half) of the dominant mode
  double tEnd = 0, fitStart = 0, fitEnd = 0;
  bool growing = false, pass = false;
  std::string criterion;
  double seconds = 0;
};

// Criteria: where the predicted rate exceeds 0.05 Cs/Delta x, |measured/predicted - 1| <= 0.1 (as the
// fluid confirmation, analysis/growth_rate.hpp); otherwise lnLateGrowth <= predicted * t_end / 2 + ln 1.5.
SolidGrowthMeasurement measureSolidGrowth(const SolidGrowthSpec& spec);

}  // namespace gsph
