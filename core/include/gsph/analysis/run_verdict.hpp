// The linear-stability verdict of one run (docs/stability.md, "The verdict of a job"): the
// scheme as it runs (method, the interpolation its pairs use at each sign of P*, `auto`
// resolved), judged by the analyser of the stability table (signStability,
// analysis/stability_table.hpp, docs/equations.md §6) for the run's dimension, h/Delta x and
// kappa, at each pressure sign the run may meet. It warns where the auto rule would refuse: a
// growth rate of kRuleTolerableRate Cs/Delta x or more at a sign the run may meet.
#pragma once
#include <string>
#include <vector>

#include "gsph/any_setup.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

// |P0| of the analysis, rho Cs^2: the convention of the auto rule (signStability).
inline constexpr double kVerdictP0 = 0.5;

// The pressure signs a run may meet: a fluid those of its initial pressures, a solid both (its
// stress changes sign as it deforms).
struct PressureSigns {
  bool positive = false, nonPositive = false;
};
// From the engine's own density sums on the initial state (one density and force evaluation).
PressureSigns initialPressureSigns(const AnySetup& setup);

struct SignVerdict {
  int sign = 1;               // +1: P* > 0, -1: P* <= 0
  bool met = false;           // the run may meet this sign
  std::string interpolation;  // what the pairs use at this sign ("-" for standard SPH)
  bool chosenByAuto = false;  // `auto` chose it
  bool stable = true;
  bool tolerated = false;   // unstable, but slower than kRuleTolerableRate (accepted by the auto rule)
  double growthRate = 0;    // largest predicted growth rate, Cs/Delta x (0 when stable)
  double eFoldingTime = 0;  // Delta x / (Cs growthRate) in the run's time unit; 0 when stable
  std::string branch;       // where omega^2 is smallest
  double kAtMin = 0;        // 1/Delta x
};

struct RunVerdict {
  bool covered = true;  // h/Delta x and kappa inside the analyser's ranges
  std::string note;     // why not covered; for solids, what the analysis leaves out
  int dimension = 1;
  double eta = 1, kappa = 3, p0 = kVerdictP0;
  std::string field;               // the spec field that chose the scheme: scheme.interpolation or scheme.method
  std::vector<SignVerdict> signs;  // +1 then -1
  // A met sign predicted unstable beyond toleration, or a run the analysis does not cover.
  bool warns() const;
  // One line for the user, without the field ("" when warns() is false).
  std::string warning() const;
  // One line: each sign's interpolation and judgement, then the note (gsphd run prints it).
  std::string summary() const;
};

// The verdict of a built setup (buildSetup) for the spec's interpolation choice.
RunVerdict runVerdict(const AnySetup& setup, InterpolationChoice choice, const PressureSigns& met);

}  // namespace gsph
