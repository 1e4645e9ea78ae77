// The Gaussian kernel's values W(r2) (docs/equations.md §1; GaussianKernel::W) for a row of
// neighbour entries at once, in SIMD lanes chosen at run time (core/src/simd/kernel_value_lanes.cpp):
//   out[k] = r2[k] > cutoff2 ? 0 : norm exp(-r2[k] invH2),  k < n,
// with the kernel's exp (portableExp) operation by operation, so every value is the scalar
// GaussianKernel::W's bit for bit on every instruction set.
#pragma once
#include <cstddef>

namespace gsph {

void gaussianKernelValues(const double* r2, std::size_t n, double cutoff2, double invH2, double norm, double* out);

}  // namespace gsph
