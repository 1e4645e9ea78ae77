// The health of a run while it runs (docs/service.md, "Run health"; docs/equations.md §10):
// three indicators sampled at progress and snapshot cadence, never every step,
//   - growth of the short-wavelength density noise (10.1) since t = 0,
//   - the largest stretch of the nearest-neighbour bonds of t = 0 (10.2; solids),
//   - the smallest pair distance in Delta x (10.3),
// their thresholds, and the running summary a job's final verdict is written from.
#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gsph/diagnostics/bond_stretch.hpp"
#include "gsph/diagnostics/health_thresholds.hpp"
#include "gsph/simulation.hpp"

namespace gsph {

// Initial noise below this (relative density) counts as this: growth is measured against at
// least 1e-4, so that a start without noise (a lattice with a uniform density: the plate's
// initial noise is exactly 0) reads growth only once its particle-scale noise exceeds 1e-2 at
// the default 100x. A smooth deformation leaves a residual of its own on a coarse lattice (the
// 2-D plate at n_thickness = 4 peaks at 1.4e-3, 14x this floor), well above round-off (1e-16).
inline constexpr double kNoiseFloor = 1e-4;
// Noise radius: R = min(kNoiseRadiusInH h, cut-off), wider than the kernel's 1-sigma scale so
// that a lattice-scale zig-zag averages out and a long wave does not (10.1).
inline constexpr double kNoiseRadiusInH = 3.0;


struct HealthSample {
  std::int64_t step = 0;
  double t = 0;
  double densityNoise = 0;         // (10.1), relative density
  double initialDensityNoise = 0;  // the same at t = 0
  double noiseGrowth = 1;          // densityNoise / max(initialDensityNoise, kNoiseFloor)
  bool hasBonds = false;           // solids: bonds were recorded at t = 0
  double maxBondStretch = 0;       // (10.2), current / initial length; 0 without bonds
  double minPairDistanceOverDx = std::numeric_limits<double>::infinity();  // (10.3)
  double minPressure = 0;          // smallest P (names a noise growth under tension "tensile")
  // Fallbacks of the last step: Godunov pairs whose spline V(s) went negative (linear V used;
  // docs/equations.md §3) and solid particles whose gradient correction fell below its order (§5).
  std::uint64_t negativeVolumePairs = 0;
  std::uint64_t gradientOrderDrops = 0;
};

// What crossed its threshold, when first, and the worst value seen.
struct IndicatorHistory {
  bool crossed = false;
  double firstT = 0, worst = 0, worstT = 0;
  std::int64_t firstStep = 0;
  bool underTension = false;  // P < 0 somewhere when it first crossed (density noise)
};

// The largest count of a fallback per sample and when it first appeared (not stored in
// checkpoints: after a resume it covers the resumed part of the run).
struct FallbackHistory {
  std::uint64_t most = 0;
  double firstT = 0, mostT = 0;
  void add(std::uint64_t count, double t) {
    if (count > 0 && most == 0) firstT = t;
    if (count > most) most = count, mostT = t;
  }
};

struct HealthSummary {
  IndicatorHistory noise, bonds, pairs;  // pairs.worst: the smallest distance (Delta x)
  FallbackHistory negativeVolume, gradientOrder;
  bool sampled = false;
  // Adds a sample; returns true when it makes an indicator cross that had not crossed before.
  bool add(const HealthSample& s, const HealthThresholds& limits);
  bool crossed() const { return noise.crossed || bonds.crossed || pairs.crossed; }
  // One line per crossed indicator, e.g. "short-wavelength density noise grew 250x by t = 2.1
  // (above 100x from t = 1.3; tensile instability)"; empty for a healthy run.
  std::vector<std::string> warnings(const HealthThresholds& limits) const;
  // One line per fallback seen (not instabilities), e.g. "the spline V(s) went negative in up to
  // 12 pairs of a step (linear V used; first at t = 0.01)"; empty if none.
  std::vector<std::string> fallbackNotes() const;
};

// The line of the indicator a sample crossed (for the reason of a stopped run); "" if none.
std::string crossingReason(const HealthSample& s, const HealthThresholds& limits);

// The fallback counts of a sample, which come from the last force evaluation.
struct HealthFallbacks {
  std::uint64_t negativeVolumePairs = 0;
  std::uint64_t gradientOrderDrops = 0;
};

// The t = 0 baseline of one run and the sampler of its state.
template <int D>
class HealthMonitor {
 public:
  // From the run's initial state (t = 0; a resumed run passes a freshly built engine).
  explicit HealthMonitor(const Simulation<D>& initial);
  HealthSample sample(const Simulation<D>& sim) const;
  // The same indicators of a state held as a bare particle set in the run's particle order (a
  // distributed run's set gathered by global index), from neighbour lists built here; the
  // fallbacks are the caller's (they need the evaluation's pair states).
  HealthSample sample(const ParticleSet<D>& p, std::int64_t step, double t, const HealthFallbacks& fallbacks) const;
  double initialDensityNoise() const { return initialNoise_; }
  std::size_t bondCount() const { return bonds_.size(); }

 private:
  HealthSample indicators(const ParticleSet<D>& p, const NeighborList<D>& neighbors, std::int64_t step, double t) const;
  double noiseOf(const ParticleSet<D>& p, const NeighborList<D>& neighbors) const;
  Box<D> box_;
  double noiseRadius_ = 0, cutoff_ = 0, dx_ = 1;
  double initialNoise_ = 0;
  std::vector<Bond> bonds_;
};

}  // namespace gsph
