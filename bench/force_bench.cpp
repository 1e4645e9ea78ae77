// Force-loop throughput: pair evaluations per second for every scheme and dimension, on a
// perturbed periodic lattice (P0 = -0.5, so `auto` exercises its negative-pressure branch).
// Counters: pairs_per_s (pair evaluations of the acceleration pass per second of one
// ForceEvaluator::evaluate with current neighbour lists: density sums, derivatives and
// accelerations); neighbours per particle within the cut-off; bytes per particle (particle
// arrays + neighbour lists with their Verlet skin). BM_NeighborBuild times a list build,
// BM_SolidSteps a step of the plate scene (particle-steps per CPU second), BM_SolidForces its
// solid passes alone.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <ctime>

#include "gsph/engine.hpp"
#include "gsph/cpu_time.hpp"
#include "gsph/simulation.hpp"

namespace {

using namespace gsph;

struct Case {
  Method method;
  InterpolationChoice interp;
  InterfacePressure pstar;
};

template <int D>
std::size_t particleBytes(const ParticleSet<D>& p) {
  const std::size_t n = p.size();
  return n * (4 * sizeof(Vec<D>) + sizeof(Mat<D>) + 4 * sizeof(double) + sizeof(std::int64_t) + 1);
}

template <int D>
void BM_Forces(benchmark::State& state) {
  const Case c{static_cast<Method>(state.range(0)), static_cast<InterpolationChoice>(state.range(1)),
               static_cast<InterfacePressure>(state.range(2))};
  const int threads = static_cast<int>(state.range(3));
  const int n = D == 1 ? 1000 : (D == 2 ? 120 : 24);
  RunSpec spec;
  spec.scene = "perturbed_lattice";
  spec.dimension = D;
  spec.sceneParameters = {{"n", n}, {"p0", -0.5}, {"displacement", 0.05}};
  spec.method = c.method;
  spec.interpolation = c.interp;
  spec.interfacePressure = c.pstar;
  spec.kappa = 3.0;
  spec.allowUnstable = true;
  omp_set_num_threads(threads);
  auto setup = std::get<SimulationSetup<D>>(buildSetup(spec));
  ForceEvaluator<D> fe(setup.box, setup.kernel, setup.eos, setup.scheme);
  ParticleSet<D> p = setup.particles;
  p.resizeDerived();
  const std::uint64_t pairsPerEvaluation = fe.evaluate(p).pairEvaluations;  // builds the lists
  std::uint64_t pairs = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    pairs += fe.evaluate(p).pairEvaluations;
    benchmark::DoNotOptimize(p.a.data());
  }
  const double cpu = processCpuSeconds() - cpu0;
  // Pair evaluations per CPU-second, summed over threads: per core, whatever the load.
  state.counters["pairs_per_cpu_s"] = static_cast<double>(pairs) / cpu;
  state.counters["pairs_per_s"] = benchmark::Counter(static_cast<double>(pairs), benchmark::Counter::kIsRate);
  state.counters["neighbours"] = static_cast<double>(pairsPerEvaluation) / p.size();
  state.counters["bytes_per_particle"] =
      static_cast<double>(particleBytes(p) + fe.neighbors().bytes()) / p.size();
  state.counters["threads"] = threads;
  state.SetLabel(std::string(toString(c.method)) + "/" + std::string(toString(c.interp)) + "/" +
                 std::string(toString(c.pstar)));
}

