// Density and the derivatives of V (see passes/density.hpp).
#include "gsph/passes/density.hpp"

#include <algorithm>
#include <vector>

#include "gsph/passes/pair_entries.hpp"
#include "gsph/simd/density_lanes.hpp"
#include "gsph/simd/kernel_value_lanes.hpp"

namespace gsph {

namespace {

// rho, P, grad V, grad grad V of particle i from its kernel sums (§1-§2).
template <int D>
void finishDensityAt(ParticleSet<D>& p, std::size_t i, double rho, const Vec<D>& gradRho, const Mat<D>& hessRho,
                     const Mat<D>& sumL, DensityDerivatives which, const LinearEos& eos, Mat<D>* velocityGradient) {
  if (velocityGradient) *velocityGradient = sumL / rho;
  p.rho[i] = rho;
  p.P[i] = eos.pressure(rho);
  p.gradV[i] = -gradRho / (rho * rho);
  p.hessV[i] = which.hessian ? Mat<D>(2.0 * gradRho * gradRho.transpose() / (rho * rho * rho) - hessRho / (rho * rho))
                             : Mat<D>::Zero();
  // Evolved (continuity) density, §5: rho and P from it; grad V and grad grad V above stay those
  // of the kernel sum (§2).
  if (p.evolvesDensity()) {
    p.rho[i] = p.rhoEvolved[i];
    p.P[i] = eos.pressure(p.rhoEvolved[i]);
  }
}

}  // namespace

template <int D>
void densityAt(ParticleSet<D>& p, std::size_t i, std::span<const std::uint32_t> nbrs, const Box<D>& box,
               const KernelParams& kernel, const LinearEos& eos, DensityDerivatives which,
               const double* kernelValues, Mat<D>* velocityGradient) {
  const GaussianKernel<D> W(kernel.h, kernel.kappa);
  const bool grad = which.gradient || which.hessian, hess = which.hessian;
  const double invH2 = 1.0 / (kernel.h * kernel.h);
  // rho_i = sum_j m_j W(x_ij, h), self term included (§1).
  double rho = p.m[i] * W.W0();
  Vec<D> gradRho = Vec<D>::Zero();
  // Hessian with the self term m_i grad grad W(0) = -2 m_i W(0)/h^2 I (§2).
  Mat<D> hessRho = (-2.0 * invH2 * p.m[i] * W.W0()) * Mat<D>::Identity();
  Mat<D> sumL = Mat<D>::Zero();  // sum_j m_j (v_j - v_i) (x) grad_i W
  for (std::size_t k = 0; k < nbrs.size(); ++k) {
    const std::uint32_t j = nbrs[k];
    const Vec<D> r = box.minimumImage(p.x[i] - p.x[j]);
    const double r2 = squaredLength<D>(r);
    if (r2 > W.cutoff2()) continue;
    const double mw = p.m[j] * (kernelValues ? kernelValues[k] : W.W(r2));
    rho += mw;
    if (grad) gradRho += (-2.0 * invH2 * mw) * r;  // derivative of the density sum
    if (hess) hessRho += (4.0 * invH2 * invH2 * mw) * (r * r.transpose()) - (2.0 * invH2 * mw) * Mat<D>::Identity();
    if (velocityGradient) sumL += (p.v[j] - p.v[i]) * ((-2.0 * invH2 * mw) * r).transpose();
  }
  finishDensityAt(p, i, rho, gradRho, hessRho, sumL, which, eos, velocityGradient);
}

namespace {

// The density pass by densityAt's scalar sums (the Hessian of rho, quintic; short rows, 1-D and
// 2-D): kernel values in lanes over chunks of rows whose entries are consecutive in the list,
// then densityAt for each needed row.
template <int D>
void computeDensityByScalarSums(ParticleSet<D>& p, const PassContext<D>& ctx, DensityDerivatives which,
                               std::vector<double>& kernelValues, std::vector<Mat<D>>* velocityGradient) {
  const GaussianKernel<D> W = ctx.kernelH();
  const NeighborList<D>& nl = ctx.neighbors;
  const std::size_t N = p.size();
  constexpr std::size_t kRowsPerChunk = 32;
  const std::size_t chunks = (N + kRowsPerChunk - 1) / kRowsPerChunk;
#pragma omp parallel
  {
    std::vector<double> r2;
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t first = c * kRowsPerChunk, last = std::min(N, first + kRowsPerChunk);
      const std::size_t begin = nl.offset(first), end = nl.offset(last - 1) + nl.of(last - 1).size();
      r2.resize(end - begin);
      for (std::size_t i = first; i < last; ++i) {
        const auto nbrs = nl.of(i);
        double* row = r2.data() + (nl.offset(i) - begin);
        for (std::size_t k = 0; k < nbrs.size(); ++k) row[k] = squaredLength<D>(ctx.box.minimumImage(p.x[i] - p.x[nbrs[k]]));
      }
      gaussianKernelValues(r2.data(), r2.size(), W.cutoff2(), W.invH2(), W.W0(), kernelValues.data() + begin);
      for (std::size_t i = first; i < last; ++i)
        if (rowNeeded(ctx.rows, i))
          densityAt(p, i, nl.of(i), ctx.box, ctx.kernel, ctx.eos, which, kernelValues.data() + nl.offset(i),
                    velocityGradient ? &(*velocityGradient)[i] : nullptr);
    }
  }
}

}  // namespace

