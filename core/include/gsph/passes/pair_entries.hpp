// Once-per-pair work over symmetric neighbour lists: a pair quantity is computed once, from the
// row of the lower index (or from either row where the list has no mirror entry), and written to
// both particles' entries (NeighborList::mirror). Different pairs never share an entry, so rows
// can run in parallel, and every value is bit for bit what evaluating the pair from each side
// with the lower index first gives: minimumImage(x_j - x_i) = -minimumImage(x_i - x_j) exactly.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/particles.hpp"
#include "gsph/simd/pair_selection_lanes.hpp"

// The pair loops below and the lambdas the passes give them are inlined into each pass's
// parallel loop: left to the compiler's budget they were called per pair, through the closure.
#define GSPH_ALWAYS_INLINE __attribute__((always_inline))

namespace gsph {

// pair(e, j, x_ij, r2) for every entry e of row i, in list order, with r2 = |x_ij|^2 <= rc2
// (entries in the Verlet skin are skipped): the gather of every pass.
template <int D, class Pair>
GSPH_ALWAYS_INLINE inline void forEachPairOf(std::size_t i, const NeighborList<D>& nl, const Box<D>& box, const ParticleSet<D>& p, double rc2,
                   Pair&& pair) {
  const auto nbrs = nl.of(i);
  const std::size_t base = nl.offset(i);
  for (std::size_t k = 0; k < nbrs.size(); ++k) {
    const std::uint32_t j = nbrs[k];
    const Vec<D> xij = box.minimumImage(p.x[i] - p.x[j]);
    const double r2 = squaredLength<D>(xij);
    if (r2 > rc2) continue;  // in the Verlet skin
    pair(base + k, j, xij, r2);
  }
}

// Rows whose outputs a pass must produce (PassContext::rows): all where `rows` is null, else
// those with rows[i] != 0 (a distributed run's owned particles, docs/scaling.md).
inline bool rowNeeded(const std::uint8_t* rows, std::size_t i) { return rows == nullptr || rows[i] != 0; }

// out[e] = value(i, j, x_ij, r2) for every entry e = (i, j) with r2 = |x_ij|^2 <= rc2 (entries in
// the Verlet skin are left as they are). value is called once per pair, from row i. With `rows`,
// only the entries of the needed rows are written: a pair is computed from the lower index's row
// if that row is needed, else from the other's.
template <int D, class T, class Value>
void fillPairEntries(const NeighborList<D>& nl, const Box<D>& box, const ParticleSet<D>& p, double rc2,
                     std::vector<T>& out, Value&& value, const std::uint8_t* rows = nullptr) {
  const std::size_t N = p.size();
  out.resize(nl.totalPairs());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    if (!rowNeeded(rows, i)) continue;
    const auto nbrs = nl.of(i);
    const std::size_t base = nl.offset(i);
    for (std::size_t k = 0; k < nbrs.size(); ++k) {
      const std::uint32_t j = nbrs[k];
      const std::uint64_t mirror = nl.mirror(base + k);
      if (j < i && mirror != NeighborList<D>::kNoMirror && rowNeeded(rows, j)) continue;  // written from j's row
      const Vec<D> xij = box.minimumImage(p.x[i] - p.x[j]);
      const double r2 = squaredLength<D>(xij);
      if (r2 > rc2) continue;  // in the Verlet skin (the same test from both sides)
      const T c = value(i, j, xij, r2);
      out[base + k] = c;
      if (mirror != NeighborList<D>::kNoMirror) out[mirror] = c;
    }
  }
}

}  // namespace gsph
