// Theory against simulation, coarse version (docs/equations.md §6): perturbed-lattice runs with
// P* = mean measure growth rates that match the dispersion relation's prediction within 10 %,
// and stable cells do not grow. The full version is `gsph-stability confirm` (docs/stability.md).
#include <gtest/gtest.h>

#include "gsph/setup/growth_run.hpp"
#include "gsph/analysis/stability_table.hpp"

namespace gsph {
namespace {

GrowthMeasurement run(const std::string& method, int d, int sign, int n) {
  GrowthRunSpec g;
  g.method = method;
  g.dimension = d;
  g.sign = sign;
  g.n = n;
  g.kappa = 4.05;  // no lattice shell on the cut-off (see docs/stability.md)
  g.tMax = 60;
  return measureGrowth(g);
}

void expectPass(const GrowthMeasurement& m) {
  EXPECT_TRUE(m.pass) << m.spec.method << " " << m.spec.dimension << "-D sign " << m.spec.sign << ": predicted "
                      << m.predictedRate << ", measured " << m.measuredRate << ", ln growth " << m.lnGrowth << " ("
                      << m.criterion << ")";
}

TEST(GrowthRateIntegration, OneDimensionalCellsMatchThePrediction) {
  for (const auto& m : stabilityMethods())
    for (int sign : {1, -1}) {
      const GrowthMeasurement g = run(m.name, 1, sign, 32);
      expectPass(g);
      if (g.predictedRate > kWeakGrowthRate) {
        EXPECT_TRUE(g.growing);
      }
    }
}

TEST(GrowthRateIntegration, TwoDimensionalCellsMatchThePrediction) {
  // Standard SPH at P0 > 0 grows on a transverse branch only; cubic at P0 > 0 fastest off the
  // symmetry lines; auto must not grow at either sign.
  expectPass(run("standard", 2, 1, 16));
  expectPass(run("godunov_linear", 2, -1, 16));
  const GrowthMeasurement cubic = run("godunov_cubic", 2, 1, 16);
  expectPass(cubic);
  EXPECT_GT(cubic.predictedRate, cubic.predictedLineRate);
  for (int sign : {1, -1}) {
    const GrowthMeasurement a = run("godunov_auto", 2, sign, 16);
    expectPass(a);
    EXPECT_LT(a.lnGrowth, 1.0);
  }
}

}  // namespace
}  // namespace gsph
