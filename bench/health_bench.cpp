// Cost of the run health sample (diagnostics/run_health.hpp) against one step of the same run,
// one thread: the 1-D sound wave (N = 100 and 10^4, kappa 5), the 2-D plate (a solid: bonds
// too) and a 2-D perturbed lattice of 120^2. The sample is taken at progress cadence (0.1 s of
// wall time by default) and at snapshots, so its share of a run is sample / (steps per
// progress period x step), far below sample / step.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "gsph/diagnostics/run_health.hpp"
#include "gsph/engine.hpp"

namespace {

using namespace gsph;

RunSpec caseSpec(int which) {
  RunSpec spec;
  switch (which) {
    case 0: spec.sceneParameters = {{"n", 100}}; break;
    case 1: spec.sceneParameters = {{"n", 10000}}; break;
    case 2: spec.scene = "plate"; break;
    default:
      spec.scene = "perturbed_lattice";
      spec.dimension = 2;
      spec.sceneParameters = {{"n", 120}, {"p0", 0.5}, {"displacement", 0.05}};
      break;
  }
  spec.tEnd = 1e9;
  return spec;
}

const char* caseName(int which) {
  static const char* names[] = {"sound_wave_N100", "sound_wave_N10000", "plate_2d", "lattice_2d_120x120"};
  return names[which];
}

void BM_Step(benchmark::State& state) {
  omp_set_num_threads(1);
  Engine engine = Engine::fromSpec(caseSpec(static_cast<int>(state.range(0))));
  engine.visit([&](auto& sim) {
    sim.advance();
    for (auto _ : state) benchmark::DoNotOptimize(sim.advance());
  });
  state.SetLabel(caseName(static_cast<int>(state.range(0))));
}

void BM_HealthSample(benchmark::State& state) {
  omp_set_num_threads(1);
  Engine engine = Engine::fromSpec(caseSpec(static_cast<int>(state.range(0))));
  engine.visit([&](auto& sim) {
    constexpr int D = std::decay_t<decltype(sim.particles().x[0])>::RowsAtCompileTime;
    const HealthMonitor<D> monitor(sim);
    sim.advance();
    for (auto _ : state) benchmark::DoNotOptimize(monitor.sample(sim));
    state.counters["bonds"] = static_cast<double>(monitor.bondCount());
  });
  state.SetLabel(caseName(static_cast<int>(state.range(0))));
}

BENCHMARK(BM_Step)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HealthSample)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
