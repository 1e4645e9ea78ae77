// Cell-list neighbour search (see neighbors/neighbor_list.hpp).
#include "gsph/neighbors/neighbor_list.hpp"

#include "gsph/neighbors/cell_counts.hpp"
#include "gsph/neighbors/index_sort.hpp"
#include "gsph/simd/pair_selection_lanes.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace gsph {

namespace {

template <int D>
struct Grid {
  std::array<int, D> n{};
  Vec<D> origin, cell;
  std::array<bool, D> periodic{};

  std::array<int, D> coords(const Vec<D>& x) const {
    std::array<int, D> c{};
    for (int k = 0; k < D; ++k) {
      const double ck = std::floor((x[k] - origin[k]) / cell[k]);  // clamped before the cast (NaN: 0)
      c[k] = ck >= n[k] - 1 ? n[k] - 1 : (ck >= 0 ? static_cast<int>(ck) : 0);
    }
    return c;
  }
  std::size_t flat(const std::array<int, D>& c) const {
    std::size_t f = 0;
    for (int k = D - 1; k >= 0; --k) f = f * n[k] + c[k];
    return f;
  }
  std::size_t count() const {
    std::size_t c = 1;
    for (int k = 0; k < D; ++k) c *= n[k];
    return c;
  }
};

// Distinct neighbouring cell indices along one axis (deduplicated when the axis has < 3 cells).
inline int axisNeighbors(int c, int n, bool periodic, std::array<int, 3>& out) {
  int m = 0;
  for (int o = -1; o <= 1; ++o) {
    int cc = c + o;
    if (periodic) cc = (cc % n + n) % n;
    else if (cc < 0 || cc >= n) continue;
    bool seen = false;
    for (int q = 0; q < m; ++q) seen = seen || out[q] == cc;
    if (!seen) out[m++] = cc;
  }
  for (int a = 1; a < m; ++a)  // insertion sort of at most 3 entries: a fixed visiting order
    for (int b = a; b > 0 && out[b - 1] > out[b]; --b) std::swap(out[b - 1], out[b]);
  return m;
}

// cell(begin, end) for the ranges [begin, end) of cellParticles of the cells around cell c.
template <int D, class F>
void forEachCandidateCell(const Grid<D>& g, const std::array<int, D>& c, const std::vector<std::uint32_t>& cellStart,
                          F&& cell) {
  std::array<std::array<int, 3>, D> nb{};
  std::array<int, D> nn{};
  for (int k = 0; k < D; ++k) nn[k] = axisNeighbors(c[k], g.n[k], g.periodic[k], nb[k]);
  std::array<int, D> idx{};
  while (true) {
    std::array<int, D> cc{};
    for (int k = 0; k < D; ++k) cc[k] = nb[k][idx[k]];
    const std::size_t flat = g.flat(cc);
    cell(cellStart[flat], cellStart[flat + 1]);
    int k = 0;
    while (k < D && ++idx[k] == nn[k]) idx[k++] = 0;
    if (k == D) break;
  }
}

template <int D, class F>
void forEachCandidate(const Grid<D>& g, const std::array<int, D>& c, const std::vector<std::uint32_t>& cellStart,
                      const std::vector<std::uint32_t>& cellParticles, F&& f) {
  forEachCandidateCell<D>(g, c, cellStart, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t p = begin; p < end; ++p) f(cellParticles[p]);
  });
}

