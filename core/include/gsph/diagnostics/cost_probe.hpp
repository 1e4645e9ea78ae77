// A short timed run of a setup on the calling thread: what one step of the run costs here (pair
// evaluations, CPU seconds) and its initial CFL time step (docs/equations.md §8). The service
// estimates a job's CPU time from it before running the job (docs/service.md, "Dry run").
#pragma once
#include <cstddef>
#include <cstdint>

#include "gsph/any_setup.hpp"

namespace gsph {

struct CostProbe {
  std::size_t particles = 0;
  double initialDt = 0;            // the CFL step of the initial state
  std::uint64_t pairsPerStep = 0;  // pair evaluations of the first step
  int steps = 0;                   // steps timed
  std::uint64_t pairsTimed = 0;    // pair evaluations of the timed steps
  double cpuSeconds = 0;           // CPU time of the timed steps (this thread)
};

// Builds the engine on a copy of the setup, takes one untimed step (neighbour list and caches
// warm up), then times steps until maxSteps or cpuBudget seconds of this thread's CPU time.
// maxSteps = 0 times nothing (only the counts and the time step).
CostProbe probeCost(const AnySetup& setup, int maxSteps, double cpuBudget);

// Steps a run of the setup to tEnd takes at the initial time step, plus one landing step per
// output time (Simulation::run lands exactly on each).
std::uint64_t estimatedSteps(const CostProbe& probe, double t0, double tEnd, double outputInterval);

}  // namespace gsph
