// The pair sums of the corrected solid velocity gradient (docs/equations.md §5; passes/solid_rates.cpp)
// for one row, in SIMD lanes chosen at run time (core/src/simd/solid_rate_lanes.cpp). For the
// pairs j of row i, with r = x_j - x_i, phi = phi(r) on the columns the order uses and
// w_j = m_j gamma_ij:
//   M += w_j phi phi^T (upper triangle),  Y += dv_j (w_j phi)^T,  Yrho += (rho_j - rho_i) w_j phi^T,
//   div += divWeight_j (dv_j . x_ij).
// The pairs are summed in kSolidLanes interleaved partial sums (pair k of the row into sum
// k mod kSolidLanes), which are then added in lane order: a fixed order, the same on every
// instruction set (IEEE add and mul without contraction into FMA) and for any thread count, but
// not the order of a sequential sum (docs/performance.md gives the measured difference).
#pragma once
#include <cstddef>

namespace gsph {

inline constexpr std::size_t kSolidLanes = 8;
// Pairs per batch handed to the lanes: a multiple of kSolidLanes.
inline constexpr std::size_t kSolidRateBatch = 64;

// One batch of a row's pairs, structure of arrays (components beyond the dimension unused).
struct SolidRateBatch {
  alignas(64) double x[3][kSolidRateBatch];   // x_ij = x_i - x_j
  alignas(64) double dv[3][kSolidRateBatch];  // v_j - v_i (a ghost's mirrored v_j where seen)
  alignas(64) double weight[kSolidRateBatch];     // m_j gamma_ij
  alignas(64) double divWeight[kSolidRateBatch];  // (m_j / rho_j) F_ij(h), 0 beyond W(h)'s cut-off
  alignas(64) double rhoDiff[kSolidRateBatch];    // rho_j - rho_i (with the density gradient only)
  std::size_t size = 0;
};

// The lanes' partial sums of one row, for up to D = 3 and the full quadratic basis (K = 9).
struct SolidRateLaneSums {
  static constexpr int kMaxColumns = 9, kMaxPacked = kMaxColumns * (kMaxColumns + 1) / 2;
  alignas(64) double moments[kMaxPacked][kSolidLanes];  // M's upper triangle, row by row
  alignas(64) double Y[3][kMaxColumns][kSolidLanes];
  alignas(64) double Yrho[kMaxColumns][kSolidLanes];
  alignas(64) double div[kSolidLanes];
};

// The monomials of the bilinear (NC = D + D(D-1)/2) or the full quadratic (NC = K) basis, in
// CorrectedGradient<D>::basis's column order: column c is r_a / h (a = first[c], second[c] < 0)
// or r_a r_b / h^2 (b = second[c]).
template <int D, int NC>
struct BasisMonomials {
  int first[NC];
  int second[NC];
  constexpr BasisMonomials() : first(), second() {
    constexpr bool bilinear = NC == D + D * (D - 1) / 2;
    int c = 0;
    for (int a = 0; a < D; ++a, ++c) first[c] = a, second[c] = -1;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b)
        if (!bilinear || a != b) first[c] = a, second[c++] = b;
  }
};

// A lane sum's partial sums added in lane order.
inline double solidLaneTotal(const double* partialSums) {
  double total = partialSums[0];
  for (std::size_t l = 1; l < kSolidLanes; ++l) total += partialSums[l];
  return total;
}

// Zeroes the sums (before a row): all of them, or those a row of this dimension and number of
// basis columns uses (the others are neither read nor written by its batches).
void clearSolidRateSums(SolidRateLaneSums& sums);
void clearSolidRateSums(SolidRateLaneSums& sums, int dimension, int columns);

// Adds the batch's pairs to the lane sums and empties the batch; the batch is padded to a multiple
// of kSolidLanes with zero weights. dimension 2 or 3; columns: the basis columns the order uses,
// 3 (bilinear) or 5 (full) in 2-D, 6 or 9 in 3-D, in CorrectedGradient<D>::basis's order.
void accumulateSolidRateBatch(SolidRateBatch& batch, int dimension, int columns, double invH, bool withDensityGradient,
                              SolidRateLaneSums& sums);

// Whether the lanes cover this dimension (2-D and 3-D; 1-D keeps the scalar sums).
inline bool solidRateLanesCover(int dimension) { return dimension == 2 || dimension == 3; }

}  // namespace gsph
