// The stability table (docs/equations.md §6; seed §3, Figure 1): for each method, dimension and sign of
// P0, the minimum of omega^2(k) over k in (0, zone boundary] and over the branches, with the k
// and branch where it occurs; and the sign rule of the `auto` interpolation found from it.
#pragma once
#include <string>
#include <vector>

#include "gsph/analysis/dispersion.hpp"

namespace gsph {

// A row of the table: a scheme as the engine runs it.
struct StabilityMethod {
  std::string name;  // standard, standard_as, godunov_linear, godunov_cubic, godunov_quintic, godunov_auto, godunov_paper
  Method method;
  InterpolationChoice interpolation;
  enum class Rule { None, FromTable, Paper } rule = Rule::None;
};
const std::vector<StabilityMethod>& stabilityMethods();
const StabilityMethod& findStabilityMethod(const std::string& name);  // InvalidArgument("method")

struct TableOptions {
  double eta = 1.0;     // h / Delta x
  double kappa = 4.0;
  double p0 = 0.5;      // |P0| / (rho_bar Cs^2); each cell uses +p0 and -p0
  int nk = 64;          // k values per branch (j/nk of the zone boundary, j = 1..nk)
  bool allBranches = false;  // false: the paper's longitudinal mode along x only
  std::vector<int> dimensions{1, 2, 3};
  std::vector<std::string> methods;  // empty: all of stabilityMethods()
  InterfacePressure interfacePressure = InterfacePressure::Mean;
  bool keepCurves = true;
};

// A case is unstable when omega^2 < -kUnstableOmega2 (Cs/Delta x)^2 somewhere; growth rates
// below kWeakGrowthRate Cs/Delta x are called weak (they grow less than e^5 in 100 Delta x/Cs).
inline constexpr double kUnstableOmega2 = 1e-9;
inline constexpr double kWeakGrowthRate = 0.05;
// The auto rule tolerates growth slower than this (Cs/Delta x; e-folding over 10 Delta x/Cs)
// when no interpolation is stable on every branch: the truncated kernel leaves the lattice small
// stiffnesses of either sign off the axis mode (e.g. 0.049 for linear, P0 > 0, 3-D at kappa = 3
// on L[111] and T2[110]; 0.0023 on T[100] at kappa = 4).
inline constexpr double kRuleTolerableRate = 0.1;

struct BranchCurve {
  std::string branch;
  bool longitudinal = true;
  std::vector<double> k, omega2;
  double minOmega2 = 0, kAtMin = 0;
};

struct StabilityCell {
  std::string method;
  int dimension = 1;
  int sign = 1;                   // sign of P0
  std::string interpolationUsed;  // what the pairs use at this sign ("-" for standard SPH)
  bool stable = true;
  double minOmega2 = 0, kAtMin = 0;
  std::string branchAtMin;
  double growthRate = 0;          // sqrt(max(0, -min omega^2)), Cs/Delta x
  bool longitudinalStable = true; // every longitudinal branch stable
  bool transverseOnly = false;    // unstable, but only on transverse branches
  bool weak = false;              // unstable with growthRate < kWeakGrowthRate
  std::string note;
  std::vector<BranchCurve> curves;
};

struct StabilityTable {
  TableOptions options;
  std::vector<StabilityCell> cells;
  double seconds = 0;  // wall time of the computation
  long omega2Evaluations = 0;
};

StabilityTable computeStabilityTable(const TableOptions& options);
std::string stabilityTableJson(const StabilityTable& table);
std::string stabilityTableCsv(const StabilityTable& table);
std::string stabilityTableText(const StabilityTable& table);

// Sign rule of InterpolationChoice::Auto for a dimension, h/Delta x and kappa: for each sign of the pair
// pressure the first of linear, cubic, quintic that is stable on every branch; if none is, the
// first whose growth rate on every branch stays below kRuleTolerableRate (|P0| = 0.5 rho Cs^2,
// P* = mean, 16 k per branch, every branch of the dimension). Cached per (dimension, eta, kappa).
struct AutoRuleResult {
  SignRule rule;
  bool positiveStable = false, nonPositiveStable = false;  // an acceptable interpolation exists
  double positiveRate = 0, nonPositiveRate = 0;             // largest growth rate of the chosen ones
  double positiveMinOmega2 = 0, nonPositiveMinOmega2 = 0;  // of the chosen interpolations
  std::string explanation;  // what was tried and why it failed, when a sign has no stable choice
};
AutoRuleResult stableSignRule(int dimension, double eta, double kappa);

// One scheme at one sign of P0, probed as the auto rule probes its candidates (|P0| = 0.5 rho Cs^2,
// P* = mean, 16 k per branch, every branch of the dimension) but never stopped early, so the growth
// rate is the largest found: the verdict of a run (analysis/run_verdict.hpp). interpolation is
// read by Godunov SPH only and must not be Auto. Cached per key.
struct SignStability {
  bool stable = true;     // every branch stable
  bool tolerable = true;  // growth below kRuleTolerableRate on every branch (what the auto rule accepts)
  double growthRate = 0;  // sqrt(max(0, -min omega^2)), Cs/Delta x
  double minOmega2 = 0, kAtMin = 0;
  std::string branch;
};
SignStability signStability(int dimension, Method method, InterpolationChoice interpolation, int sign, double eta,
                            double kappa);

}  // namespace gsph
