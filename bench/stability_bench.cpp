// Cost of the stability analyser (docs/stability.md): one omega^2 from the engine linearisation
// per dimension and scheme, the closed form, the auto rule at job start (uncached), and the
// longitudinal (64 k per branch) and all-branch (32 k) tables at kappa = 4.
#include <benchmark/benchmark.h>

#include <numbers>

#include "gsph/analysis/stability_table.hpp"

namespace {

using namespace gsph;

DispersionSpec spec(int d, InterpolationChoice i) {
  DispersionSpec s;
  s.dimension = d;
  s.method = Method::GodunovSPH;
  s.interpolation = i;
  s.p0 = -0.5;
  s.kappa = 4.0;
  return s;
}

void BM_Omega2Numeric(benchmark::State& st) {
  const int d = static_cast<int>(st.range(0));
  const InterpolationChoice i = static_cast<InterpolationChoice>(st.range(1));
  const DispersionRelation rel(spec(d, i));
  const Branch b = dispersionBranches(d, false).front();
  for (auto _ : st) benchmark::DoNotOptimize(rel.omega2(b, std::numbers::pi));
  st.SetLabel(std::to_string(d) + "-D " + std::string(toString(i)) + ", k = pi/dx, 4 force evaluations");
}
BENCHMARK(BM_Omega2Numeric)->ArgsProduct({{1, 2, 3}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

void BM_Omega2ClosedForm(benchmark::State& st) {
  const int d = static_cast<int>(st.range(0));
  const DispersionRelation rel(spec(d, InterpolationChoice::Linear));
  const Branch b = dispersionBranches(d, false).front();
  for (auto _ : st) benchmark::DoNotOptimize(rel.omega2ClosedForm(b, std::numbers::pi));
}
BENCHMARK(BM_Omega2ClosedForm)->DenseRange(1, 3)->Unit(benchmark::kMicrosecond);

// A new kappa each iteration defeats the per-process cache, as at the first job of a kind.
void BM_AutoRuleColdStart(benchmark::State& st) {
  const int d = static_cast<int>(st.range(0));
  double kappa = 3.0;
  for (auto _ : st) {
    kappa += 1e-7;
    benchmark::DoNotOptimize(stableSignRule(d, 1.0, kappa));
  }
  st.SetLabel(std::to_string(d) + "-D, h = dx, kappa = 3");
}
BENCHMARK(BM_AutoRuleColdStart)->DenseRange(1, 3)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_Table(benchmark::State& st) {
  TableOptions o;
  o.kappa = 4.0;
  o.allBranches = st.range(0) != 0;
  o.nk = static_cast<int>(st.range(1));
  o.keepCurves = false;
  long n = 0;
  for (auto _ : st) n = computeStabilityTable(o).omega2Evaluations;
  st.counters["omega2"] = static_cast<double>(n);
  st.SetLabel(o.allBranches ? "all branches" : "longitudinal");
}
// All branches at 32 k: 64 k would need 128^3-particle slabs along [111].
BENCHMARK(BM_Table)->Args({0, 64})->Args({1, 32})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
