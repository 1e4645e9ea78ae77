// Fluid passes (see passes/fluid_forces.hpp); the pair scalars are the scheme's
// (passes/scheme_passes.hpp).
#include "gsph/passes/fluid_forces.hpp"

#include <algorithm>
#include <limits>

#include "gsph/passes/pair_entries.hpp"
#include "gsph/simd/fluid_gather_lanes.hpp"

namespace gsph {

template <int D>
ForceStats gatherFluidAccelerations(ParticleSet<D>& p, const PassContext<D>& ctx,
                                    const std::vector<double>& pairScalar) {
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "x and v as D doubles per particle");
  const std::size_t N = p.size();
  const GaussianKernel<D> Wh = ctx.kernelH();
  FluidGatherArrays arrays;
  arrays.x = p.x.data()->data(), arrays.v = p.v.data()->data();
  arrays.m = p.m.data(), arrays.rho = p.rho.data();
  arrays.pairScalar = pairScalar.data(), arrays.kernelValues = ctx.kernelValues.data();
  arrays.box = laneBoxOf(ctx.box);
  arrays.rc2 = ctx.cutoff * ctx.cutoff;
  arrays.kernelCutoff2 = Wh.cutoff2();
  arrays.gradientFactor = -2.0 * Wh.invH2();  // GaussianKernel::gradFactorOfW
  double minDist2 = std::numeric_limits<double>::infinity();
  std::uint64_t pairs = 0;
  // acc_i = sum_j m_j c_ij x_ij (c_ij the pair scalar, lower index first: schemes/pair_forces.hpp);
  // div v_i = sum_j m_j / rho_j (v_j - v_i) . grad_i W(x_ij, h), for the time step (§8).
  if constexpr (!kRowPassesInLanes<D>) {
    const double rc2 = arrays.rc2;
#pragma omp parallel for schedule(static) reduction(+ : pairs) reduction(min : minDist2)
    for (std::size_t i = 0; i < N; ++i) {
      if (!rowNeeded(ctx.rows, i)) continue;
      Vec<D> acc = Vec<D>::Zero();
      double div = 0.0, dmin2 = std::numeric_limits<double>::infinity();
      forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, rc2, [&](std::size_t e, std::uint32_t j, const Vec<D>& r, double r2) GSPH_ALWAYS_INLINE {
        ++pairs;
        dmin2 = std::min(dmin2, r2);
        const double c = pairScalar[e];
        if (i < j) {
          const Vec<D> f = c * r;
          acc += p.m[j] * f;
        } else {
          const Vec<D> f = c * Vec<D>(-r);
          acc -= p.m[j] * f;
        }
        if (r2 <= Wh.cutoff2()) div += p.m[j] / p.rho[j] * Wh.gradFactorOfW(ctx.kernelValues[e]) * (p.v[j] - p.v[i]).dot(r);
      });
      p.a[i] = acc;
      p.divV[i] = div;
      minDist2 = std::min(minDist2, dmin2);
    }
  } else {  // each entry's terms in lanes (simd/fluid_gather_lanes.hpp)
#pragma omp parallel for schedule(static) reduction(+ : pairs) reduction(min : minDist2)
    for (std::size_t i = 0; i < N; ++i) {
      if (!rowNeeded(ctx.rows, i)) continue;
      const auto nbrs = ctx.neighbors.of(i);
      FluidGatherRowSums row;
      gatherFluidRow(D, arrays, i, nbrs.data(), nbrs.size(), ctx.neighbors.offset(i), row);
      for (int k = 0; k < D; ++k) p.a[i][k] = row.acc[k];
      p.divV[i] = row.div;
      pairs += row.pairs;
      minDist2 = std::min(minDist2, row.minR2);
    }
  }
  ForceStats st;
  st.pairEvaluations = pairs;
  st.minPairDistance = std::sqrt(minDist2);
  for (std::size_t i = 0; i < N; ++i)
    if (rowNeeded(ctx.rows, i)) st.maxDivV = std::max(st.maxDivV, std::abs(p.divV[i]));
  return st;
}

template <int D>
void computeContinuityRate(ParticleSet<D>& p, const PassContext<D>& ctx) {
  const GaussianKernel<D> Wh = ctx.kernelH();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!rowNeeded(ctx.rows, i)) continue;
    double drho = 0.0;
    forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, Wh.cutoff2(), [&](std::size_t e, std::uint32_t j, const Vec<D>& r, double) GSPH_ALWAYS_INLINE {
      drho += p.m[j] * Wh.gradFactorOfW(ctx.kernelValues[e]) * (p.v[i] - p.v[j]).dot(r);
    });
    p.drhodt[i] = drho;
  }
}

#define GSPH_INSTANTIATE(D)                                                                                     \
  template ForceStats gatherFluidAccelerations<D>(ParticleSet<D>&, const PassContext<D>&,                       \
                                                  const std::vector<double>&);                                  \
  template void computeContinuityRate<D>(ParticleSet<D>&, const PassContext<D>&);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
