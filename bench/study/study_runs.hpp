// Speed-against-accuracy study: one run of a scene with one method at one resolution, with its
// cost (CPU and wall seconds, steps, pair evaluations), its accuracy measure and its stability
// outcome (docs/speed_accuracy.md). Scenes: the 1-D sound wave (docs/equations.md §9), the plate as a
// 3-D periodic strip and the plate in 2-D plane strain (docs/equations.md §9, seed §4.2), and three
// Riemann problems of the riemann_problem scene (docs/equations.md (9.5)): a shock tube, a
// collision and a pull-apart into tension.
#pragma once
#include <cstdint>
#include <stop_token>
#include <string>
#include <vector>

#include "gsph/cpu_time.hpp"
#include "gsph/run_spec.hpp"
#include "gsph/simulation.hpp"

namespace gsph::study {

// A method variant of the study: the scheme and its options, with a short label.
struct Variant {
  std::string label;  // e.g. "godunov_quintic_riemann"
  Method method = Method::GodunovSPH;
  InterpolationChoice interpolation = InterpolationChoice::Auto;
  InterfacePressure interfacePressure = InterfacePressure::Riemann;
  Reconstruction reconstruction = Reconstruction::First;  // docs/equations.md (4.10)
};

// Every variant the study knows: standard, artificial_stress, godunov_{linear,cubic,quintic,auto}_{mean,riemann}.
const std::vector<Variant>& allVariants();
// The second-order states of the Riemann P*: godunov_{linear,cubic,quintic,auto}_riemann_second
// (not in allVariants, so that the presets that run "all" methods keep their rows).
const std::vector<Variant>& secondOrderVariants();
const Variant& findVariant(const std::string& label);  // throws InvalidArgument("method", ...)

enum class SceneKind { Wave, Plate2D, Plate3D, Tube, Collision, PullApart };
// "wave", "plate2d", "plate3d", "tube", "collision", "pullapart"
SceneKind parseSceneKind(const std::string& name);
bool isRiemannScene(SceneKind s);
// The pull-apart's position noise (riemann_problem `noise`, in the local spacing): a grid-scale
// density perturbation of ~1e-3, far above round-off and far below the flow's own variation.
inline constexpr double kPullApartNoise = 1e-3;
// The pull-apart's velocity jumps smoothed by a tanh of this width in dx (the scene's
// velocity_width): with a sharp jump every method breaks open at the centre (docs/riemann_study.md).
inline constexpr double kPullApartVelocityWidth = 2.0;
std::string sceneName(SceneKind s);

struct RunRequest {
  SceneKind scene = SceneKind::Wave;
  Variant variant;
  int resolution = 100;   // wave: particles n; plate: particles across the thickness
  double kappa = 3.0;
  double tEnd = 0;        // wave: time; plate: in seconds; 0 = the scene's study default
  int threads = 1;
  double cpuBudget = 0;   // stop a run after this many CPU seconds (0: no limit); outcome "budget"
  // Wave parameters.
  // Amplitude 1e-4 (the scene's default is 1e-3): at 1e-3 the non-linear term of the wave
  // itself, about A k Cs t = 0.6 % at t = 1, would floor the error against the linear solution.
  // The noise keeps the scene's ratio noise / amplitude (1e-6 Delta x per 1e-3).
  double p0 = -0.5, amplitude = 1e-4, noise = 1e-7;
  double accuracyTime = 1.0;  // the wave's L2 error is measured at this time (one period at Cs = 1)
  // Plate parameter: tip velocity V_f / c0 (1e-3: small amplitude, comparable with thin-plate theory).
  double vf = 1e-3;
  int gradientCorrection = -1;  // plate: the scene's gradient_correction (-1: the scene default)
  double crackStretch = 1.5;  // plate: bond stretch (in Delta x) declared a crack; 0 = never stop
  double cfl = 0.0;  // 0: the scene's default (SceneInfo::defaultCfl)
};

struct RunResult {
  RunRequest request;
  std::string outcome = "completed";  // completed | unstable | crashed | budget
  std::string message;
  double failTime = -1;     // simulated time when the run was declared unstable or crashed
  double tReached = 0;
  std::size_t particles = 0;
  double dx = 0;
  std::int64_t steps = 0;
  std::uint64_t pairEvaluations = 0;  // summed over steps (Diagnostics::pairEvaluations)
  double cpuSeconds = 0;    // CLOCK_PROCESS_CPUTIME_ID over construction + time loop (all threads)
  double wallSeconds = 0;
  double diagCpuSeconds = 0;   // the study's own measurements in the loop, excluded from cpuSeconds
  double setupCpuSeconds = 0;  // buildSetup (includes the stability table of `auto`, once per process)
  // Wave: L2 error of rho/rho_bar - 1 against the linear solution at tReached over the amplitude;
  // phase-speed error |c/Cs - 1|; high-band noise over the amplitude.
  // l2Error at accuracyTime (RunRequest::accuracyTime, or when the run stopped before it),
  // l2ErrorEnd at tReached.
  double l2Error = -1, l2ErrorEnd = -1, accuracyTime = -1, phaseSpeedError = -1, noise = -1;
  // Plate: measured period, the thin-plate value and |T/T_thin - 1|; largest bond stretch.
  double period = -1, periodAnalytic = -1, periodError = -1, bondStretch = -1, tipAmplitude = -1;
  // Riemann problems at tReached: L1 errors of rho and u against the exact solution (cleanUntil:
  // the time up to which it holds), the largest excursion of rho above the exact maximum and below
  // the exact minimum as fractions of the exact range (the jump); pull-apart: the largest noise of
  // the middle state (riemannPlateauNoise, 3 h inside the fans' tails) over that of the initial lattice.
  double l1Rho = -1, l1U = -1, cleanUntil = -1, overshoot = -1, undershoot = -1, noiseGrowth = -1;
  std::vector<double> tipTime, tipDisplacement;  // plate only, when requested
};

// Runs one case; never throws for failures of the run itself (outcome "crashed" with the message).
RunResult runOne(const RunRequest& r, bool keepTipHistory = false);

// The riemann_problem spec of a Riemann study scene (study_riemann.cpp) and its run.
RunSpec riemannSpec(const RunRequest& r, RunSpec base);
double riemannDefaultEnd(const RunRequest& r);  // tube, collision: 0.1; pull-apart: 100 Delta x / Cs
// Ends a run with outcome "budget" at time t once it has used more than r.cpuBudget CPU seconds
// since cpu0, the study's own measurements (diagCpu) excluded; 0: no limit.
inline void stopAtBudget(RunResult& out, const RunRequest& r, double cpu0, double diagCpu, double t,
                         std::stop_source& stop) {
  if (r.cpuBudget > 0 && processCpuSeconds() - cpu0 - diagCpu > r.cpuBudget && out.outcome == "completed") {
    out.outcome = "budget";
    out.failTime = t;
    out.message = "CPU budget exhausted";
    stop.request_stop();
  }
}

void runRiemann(RunResult& out, const RunSpec& spec, SimulationSetup<1> setup, const RunRequest& r, double tEnd);

// Instability criteria (docs/speed_accuracy.md): wave: high-band noise above this fraction of
// the amplitude; plate: a bond stretched beyond RunRequest::crackStretch Delta x (a crack)
inline constexpr double kWaveNoiseLimit = 0.5;
// (RunRequest::crackStretch, default 1.5).

std::string csvHeader();
std::string csvRow(const RunResult& r);
// The end time a request runs to, as its CSV row records it: t_end where given, else the scene's
// (wave 5, the Riemann problems riemannDefaultEnd); 0 for a plate without one (1.1 periods of its
// analytic period, known after the run).
double requestedEndTime(const RunRequest& q);

}  // namespace gsph::study
