// Neighbour lists by cell lists, periodic and open axes, O(N) per build, with a Verlet skin:
// the lists hold every j != i with |x_ij| <= cutoff + skin and are rebuilt only when some
// particle has moved more than skin/2 since the last build, so they always contain every pair
// within the cutoff. Each list is sorted by j: sums run in a canonical order, independent of
// the thread count and of when the list was built (exact restarts).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "gsph/box.hpp"

namespace gsph {

template <int D>
class NeighborList {
 public:
  // Unconditional build with radius `radius`. With `rows` (a distributed run's owned particles),
  // only the rows with rows[i] != 0 get lists; the others stay empty, and entries towards them
  // have no mirror (so the pair passes write nothing into those rows).
  void build(std::span<const Vec<D>> x, const Box<D>& box, double radius, const std::uint8_t* rows = nullptr);

  // Lists of the given rows only (every other row empty; no mirrors), radius `radius`: each is
  // the list build() gives that row (same test, sorted by j), found in a local frame around the
  // rows (neighbor_rows.cpp) at a cost that grows with the rows' neighbourhood, not with the set:
  // the stability probe's few targets in a large periodic slab. The next update() rebuilds.
  void buildRows(std::span<const Vec<D>> x, const Box<D>& box, double radius, std::span<const std::uint32_t> rows);

  // Verlet update: rebuilds with radius cutoff + skin when needed; returns true if rebuilt.
  bool update(std::span<const Vec<D>> x, const Box<D>& box, double cutoff, double skin,
              const std::uint8_t* rows = nullptr);

  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  // Entries are numbered in list order: entry(i, k) = offset(i) + k. mirror(e) is the entry of
  // the same pair in the other particle's list (the lists are symmetric), so that a pair
  // quantity can be computed once and read from both sides (kNoMirror: none, which the
  // symmetric pair test should never give; users fall back to computing the pair).
  static constexpr std::uint64_t kNoMirror = ~std::uint64_t(0);
  std::size_t offset(std::size_t i) const { return offsets_[i]; }
  std::uint64_t mirror(std::size_t entry) const { return mirror_[entry]; }
  const std::uint64_t* mirrorsOf(std::size_t i) const { return mirror_.data() + offsets_[i]; }  // row i's
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t totalPairs() const { return indices_.size(); }  // entries, skin included
  double radius() const { return radius_; }
  std::size_t builds() const { return builds_; }
  std::size_t bytes() const {
    return indices_.capacity() * sizeof(std::uint32_t) + offsets_.capacity() * sizeof(std::uint64_t) +
           mirror_.capacity() * sizeof(std::uint64_t) +
           cellStart_.capacity() * sizeof(std::uint32_t) + cellParticles_.capacity() * sizeof(std::uint32_t) +
           cellOf_.capacity() * sizeof(std::uint32_t) + xBuilt_.capacity() * sizeof(Vec<D>) +
           D * cellX_[0].capacity() * sizeof(double) + blockBytes();
  }

 private:
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint64_t> mirror_;
  std::vector<std::uint32_t> cellStart_, cellParticles_, cellOf_;
  // Each thread's rows of the last build before they are concatenated, kept so that the next
  // build writes into memory already mapped (no page faults, no regrowth).
  std::vector<std::vector<std::uint32_t>> blocks_;
  std::size_t blockBytes() const {
    std::size_t b = 0;
    for (const auto& v : blocks_) b += v.capacity() * sizeof(std::uint32_t);
    return b;
  }
  std::vector<double> cellX_[D];  // cellX_[c][q]: component c of cellParticles_[q]'s position (3-D lanes' search)
  std::vector<Vec<D>> xBuilt_;  // positions at the last build (Verlet criterion)
  double radius_ = 0, cutoffBuilt_ = -1, skinBuilt_ = -1;
  const std::uint8_t* rowsBuilt_ = nullptr;
  std::size_t builds_ = 0;
};

// O(N^2) reference used by the tests.
template <int D>
std::vector<std::vector<std::uint32_t>> bruteForceNeighbors(std::span<const Vec<D>> x, const Box<D>& box,
                                                            double cutoff);

}  // namespace gsph
