// Short-wavelength density noise (see diagnostics/density_noise.hpp; docs/equations.md (10.1)).
#include "gsph/diagnostics/density_noise.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace gsph {

template <int D>
DensityNoise densityNoise(std::span<const Vec<D>> x, std::span<const double> rho, const Box<D>& box,
                          const NeighborList<D>& neighbors, double radius) {
  const double R2 = radius * radius;
  // Each particle's n_i^2 in parallel (0 where no slope is found, marked as not counted), then
  // summed in particle order: the same bits for any thread count.
  const std::size_t N = x.size();
  std::vector<double> squared(N, 0.0);
  std::vector<std::uint8_t> found(N, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    // Weighted least-squares slope g_i through (x_i, rho_i): M g = b (10.1).
    Mat<D> M = Mat<D>::Zero();
    Vec<D> b = Vec<D>::Zero();
    double wSum = 0, wDrho = 0;
    Vec<D> wX = Vec<D>::Zero();
    for (std::uint32_t j : neighbors.of(i)) {
      const Vec<D> xji = box.minimumImage(x[j] - x[i]);
      const double r2 = xji.squaredNorm();
      if (!(r2 < R2)) continue;
      const double s = 1.0 - r2 / R2, w = s * s;
      const double drho = rho[j] - rho[i];
      M += w * xji * xji.transpose();
      b += w * drho * xji;
      wSum += w;
      wDrho += w * drho;
      wX += w * xji;
    }
    if (!(wSum > 0)) continue;
    Mat<D> Minv;
    bool invertible = false;
    // Singular when the neighbours span fewer than D directions: |det M| below 1e-12 (tr M / D)^D.
    M.computeInverseWithCheck(Minv, invertible, 1e-12 * std::pow(M.trace() / D, D));
    if (!invertible) continue;
    const Vec<D> g = Minv * b;
    // rhoHat_i - rho_i = sum_j w (rho_j - rho_i - g . x_ji) / sum_j w
    const double residual = (wDrho - g.dot(wX)) / wSum;
    const double n = -residual / rho[i];
    squared[i] = n * n;
    found[i] = 1;
  }
  double sum = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (!found[i]) continue;
    sum += squared[i];
    ++counted;
  }
  return {counted ? std::sqrt(sum / double(counted)) : 0.0, counted};
}

template DensityNoise densityNoise<1>(std::span<const Vec<1>>, std::span<const double>, const Box<1>&,
                                      const NeighborList<1>&, double);
template DensityNoise densityNoise<2>(std::span<const Vec<2>>, std::span<const double>, const Box<2>&,
                                      const NeighborList<2>&, double);
template DensityNoise densityNoise<3>(std::span<const Vec<3>>, std::span<const double>, const Box<3>&,
                                      const NeighborList<3>&, double);

}  // namespace gsph