template <int D>
void computeDensity(ParticleSet<D>& p, const PassContext<D>& ctx, DensityDerivatives which,
                    std::vector<double>& kernelValues, std::vector<Mat<D>>* velocityGradient) {
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "x and v as D doubles per particle");
  const GaussianKernel<D> W = ctx.kernelH();
  const NeighborList<D>& nl = ctx.neighbors;
  const std::size_t N = p.size();
  kernelValues.resize(nl.totalPairs());
  if (velocityGradient) velocityGradient->resize(N);
  if (which.hessian || !kRowPassesInLanes<D>) {
    computeDensityByScalarSums(p, ctx, which, kernelValues, velocityGradient);
    return;
  }
  DensityRowArrays arrays;
  arrays.x = p.x.data()->data(), arrays.v = p.v.data()->data(), arrays.m = p.m.data();
  arrays.box = laneBoxOf(ctx.box);
  arrays.cutoff2 = W.cutoff2(), arrays.invH2 = W.invH2(), arrays.norm = W.W0();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    const auto nbrs = nl.of(i);
    const bool needed = rowNeeded(ctx.rows, i);
    DensityRowSums sums;
    sums.rho = p.m[i] * W.W0();  // the self term (§1)
    densityRow(D, arrays, i, nbrs.data(), nbrs.size(), {needed, which.gradient, velocityGradient != nullptr},
               kernelValues.data() + nl.offset(i), sums);
    if (!needed) continue;
    Vec<D> gradRho;
    Mat<D> sumL;
    for (int a = 0; a < D; ++a) {
      gradRho[a] = sums.gradRho[a];
      for (int b = 0; b < D; ++b) sumL(a, b) = sums.sumL[a * D + b];
    }
    finishDensityAt(p, i, sums.rho, gradRho, Mat<D>(Mat<D>::Zero()), sumL, which, ctx.eos,
                    velocityGradient ? &(*velocityGradient)[i] : nullptr);
  }
}

#define GSPH_INSTANTIATE(D)                                                                                       \
  template void densityAt<D>(ParticleSet<D>&, std::size_t, std::span<const std::uint32_t>, const Box<D>&,         \
                             const KernelParams&, const LinearEos&, DensityDerivatives, const double*, Mat<D>*);   \
  template void computeDensity<D>(ParticleSet<D>&, const PassContext<D>&, DensityDerivatives, std::vector<double>&, \
                                  std::vector<Mat<D>>*);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
