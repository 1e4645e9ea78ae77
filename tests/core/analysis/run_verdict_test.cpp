// The verdict of a run (analysis/run_verdict.hpp) against the stability table computed on its own
// path (computeStabilityTable: Richardson-extrapolated differences of the engine's forces) and
// the closed-form lattice sums, for the signs each run meets.
#include "gsph/analysis/run_verdict.hpp"

#include <gtest/gtest.h>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/setup/setup.hpp"

namespace gsph {
namespace {

RunSpec wave(InterpolationChoice interp, double p0, ParameterValues extra = {}) {
  RunSpec s;
  s.scene = "sound_wave";
  s.interpolation = interp;
  s.sceneParameters = std::move(extra);
  s.sceneParameters["p0"] = p0;
  return s;
}

RunVerdict verdictOf(const RunSpec& spec) {
  const AnySetup setup = buildSetup(spec);
  return runVerdict(setup, spec.interpolation, initialPressureSigns(setup));
}

// The growth rate of one cell of the table (every branch, 16 k, |P0| = 0.5, P* mean).
double tableRate(const std::string& row, int d, int sign, double kappa) {
  TableOptions o;
  o.methods = {row};
  o.dimensions = {d};
  o.allBranches = true;
  o.nk = 16;
  o.kappa = kappa;
  o.keepCurves = false;
  for (const StabilityCell& c : computeStabilityTable(o).cells)
    if (c.sign == sign) return c.growthRate;
  ADD_FAILURE() << "no cell";
  return 0;
}

TEST(RunVerdict, ExplicitCubicUnderNegativePressureIn1DWarns) {
  const RunSpec spec = wave(InterpolationChoice::Cubic, -0.5);
  const RunVerdict v = verdictOf(spec);
  ASSERT_EQ(v.signs.size(), 2u);
  const SignVerdict& pos = v.signs[0];
  const SignVerdict& neg = v.signs[1];
  EXPECT_FALSE(pos.met);  // every initial pressure is near P0 = -0.5 rho Cs^2
  EXPECT_TRUE(neg.met);
  EXPECT_EQ(neg.interpolation, "cubic");
  EXPECT_FALSE(neg.chosenByAuto);
  EXPECT_FALSE(neg.stable);
  EXPECT_FALSE(neg.tolerated);
  const double kappa = std::get<SimulationSetup<1>>(buildSetup(spec)).kernel.kappa;
  EXPECT_NEAR(neg.growthRate, tableRate("godunov_cubic", 1, -1, kappa), 1e-4 * neg.growthRate);
  // e-folding time Delta x / (Cs growth rate): Delta x = 1/100 on the unit box, Cs = 1.
  EXPECT_NEAR(neg.eFoldingTime, 0.01 / neg.growthRate, 1e-12);
  EXPECT_TRUE(v.warns());
  EXPECT_EQ(v.field, "scheme.interpolation");
  EXPECT_NE(v.warning().find("cubic is predicted unstable for negative pressure in 1-D"), std::string::npos)
      << v.warning();
}

TEST(RunVerdict, ExplicitCubicUnderPositivePressureIn1DIsStable) {
  const RunVerdict v = verdictOf(wave(InterpolationChoice::Cubic, 0.5));
  EXPECT_TRUE(v.signs[0].met);
  EXPECT_FALSE(v.signs[1].met);
  EXPECT_TRUE(v.signs[0].stable);
  EXPECT_FALSE(v.signs[1].stable);  // judged, but this run does not meet it
  EXPECT_FALSE(v.warns());
  EXPECT_EQ(v.warning(), "");
}

TEST(RunVerdict, AutoRecordsItsChoicePerSign) {
  const RunSpec spec = wave(InterpolationChoice::Auto, -0.5);
  const AnySetup setup = buildSetup(spec);
  const auto& s = std::get<SimulationSetup<1>>(setup);
  const AutoRuleResult rule = stableSignRule(1, 1.0, s.kernel.kappa);
  const RunVerdict v = runVerdict(setup, spec.interpolation, initialPressureSigns(setup));
  EXPECT_EQ(v.signs[0].interpolation, std::string(toString(rule.rule.positive)));
  EXPECT_EQ(v.signs[1].interpolation, std::string(toString(rule.rule.nonPositive)));
  for (const SignVerdict& sv : v.signs) {
    EXPECT_TRUE(sv.chosenByAuto);
    EXPECT_TRUE(sv.stable) << sv.sign;
    EXPECT_EQ(sv.growthRate, 0.0);
  }
  EXPECT_FALSE(v.warns());
}

// Linear Godunov SPH has closed-form lattice sums: the verdict's rate is theirs (the table's
// Richardson path agrees to its own accuracy).
TEST(RunVerdict, LinearRateAgreesWithTheTable) {
  const RunSpec spec = wave(InterpolationChoice::Linear, -0.5);
  const RunVerdict v = verdictOf(spec);
  const double kappa = std::get<SimulationSetup<1>>(buildSetup(spec)).kernel.kappa;
  const double table = tableRate("godunov_linear", 1, -1, kappa);
  EXPECT_EQ(v.signs[1].stable, !(table > 0));
  EXPECT_NEAR(v.signs[1].growthRate, table, 1e-4 * std::max(table, 1e-3));
}

TEST(RunVerdict, StandardSphIsJudgedByItsMethodRow) {
  RunSpec spec = wave(InterpolationChoice::Auto, -0.5);
  spec.method = Method::StandardSPH;
  const RunVerdict v = verdictOf(spec);
  EXPECT_EQ(v.field, "scheme.method");
  EXPECT_EQ(v.signs[1].interpolation, "-");
  EXPECT_FALSE(v.signs[1].chosenByAuto);
  const double kappa = std::get<SimulationSetup<1>>(buildSetup(spec)).kernel.kappa;
  EXPECT_NEAR(v.signs[1].growthRate, tableRate("standard", 1, -1, kappa), 1e-4 * v.signs[1].growthRate);
  EXPECT_TRUE(v.warns());  // the tensile instability of standard SPH (seed §3)
}

TEST(RunVerdict, OutsideTheAnalysedRangeIsNotJudged) {
  const RunVerdict v = verdictOf(wave(InterpolationChoice::Cubic, -0.5, {{"eta", 3.5}}));
  EXPECT_FALSE(v.covered);
  EXPECT_TRUE(v.warns());
  EXPECT_NE(v.warning().find("h/dx = 3.5"), std::string::npos) << v.warning();
}

// A solid may meet both signs (the plate's range is +-c_L V_f c0 / Cs^2); its verdict is the solid
// table's over that range (setup/solid_scheme.hpp), stable for the plate's linear / cubic at G = 4.
TEST(RunVerdict, SolidMeetsBothSigns) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = 2;
  spec.sceneParameters = {{"n_thickness", 4}};
  spec.allowUnstable = true;
  const RunVerdict v = verdictOf(spec);
  EXPECT_TRUE(v.signs[0].met && v.signs[1].met);
  EXPECT_NE(v.note.find("solid table"), std::string::npos) << v.note;
  for (const SignVerdict& sv : v.signs) EXPECT_TRUE(sv.stable) << sv.sign << " " << sv.growthRate;
  EXPECT_FALSE(v.warns()) << v.warning();
  // auto accepted these interpolations (tolerable on every branch): the verdict agrees.
  EXPECT_FALSE(v.warns()) << v.warning();
}

}  // namespace
}  // namespace gsph