template <int D>
void BM_NeighborBuild(benchmark::State& state) {
  const int n = D == 1 ? 1000 : (D == 2 ? 120 : 24);
  RunSpec spec;
  spec.scene = "perturbed_lattice";
  spec.dimension = D;
  spec.sceneParameters = {{"n", n}, {"p0", -0.5}, {"displacement", 0.05}};
  omp_set_num_threads(static_cast<int>(state.range(0)));
  auto setup = std::get<SimulationSetup<D>>(buildSetup(spec));
  ForceEvaluator<D> fe(setup.box, setup.kernel, setup.eos, setup.scheme);
  NeighborList<D> nl;
  for (auto _ : state) nl.build(setup.particles.x, setup.box, fe.cutoff() + fe.skin());
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * setup.particles.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NeighborBuild<3>)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The plate scene (the 2-D plate or the 3-D periodic strip, n = range(0) particles across the
// thickness; Godunov SPH, `auto`, Riemann P*, first-order states, the solid defaults) on
// range(1) threads.
template <int D>
SimulationSetup<D> plateSetup(const benchmark::State& state) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = D;
  spec.sceneParameters = {{"n_thickness", static_cast<double>(state.range(0))}};
  if (D == 2) spec.sceneParameters["vf"] = 0.05;
  omp_set_num_threads(static_cast<int>(state.range(1)));
  return std::get<SimulationSetup<D>>(buildSetup(spec));
}

// Steps of the plate scene: the solid passes and the step's other work as a job runs them, after
// the job start.
template <int D>
void BM_SolidSteps(benchmark::State& state) {
  Simulation<D> sim(plateSetup<D>(state));
  sim.advance();  // builds the lists
  const std::size_t builds0 = sim.forces().neighbors().builds();
  std::uint64_t steps = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    sim.advance();
    ++steps;
  }
  const double cpu = processCpuSeconds() - cpu0;
  const double particleSteps = static_cast<double>(steps) * static_cast<double>(sim.particles().size());
  state.counters["particle_steps_per_cpu_s"] = particleSteps / cpu;
  state.counters["particles"] = static_cast<double>(sim.particles().size());
  state.counters["list_builds_per_step"] =
      static_cast<double>(sim.forces().neighbors().builds() - builds0) / static_cast<double>(steps);
}
BENCHMARK(BM_SolidSteps<2>)->Args({10, 1})->Iterations(600)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_SolidSteps<3>)->Args({10, 1})->Args({10, 2})->Iterations(20)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The solid passes alone (rates and forces: both pair states, the rates, the accelerations, the
// clamp ghosts) on the plate scene's initial state, the lists current: one step's evaluation.
template <int D>
void BM_SolidForces(benchmark::State& state) {
  const SimulationSetup<D> setup = plateSetup<D>(state);
  ForceEvaluator<D> fe(setup.box, setup.kernel, setup.eos, setup.scheme,
                       setup.material ? setup.material->shearModulus() : 0.0, setup.velocityGradientCorrection);
  ParticleSet<D> p = setup.particles;
  p.resizeDerived();
  for (auto& x : p.x) setup.box.wrap(x);
  fe.setClampGhosts(setup.clampGhosts);
  fe.evaluate(p);  // builds the lists
  std::uint64_t pairs = 0;
  const double cpu0 = processCpuSeconds();
  for (auto _ : state) {
    pairs += fe.evaluateSolidRates(p).pairEvaluations;
    pairs += fe.evaluateSolidForces(p).pairEvaluations;
    benchmark::DoNotOptimize(p.a.data());
  }
  const double cpu = processCpuSeconds() - cpu0;
  state.counters["pairs_per_cpu_s"] = static_cast<double>(pairs) / cpu;
  state.counters["particles"] = static_cast<double>(p.size());
}
BENCHMARK(BM_SolidForces<2>)->Args({10, 1})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_SolidForces<3>)->Args({10, 1})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void schemes(benchmark::internal::Benchmark* b) {
  for (int t : {1, 2}) {
    b->Args({int(Method::StandardSPH), int(InterpolationChoice::Linear), int(InterfacePressure::Mean), t});
    for (auto i : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Quintic, InterpolationChoice::Auto})
      b->Args({int(Method::GodunovSPH), int(i), int(InterfacePressure::Mean), t});
    b->Args({int(Method::GodunovSPH), int(InterpolationChoice::Cubic), int(InterfacePressure::Riemann), t});
  }
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
}

BENCHMARK(BM_Forces<1>)->Apply(schemes);
BENCHMARK(BM_Forces<2>)->Apply(schemes);
BENCHMARK(BM_Forces<3>)->Apply(schemes);

}  // namespace

BENCHMARK_MAIN();
