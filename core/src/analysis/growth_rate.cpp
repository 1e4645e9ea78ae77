// Growth-rate measurement on the perturbed_lattice scene (see analysis/growth_rate.hpp).
#include "gsph/analysis/growth_rate.hpp"

#include <chrono>
#include <cmath>
#include <stop_token>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/schemes/pair_forces.hpp"

namespace gsph {

namespace {

// RMS displacement from the lattice sites (i + 1/2) Delta x (Delta x = 1 in the scene).
template <int D>
double rmsDisplacement(const ParticleSet<D>& p, const std::vector<Vec<D>>& site, const Box<D>& box) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += box.minimumImage(p.x[i] - site[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(p.size()));
}

template <int D>
void runLattice(SimulationSetup<D> setup, const GrowthRunSpec& g, const StabilityMethod& m, GrowthMeasurement& out) {
  if (m.rule == StabilityMethod::Rule::Paper) setup.scheme.autoRule = paperSignRule(D);
  std::vector<Vec<D>> site(setup.particles.size());
  for (std::size_t i = 0; i < site.size(); ++i)
    for (int a = 0; a < D; ++a) site[i][a] = std::floor(setup.particles.x[i][a]) + 0.5;
  Simulation<D> sim(std::move(setup));
  out.interpolationUsed = m.method == Method::GodunovSPH
                              ? std::string(toString(resolveInterpolation(sim.setup().scheme, g.sign * 1.0)))
                              : "-";
  const Box<D>& box = sim.setup().box;
  out.t.push_back(0);
  out.amplitude.push_back(rmsDisplacement<D>(sim.particles(), site, box));
  while (sim.time() < g.tMax - 1e-12) {
    sim.advance(g.tMax - sim.time());
    if (sim.firstNonFinite()) break;
    out.t.push_back(sim.time());
    out.amplitude.push_back(rmsDisplacement<D>(sim.particles(), site, box));
    if (out.amplitude.back() > g.saturation) break;
  }
}

}  // namespace

GrowthMeasurement measureGrowth(const GrowthRunSpec& g) {
  const auto t0 = std::chrono::steady_clock::now();
  const StabilityMethod& m = findStabilityMethod(g.method);
  if (g.sign != 1 && g.sign != -1) throw InvalidArgument("sign", "must be +1 or -1");
  GrowthMeasurement out;
  out.spec = g;
  // Prediction: every branch, every k of the box (k_a = 2 pi j / n, j = 1..n/2 along the axes used).
  {
    DispersionSpec s;
    s.dimension = g.dimension;
    s.method = m.method;
    s.interpolation = m.interpolation;
    s.eta = g.eta;
    s.kappa = g.kappa;
    s.p0 = g.sign * g.p0;
    if (m.rule == StabilityMethod::Rule::Paper) s.autoRule = paperSignRule(g.dimension);
    if (m.rule == StabilityMethod::Rule::FromTable) s.autoRule = stableSignRule(g.dimension, g.eta, g.kappa).rule;
    const DispersionRelation rel(s);
    for (const Branch& b : dispersionBranches(g.dimension, true)) {
      for (double k : kGrid(b, g.n / 2)) {
        const double w2 = rel.omega2(b, k);
        const double rate = std::sqrt(std::max(0.0, -w2));
        if (rate > out.predictedRate) out.predictedRate = rate, out.predictedBranch = b.name, out.predictedK = k;
      }
    }
  }
  RunSpec spec;
  spec.scene = "perturbed_lattice";
  spec.dimension = g.dimension;
  spec.sceneParameters = {{"n", g.n}, {"p0", g.sign * g.p0}, {"displacement", g.displacement}, {"eta", g.eta},
                          {"seed", static_cast<double>(g.seed)}};
  spec.method = m.method;
  spec.interpolation = m.interpolation;
  spec.interfacePressure = InterfacePressure::Mean;
  spec.kappa = g.kappa;
  spec.cfl = g.cfl;
  spec.tEnd = g.tMax;
  spec.allowUnstable = true;  // unstable cells are run on purpose
  AnySetup setup = buildSetup(spec);
  std::visit([&]<int D>(SimulationSetup<D>& s) { runLattice<D>(std::move(s), g, m, out); }, setup);
  out.tEnd = out.t.back();
  const double A0 = out.amplitude.front();
  double Amax = A0;
  for (double a : out.amplitude) Amax = std::max(Amax, a);
  out.lnGrowth = std::log(Amax / A0);
  // Exponential window: from e^2.5 A0 (the fastest mode dominates) to the end of the run.
  const double lo = std::log(A0) + 2.5;
  double st = 0, sa = 0, stt = 0, sta = 0;
  int cnt = 0;
  for (std::size_t i = 0; i < out.t.size(); ++i) {
    const double la = std::log(out.amplitude[i]);
    if (la < lo) continue;
    if (cnt == 0) out.fitStart = out.t[i];
    out.fitEnd = out.t[i];
    st += out.t[i], sa += la, stt += out.t[i] * out.t[i], sta += out.t[i] * la;
    ++cnt;
  }
  out.growing = cnt >= 5 && out.fitEnd - out.fitStart > 0;
  if (out.growing) out.measuredRate = (cnt * sta - st * sa) / (cnt * stt - st * st);
  if (out.predictedRate > kWeakGrowthRate) {
    out.pass = out.growing && std::abs(out.measuredRate / out.predictedRate - 1.0) <= 0.1;
    out.criterion = "measured rate within 10% of the predicted rate";
  } else {
    out.pass = out.lnGrowth <= out.predictedRate * out.tEnd + std::log(kAmplitudeAllowance);
    out.criterion = "ln(max A / A0) <= predicted rate * t + ln " + std::to_string(kAmplitudeAllowance);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gsph
