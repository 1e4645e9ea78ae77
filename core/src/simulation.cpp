// Kick-drift-kick leapfrog (docs/equations.md §8) and the run loop.
#include "gsph/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gsph/riemann/pair_check.hpp"
#include "gsph/output_times.hpp"

namespace gsph {

template <int D>
Simulation<D>::Simulation(SimulationSetup<D> setup)
    : setup_(std::move(setup)), p_(setup_.particles),
      forces_(setup_.box, setup_.kernel, setup_.eos, setup_.scheme,
              setup_.material ? setup_.material->shearModulus() : 0.0, setup_.velocityGradientCorrection),
      time_(setup_.time), step_(setup_.step) {
  p_.resizeDerived();
  for (auto& x : p_.x) setup_.box.wrap(x);
  forces_.setClampGhosts(setup_.clampGhosts);
  stats_ = forces_.evaluate(p_);
  if (setup_.restartAcceleration.size() == p_.size()) p_.a = setup_.restartAcceleration;
  if (setup_.restartMaxDivV >= 0) stats_.maxDivV = setup_.restartMaxDivV;
  setup_.restartAcceleration.clear();
  if (p_.isSolid() && setup_.restartStressRate.size() == p_.size()) p_.dSdt = setup_.restartStressRate;
  if (p_.evolvesDensity() && setup_.restartDensityRate.size() == p_.size()) p_.drhodt = setup_.restartDensityRate;
  setup_.restartStressRate.clear();
  setup_.restartDensityRate.clear();
}

template <int D>
double Simulation<D>::stableTimeStep() const {
  const double h = setup_.kernel.h;
  const double c = setup_.signalSpeed > 0 ? setup_.signalSpeed : setup_.eos.Cs;
  return setup_.cfl * h / (c + h * stats_.maxDivV);  // §8
}

template <int D>
StepReport Simulation<D>::advance(double maxDt) {
  const double dt = std::min(stableTimeStep(), maxDt);
  forces_.setTimeStep(dt);  // time-centring of second-order states (docs/equations.md (4.10))
  const std::size_t N = p_.size();
  for (std::size_t i = 0; i < N; ++i) {
    if (p_.isFixed(i)) continue;
    p_.v[i] += (0.5 * dt) * p_.a[i];  // kick
    p_.x[i] += dt * p_.v[i];          // drift
    setup_.box.wrap(p_.x[i]);
  }
  // Stress and evolved density (§5, §8) are advanced like positions (Stoermer-Verlet with x, S,
  // rho as coordinates and v as momentum): their rates are evaluated at the drifted positions
  // with the half-step velocities, S_{n+1} = S_n + dt dS/dt(x_{n+1}, v_{n+1/2}), and the force
  // of the second kick then sees S_{n+1}. Kicking S like v instead, with rates from two
  // different half steps (a Heun-like update of the v-S oscillation), amplifies every mode by
  // (1 + (omega dt)^4 / 4)^(1/2) per step; it blew up solids without the Riemann solver's
  // dissipation. Clamped particles keep v = 0 but their S and rho still respond to their moving
  // neighbours, as the clamp's material does.
  auto advanceRates = [&] {
    for (std::size_t i = 0; i < p_.S.size(); ++i) p_.S[i] += dt * p_.dSdt[i];
    for (std::size_t i = 0; i < p_.rhoEvolved.size(); ++i) p_.rhoEvolved[i] += dt * p_.drhodt[i];
  };
  if (p_.isSolid()) {
    const ForceStats rates = forces_.evaluateSolidRates(p_);
    advanceRates();
    stats_ = forces_.evaluateSolidForces(p_);
    stats_.pairEvaluations += rates.pairEvaluations;
    stats_.maxDivV = rates.maxDivV;
    stats_.gradientOrderDrops = rates.gradientOrderDrops;
  } else {
    if (p_.evolvesDensity()) {  // fluid with a continuity density: rates from a full evaluation
      forces_.evaluate(p_);
      advanceRates();
    }
    stats_ = forces_.evaluate(p_);
  }
  for (std::size_t i = 0; i < N; ++i)
    if (!p_.isFixed(i)) p_.v[i] += (0.5 * dt) * p_.a[i];  // kick
  time_ += dt;
  ++step_;
  return {step_, time_, dt, 0.0, diagnostics()};
}

template <int D>
Diagnostics Simulation<D>::diagnostics() const {
  Diagnostics d;
  d.minDensity = std::numeric_limits<double>::infinity();
  d.maxDensity = -d.minDensity;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    d.totalMass += p_.m[i];
    for (int k = 0; k < D; ++k) d.momentum[k] += p_.m[i] * p_.v[i][k];
    d.kineticEnergy += 0.5 * p_.m[i] * p_.v[i].squaredNorm();
    d.maxAcceleration = std::max(d.maxAcceleration, p_.a[i].norm());
    d.minDensity = std::min(d.minDensity, p_.rho[i]);
    d.maxDensity = std::max(d.maxDensity, p_.rho[i]);
  }
  d.minPairDistanceOverDx = stats_.minPairDistance / setup_.dx;
  d.pairEvaluations = stats_.pairEvaluations;
  d.gradientOrderDrops = stats_.gradientOrderDrops;
  return d;
}

template <int D>
std::optional<std::size_t> Simulation<D>::firstNonFinite() const {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.rho[i]) || !p_.a[i].allFinite()) return i;
  return std::nullopt;
}

template <int D>
RunOutcome Simulation<D>::run(double tEnd, double outputInterval, std::stop_token stop, const Observer<D>& observer) {
  // Output times are k * outputInterval; the step is shortened to land on them and on tEnd.
  auto nextOutput = [&](double t) { return nextOutputTime(t, outputInterval, tEnd); };
  const double eps = 1e-12 * std::max(1.0, tEnd);
  double target = nextOutput(time_);
  while (time_ < tEnd - eps) {
    if (stop.stop_requested()) return {RunStatus::Stopped, "stop requested", step_, time_, -1};
    StepReport r = advance(target - time_);
    r.tEnd = tEnd;
    if (target - time_ <= eps) time_ = target;  // remove the round-off of the last step
    if (auto bad = firstNonFinite()) {
      const auto id = [&](std::size_t i) { return p_.id.empty() ? std::int64_t(i) : p_.id[i]; };
      std::string why = "non-finite particle state";
      // A Riemann P* that failed names its pair (docs/equations.md (4.8)).
      if (setup_.scheme.method == Method::GodunovSPH && setup_.scheme.interfacePressure == InterfacePressure::Riemann)
        if (auto pair = findFailedRiemannPair<D>(p_, setup_.box, *bad, forces_.neighbors().of(*bad), setup_.eos.Cs))
          why += "; the Riemann problem of particles " + std::to_string(id(pair->i)) + " and " +
                 std::to_string(id(pair->j)) + " has no finite P*: " + pair->reason;
      return {RunStatus::Failed, why, step_, time_, id(*bad)};
    }
    r.t = time_;
    if (observer.onStep) observer.onStep(r);
    if (time_ >= target - eps) {
      if (observer.onOutput) observer.onOutput(*this);
      target = nextOutput(time_);
    }
  }
  return {RunStatus::Completed, "", step_, time_, -1};
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

}  // namespace gsph
