// Simulation box: an axis-aligned domain, each axis periodic or open.
#pragma once
#include <cmath>

#include "gsph/types.hpp"

namespace gsph {

// |d|^2 from the components as scalars, summed left to right: the bits of Eigen's squaredNorm
// (tests/core/box_test.cpp), without making the displacement a vector in memory first.
template <int D>
inline double squaredLength(const Vec<D>& d) {
  double s = d[0] * d[0];
  for (int k = 1; k < D; ++k) s += d[k] * d[k];
  return s;
}

template <int D>
struct Box {
  Vec<D> lower = Vec<D>::Zero();
  Vec<D> length = Vec<D>::Ones();
  std::array<bool, D> periodic{};

  // Periodic along every axis: a body without a free surface.
  bool periodicEverywhere() const {
    for (int k = 0; k < D; ++k)
      if (!periodic[k]) return false;
    return true;
  }

  // Minimum-image displacement along periodic axes (requires length >= 2 * cutoff there). Each
  // component is formed as a scalar and stored once: modified in place, d was kept in memory and
  // reloaded as a vector by the pair loops' squaredNorm, a store-forwarding stall in every pair.
  Vec<D> minimumImage(const Vec<D>& d) const {
    Vec<D> out;
    for (int k = 0; k < D; ++k) {
      double c = d[k];
      if (periodic[k]) {
        const double half = 0.5 * length[k];
        c = c > half ? c - length[k] : (c < -half ? c + length[k] : c);
      }
      out[k] = c;
    }
    return out;
  }

  // Map a position back into [lower, lower + length) along periodic axes.
  void wrap(Vec<D>& x) const {
    for (int k = 0; k < D; ++k) {
      if (!periodic[k]) continue;
      double y = x[k] - lower[k];
      y -= length[k] * std::floor(y / length[k]);
      if (y >= length[k]) y = 0.0;  // guard the rounding of floor at the upper edge
      x[k] = lower[k] + y;
    }
  }
};

}  // namespace gsph
