// Pass 1: density by summation and the derivatives of V = 1/rho used by the spline
// interpolations (docs/equations.md §1-§2), P from the EoS; an evolved (continuity) density
// replaces rho and P but not the kernel sums' derivatives (§5).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/passes/pass_context.hpp"
#include "gsph/particles.hpp"

namespace gsph {

struct DensityDerivatives {
  bool gradient = false;  // grad V (cubic and quintic)
  bool hessian = false;   // grad grad V (quintic)
};

// rho, P, gradV, hessV of particle i from the given neighbours (those beyond kappa h are skipped);
// kernelValues, where given, holds W(x_ij, h) for each of them (else it is evaluated here);
// velocityGradient, where given, receives (grad v)_i = (1/rho_i) sum_j m_j (v_j - v_i) (x) grad_i W
// (second-order states, docs/equations.md (4.10)).
template <int D>
void densityAt(ParticleSet<D>& p, std::size_t i, std::span<const std::uint32_t> nbrs, const Box<D>& box,
               const KernelParams& kernel, const LinearEos& eos, DensityDerivatives which,
               const double* kernelValues = nullptr, Mat<D>* velocityGradient = nullptr);

// W(x_ij, h) into every neighbour entry of every row (0 beyond kappa h, where every reader skips
// the entry by the same test), and rho, P, gradV (and the velocity gradient) of each needed row,
// from the row's entries in SIMD lanes (simd/density_lanes.hpp: densityAt's sums bit for bit);
// with the Hessian (quintic), the kernel values in lanes and densityAt's scalar sums. Each side of
// a pair evaluates W itself, which costs less than a scalar exp once per pair and its write to
// the mirror entry. The gathers of the later passes read the same values for div v and drho/dt.
template <int D>
void computeDensity(ParticleSet<D>& p, const PassContext<D>& ctx, DensityDerivatives which,
                    std::vector<double>& kernelValues, std::vector<Mat<D>>* velocityGradient = nullptr);

}  // namespace gsph
