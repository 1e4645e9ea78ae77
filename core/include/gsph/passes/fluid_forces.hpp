// Fluid passes (docs/equations.md §3, §4, §7, §8): the pair term once per pair (the scheme's,
// passes/scheme_passes.hpp), then each particle's gather of its accelerations and div v; the continuity rate of an evolved density (§5).
#pragma once
#include <vector>

#include "gsph/passes/pass_context.hpp"
#include "gsph/particles.hpp"
#include "gsph/schemes/pair_forces.hpp"

namespace gsph {

// The pair states (v, rho, P, grad V, grad grad V, ln rho, 1/rho) of every particle, and grad v
// and grad ln rho where given (second-order states, (4.10)).
template <int D>
void fillPairStates(const ParticleSet<D>& p, std::vector<PairParticle<D>>& out,
                    const std::vector<Mat<D>>* gradVel = nullptr,
                    const std::vector<Vec<D>>* gradLogRho = nullptr) {
  out.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    out[i] = makePairParticle<D>(p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i], gradVel ? &(*gradVel)[i] : nullptr,
                                 gradLogRho ? &(*gradLogRho)[i] : nullptr);
}

// a_i = sum_j m_j c_ij x_ij (c_ji x_ji with the opposite sign where j < i: f_ij = -f_ji bit for
// bit) and div v_i for the time step (§8), from the pair scalars; the smallest pair distance.
// Each entry's terms in SIMD lanes, summed in list order (simd/fluid_gather_lanes.hpp).
template <int D>
ForceStats gatherFluidAccelerations(ParticleSet<D>& p, const PassContext<D>& ctx,
                                    const std::vector<double>& pairScalar);

// drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W(x_ij, h) (§5).
template <int D>
void computeContinuityRate(ParticleSet<D>& p, const PassContext<D>& ctx);

}  // namespace gsph
