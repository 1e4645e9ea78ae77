// Pass 1: density by summation and the derivatives of V = 1/rho used by the spline
// interpolations (docs/equations.md §1-§2), P from the EoS; an evolved (continuity) density
// replaces rho and P but not the kernel sums' derivatives (§5).
#pragma once
#include <cstdint>
#include <span>

#include "gsph/passes/pass_context.hpp"
#include "gsph/particles.hpp"

namespace gsph {

struct DensityDerivatives {
  bool gradient = false;  // grad V (cubic and quintic)
  bool hessian = false;   // grad grad V (quintic)
};

// rho, P, gradV, hessV of particle i from the given neighbours (those beyond kappa h are skipped).
template <int D>
void densityAt(ParticleSet<D>& p, std::size_t i, std::span<const std::uint32_t> nbrs, const Box<D>& box,
               const KernelParams& kernel, const LinearEos& eos, DensityDerivatives which);

// densityAt for every particle, over the context's neighbour lists.
template <int D>
void computeDensity(ParticleSet<D>& p, const PassContext<D>& ctx, DensityDerivatives which);

}  // namespace gsph
