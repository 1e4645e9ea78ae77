// The density pass's row sums (passes/density.cpp; docs/equations.md §1, §2 and (4.10)) with the
// per-entry work in SIMD lanes chosen at run time (core/src/simd/density_lanes.cpp). For the
// entries k of row i (x_ij = minimumImage(x_i - x_j), r2 = |x_ij|^2):
//   kernelValues[k] = W(r2) (GaussianKernel::W, as simd/kernel_value_lanes.hpp forms it), and,
//   where sums are asked for, over the entries with r2 <= (kappa h)^2, with mw = m_j W:
//   rho += mw,  gradRho += (-2/h^2 mw) x_ij,  sumL += (v_j - v_i) (x) ((-2/h^2 mw) x_ij).
// Each entry's terms are formed with the scalar loop's operations; the sums run over the entries
// within the cut-off in list order (those outside, W = 0, would add +0, neutral in sums that never
// hold -0, and are left out: in 3-D two thirds of a row), so the results are densityAt's bit for
// bit on every instruction set (tests/core/simd/fluid_pass_lanes_test.cpp).
#pragma once
#include <cstddef>
#include <cstdint>

#include "gsph/simd/lane_box.hpp"

namespace gsph {

struct DensityRowArrays {
  const double* x = nullptr;  // D doubles per particle
  const double* v = nullptr;
  const double* m = nullptr;
  LaneBox box;
  double cutoff2 = 0, invH2 = 1, norm = 1;  // GaussianKernel's (kappa h)^2, 1/h^2, W(0)
};

// The sums start from what the caller puts in (rho: the self term m_i W(0); the others 0).
struct DensityRowSums {
  double rho = 0;
  double gradRho[3] = {0, 0, 0};
  double sumL[9] = {};  // row-major D x D
};

struct DensityRowWanted {
  bool sums = true;               // else kernel values only (a row whose outputs are not needed)
  bool gradient = false;          // gradRho
  bool velocityGradient = false;  // sumL
};

void densityRow(int dimension, const DensityRowArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n,
                DensityRowWanted wanted, double* kernelValues, DensityRowSums& sums);

}  // namespace gsph
