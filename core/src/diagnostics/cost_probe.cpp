// Timed probe of a setup (see diagnostics/cost_probe.hpp).
#include "gsph/diagnostics/cost_probe.hpp"
#include "gsph/cpu_time.hpp"

#include <time.h>

#include <cmath>

namespace gsph {

namespace {

template <int D>
CostProbe probe(const SimulationSetup<D>& setup, int maxSteps, double cpuBudget) {
  Simulation<D> sim(setup);
  CostProbe out;
  out.particles = sim.particles().size();
  out.initialDt = sim.stableTimeStep();
  out.pairsPerStep = sim.advance().diagnostics.pairEvaluations;
  const double start = threadCpuSeconds();
  while (out.steps < maxSteps && threadCpuSeconds() - start < cpuBudget) {
    out.pairsTimed += sim.advance().diagnostics.pairEvaluations;
    ++out.steps;
  }
  out.cpuSeconds = threadCpuSeconds() - start;
  return out;
}
}  // namespace

CostProbe probeCost(const AnySetup& setup, int maxSteps, double cpuBudget) {
  return std::visit([&](const auto& s) { return probe(s, maxSteps, cpuBudget); }, setup);
}

std::uint64_t estimatedSteps(const CostProbe& p, double t0, double tEnd, double outputInterval) {
  if (!(p.initialDt > 0) || !(tEnd > t0)) return 0;
  double steps = std::ceil((tEnd - t0) / p.initialDt);
  if (outputInterval > 0) steps += std::floor((tEnd - t0) / outputInterval);
  return static_cast<std::uint64_t>(steps);
}

}  // namespace gsph
