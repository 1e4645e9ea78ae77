// The box as the row passes' lanes take it (simd/density_lanes.hpp, fluid_gather_lanes.hpp,
// pair_selection_lanes.hpp): the axes' lengths and periodicity, components beyond the dimension
// unused; laneBoxOf copies them from a Box<D> (gsph/box.hpp).
#pragma once
#include <cstddef>

namespace gsph {

struct LaneBox {
  double length[3] = {1, 1, 1};
  bool periodic[3] = {false, false, false};
};

template <class BoxType>
LaneBox laneBoxOf(const BoxType& box) {
  LaneBox b;
  for (std::size_t k = 0; k < box.periodic.size(); ++k) b.length[k] = box.length[k], b.periodic[k] = box.periodic[k];
  return b;
}

}  // namespace gsph
