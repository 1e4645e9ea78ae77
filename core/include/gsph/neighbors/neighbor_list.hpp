// Neighbour lists by cell lists, periodic and open axes, O(N) per build.
// Each particle gathers its own neighbours (j != i, |x_ij| <= cutoff) in a fixed order, so the
// result does not depend on the number of threads.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/box.hpp"

namespace gsph {

template <int D>
class NeighborList {
 public:
  // Rebuild for the given positions; cutoff is the largest interaction radius.
  void build(std::span<const Vec<D>> x, const Box<D>& box, double cutoff);

  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t totalPairs() const { return indices_.size(); }
  std::size_t bytes() const {
    return indices_.capacity() * sizeof(std::uint32_t) + offsets_.capacity() * sizeof(std::uint64_t) +
           cellStart_.capacity() * sizeof(std::uint32_t) + cellParticles_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> cellStart_, cellParticles_, cellOf_;
};

// O(N^2) reference used by the tests.
template <int D>
std::vector<std::vector<std::uint32_t>> bruteForceNeighbors(std::span<const Vec<D>> x, const Box<D>& box,
                                                            double cutoff);

}  // namespace gsph
