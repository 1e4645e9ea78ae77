// Simulation box: an axis-aligned domain, each axis periodic or open.
#pragma once
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  // component is formed as a scalar; the first two are stored with one 16-byte store, as the pair
  // loops' Eigen arithmetic loads them. Modified in place, d went through memory as 8-byte stores
  // and came back as a 16-byte load: a store-forwarding stall in every pair.
  Vec<D> minimumImage(const Vec<D>& d) const {
    Vec<D> out;
    int k = 0;
#if defined(__SSE2__)
    if constexpr (D >= 2) {
      _mm_storeu_pd(out.data(), _mm_set_pd(component(d, 1), component(d, 0)));
      k = 2;
    }
#endif
    for (; k < D; ++k) out[k] = component(d, k);
    return out;
  }
  // Component k of minimumImage(d).
  double component(const Vec<D>& d, int k) const {
    const double c = d[k];
    if (!periodic[k]) return c;
    const double half = 0.5 * length[k];
    return c > half ? c - length[k] : (c < -half ? c + length[k] : c);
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
