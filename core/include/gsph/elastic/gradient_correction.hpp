// Order of the surface-corrected velocity gradient of solids (docs/equations.md §5; the
// weights are in elastic/corrected_gradient.hpp, used by passes/solid_rates.cpp).
// The numbers are those the API has always accepted for `gradient_correction`.
#pragma once

namespace gsph {

enum class GradientCorrection {
  Plain = 0,      // the plain SPH gradient of §5, no correction
  Linear = 1,     // exact for linear velocity fields, also where a free surface cuts the kernel
  Quadratic = 2,  // exact for quadratic fields (needs three layers of neighbours per axis)
  SignAware = 3,  // Quadratic where P > 0, Linear where P <= 0
  Bilinear = 4,   // exact for linear fields plus the mixed products x_a x_b (a != b): bending
};

inline bool isCorrected(GradientCorrection g) { return g != GradientCorrection::Plain; }

}  // namespace gsph
