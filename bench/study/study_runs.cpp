// One study run (see study_runs.hpp). Cost is measured with CLOCK_PROCESS_CPUTIME_ID (all
// threads of the process) and a steady wall clock; the accuracy measures are those of
// gsph/diagnostics/scene_diagnostics.hpp.
#include "study_runs.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <stop_token>

#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/engine.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "gsph/cpu_time.hpp"

namespace gsph::study {

namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The variants of the scheme registry (schemes/scheme_registry.hpp): <study label> for the schemes
// without interpolation, <study label>_<interpolation>_<interface pressure> for the others.
std::vector<Variant> makeVariants() {
  std::vector<Variant> v;
  for (const SchemeInfo& s : schemeRegistry()) {
    if (!s.interpolated) {
      v.push_back({std::string(s.studyLabel), s.method, InterpolationChoice::Linear, InterfacePressure::Mean});
      continue;
    }
    for (InterpolationChoice c : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Quintic,
                                  InterpolationChoice::Auto})
      for (InterfacePressure p : {InterfacePressure::Mean, InterfacePressure::Riemann})
        v.push_back({std::string(s.studyLabel) + "_" + std::string(toString(c)) + "_" + std::string(toString(p)),
                     s.method, c, p});
  }
  return v;
}

std::vector<Variant> makeSecondOrderVariants() {
  std::vector<Variant> v;
  for (const Variant& x : allVariants())
    if (x.method == Method::GodunovSPH && x.interfacePressure == InterfacePressure::Riemann) {
      Variant s = x;
      s.label += "_second";
      s.reconstruction = Reconstruction::Second;
      v.push_back(s);
    }
  return v;
}

RunSpec makeSpec(const RunRequest& r) {
  RunSpec s;
  s.method = r.variant.method;
  s.interpolation = r.variant.interpolation;
  s.interfacePressure = r.variant.interfacePressure;
  s.reconstruction = r.variant.reconstruction;
  s.kappa = r.kappa;
  s.cfl = r.cfl;
  s.allowUnstable = true;  // unstable cases are part of the study
  switch (r.scene) {
    case SceneKind::Wave:
      s.scene = "sound_wave";
      s.dimension = 1;
      s.sceneParameters = {{"n", r.resolution}, {"p0", r.p0}, {"amplitude", r.amplitude}, {"noise", r.noise}};
      break;
    case SceneKind::Plate2D:
    case SceneKind::Plate3D:
      s.scene = "plate";
      s.dimension = r.scene == SceneKind::Plate2D ? 2 : 3;
      s.sceneParameters = {{"n_thickness", r.resolution}, {"vf", r.vf}};
      if (r.gradientCorrection >= 0) s.sceneParameters["gradient_correction"] = r.gradientCorrection;
      // The plain gradient goes with the plain clamp and no shear damping (both need a corrected one).
      if (r.gradientCorrection == 0) s.sceneParameters["clamp_ghosts"] = 0, s.sceneParameters["shear_damping"] = 0;
      // The standard schemes carry Monaghan viscosity on the plate, as the peers' plate runs do
      // (docs/equations.md §7); Godunov SPH relies on the Riemann solver instead.
      s.artificialViscosity = r.variant.method != Method::GodunovSPH;
      break;
    case SceneKind::Tube:
    case SceneKind::Collision:
    case SceneKind::PullApart:
      return riemannSpec(r, s);
  }
  return s;
}

// Shared state of the time loop of one run.
template <int D>
struct Loop {
  RunResult& out;
  Simulation<D>& sim;
  std::stop_source stop;
  double cpu0;
  double budget;
};

template <int D>
void finishCommon(RunResult& out, const Simulation<D>& sim, const RunOutcome& o) {
  out.tReached = sim.time();
  out.steps = sim.step();
  if (o.status == RunStatus::Failed && out.outcome == "completed") {
    out.outcome = "unstable";
    out.message = o.message;
    out.failTime = o.time;
  }
}

