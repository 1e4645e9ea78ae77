// Run health indicators, their thresholds and the summary (see diagnostics/run_health.hpp;
// docs/equations.md §10).
#include "gsph/diagnostics/run_health.hpp"

#include <algorithm>
#include <cstdio>

#include "gsph/diagnostics/density_noise.hpp"
#include "gsph/errors.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {
std::string g3(double v) { return formatNumber("%.3g", v); }

void checkIn(const char* field, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi))
    throw InvalidArgument(std::string("health_thresholds.") + field,
                          "got " + g3(v) + ", allowed range [" + g3(lo) + ", " + g3(hi) + "] " + unit);
}

std::string noiseLine(double growth, double t, const IndicatorHistory* h, const HealthThresholds& limits,
                      bool underTension) {
  std::string s = "short-wavelength density noise grew " + g3(growth) + "\u00d7 by t = " + g3(t);
  s += " (";
  if (h && h->firstT < t) s += "above " + g3(limits.maxNoiseGrowth) + "\u00d7 from t = " + g3(h->firstT) + "; ";
  return s + (underTension ? "tensile instability)" : "particle noise)");
}
std::string bondLine(double stretch, double t, const IndicatorHistory* h, const HealthThresholds& limits) {
  std::string s = "bonds stretched to " + g3(stretch) + "\u00d7 their initial length at t = " + g3(t) + " (";
  if (h && h->firstT < t) s += "above " + g3(limits.maxBondStretch) + "\u00d7 from t = " + g3(h->firstT) + "; ";
  return s + "fracture)";
}
std::string pairLine(double d, double t, const IndicatorHistory* h, const HealthThresholds& limits) {
  std::string s = "particles came within " + g3(d) + " \u0394x of each other at t = " + g3(t) + " (";
  if (h && h->firstT < t) s += "below " + g3(limits.minPairDistanceOverDx) + " \u0394x from t = " + g3(h->firstT) + "; ";
  return s + "particle clumping)";
}

bool noiseCrosses(const HealthSample& s, const HealthThresholds& l) { return s.noiseGrowth > l.maxNoiseGrowth; }
bool bondsCross(const HealthSample& s, const HealthThresholds& l) {
  return s.hasBonds && s.maxBondStretch > l.maxBondStretch;
}
bool pairsCross(const HealthSample& s, const HealthThresholds& l) {
  return s.minPairDistanceOverDx < l.minPairDistanceOverDx;
}
}  // namespace

void checkHealthThresholds(const HealthThresholds& t) {
  using T = HealthThresholds;
  checkIn("max_noise_growth", t.maxNoiseGrowth, T::noiseGrowthMin, T::noiseGrowthMax, "(times the initial noise)");
  checkIn("max_bond_stretch", t.maxBondStretch, T::bondStretchMin, T::bondStretchMax, "(times the initial length)");
  checkIn("min_pair_distance_over_dx", t.minPairDistanceOverDx, T::pairDistanceMin, T::pairDistanceMax,
          "(Delta x; 0: never)");
}

bool HealthSummary::add(const HealthSample& s, const HealthThresholds& l) {
  const bool first = !sampled;
  sampled = true;
  bool newly = false;
  auto track = [&](IndicatorHistory& h, bool crosses, double value, bool worse) {
    if (first || worse) {
      h.worst = value;
      h.worstT = s.t;
    }
    if (crosses && !h.crossed) {
      h.crossed = true;
      h.firstT = s.t;
      h.firstStep = s.step;
      h.underTension = s.minPressure < 0;
      newly = true;
    }
  };
  track(noise, noiseCrosses(s, l), s.noiseGrowth, s.noiseGrowth > noise.worst);
  track(bonds, bondsCross(s, l), s.maxBondStretch, s.maxBondStretch > bonds.worst);
  track(pairs, pairsCross(s, l), s.minPairDistanceOverDx, s.minPairDistanceOverDx < pairs.worst);
  negativeVolume.add(s.negativeVolumePairs, s.t);
  gradientOrder.add(s.gradientOrderDrops, s.t);
  return newly;
}

std::vector<std::string> HealthSummary::fallbackNotes() const {
  std::vector<std::string> out;
  if (negativeVolume.most > 0)
    out.push_back("the spline V(s) went negative inside up to " + std::to_string(negativeVolume.most) +
                  " pairs of a sampled step (linear V used there; first at t = " + g3(negativeVolume.firstT) +
                  ", most at t = " + g3(negativeVolume.mostT) + ")");
  if (gradientOrder.most > 0)
    out.push_back("the corrected velocity gradient fell below its order at up to " +
                  std::to_string(gradientOrder.most) + " particles of a sampled step (moments near-singular; first at t = " +
                  g3(gradientOrder.firstT) + ", most at t = " + g3(gradientOrder.mostT) + ")");
  return out;
}

