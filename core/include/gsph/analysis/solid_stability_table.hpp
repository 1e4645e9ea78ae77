// The solid stability table (docs/stability.md, "Solids"): for each dimension, interpolation,
// gradient_correction order and shear modulus, the largest growth rate of the solid scheme as it
// runs (analysis/solid_dispersion.hpp) over the lattice directions and k, as a function of the
// isotropic pre-stress P0 in [-p0Max, p0Max], and the range of |P0| on each side of 0 over which
// it is stable. J(k) is affine in P0 at a fixed interpolation (P enters the force only through
// P = Cs^2 (rho - rho0_eos) and the Riemann solver's wave speeds depend on rho, not on P), so it
// is computed at P0 = -0.5 and +0.5 only and interpolated; the test checks the affinity.
#pragma once
#include <string>
#include <vector>

#include "gsph/analysis/solid_dispersion.hpp"
#include "gsph/analysis/stability_table.hpp"

namespace gsph {

// Growth rates above this (Cs / Delta x) count as unstable: e-folding over 1000 Delta x / Cs,
// well above the central-difference noise of Re lambda (below 1e-6 on neutral modes).
inline constexpr double kSolidUnstableRate = 1e-3;
// The plate's shear modulus mu / K = 3 (1 - 2 nu) / (2 (1 + nu)) at nu = 0.3975 (docs/elastic.md).
inline constexpr double kPlateShearRatio = 3.0 * (1.0 - 2.0 * 0.3975) / (2.0 * (1.0 + 0.3975));

struct SolidTableOptions {
  double eta = 1.0, kappa = 4.0;
  int nk = 8;  // k values per direction (j/nk of the zone boundary)
  std::vector<int> dimensions{1, 2, 3};
  std::vector<InterpolationChoice> interpolations{InterpolationChoice::Linear, InterpolationChoice::Cubic,
                                                  InterpolationChoice::Quintic};
  std::vector<GradientCorrection> corrections{GradientCorrection::Plain, GradientCorrection::Bilinear};
  std::vector<double> mus{0.0, kPlateShearRatio};  // mu / (rho_bar Cs^2)
  double shearDamping = 5.0;  // alpha_s where the gradient is corrected and mu > 0 (the solids' default)
  InterfacePressure interfacePressure = InterfacePressure::Mean;
  Reconstruction reconstruction = Reconstruction::First;  // of the Riemann P* (4.10)
  bool diagonals = true;      // also [11] (2-D), [110] and [111] (3-D); false: the axis only
  int maxNonZero = 3;         // skip directions with more non-zero components (2: no [111])
  double p0Max = 0.9, p0Step = 0.01;
};

struct SolidTableRow {
  int dimension = 1;
  std::string interpolation;
  int correction = 0;
  double mu = 0, shearDamping = 0;
  std::vector<double> p0, growth;   // max growth rate over directions, k and modes at each P0
  std::vector<double> growthLongitudinal;  // the same over the longitudinal (L) modes only
  std::vector<std::string> where;   // direction, k and mode kind of that maximum
  // Every P0 in [-stableNegative, 0] has growth <= kSolidUnstableRate (-1: not even P0 = 0), every
  // P0 in [0, stablePositive] too; the same for the longitudinal modes only, and for growth below
  // kWeakGrowthRate (weak growth tolerated).
  double stableNegative = 0, stablePositive = 0;
  double longitudinalNegative = 0, longitudinalPositive = 0;
  double weakNegative = 0, weakPositive = 0;
  double growthAtMinusHalf = 0, growthAtPlusHalf = 0;
  double omega2AtMinusHalf = 0, kAtMinusHalf = 0;  // omega^2 of the fastest-growing mode at P0 = -0.5, its |k|
  std::string kindAtMinusHalf;
  long blochMatrices = 0;
  double seconds = 0;
};

struct SolidStabilityTable {
  SolidTableOptions options;
  std::vector<SolidTableRow> rows;
  double seconds = 0, cpuSeconds = 0;  // wall and process CPU time
};

SolidStabilityTable computeSolidStabilityTable(const SolidTableOptions& options);
// One row (exposed for tests and the tool).
SolidTableRow computeSolidTableRow(const SolidTableOptions& options, int dimension, InterpolationChoice interpolation,
                                   GradientCorrection correction, double mu);
std::string solidStabilityTableText(const SolidStabilityTable& table);
std::string solidStabilityTableCsv(const SolidStabilityTable& table);

// Lattice directions of the table for a dimension.
std::vector<std::array<int, 3>> solidTableDirections(int dimension, bool diagonals);

}  // namespace gsph