// The cell grid of side >= radius over the box (open axes: over the particles' extent), and the
// particles sorted into it.
template <int D>
Grid<D> sortIntoCells(std::span<const Vec<D>> x, const Box<D>& box, double radius, std::vector<std::uint32_t>& cellStart,
                      std::vector<std::uint32_t>& cellParticles, std::vector<std::uint32_t>& cellOf) {
  const std::size_t N = x.size();
  Grid<D> g;
  g.periodic = box.periodic;
  for (int k = 0; k < D; ++k) {
    double lo = box.lower[k], hi = box.lower[k] + box.length[k];
    if (!box.periodic[k]) {
      for (const auto& p : x) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    }
    const double extent = std::max(hi - lo, radius);
    const double cells = std::floor(extent / radius);  // capped before the cast (huge or non-finite spread)
    g.n[k] = cells < double(1 << 20) ? std::max(1, static_cast<int>(cells)) : (1 << 20);
    g.origin[k] = lo;
  }
  // At most about 8 cells per particle: widely spread particles get coarser cells instead of a
  // grid whose size follows the spread (memory O(N), not O(extent^D)).
  const std::size_t maxCells = std::max<std::size_t>(64, 8 * N);
  coarsenCellCounts<D>(g.n, maxCells);
  for (int k = 0; k < D; ++k) {
    double lo = box.lower[k], hi = box.lower[k] + box.length[k];
    if (!box.periodic[k]) {
      for (const auto& p : x) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    }
    g.cell[k] = std::max(hi - lo, radius) / g.n[k];
  }
  const std::size_t nCells = g.count();
  cellOf.resize(N);
  cellStart.assign(nCells + 1, 0);
  for (std::size_t i = 0; i < N; ++i) {
    cellOf[i] = static_cast<std::uint32_t>(g.flat(g.coords(x[i])));
    ++cellStart[cellOf[i] + 1];
  }
  for (std::size_t c = 0; c < nCells; ++c) cellStart[c + 1] += cellStart[c];
  cellParticles.resize(N);
  {
    std::vector<std::uint32_t> fill(cellStart.begin(), cellStart.end() - 1);
    for (std::size_t i = 0; i < N; ++i) cellParticles[fill[cellOf[i]]++] = static_cast<std::uint32_t>(i);
  }
  return g;
}

}  // namespace

template <int D>
void NeighborList<D>::build(std::span<const Vec<D>> x, const Box<D>& box, double radius, const std::uint8_t* rows) {
  const std::size_t N = x.size();
  radius_ = radius;
  ++builds_;
  xBuilt_.assign(x.begin(), x.end());
  const Grid<D> g = sortIntoCells<D>(x, box, radius, cellStart_, cellParticles_, cellOf_);
  CandidatePositions cellPositions;  // the lanes' test loads the candidates' positions as vectors
  if constexpr (kRowPassesInLanes<D>) {
    for (int c = 0; c < D; ++c) {
      cellX_[c].assign(N + kCandidatePadding, 0.0);
      for (std::size_t q = 0; q < N; ++q) cellX_[c][q] = x[cellParticles_[q]][c];
      cellPositions.x[c] = cellX_[c].data();
    }
  }
  const double rc2 = radius * radius;
  PairSelectionArrays arrays;  // the same test in lanes (simd/pair_selection_lanes.hpp)
  arrays.x = x.data()->data();
  arrays.box = laneBoxOf(box);
  arrays.rc2 = rc2;
  offsets_.assign(N + 1, 0);
  const std::uint32_t maxIndex = N ? static_cast<std::uint32_t>(N - 1) : 0;
  // One pass: each thread gathers a contiguous block of particles into its own buffer, each
  // list sorted by j; the blocks are then concatenated in particle order.
  std::size_t threads = 1;
#pragma omp parallel
  {
#pragma omp single
    {
      threads = static_cast<std::size_t>(omp_get_num_threads());
      if (blocks_.size() < threads) blocks_.resize(threads);
    }
    std::vector<std::uint32_t>& buf = blocks_[omp_get_thread_num()];
    buf.clear();
    std::vector<std::int64_t> within;  // a cell's candidates within the radius (the lanes' test)
    IndexSortWork sortWork;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
      const std::size_t start = buf.size();
      if (rows && !rows[i]) {
        offsets_[i + 1] = 0;
        continue;
      }
      const Vec<D> xi = x[i];
      if constexpr (kRowPassesInLanes<D>) {
        // Cells visited one after another whose particles lie together in cellParticles (the
        // neighbours along axis 0) are tested as one span: the same candidates in the same order.
        std::uint32_t spanBegin = 0, spanEnd = 0;
        auto testSpan = [&] {
          const std::size_t n = spanEnd - spanBegin;
          within.resize(std::max<std::size_t>(within.size(), n + kPairSelectionSlack));
          CandidatePositions xc;
          for (int c = 0; c < D; ++c) xc.x[c] = cellPositions.x[c] + spanBegin;
          const std::size_t found =
              candidatesWithin(D, arrays, i, cellParticles_.data() + spanBegin, xc, n, within.data());
          for (std::size_t q = 0; q < found; ++q) buf.push_back(static_cast<std::uint32_t>(within[q]));
        };
        forEachCandidateCell<D>(g, g.coords(xi), cellStart_, [&](std::uint32_t begin, std::uint32_t end) {
          if (begin != spanEnd) {
            if (spanEnd != spanBegin) testSpan();
            spanBegin = begin;
          }
          spanEnd = end;
        });
        if (spanEnd != spanBegin) testSpan();
      } else {
        forEachCandidate<D>(g, g.coords(xi), cellStart_, cellParticles_, [&](std::uint32_t j) {
          if (j != i && squaredLength<D>(box.minimumImage(xi - x[j])) <= rc2) buf.push_back(j);
        });
      }
      sortNeighbourIndices(buf.data() + start, buf.size() - start, maxIndex, sortWork);
      offsets_[i + 1] = buf.size() - start;
    }
  }
  for (std::size_t i = 0; i < N; ++i) offsets_[i + 1] += offsets_[i];
  if (threads == 1) {
    indices_.swap(blocks_[0]);  // the one block is the list; the old list's memory is the next build's block
  } else {
    indices_.clear();
    indices_.reserve(offsets_[N]);
    for (std::size_t t = 0; t < threads; ++t) indices_.insert(indices_.end(), blocks_[t].begin(), blocks_[t].end());
  }
  // Mirror entries: the entry of i in j's list. The rows are visited in increasing i, and each
  // list is sorted, so a cursor per row that only moves forward finds it (entries passed over
  // have no mirror). The pair test above is symmetric (minimumImage(-d) = -minimumImage(d)
  // exactly), so every entry between two listed rows has its mirror.
  // Each thread sweeps its own block of rows, its cursors starting at the block's first row
  // (found by a binary search per row; the first block's are the rows' starts).
  mirror_.resize(indices_.size());
