// The interpolation rule of an elastic-solid job from the solid stability table
// (docs/solid_stability.md, "auto for solids"): the rows of the solid dispersion relation
// (analysis/solid_stability_table.hpp) for the job's dimension, h/Delta x, kappa, mu/K, shear
// damping and P*, read over the range of the isotropic pressure the job can meet. `auto` picks for
// each sign of P* the interpolation stable over that side of the range (the fluid rule's choice
// first, so a job it already suits keeps its scheme), and only where the job's gradient_correction
// order has none, another order that has. Rows are memoised per process (pure functions of their
// key). Pressures in rho Cs^2 (P / (rho Cs^2) = 1 - rho0_eos / rho, the analysis' P0).
#pragma once
#include <string>
#include <vector>

#include "gsph/elastic/gradient_correction.hpp"
#include "gsph/elastic/pressure_range.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

// The analysed scheme, less the interpolation and the gradient-correction order.
struct SolidSchemeKey {
  int dimension = 2;
  double eta = 1, kappa = 3;
  double mu = 0;            // mu / (rho Cs^2)
  double shearDamping = 0;  // alpha_s (applied by the engine where the gradient is corrected and mu > 0)
  InterfacePressure interfacePressure = InterfacePressure::Riemann;
  Reconstruction reconstruction = Reconstruction::First;  // of the Riemann P* (4.10)
};

// One sign of P* judged over its side of the range.
struct SolidSideJudgement {
  bool met = false;  // the range reaches this side (P > 0, or P <= 0)
  Interpolation interpolation = Interpolation::Linear;
  double growth = 0;  // largest growth rate over the side's P0 (Cs / Delta x)
  std::string where;  // direction, k and mode kind of it
  bool stable = true;     // growth <= kSolidUnstableRate
  bool tolerated = false; // unstable, growth < kWeakGrowthRate (less than e^5 over 100 Delta x / Cs)
};

struct SolidRuleResult {
  bool covered = true;  // false: not judged (h/dx, kappa, mu, range outside the analysis)
  std::string note;     // why not covered, or what the judgement used
  GradientCorrection correction = GradientCorrection::Bilinear;
  bool correctionChanged = false;
  SignRule rule{};
  SolidSideJudgement positive, nonPositive;
  int rowsComputed = 0;  // solid table rows computed by this call (0: all memoised)
  double seconds = 0;    // wall time of this call
  bool acceptable() const;  // every met side stable or tolerated
  std::string explanation() const;  // for errors and verdicts: what was judged and what grows
};

inline constexpr int kSolidRuleNk = 8;  // k per direction of the rows (peak near k = 1.96 lies on the grid)
// 3-D rows: k = pi j / nk per axis (j = 1..nk along [100], [110], [111]) with 2 nk the smallest even
// slab that holds two cut-offs, so that one impulse response on 1000 (kappa = 3) to 1728 (kappa = 4)
// particles gives every k: nk = 5 at kappa = 3 and 3.5, 6 at kappa = 4.
int solidRuleNk3d(double eta, double kappa);

// `auto` for a solid (the job's order first, then, unless orderFixed (the spec names the order),
// 1, 3, 2, 4, 0 where the job's has no stable choice; 0 only if plainAllowed: no damping, no clamp
// ghosts). fluidRule: the fluid table's choice, tried first at each sign, and kept at a sign where
// nothing is stable.
SolidRuleResult solidAutoRule(const SolidSchemeKey& key, GradientCorrection jobCorrection,
                              const SolidPressureRange& range, const SignRule& fluidRule, bool plainAllowed,
                              bool orderFixed);
// The judgement of a fixed rule (a fixed interpolation, or auto as resolved).
SolidRuleResult judgeSolidRule(const SolidSchemeKey& key, GradientCorrection correction, const SignRule& rule,
                               const SolidPressureRange& range);
// Whether the analysis covers the key and range; "" or the reason.
std::string solidRuleCoverage(const SolidSchemeKey& key, const SolidPressureRange& range);

}  // namespace gsph
