// V(s) of an interpolant's polynomial (schemes/godunov_pair.hpp), for the tests that sample it.
#pragma once
#include "gsph/schemes/godunov_pair.hpp"

namespace gsph {

inline double evaluatePolynomial(const AxisPolynomial& a, double s) {  // Horner
  double v = 0;
  for (int k = 5; k >= 0; --k) v = v * s + a[k];
  return v;
}

}  // namespace gsph
