// Simulation box: an axis-aligned domain, each axis periodic or open.
#pragma once
#include <cmath>

#include "gsph/types.hpp"

namespace gsph {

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

  // Minimum-image displacement along periodic axes (requires length >= 2 * cutoff there).
  Vec<D> minimumImage(Vec<D> d) const {
    for (int k = 0; k < D; ++k) {
      if (!periodic[k]) continue;
      const double half = 0.5 * length[k];
      if (d[k] > half) d[k] -= length[k];
      else if (d[k] < -half) d[k] += length[k];
    }
    return d;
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
