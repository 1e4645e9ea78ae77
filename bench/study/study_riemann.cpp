// The Riemann problems of the study (riemann_problem scene, docs/equations.md (9.5)): a shock tube
// rho_L/rho_R = 2 at rest, a collision u_L = -u_R = Cs, and a pull-apart u_L = -u_R = -0.5 Cs with
// P0 = 0, whose middle state rho* = e^-0.5 is at P* = -0.39 rho0 Cs^2 (tension). Standard SPH
// runs with Monaghan viscosity (docs/equations.md §7), Godunov SPH with its Riemann P* alone.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <stop_token>

#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/scenes/scenes.hpp"
#include "study_runs.hpp"
#include "gsph/cpu_time.hpp"

namespace gsph::study {

namespace {

// The pull-apart's noise (riemannPlateauNoise): the spacing irregularity of the particles in the
// uniform middle state at least 3 h from the fans' tails, counted from the time that plateau holds
// kPlateauMinimum particles, over its initial level on the whole lattice. 3 h: the kernel's
// smoothing of the tails' kinks reaches about 2-3 h; the fans themselves (smooth profiles, whose
// early few-h width dominated an earlier measure over fixed particles) stay outside.
constexpr double kTailMarginInH = 3.0;
constexpr std::size_t kPlateauMinimum = 16;

}  // namespace

RunSpec riemannSpec(const RunRequest& r, RunSpec s) {
  s.scene = "riemann_problem";
  s.dimension = 1;
  s.sceneParameters = {{"n", r.resolution}};
  if (r.scene == SceneKind::Collision) s.sceneParameters.insert({{"rho_l", 1.0}, {"u_l", 1.0}, {"u_r", -1.0}});
  if (r.scene == SceneKind::PullApart)
    s.sceneParameters.insert({{"rho_l", 1.0}, {"u_l", -0.5}, {"u_r", 0.5}, {"p0", 0.0}, {"noise", kPullApartNoise},
                              {"velocity_width", kPullApartVelocityWidth}});
  s.artificialViscosity = r.variant.method != Method::GodunovSPH;  // the standard schemes' shock capturing
  return s;
}

double riemannDefaultEnd(const RunRequest& r) {
  return r.scene == SceneKind::PullApart ? 100.0 / r.resolution : 0.1;
}

void runRiemann(RunResult& out, const RunSpec& spec, SimulationSetup<1> setup, const RunRequest& r, double tEnd) {
  const ParameterValues params =
      resolveParameters(findScene("riemann_problem").info.parameters, spec.sceneParameters, "scene_parameters");
  const double cpu0 = processCpuSeconds();
  std::vector<std::size_t> all(setup.particles.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const double noise0 = spacingNoise(setup.particles, all), margin = kTailMarginInH * setup.kernel.h;
  Simulation<1> sim(std::move(setup));
  double diagCpu = 0;
  double noiseMax = 0;
  std::stop_source stop;
  Observer<1> obs;
  obs.onStep = [&](const StepReport& rep) {
    out.pairEvaluations += rep.diagnostics.pairEvaluations;
    if (r.scene == SceneKind::PullApart) {
      const double c0 = processCpuSeconds();
      const PlateauNoise v = riemannPlateauNoise(sim.particles(), params, sim.time(), margin);
      if (v.count >= kPlateauMinimum && !(v.noise <= noiseMax)) noiseMax = v.noise;  // NaN counts as growth
      diagCpu += processCpuSeconds() - c0;
    }
    stopAtBudget(out, r, cpu0, diagCpu, rep.t, stop);
  };
  const RunOutcome o = sim.run(tEnd, 0.0, stop.get_token(), obs);
  out.cpuSeconds = processCpuSeconds() - cpu0 - diagCpu;
  out.diagCpuSeconds = diagCpu;
  out.tReached = sim.time();
  out.steps = sim.step();
  if (r.scene == SceneKind::PullApart) out.noiseGrowth = noise0 > 0 ? noiseMax / noise0 : -1;
  if (o.status == RunStatus::Failed) {
    out.outcome = "unstable";
    out.message = o.message;
    out.failTime = o.time;
    return;
  }
  if (out.outcome != "completed") return;  // the budget ran out before t_end: no accuracy
  const RiemannMeasures m = measureRiemannProblem(sim.particles(), params, sim.time());
  out.l1Rho = m.l1Rho;
  out.l1U = m.l1U;
  out.cleanUntil = m.cleanUntil;
  out.overshoot = m.overshoot;
  out.undershoot = m.undershoot;
}

}  // namespace gsph::study
