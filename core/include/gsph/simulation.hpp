// The time loop: kick-drift-kick leapfrog with a CFL time step (docs/equations.md §8), per-step
// diagnostics, a stop request and an observer, so a server can drive it.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <stop_token>
#include <string>

#include "gsph/elastic/material.hpp"
#include "gsph/elastic/pressure_range.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {

struct Diagnostics {
  double totalMass = 0;
  std::array<double, 3> momentum{};  // components beyond D are zero
  double kineticEnergy = 0;
  double maxAcceleration = 0;
  double minDensity = 0, maxDensity = 0;
  double minPairDistanceOverDx = 0;  // min |x_ij| / Delta x (clumping indicator)
  std::uint64_t pairEvaluations = 0;
  // Solid particles whose gradient correction fell below its order in the last step (§5).
  std::uint64_t gradientOrderDrops = 0;
};

struct StepReport {
  std::int64_t step = 0;
  double t = 0, dt = 0, tEnd = 0;
  Diagnostics diagnostics;
};

template <int D>
struct SimulationSetup {
  ParticleSet<D> particles;
  Box<D> box;
  KernelParams kernel;
  LinearEos eos;
  SchemeOptions scheme;
  double dx = 1.0;   // initial particle spacing (diagnostic unit)
  double cfl = 0.3;  // C_cfl of §8
  double signalSpeed = 0.0;  // c of §8; 0 means eos.Cs
  double time = 0.0;
  std::int64_t step = 0;
  // Restart: the KDK state also holds the last accelerations and max|div v| (both computed with
  // half-step velocities when forces depend on v), so a checkpoint stores them; empty = fresh start.
  std::vector<Vec<D>> restartAcceleration;
  double restartMaxDivV = -1.0;
  // Elastic solids (docs/equations.md §5): the material (its shear modulus enters Hooke's law); set
  // exactly when particles.S is non-empty. Restart also needs the last rates of S and rhoEvolved.
  std::optional<ElasticMaterial> material;
  GradientCorrection velocityGradientCorrection = GradientCorrection::Plain;  // solids (elastic/gradient_correction.hpp)
  ClampGhosts<D> clampGhosts;          // fixed particles acting as mirrored ghosts (solids; empty: none)
  std::vector<Mat<D>> restartStressRate;
  std::vector<double> restartDensityRate;
  // Godunov solids: the pressure range the setup judged the scheme over (setup/solid_scheme.hpp).
  std::optional<SolidPressureRange> solidPressureRange;
};

enum class RunStatus { Completed, Stopped, Failed };

struct RunOutcome {
  RunStatus status = RunStatus::Completed;
  std::string message;
  std::int64_t step = 0;
  double time = 0;
  std::int64_t particle = -1;  // offending particle id for Failed
};

template <int D>
class Simulation;

// Called at every step and at every output time (t = k * outputInterval, and t_end).
template <int D>
struct Observer {
  std::function<void(const StepReport&)> onStep;
  std::function<void(const Simulation<D>&)> onOutput;
};

template <int D>
class Simulation {
 public:
  explicit Simulation(SimulationSetup<D> setup);

  // One KDK step; dt from the CFL condition, capped at maxDt.
  StepReport advance(double maxDt = std::numeric_limits<double>::infinity());

  // Run to tEnd, landing exactly on output times; stops within one step of a stop request.
  RunOutcome run(double tEnd, double outputInterval, std::stop_token stop, const Observer<D>& observer);

  double time() const { return time_; }
  std::int64_t step() const { return step_; }
  double stableTimeStep() const;
  double maxDivV() const { return stats_.maxDivV; }
  const ParticleSet<D>& particles() const { return p_; }
  const ForceEvaluator<D>& forces() const { return forces_; }
  const SimulationSetup<D>& setup() const { return setup_; }
  Diagnostics diagnostics() const;
  // First particle with a non-finite position, velocity or density, if any.
  std::optional<std::size_t> firstNonFinite() const;

 private:
  SimulationSetup<D> setup_;  // initial configuration and parameters (particles as given)
  ParticleSet<D> p_;
  ForceEvaluator<D> forces_;
  ForceStats stats_;
  double time_;
  std::int64_t step_;
};

}  // namespace gsph
