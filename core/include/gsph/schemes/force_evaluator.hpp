// One force evaluation as a sequence of passes (passes/*.hpp), each a function of the particle
// arrays and the neighbour lists: density and its derivatives (docs/equations.md §1-§2), the pair
// state once per pair (§3, §4, §7), then each particle's gather of its accelerations; for solids
// the rates (velocity gradient with its correction, dS/dt, drho/dt; §5) and the accelerations as
// two halves. ForceEvaluator owns the neighbour lists and the per-entry caches between passes.
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/elastic/clamp_ghost_field.hpp"
#include "gsph/elastic/corrected_gradient.hpp"
#include "gsph/elastic/gradient_correction.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/particles.hpp"
#include "gsph/passes/pass_context.hpp"
#include "gsph/passes/solid_forces.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_kernels.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

template <int D>
class ForceEvaluator {
 public:
  ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme);
  // Elastic solids (§5): shear modulus mu of Hooke's law. Particle sets with a non-empty S then
  // get the solid equation of motion, the velocity gradient and dS/dt; sets with a non-empty
  // rhoEvolved get rho from it and drho/dt by continuity. gradientCorrection: the order of the
  // surface-corrected velocity gradient (elastic/gradient_correction.hpp); the force is its adjoint.
  ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme, double shearModulus,
                 GradientCorrection gradientCorrection = GradientCorrection::Plain);

  // Fills rho, P, gradV, hessV, divV and a for the current positions and velocities
  // (and gradVel, dSdt for solids, drhodt for an evolved density).
  ForceStats evaluate(ParticleSet<D>& p);
  // evaluate() for solids in two halves, so that S and rho can be advanced in between
  // (Simulation::advance): the rates for the current x, v, S, rho, then the accelerations for
  // the same positions and the updated S and rhoEvolved.
  ForceStats evaluateSolidRates(ParticleSet<D>& p);
  ForceStats evaluateSolidForces(ParticleSet<D>& p);

  // Largest interaction radius (kappa sqrt(2) h for Godunov SPH, kappa h otherwise).
  double cutoff() const;
  // Verlet skin of the neighbour lists (rebuilt when a particle moved more than skin/2).
  double skin() const;
  const NeighborList<D>& neighbors() const { return neighbors_; }
  const Box<D>& box() const { return box_; }
  const KernelParams& kernel() const { return kernel_; }
  const LinearEos& eos() const { return eos_; }
  const SchemeOptions& scheme() const { return scheme_; }
  double shearModulus() const { return shearModulus_; }
  // Clamped particles whose mirrored velocity view the free particles' gradients take
  // (elastic/clamp_ghosts.hpp); they need a corrected gradient, whose force is separable into
  // the two particles' stresses.
  void setClampGhosts(ClampGhosts<D> ghosts);  // before the first evaluation

  // Whether the derivative estimates of §2 are needed (splines, second-order states) and the
  // Hessian (quintic); whether the Riemann states are second order ((4.10): grad v is needed).
  bool needsGradient() const;
  bool needsHessian() const;
  bool secondOrderStates() const;
  // The time step of the characteristic time-centring of second-order states (4.10), before the
  // evaluation of each step (0 before the first).
  void setTimeStep(double dt) { scheme_.reconstructionDt = dt; }
  // Solids with second-order states: grad ln rho of the continuity density from the last rates
  // pass (the density slope of the acceleration pass's states, §5); empty otherwise.
  const std::vector<Vec<D>>& logDensityGradient() const { return logDensityGradient_; }

  // A distributed run's evaluation (docs/scaling.md, "Per-pass halo"): the passes produce
  // the outputs of the rows with rows[i] != 0 only (rows: one flag per particle, kept alive by
  // the caller), and afterDensity(p, L) runs between the density pass and the pair passes, where it
  // brings rho, P, grad V, grad grad V of the other rows from their owners, and the velocity
  // gradient L of second-order fluid states (4.10) where L is not null. Solids: the caller brings
  // the rates' outputs of the other rows (gradVel, S, rhoEvolved, solidRateOutputs) between
  // evaluateSolidRates and evaluateSolidForces; a continuity density's rhoEvolved between two
  // evaluations (Simulation::advance). Null rows: every row.
  using AfterDensity = std::function<void(ParticleSet<D>&, std::vector<Mat<D>>* velocityGradient)>;
  void setNeededRows(const std::uint8_t* rows, AfterDensity afterDensity);
  // The per-particle outputs of the last solid rates pass that the force pass reads from the
  // neighbours and the ParticleSet does not hold: Q_i (corrected gradients; else empty) and
  // grad ln rho (second-order states; else empty). For a distributed run's halo refresh.
  struct SolidRateOutputs {
    std::vector<typename CorrectedGradient<D>::Weights>* correction;
    std::vector<Vec<D>>* logDensityGradient;
  };
  SolidRateOutputs solidRateOutputs() { return {&correctionQ_, &logDensityGradient_}; }
  // Solids: count the gradient-order drops (ForceStats) of the rows with rows[i] != 0 only (a
  // distributed run's owned particles); null: of every row. The results are unchanged.
  void setCountedRows(const std::uint8_t* rows) { countedRows_ = rows; }

  // Pairs of the last evaluation whose spline V went negative, so linear V was used (§3;
  // diagnostics/negative_volume.hpp): one sweep over the pairs, for the health cadence.
  // rows: only pairs whose lower-index particle has rows[i] != 0 (countNegativeVolumePairs).
  std::uint64_t negativeVolumePairs(const ParticleSet<D>& p, const std::uint8_t* rows = nullptr) const;

  // Accelerations a of the target particles only, for the linear stability analysis (§6):
  // rho, P, gradV, hessV are filled for the targets and their neighbours, nothing else changes.
  void evaluateTargets(ParticleSet<D>& p, std::span<const std::uint32_t> targets) const;

 private:
  // firstOrderStates: the scheme with first-order Riemann states (the solid rates pass, below).
  PassContext<D> context(bool firstOrderStates = false) const {
    return {box_, kernel_, eos_, firstOrderStates ? firstOrderScheme_ : scheme_, neighbors_, cutoff(), kernelValues_, rows_,
            countedRows_};
  }
  SolidPassInputs<D> solidInputs() {
    return {states_, artificialStress_, shearModulus_, gradientCorrection_, ghosts_, kernels_->of<D>().solidPairTerm};
  }
  void prepare(ParticleSet<D>& p);  // derived arrays sized, neighbour lists, densities
  void prepareSolidPairs(const ParticleSet<D>& p, bool secondOrder);

  Box<D> box_;
  KernelParams kernel_;
  LinearEos eos_;
  SchemeOptions scheme_;
  SchemeOptions firstOrderScheme_;  // scheme_ with reconstruction = first
  const SchemeKernels* kernels_;  // the scheme's pair functions (registry row)
  NeighborList<D> neighbors_;
  double shearModulus_ = 0.0;
  GradientCorrection gradientCorrection_ = GradientCorrection::Plain;
  ClampGhostField<D> ghosts_;
  // Between passes, reused from step to step.
  std::vector<PairParticle<D>> states_;
  std::vector<Mat<D>> artificialStress_;
  std::vector<double> kernelValues_;             // per neighbour entry: W(x_ij, h) of the density pass
  std::vector<Mat<D>> velocityGradient_;         // per particle (second-order states)
  std::vector<double> fluidPairScalar_;          // per neighbour entry (fluids)
  std::vector<SolidPairCache> solidPairCache_;   // per neighbour entry (Godunov solids)
  std::vector<typename CorrectedGradient<D>::Weights> correctionQ_;  // Q_i of the last rates pass
  std::vector<Vec<D>> logDensityGradient_;  // grad ln rho of the last rates pass (second-order solids)
  const std::uint8_t* rows_ = nullptr;                  // setNeededRows
  const std::uint8_t* countedRows_ = nullptr;           // setCountedRows
  AfterDensity afterDensity_;
};

}  // namespace gsph
