// The stability table against the seed's statements (seed §3, docs/equations.md §6), the auto rule
// against the table, its use at job start, and the output formats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

TEST(StabilityTableIntegration, LongitudinalTableReproducesTheSeed) {
  TableOptions o;
  o.nk = 16;
  o.methods = {"standard", "godunov_linear", "godunov_cubic", "godunov_quintic"};
  const StabilityTable t = computeStabilityTable(o);
  for (int d = 1; d <= 3; ++d) EXPECT_FALSE(cell(t, "standard", d, -1).stable) << d << "-D";
  EXPECT_FALSE(cell(t, "godunov_cubic", 1, -1).stable);
  EXPECT_TRUE(cell(t, "godunov_quintic", 1, -1).stable);
  EXPECT_TRUE(cell(t, "godunov_linear", 3, 1).stable);
  EXPECT_FALSE(cell(t, "godunov_linear", 3, -1).stable);
  EXPECT_TRUE(cell(t, "godunov_cubic", 3, -1).stable);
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

// The rule is the first of linear, cubic, quintic that the all-branch table finds stable, else
// the first whose growth stays below kRuleTolerableRate on every branch.
TEST(StabilityTableIntegration, AutoRuleFollowsTheAllBranchTable) {
  TableOptions o;
  o.nk = 16;
  o.allBranches = true;
  o.dimensions = {1, 2};
  o.methods = {"godunov_linear", "godunov_cubic", "godunov_quintic"};
  const StabilityTable t = computeStabilityTable(o);
  for (int d : {1, 2}) {
    const AutoRuleResult r = stableSignRule(d, o.eta, o.kappa);
    for (int sign : {1, -1}) {
      std::string stable, tolerable;
      for (const char* m : {"godunov_linear", "godunov_cubic", "godunov_quintic"}) {
        const StabilityCell& c = cell(t, m, d, sign);
        if (stable.empty() && c.stable) stable = c.interpolationUsed;
        if (tolerable.empty() && c.growthRate < kRuleTolerableRate) tolerable = c.interpolationUsed;
      }
      const std::string expected = stable.empty() ? tolerable : stable;
      ASSERT_FALSE(expected.empty()) << d << "-D sign " << sign;
      EXPECT_EQ(std::string(toString(sign > 0 ? r.rule.positive : r.rule.nonPositive)), expected) << d << "-D sign " << sign;
      EXPECT_TRUE(sign > 0 ? r.positiveStable : r.nonPositiveStable);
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
