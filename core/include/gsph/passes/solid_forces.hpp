// Solid passes (docs/equations.md §5, §7; seed eq. 12; SI17; GMS01), over the same positions:
// the Godunov pair state once per pair, the rates (velocity gradient L with its surface
// correction, Hooke + Jaumann dS/dt, continuity drho/dt, div v) and the accelerations, so that
// a step can advance S and rho between the rates and the forces (Simulation::advance).
#pragma once
#include <vector>

#include "gsph/elastic/clamp_ghost_field.hpp"
#include "gsph/elastic/corrected_gradient.hpp"
#include "gsph/passes/pass_context.hpp"
#include "gsph/particles.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_kernels.hpp"

namespace gsph {

// Godunov pair scalars (P*, V2 F), per neighbour entry.
struct SolidPairCache {
  GodunovSolidScalars scalars;
};

// What the solid passes share: the pair states, the tensor artificial stress of GMS01 (§7;
// empty unless the scheme asks for it), the material and the gradient's correction order.
template <int D>
struct SolidPassInputs {
  const std::vector<PairParticle<D>>& states;
  const std::vector<Mat<D>>& artificialStress;
  double shearModulus;
  GradientCorrection correction;
  ClampGhostField<D>& ghosts;
  // The scheme's solid pair term (schemes other than Godunov SPH, whose pairs take the cache).
  decltype(SchemeKernelsOf<D>::solidPairTerm) solidPairTerm;
};

// R_i of every particle (Method::ArtificialStressSPH), else an empty array.
template <int D>
void fillArtificialStress(const ParticleSet<D>& p, const SchemeOptions& scheme, std::vector<Mat<D>>& R);

// Godunov SPH: the pair scalars once per pair, lower index first, in both particles' entries.
template <int D>
void computeSolidPairState(const ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                           std::vector<SolidPairCache>& cache);

// Rates for the current x, v, S, rho; with a corrected gradient, Q_i for the force pass. With
// logDensityGradient (second-order states), also grad ln rho_i of the continuity density, with
// the weights of L (§5).
template <int D>
ForceStats computeSolidRates(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                             const std::vector<SolidPairCache>& cache,
                             std::vector<typename CorrectedGradient<D>::Weights>& correctionQ,
                             std::vector<Vec<D>>* logDensityGradient = nullptr);

// Accelerations for the current S and rho, the adjoint of the rates' gradient.
template <int D>
ForceStats computeSolidAccelerations(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                                     const std::vector<SolidPairCache>& cache,
                                     const std::vector<typename CorrectedGradient<D>::Weights>& correctionQ);

}  // namespace gsph
