// Thresholds of the run health indicators (diagnostics/run_health.hpp): the spec fields
// health_thresholds.*, with their allowed ranges (docs/service.md, "Run health", argues the defaults).
#pragma once

namespace gsph {

// Spec fields health_thresholds.* (docs/service.md lists the arguments for the defaults).
struct HealthThresholds {
  double maxNoiseGrowth = 100;         // x the initial noise; allowed [2, 1e12]
  double maxBondStretch = 2;           // x the initial bond length; allowed [1.1, 1000]
  double minPairDistanceOverDx = 0.1;  // Delta x; allowed [0, 0.9], 0: never
  static constexpr double noiseGrowthMin = 2, noiseGrowthMax = 1e12;
  static constexpr double bondStretchMin = 1.1, bondStretchMax = 1000;
  static constexpr double pairDistanceMin = 0, pairDistanceMax = 0.9;
};
// Throws InvalidArgument naming health_thresholds.<field> and its allowed range.
void checkHealthThresholds(const HealthThresholds& t);

}  // namespace gsph