#pragma omp parallel
  {
    std::vector<std::uint64_t> cursor;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
      if (cursor.empty()) {
        cursor.assign(offsets_.begin(), offsets_.end() - 1);
        if (i > 0)
          for (std::size_t j = 0; j < N; ++j)
            cursor[j] = static_cast<std::uint64_t>(
                std::lower_bound(indices_.begin() + offsets_[j], indices_.begin() + offsets_[j + 1], i) - indices_.begin());
      }
      for (std::uint64_t e = offsets_[i]; e < offsets_[i + 1]; ++e) {
        const std::uint32_t j = indices_[e];
        std::uint64_t& c = cursor[j];
        const std::uint64_t last = offsets_[j + 1];
        while (c < last && indices_[c] < i) ++c;
        mirror_[e] = c < last && indices_[c] == i ? c : kNoMirror;
      }
    }
  }
}

template <int D>
bool NeighborList<D>::update(std::span<const Vec<D>> x, const Box<D>& box, double cutoff, double skin,
                             const std::uint8_t* rows) {
  bool rebuild = x.size() != xBuilt_.size() || cutoff != cutoffBuilt_ || skin != skinBuilt_ || rows != rowsBuilt_;
  const double limit2 = 0.25 * skin * skin;
  for (std::size_t i = 0; !rebuild && i < x.size(); ++i)
    rebuild = squaredLength<D>(box.minimumImage(x[i] - xBuilt_[i])) > limit2;
  if (!rebuild) return false;
  cutoffBuilt_ = cutoff;
  skinBuilt_ = skin;
  rowsBuilt_ = rows;
  build(x, box, cutoff + skin, rows);
  return true;
}

template <int D>
std::vector<std::vector<std::uint32_t>> bruteForceNeighbors(std::span<const Vec<D>> x, const Box<D>& box,
                                                            double cutoff) {
  std::vector<std::vector<std::uint32_t>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < x.size(); ++j)
      if (j != i && box.minimumImage(x[i] - x[j]).squaredNorm() <= cutoff * cutoff)
        out[i].push_back(static_cast<std::uint32_t>(j));
  return out;
}

template class NeighborList<1>;
template class NeighborList<2>;
template class NeighborList<3>;
template std::vector<std::vector<std::uint32_t>> bruteForceNeighbors<1>(std::span<const Vec<1>>, const Box<1>&, double);
template std::vector<std::vector<std::uint32_t>> bruteForceNeighbors<2>(std::span<const Vec<2>>, const Box<2>&, double);
template std::vector<std::vector<std::uint32_t>> bruteForceNeighbors<3>(std::span<const Vec<3>>, const Box<3>&, double);

}  // namespace gsph
