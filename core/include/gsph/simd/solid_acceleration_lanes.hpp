// The pair sums of the corrected Godunov solid acceleration (docs/equations.md §5, reassociated
// per particle: passes/solid_accelerations.cpp) for one row, in SIMD lanes chosen at run time
// (core/src/simd/solid_acceleration_lanes.cpp). For the pairs j of row i, with phi = phi(x_j - x_i)
// on the columns the order uses, w_j = -m_j F_ij (F_ij = V2_ij F of the pair cache):
//   own += w_j phi,  neighbour += w_j (B_j phi),  pressure += m_j (P_i + P_j - 2 P*) F_ij x_ij,
//   damping += m_j d_ij  (the grid-scale shear damping, shearDampingAcceleration).
// Summed in kSolidLanes interleaved partial sums added in lane order, as the rates' lanes
// (simd/solid_rate_lanes.hpp): the same bits on every instruction set and thread count.
#pragma once
#include <cstddef>

#include "gsph/simd/solid_rate_lanes.hpp"

namespace gsph {

inline constexpr std::size_t kSolidAccelerationBatch = 64;

// One batch of a row's pairs, structure of arrays (components beyond the dimension unused).
struct SolidAccelerationBatch {
  static constexpr int kMaxFactor = 3 * SolidRateLaneSums::kMaxColumns;
  alignas(64) double x[3][kSolidAccelerationBatch];   // x_ij = x_i - x_j
  alignas(64) double r2[kSolidAccelerationBatch];     // |x_ij|^2 (damping only)
  alignas(64) double dv[3][kSolidAccelerationBatch];  // v_j - v_i (damping only)
  alignas(64) double gradVel[9][kSolidAccelerationBatch];  // L_j, row-major D x D (damping only)
  alignas(64) double factor[kMaxFactor][kSolidAccelerationBatch];  // B_j, column-major D x NC
  alignas(64) double mass[kSolidAccelerationBatch];   // m_j
  alignas(64) double rho[kSolidAccelerationBatch];    // rho_j (damping only)
  alignas(64) double pressure[kSolidAccelerationBatch];  // P_j
  alignas(64) double Pstar[kSolidAccelerationBatch];
  alignas(64) double gradientFactor[kSolidAccelerationBatch];  // V2_ij F_ij
  std::size_t size = 0;
};

// What a row shares with all its pairs.
struct SolidAccelerationRow {
  double gradVel[9] = {};  // L_i, row-major D x D
  double rho = 1, pressure = 0;
  double shearModulus = 0, shearDamping = 0;  // damping on where shearDamping > 0
  double invH = 1;
};

struct SolidAccelerationLaneSums {
  alignas(64) double own[SolidRateLaneSums::kMaxColumns][kSolidLanes];
  alignas(64) double neighbour[3][kSolidLanes];
  alignas(64) double pressure[3][kSolidLanes];
  alignas(64) double damping[3][kSolidLanes];
};

// All the sums, or those a row of this dimension and number of basis columns uses.
void clearSolidAccelerationSums(SolidAccelerationLaneSums& sums);
void clearSolidAccelerationSums(SolidAccelerationLaneSums& sums, int dimension, int columns);

// Adds the batch's pairs to the lane sums and empties the batch (padding with zero masses).
// dimension 2 or 3; columns as for accumulateSolidRateBatch.
void accumulateSolidAccelerationBatch(SolidAccelerationBatch& batch, int dimension, int columns,
                                      const SolidAccelerationRow& row, SolidAccelerationLaneSums& sums);

}  // namespace gsph