void runWave(RunResult& out, const RunSpec& spec, SimulationSetup<1> setup, const RunRequest& r, double tEnd) {
  const ParameterValues params =
      resolveParameters(findScene("sound_wave").info.parameters, spec.sceneParameters, "scene_parameters");
  const double rhoBar = latticeDensity(1, setup.dx, setup.particles.m[0], setup.kernel.h, setup.kernel.kappa);
  const double cpu0 = processCpuSeconds();
  Simulation<1> sim(std::move(setup));
  std::stop_source stop;
  std::vector<double> ts, phases;
  double diagCpu = 0;  // time spent in the study's own measurements, not charged to the method
  const double sampleDt = 0.02;  // phase samples (25 per wave period at Cs = 1)
  double nextSample = 0;
  WaveMeasures last = measureSoundWave(sim.particles(), params, rhoBar, sim.time());
  ts.push_back(sim.time());
  phases.push_back(last.phase);
  nextSample += sampleDt;
  Observer<1> obs;
  obs.onStep = [&](const StepReport& rep) {
    out.pairEvaluations += rep.diagnostics.pairEvaluations;
    if (rep.t >= nextSample - 1e-12 || rep.t >= tEnd - 1e-12) {
      const double c0 = processCpuSeconds();
      last = measureSoundWave(sim.particles(), params, rhoBar, rep.t);
      diagCpu += processCpuSeconds() - c0;
      ts.push_back(rep.t);
      phases.push_back(last.phase);
      nextSample += sampleDt;
      if (!(last.noise <= kWaveNoiseLimit * r.amplitude)) {
        out.outcome = "unstable";
        out.failTime = rep.t;
        out.message = "high-band noise above " + std::to_string(kWaveNoiseLimit) + " of the amplitude";
        stop.request_stop();
      }
    }
    stopAtBudget(out, r, cpu0, diagCpu, rep.t, stop);
  };
  // The accuracy measure is taken at the fixed time tAcc (steps land on multiples of it); the
  // run goes on to tEnd for its stability outcome.
  const double tAcc = std::min(r.accuracyTime, tEnd);
  obs.onOutput = [&](const Simulation<1>& s) {
    if (out.accuracyTime < 0 && s.time() >= tAcc - 1e-12) {
      const double c0 = processCpuSeconds();
      out.l2Error = measureSoundWave(s.particles(), params, rhoBar, s.time()).l2Error / r.amplitude;
      out.accuracyTime = s.time();
      diagCpu += processCpuSeconds() - c0;
    }
  };
  const RunOutcome o = sim.run(tEnd, tAcc, stop.get_token(), obs);
  out.cpuSeconds = processCpuSeconds() - cpu0 - diagCpu;
  out.diagCpuSeconds = diagCpu;
  finishCommon(out, sim, o);
  if (o.status != RunStatus::Failed) {
    last = measureSoundWave(sim.particles(), params, rhoBar, sim.time());
    out.l2ErrorEnd = last.l2Error / r.amplitude;
    out.noise = last.noise / r.amplitude;
    if (out.accuracyTime < 0) {  // stopped before tAcc: the error when it stopped
      out.l2Error = out.l2ErrorEnd;
      out.accuracyTime = sim.time();
    }
  }
  if (ts.size() >= 3) out.phaseSpeedError = std::abs(phaseSpeed(ts, phases, 2.0 * M_PI) / params.at("cs") - 1.0);
}

