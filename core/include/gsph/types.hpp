// Basic fixed-size types shared by every module; D is the number of space dimensions.
#pragma once
#include "gsph/eigen.hpp"
#include <array>
#include <cstdint>

namespace gsph {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
template <int D>
using Mat = Eigen::Matrix<double, D, D>;

}  // namespace gsph
