// The fluid gather of one row (passes/fluid_forces.cpp; docs/equations.md §3 and §8) with its
// per-entry work in SIMD lanes chosen at run time (core/src/simd/fluid_gather_lanes.cpp). For the
// entries e = (i, j) of row i with r2 = |x_ij|^2 <= rc2 (x_ij = minimumImage(x_i - x_j)):
//   acc  += m_j (c_e x_ij)                                       (c_e: the pair scalar of entry e)
//   div  += (m_j / rho_j) (-2/h^2 W_e) ((v_j - v_i) . x_ij)      where r2 <= (kappa h)^2
//   minR2 = min(minR2, r2),  pairs += 1.
// The lanes form each entry's terms with the scalar loop's operations (the minimum image of
// Box::component, |x_ij|^2 left to right, no FMA contraction); the sums then run over the entries
// in list order, one add per entry and component, entries outside adding +0 (a neutral element
// of sums that start at +0). So acc and div are the scalar gather's bit for bit on every
// instruction set (tests/core/simd/fluid_gather_lanes_test.cpp).
#pragma once
#include <cstddef>
#include <cstdint>

#include "gsph/simd/lane_box.hpp"

namespace gsph {

// What the rows of one gather share: particle arrays (x and v with D doubles per particle), the
// per-entry pair scalars and kernel values indexed from the row's first entry, the box, the radii.
struct FluidGatherArrays {
  const double* x = nullptr;
  const double* v = nullptr;
  const double* m = nullptr;
  const double* rho = nullptr;
  const double* pairScalar = nullptr;
  const double* kernelValues = nullptr;
  LaneBox box;
  double rc2 = 0;              // the interaction radius squared
  double kernelCutoff2 = 0;    // (kappa h)^2: where W(x_ij, h) and div v take part
  double gradientFactor = 0;   // -2/h^2, as GaussianKernel::gradFactorOfW forms it
};

struct FluidGatherRowSums {
  double acc[3] = {0, 0, 0};
  double div = 0;
  double minR2 = 0;
  std::uint64_t pairs = 0;
};

// The sums of row i over its neighbour entries nbrs[0, n), the first of which is entry `first`.
void gatherFluidRow(int dimension, const FluidGatherArrays& a, std::size_t i, const std::uint32_t* nbrs,
                    std::size_t n, std::size_t first, FluidGatherRowSums& out);

}  // namespace gsph