template <int D>
void runPlate(RunResult& out, const RunSpec& spec, SimulationSetup<D> setup, const RunRequest& r, double tEnd,
              bool keepTip) {
  const ParameterValues params = resolveParameters(findScene("plate").info.parameters, spec.sceneParameters, "scene_parameters");
  out.periodAnalytic = platePeriodPlaneStrain(params);
  const PlateProbe<D> probe(setup.particles, setup.box, setup.dx);
  const double cpu0 = processCpuSeconds();
  Simulation<D> sim(std::move(setup));
  std::stop_source stop;
  std::vector<double> ts{sim.time()}, ys{probe.tipDisplacement(sim.particles())};
  double stretch = probe.bondStretch(sim.particles()), amp = 0;
  double diagCpu = 0;  // time spent in the study's own measurements, not charged to the method
  Observer<D> obs;
  obs.onStep = [&](const StepReport& rep) {
    out.pairEvaluations += rep.diagnostics.pairEvaluations;
    const double c0 = processCpuSeconds();
    ts.push_back(rep.t);
    ys.push_back(probe.tipDisplacement(sim.particles()));
    amp = std::max(amp, std::abs(ys.back()));
    if (rep.step % 20 == 0 || rep.t >= tEnd - 1e-12) {
      stretch = std::max(stretch, probe.bondStretch(sim.particles()));
      if (r.crackStretch > 0 && !(stretch <= r.crackStretch)) {
        out.outcome = "unstable";
        out.failTime = rep.t;
        out.message = "crack: a bond stretched beyond " + std::to_string(r.crackStretch) + " dx";
        stop.request_stop();
      }
    }
    diagCpu += processCpuSeconds() - c0;
    stopAtBudget(out, r, cpu0, diagCpu, rep.t, stop);
  };
  const RunOutcome o = sim.run(tEnd, 0.0, stop.get_token(), obs);
  out.cpuSeconds = processCpuSeconds() - cpu0 - diagCpu;
  out.diagCpuSeconds = diagCpu;
  finishCommon(out, sim, o);
  out.bondStretch = stretch;
  out.tipAmplitude = amp;
  if (out.outcome == "completed") {
    out.period = periodFromZeroCrossings(ts, ys);
    if (out.period > 0) out.periodError = std::abs(out.period / out.periodAnalytic - 1.0);
  }
  if (keepTip) {
    out.tipTime = std::move(ts);
    out.tipDisplacement = std::move(ys);
  }
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.8g", v);
  return b;
}

std::string quoted(std::string s) {
  for (char& c : s)
    if (c == '"' || c == ',' || c == '\n') c = ' ';
  return s;
}

}  // namespace

const std::vector<Variant>& allVariants() {
  static const std::vector<Variant> v = makeVariants();
  return v;
}

const std::vector<Variant>& secondOrderVariants() {
  static const std::vector<Variant> v = makeSecondOrderVariants();
  return v;
}

const Variant& findVariant(const std::string& label) {
  std::string allowed;
  for (const auto* list : {&allVariants(), &secondOrderVariants()})
    for (const Variant& v : *list) {
      if (v.label == label) return v;
      allowed += (allowed.empty() ? "" : ", ") + v.label;
    }
  throw InvalidArgument("method", "unknown study method '" + label + "'; allowed: " + allowed);
}

SceneKind parseSceneKind(const std::string& name) {
  if (name == "wave") return SceneKind::Wave;
  if (name == "plate2d") return SceneKind::Plate2D;
  if (name == "plate3d") return SceneKind::Plate3D;
  if (name == "tube") return SceneKind::Tube;
  if (name == "collision") return SceneKind::Collision;
  if (name == "pullapart") return SceneKind::PullApart;
  throw InvalidArgument("scene", "unknown study scene '" + name +
                                     "'; allowed: wave, plate2d, plate3d, tube, collision, pullapart");
}

bool isRiemannScene(SceneKind s) {
  return s == SceneKind::Tube || s == SceneKind::Collision || s == SceneKind::PullApart;
}

std::string sceneName(SceneKind s) {
  switch (s) {
    case SceneKind::Wave: return "wave";
    case SceneKind::Plate2D: return "plate2d";
    case SceneKind::Plate3D: return "plate3d";
    case SceneKind::Tube: return "tube";
    case SceneKind::Collision: return "collision";
    case SceneKind::PullApart: return "pullapart";
  }
  return "?";
}

