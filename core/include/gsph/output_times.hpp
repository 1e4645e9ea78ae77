// Output times k * outputInterval (and tEnd): the step is shortened to land on them.
#pragma once
#include <algorithm>
#include <cmath>

namespace gsph {

// The first output time after t (tEnd when outputInterval is not positive, never beyond tEnd);
// a t within 1e-12 relative of an output time counts as at it.
inline double nextOutputTime(double t, double outputInterval, double tEnd) {
  if (!(outputInterval > 0)) return tEnd;
  const double k = std::floor(t / outputInterval * (1 + 1e-12)) + 1;
  return std::min(tEnd, k * outputInterval);
}

}  // namespace gsph