std::vector<std::string> HealthSummary::warnings(const HealthThresholds& l) const {
  std::vector<std::string> out;
  if (noise.crossed) out.push_back(noiseLine(noise.worst, noise.worstT, &noise, l, noise.underTension));
  if (bonds.crossed) out.push_back(bondLine(bonds.worst, bonds.worstT, &bonds, l));
  if (pairs.crossed) out.push_back(pairLine(pairs.worst, pairs.worstT, &pairs, l));
  return out;
}

std::string crossingReason(const HealthSample& s, const HealthThresholds& l) {
  if (noiseCrosses(s, l))
    return noiseLine(s.noiseGrowth, s.t, nullptr, l, s.minPressure < 0) + ", above health_thresholds.max_noise_growth " +
           g3(l.maxNoiseGrowth);
  if (bondsCross(s, l))
    return bondLine(s.maxBondStretch, s.t, nullptr, l) + ", above health_thresholds.max_bond_stretch " +
           g3(l.maxBondStretch);
  if (pairsCross(s, l))
    return pairLine(s.minPairDistanceOverDx, s.t, nullptr, l) + ", below health_thresholds.min_pair_distance_over_dx " +
           g3(l.minPairDistanceOverDx);
  return "";
}

template <int D>
HealthMonitor<D>::HealthMonitor(const Simulation<D>& initial)
    : box_(initial.forces().box()),
      noiseRadius_(std::min(kNoiseRadiusInH * initial.forces().kernel().h, initial.forces().cutoff())),
      cutoff_(initial.forces().cutoff()), dx_(initial.setup().dx) {
  const auto& p = initial.particles();
  initialNoise_ = noiseOf(p, initial.forces().neighbors());
  if (p.isSolid()) bonds_ = nearestNeighbourBonds<D>(p.x, box_, initial.forces().neighbors());
}

template <int D>
double HealthMonitor<D>::noiseOf(const ParticleSet<D>& p, const NeighborList<D>& neighbors) const {
  return densityNoise<D>(p.x, p.rho, box_, neighbors, noiseRadius_).rms;
}

template <int D>
HealthSample HealthMonitor<D>::indicators(const ParticleSet<D>& p, const NeighborList<D>& neighbors, std::int64_t step,
                                          double t) const {
  HealthSample s;
  s.step = step;
  s.t = t;
  s.densityNoise = noiseOf(p, neighbors);
  s.initialDensityNoise = initialNoise_;
  s.noiseGrowth = s.densityNoise / std::max(initialNoise_, kNoiseFloor);
  s.hasBonds = !bonds_.empty();
  s.maxBondStretch = maxBondStretch<D>(p.x, box_, bonds_);
  s.minPairDistanceOverDx = minPairDistance<D>(p.x, box_, neighbors) / dx_;
  s.minPressure = p.P.empty() ? 0.0 : *std::min_element(p.P.begin(), p.P.end());
  return s;
}

template <int D>
HealthSample HealthMonitor<D>::sample(const Simulation<D>& sim) const {
  HealthSample s = indicators(sim.particles(), sim.forces().neighbors(), sim.step(), sim.time());
  s.negativeVolumePairs = sim.forces().negativeVolumePairs(sim.particles());
  s.gradientOrderDrops = sim.diagnostics().gradientOrderDrops;
  return s;
}

template <int D>
HealthSample HealthMonitor<D>::sample(const ParticleSet<D>& p, std::int64_t step, double t,
                                      const HealthFallbacks& fallbacks) const {
  // Lists of the noise radius R only (the build is most of a sample's cost; R <= the cut-off, so
  // about (R / cut-off)^D of the pairs), sorted by j as the run's own: the noise sums run over
  // the same neighbours in the same order, and the closest pair is the same unless it is R or
  // more apart, when the lists of the cut-off are built to find it.
  NeighborList<D> neighbors;
  neighbors.build(p.x, box_, noiseRadius_);
  HealthSample s = indicators(p, neighbors, step, t);
  if (!(s.minPairDistanceOverDx * dx_ < noiseRadius_) && noiseRadius_ < cutoff_) {
    neighbors.build(p.x, box_, cutoff_);
    s.minPairDistanceOverDx = minPairDistance<D>(p.x, box_, neighbors) / dx_;
  }
  s.negativeVolumePairs = fallbacks.negativeVolumePairs;
  s.gradientOrderDrops = fallbacks.gradientOrderDrops;
  return s;
}

template class HealthMonitor<1>;
template class HealthMonitor<2>;
template class HealthMonitor<3>;

}  // namespace gsph