RunResult runOne(const RunRequest& r, bool keepTipHistory) {
  RunResult out;
  out.request = r;
  omp_set_num_threads(r.threads);
  const double wall0 = wallSeconds();
  try {
    const RunSpec spec = makeSpec(r);
    const double cpuSetup0 = processCpuSeconds();
    AnySetup setup = buildSetup(spec);
    out.setupCpuSeconds = processCpuSeconds() - cpuSetup0;
    std::visit([&](const auto& s) { out.particles = s.particles.size(), out.dx = s.dx; }, setup);
    if (r.scene == SceneKind::Wave) {
      const double tEnd = r.tEnd > 0 ? r.tEnd : 5.0;
      runWave(out, spec, std::get<SimulationSetup<1>>(std::move(setup)), r, tEnd);
    } else if (isRiemannScene(r.scene)) {
      const double tEnd = r.tEnd > 0 ? r.tEnd : riemannDefaultEnd(r);
      runRiemann(out, spec, std::get<SimulationSetup<1>>(std::move(setup)), r, tEnd);
    } else {
      const ParameterValues params =
          resolveParameters(findScene("plate").info.parameters, spec.sceneParameters, "scene_parameters");
      const double tEnd = r.tEnd > 0 ? r.tEnd : 1.1 * platePeriodPlaneStrain(params);
      if (r.scene == SceneKind::Plate2D) runPlate<2>(out, spec, std::get<SimulationSetup<2>>(std::move(setup)), r, tEnd, keepTipHistory);
      else runPlate<3>(out, spec, std::get<SimulationSetup<3>>(std::move(setup)), r, tEnd, keepTipHistory);
    }
  } catch (const std::exception& e) {
    out.outcome = "crashed";
    out.message = e.what();
  }
  out.wallSeconds = wallSeconds() - wall0;
  return out;
}

std::string csvHeader() {
  return "scene,method,kappa,resolution,dx,particles,threads,t_end,t_reached,steps,pair_evaluations,cpu_s,wall_s,"
         "setup_cpu_s,diag_cpu_s,particle_steps_per_cpu_s,outcome,fail_time,accuracy_time,l2_error,l2_error_end,"
         "phase_speed_error,noise,period,"
         "period_analytic,period_error,bond_stretch,tip_amplitude,l1_rho,l1_u,clean_until,overshoot,undershoot,"
         "noise_growth,message";
}

double requestedEndTime(const RunRequest& q) {
  return q.tEnd > 0                   ? q.tEnd
         : q.scene == SceneKind::Wave ? 5.0
         : isRiemannScene(q.scene)    ? riemannDefaultEnd(q)
                                      : 0.0;
}

std::string csvRow(const RunResult& r) {
  const RunRequest& q = r.request;
  std::ostringstream o;
  const double requested = requestedEndTime(q);
  const double tEnd = requested > 0 ? requested : (r.periodAnalytic > 0 ? 1.1 * r.periodAnalytic : 0);
  const double pps = r.cpuSeconds > 0 ? double(r.particles) * double(r.steps) / r.cpuSeconds : 0;
  o << sceneName(q.scene) << ',' << q.variant.label << ',' << num(q.kappa) << ',' << q.resolution << ',' << num(r.dx) << ','
    << r.particles << ',' << q.threads << ',' << num(tEnd) << ',' << num(r.tReached) << ',' << r.steps << ','
    << r.pairEvaluations << ',' << num(r.cpuSeconds) << ',' << num(r.wallSeconds) << ',' << num(r.setupCpuSeconds) << ',' << num(r.diagCpuSeconds) << ','
    << num(pps) << ',' << r.outcome << ',' << num(r.failTime) << ',' << num(r.accuracyTime) << ',' << num(r.l2Error) << ',' << num(r.l2ErrorEnd) << ',' << num(r.phaseSpeedError)
    << ',' << num(r.noise) << ',' << num(r.period) << ',' << num(r.periodAnalytic) << ',' << num(r.periodError) << ','
    << num(r.bondStretch) << ',' << num(r.tipAmplitude) << ',' << num(r.l1Rho) << ',' << num(r.l1U) << ','
    << num(r.cleanUntil) << ',' << num(r.overshoot) << ',' << num(r.undershoot) << ',' << num(r.noiseGrowth) << ','
    << quoted(r.message);
  return o.str();
}

}  // namespace gsph::study
