// The stability table and the auto rule against the seed paper's verdicts (seed §3-4, Figure 1;
// docs/equations.md §6), the rule's use at job start, and the output formats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/setup/setup.hpp"

namespace gsph {
namespace {

const StabilityCell& cell(const StabilityTable& t, const std::string& m, int d, int sign) {
  for (const auto& c : t.cells)
    if (c.method == m && c.dimension == d && c.sign == sign) return c;
  throw std::runtime_error("no cell " + m);
}

// The seed paper's verdicts on Godunov SPH (h = dx, P* = mean, the longitudinal mode of its §3),
// written down from its text (/work/shared/seed/000_2931e8b9009dd72d.txt, English in paper-en.md).
// Figure 1, the table itself, is an image that the text does not hold; these are the cells the
// text states, with where it states them. Independent of the engine's analysis.
struct SeedVerdict {
  int dimension;
  int sign;  // of P0
  Interpolation interpolation;
  bool stable;
  const char* where;
};
const SeedVerdict kSeedVerdicts[] = {
    {1, -1, Interpolation::Cubic, false, "seed 4.1: by Fig. 1, in 1-D at negative pressure cubic is unstable"},
    {1, -1, Interpolation::Quintic, true, "seed 4.1: ... and quintic is stable (Figs. 2, 3 confirm)"},
    {3, +1, Interpolation::Linear, true, "seed 4.2: in 3-D linear is stable at positive pressure"},
    {3, -1, Interpolation::Cubic, true, "seed 4.2: ... and cubic at negative pressure"},
    {3, -1, Interpolation::Linear, false, "seed 4.2, Fig. 5: linear at negative pressure cracks the plate"},
    // The rule the seed's author runs with (docs/equations.md §3): each choice is a stable cell.
    {1, +1, Interpolation::Cubic, true, "author's rule: 1-D cubic at P > 0"},
    {2, +1, Interpolation::Linear, true, "author's rule: 2-D linear at P > 0"},
    {2, -1, Interpolation::Cubic, true, "author's rule: 2-D cubic at P <= 0"},
};
// Seed §3 (end): "for every dimension and sign of the pressure some interpolation is stable".
// Abstract and §1: standard SPH has the tensile instability at negative pressure.

std::string methodName(Interpolation i) { return "godunov_" + std::string(toString(i)); }
int order(Interpolation i) { return i == Interpolation::Linear ? 1 : i == Interpolation::Cubic ? 3 : 5; }

TEST(StabilityTableIntegration, LongitudinalTableReproducesTheSeed) {
  TableOptions o;
  o.nk = 16;
  o.methods = {"standard", "godunov_linear", "godunov_cubic", "godunov_quintic"};
  const StabilityTable t = computeStabilityTable(o);
  for (const SeedVerdict& v : kSeedVerdicts)
    EXPECT_EQ(cell(t, methodName(v.interpolation), v.dimension, v.sign).stable, v.stable) << v.where;
  for (int d = 1; d <= 3; ++d) EXPECT_FALSE(cell(t, "standard", d, -1).stable) << d << "-D";
  for (int d = 1; d <= 3; ++d)
    for (int sign : {1, -1}) {
      bool any = false;
      for (const char* m : {"godunov_linear", "godunov_cubic", "godunov_quintic"}) any = any || cell(t, m, d, sign).stable;
      EXPECT_TRUE(any) << d << "-D sign " << sign;
    }
  // Where a cell is unstable the reported minimum is a value of its curve.
  const StabilityCell& c = cell(t, "godunov_linear", 3, -1);
  EXPECT_LT(c.minOmega2, 0);
  EXPECT_NEAR(c.growthRate, std::sqrt(-c.minOmega2), 1e-15);
  EXPECT_EQ(c.branchAtMin, "L[100]");
}

// The auto rule (the first of linear, cubic, quintic that its all-branch analysis accepts) against
// the seed: every dimension and sign has an accepted interpolation; the rule never picks one the
// seed finds unstable, and never one of higher order than one the seed finds stable (so where the
// seed rules out every lower order, as for 3-D P < 0, the rule is the seed's choice). At h = dx, for
// the kappa of the plate (3) and of the sound wave and table (4).
TEST(StabilityTableIntegration, AutoRuleAgreesWithTheSeed) {
  for (double kappa : {3.0, 4.0})
    for (int d = 1; d <= 3; ++d) {
      const AutoRuleResult r = stableSignRule(d, 1.0, kappa);
      for (int sign : {1, -1}) {
        const Interpolation pick = sign > 0 ? r.rule.positive : r.rule.nonPositive;
        const std::string what = std::to_string(d) + "-D sign " + std::to_string(sign) + " kappa " +
                                 std::to_string(kappa) + ": rule " + std::string(toString(pick));
        EXPECT_TRUE(sign > 0 ? r.positiveStable : r.nonPositiveStable) << what << " " << r.explanation;
        int lowestStable = 99;
        for (const SeedVerdict& v : kSeedVerdicts) {
          if (v.dimension != d || v.sign != sign) continue;
          if (v.stable) {
            lowestStable = std::min(lowestStable, order(v.interpolation));
          } else {
            EXPECT_NE(pick, v.interpolation) << what << "; " << v.where;
          }
        }
        EXPECT_LE(order(pick), lowestStable) << what;
      }
    }
  // The seed author's rule as the engine encodes it (godunov_paper) is the table's author's rule.
  for (int d = 1; d <= 3; ++d) {
    const SignRule paper = paperSignRule(d);
    for (int sign : {1, -1}) {
      bool listed = false;
      for (const SeedVerdict& v : kSeedVerdicts)
        listed = listed || (v.dimension == d && v.sign == sign && v.stable &&
                            v.interpolation == (sign > 0 ? paper.positive : paper.nonPositive));
      EXPECT_TRUE(listed) << d << "-D sign " << sign;
    }
  }
}

TEST(AutoRule, JobStartTakesTheRuleFromTheTable) {
  RunSpec spec;
  spec.scene = "sound_wave";
  spec.method = Method::GodunovSPH;
  spec.interpolation = InterpolationChoice::Auto;
  spec.kappa = 4.0;
  const AnySetup s = buildSetup(spec);
  const auto& setup = std::get<SimulationSetup<1>>(s);
  const AutoRuleResult r = stableSignRule(1, 1.0, 4.0);
  EXPECT_EQ(setup.scheme.interpolation.positive, r.rule.positive);
  EXPECT_EQ(setup.scheme.interpolation.nonPositive, r.rule.nonPositive);
}

TEST(AutoRule, RefusesARunWithNoStableInterpolation) {
  RunSpec spec;
  spec.scene = "sound_wave";
  spec.interpolation = InterpolationChoice::Auto;
  spec.kappa = 4.0;
  spec.sceneParameters = {{"eta", 0.7}};  // h well below dx: nothing is stable at P < 0 in 1-D
  ASSERT_FALSE(stableSignRule(1, 0.7, 4.0).nonPositiveStable);
  try {
    buildSetup(spec);
    ADD_FAILURE() << "run not refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "interpolation");
    EXPECT_NE(std::string(e.what()).find("negative pressure"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allow_unstable"), std::string::npos) << e.what();
  }
  spec.allowUnstable = true;
  EXPECT_NO_THROW(buildSetup(spec));
  spec.allowUnstable = false;
  spec.interpolation = InterpolationChoice::Quintic;  // an explicit choice is the user's
  EXPECT_NO_THROW(buildSetup(spec));
}

TEST(StabilityTable, WritesEveryCellAsJsonAndCsv) {
  TableOptions o;
  o.nk = 4;
  o.dimensions = {1};
  const StabilityTable t = computeStabilityTable(o);
  EXPECT_EQ(t.cells.size(), 2 * stabilityMethods().size());
  const std::string csv = stabilityTableCsv(t), json = stabilityTableJson(t);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + t.cells.size());
  std::size_t n = 0;
  for (std::size_t at = json.find("\"method\""); at != std::string::npos; at = json.find("\"method\"", at + 1)) ++n;
  EXPECT_EQ(n, t.cells.size());
  EXPECT_NE(json.find("\"omega2\": ["), std::string::npos);
  EXPECT_THROW(findStabilityMethod("nope"), InvalidArgument);
}

}  // namespace
}  // namespace gsph
