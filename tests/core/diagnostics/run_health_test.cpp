// The run health summary, its warnings and thresholds (diagnostics/run_health.hpp), and the
// monitor's baseline against the indicator functions called directly.
#include <gtest/gtest.h>

#include "gsph/diagnostics/density_noise.hpp"
#include "gsph/diagnostics/run_health.hpp"
#include "gsph/engine.hpp"
#include "gsph/errors.hpp"

namespace gsph {
namespace {

HealthSample noiseSample(double t, double growth, double minP) {
  HealthSample s;
  s.t = t;
  s.step = static_cast<std::int64_t>(t * 10);
  s.noiseGrowth = growth;
  s.minPressure = minP;
  s.minPairDistanceOverDx = 1.0;
  return s;
}

TEST(RunHealth, SummaryRecordsTheFirstCrossingAndTheWorstValue) {
  const HealthThresholds limits;  // 100x, 2x, 0.1 dx
  HealthSummary h;
  EXPECT_FALSE(h.add(noiseSample(0, 1, -0.5), limits));
  EXPECT_FALSE(h.add(noiseSample(1.0, 99, -0.5), limits));  // below: no crossing
  EXPECT_TRUE(h.add(noiseSample(1.3, 120, -0.5), limits));  // the first crossing
  EXPECT_FALSE(h.add(noiseSample(2.1, 250, -0.5), limits));  // crossed already
  EXPECT_FALSE(h.add(noiseSample(3.0, 180, -0.5), limits));
  ASSERT_TRUE(h.noise.crossed);
  EXPECT_DOUBLE_EQ(h.noise.firstT, 1.3);
  EXPECT_DOUBLE_EQ(h.noise.worst, 250);
  EXPECT_DOUBLE_EQ(h.noise.worstT, 2.1);
  EXPECT_FALSE(h.bonds.crossed);
  EXPECT_FALSE(h.pairs.crossed);
  const std::vector<std::string> w = h.warnings(limits);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "short-wavelength density noise grew 250\u00d7 by t = 2.1 (above 100\u00d7 from t = 1.3; tensile instability)");
}

TEST(RunHealth, HealthyRunHasNoWarning) {
  const HealthThresholds limits;
  HealthSummary h;
  for (double t : {0.0, 1.0, 2.0}) h.add(noiseSample(t, 1.0 - 0.1 * t, -0.5), limits);
  EXPECT_FALSE(h.crossed());
  EXPECT_TRUE(h.warnings(limits).empty());
}

TEST(RunHealth, BondsAndPairsCrossTheirThresholds) {
  const HealthThresholds limits;
  HealthSample s = noiseSample(6e-5, 1, 0.1);
  s.hasBonds = true;
  s.maxBondStretch = 6.6;
  s.minPairDistanceOverDx = 0.05;
  EXPECT_EQ(crossingReason(s, limits).rfind("bonds stretched to 6.6\u00d7 their initial length at t = 6e-05 (fracture)", 0), 0u);
  HealthSummary h;
  EXPECT_TRUE(h.add(s, limits));
  EXPECT_TRUE(h.bonds.crossed);
  EXPECT_TRUE(h.pairs.crossed);
  EXPECT_DOUBLE_EQ(h.pairs.worst, 0.05);
  s.hasBonds = false;  // a fluid: no bonds, never a bond crossing
  HealthSummary fluid;
  fluid.add(s, limits);
  EXPECT_FALSE(fluid.bonds.crossed);
  // Noise growth without tension is named particle noise, not a tensile instability.
  EXPECT_NE(crossingReason(noiseSample(1, 500, 0.2), limits).find("particle noise"), std::string::npos);
}

TEST(RunHealth, ThresholdsOutsideTheirRangesNameTheField) {
  auto fieldOf = [](HealthThresholds t) -> std::string {
    try {
      checkHealthThresholds(t);
    } catch (const InvalidArgument& e) {
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(fieldOf({}), "");
  EXPECT_EQ(fieldOf({1.5, 2, 0.1}), "health_thresholds.max_noise_growth");
  EXPECT_EQ(fieldOf({std::nan(""), 2, 0.1}), "health_thresholds.max_noise_growth");
  EXPECT_EQ(fieldOf({100, 1.0, 0.1}), "health_thresholds.max_bond_stretch");
  EXPECT_EQ(fieldOf({100, 2, -0.1}), "health_thresholds.min_pair_distance_over_dx");
  EXPECT_EQ(fieldOf({100, 2, 1.0}), "health_thresholds.min_pair_distance_over_dx");
}

TEST(RunHealth, MonitorBaselineIsTheInitialNoise) {
  RunSpec spec;  // sound_wave, N = 100, the scene's defaults
  spec.sceneParameters = {{"n", 100}};
  spec.tEnd = 0.1;
  Engine engine = Engine::fromSpec(spec);
  engine.visit([](auto& sim) {
    constexpr int D = std::decay_t<decltype(sim.particles().x[0])>::RowsAtCompileTime;
    const HealthMonitor<D> monitor(sim);
    const auto& f = sim.forces();
    const double R = std::min(kNoiseRadiusInH * f.kernel().h, f.cutoff());
    const double direct = densityNoise<D>(sim.particles().x, sim.particles().rho, f.box(), f.neighbors(), R).rms;
    EXPECT_EQ(monitor.initialDensityNoise(), direct);
    const HealthSample s = monitor.sample(sim);
    EXPECT_EQ(s.noiseGrowth, direct / std::max(direct, kNoiseFloor));
    EXPECT_FALSE(s.hasBonds);  // a fluid
    EXPECT_EQ(monitor.bondCount(), 0u);
  });
}

}  // namespace
}  // namespace gsph
