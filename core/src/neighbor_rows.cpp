// NeighborList::buildRows (see neighbors/neighbor_list.hpp): the lists of a few rows of a large
// particle set, e.g. the stability probe's target in a periodic slab. Candidates come from a local
// frame around the first row: every periodic image of every particle within reach of it (the rows'
// spread + radius), sorted into cells of side radius/2 with coordinates stored per axis so that the
// distance tests vectorise. Each candidate is then kept by build()'s own test,
// |minimumImage(x_i - x_j)| <= radius, and each list sorted by j: the list build() gives that row.
#include <algorithm>
#include <array>
#include <cmath>

#include "gsph/neighbors/index_sort.hpp"
#include "gsph/neighbors/neighbor_list.hpp"

namespace gsph {

template <int D>
void NeighborList<D>::buildRows(std::span<const Vec<D>> x, const Box<D>& box, double radius,
                                std::span<const std::uint32_t> rows) {
  const std::size_t N = x.size();
  radius_ = radius;
  ++builds_;
  xBuilt_.clear();
  cutoffBuilt_ = -1;  // not a Verlet list: update() rebuilds
  offsets_.assign(N + 1, 0);
  indices_.clear();
  mirror_.clear();
  if (rows.empty()) return;
  // Candidates within a slightly larger radius in the local frame; build()'s test decides.
  const double rc2 = radius * radius, search = radius * (1.0 + 1e-9);
  const Vec<D> origin = x[rows[0]];
  std::vector<Vec<D>> local(rows.size());
  double spread = 0;
  for (std::size_t q = 0; q < rows.size(); ++q) {
    local[q] = box.minimumImage(x[rows[q]] - origin);
    spread = std::max(spread, local[q].norm());
  }
  const double reach = spread + search;
  std::array<int, D> shifts{};
  for (int a = 0; a < D; ++a)
    shifts[a] = box.periodic[a] ? std::max(0, static_cast<int>(std::ceil((reach - 0.5 * box.length[a]) / box.length[a]))) : 0;
  std::vector<Vec<D>> img;
  std::vector<std::uint32_t> imgId;
  for (std::size_t j = 0; j < N; ++j) {
    const Vec<D> d = box.minimumImage(x[j] - origin);
    std::array<int, D> m{};
    for (int a = 0; a < D; ++a) m[a] = -shifts[a];
    while (true) {
      Vec<D> e = d;
      for (int a = 0; a < D; ++a) e[a] += m[a] * box.length[a];
      if (e.squaredNorm() <= reach * reach) img.push_back(e), imgId.push_back(static_cast<std::uint32_t>(j));
      int a = 0;
      while (a < D && ++m[a] > shifts[a]) m[a] = -shifts[a], ++a;
      if (a == D) break;
    }
  }
  // Images in cells of side search/2 over [-reach, reach]^D, coordinates per axis.
  const double cell = 0.5 * search;
  const int nc = std::max(1, static_cast<int>(std::ceil(2.0 * reach / cell)));
  auto cellOf = [&](double c) { return std::clamp(static_cast<int>(std::floor((c + reach) / cell)), 0, nc - 1); };
  std::size_t ncells = 1;
  for (int a = 0; a < D; ++a) ncells *= nc;
  auto flat = [&](const std::array<int, D>& c) {
    std::size_t f = 0;
    for (int a = D - 1; a >= 0; --a) f = f * nc + c[a];
    return f;
  };
  std::vector<std::uint32_t> start(ncells + 1, 0), slot(img.size());
  for (std::size_t q = 0; q < img.size(); ++q) {
    std::array<int, D> c;
    for (int a = 0; a < D; ++a) c[a] = cellOf(img[q][a]);
    slot[q] = static_cast<std::uint32_t>(flat(c));
    ++start[slot[q] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  std::array<std::vector<double>, D> ix;
  for (int a = 0; a < D; ++a) ix[a].resize(img.size());
  std::vector<std::uint32_t> iid(img.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t q = 0; q < img.size(); ++q) {
      const std::uint32_t at = fill[slot[q]]++;
      for (int a = 0; a < D; ++a) ix[a][at] = img[q][a];
      iid[at] = imgId[q];
    }
  }
  std::vector<std::vector<std::uint32_t>> lists(rows.size());
  const std::uint32_t maxIndex = N ? static_cast<std::uint32_t>(N - 1) : 0;
#pragma omp parallel
  {
    IndexSortWork sortWork;
#pragma omp for schedule(dynamic, 16)
    for (std::size_t q = 0; q < rows.size(); ++q) {
      const std::uint32_t i = rows[q];
      const Vec<D>& c = local[q];
      std::vector<std::uint32_t>& out = lists[q];
      const int span = static_cast<int>(std::ceil(search / cell));
      std::array<int, D> lo, hi, cc;
      for (int a = 0; a < D; ++a) {
        lo[a] = std::max(0, cellOf(c[a]) - span);
        hi[a] = std::min(nc - 1, cellOf(c[a]) + span);
        cc[a] = lo[a];
      }
      const double s2 = search * search;
      double r2[64];
      while (true) {
        std::array<int, D> first = cc, last = cc;  // cells contiguous along axis 0: one run
        first[0] = lo[0];
        last[0] = hi[0];
        const std::uint32_t b = start[flat(first)], e = start[flat(last) + 1];
        for (std::uint32_t q0 = b; q0 < e; q0 += 64) {
          const std::uint32_t n = std::min<std::uint32_t>(64, e - q0);
          for (std::uint32_t t = 0; t < n; ++t) r2[t] = 0;
          for (int a = 0; a < D; ++a) {
            const double* xa = ix[a].data() + q0;
            for (std::uint32_t t = 0; t < n; ++t) r2[t] += (xa[t] - c[a]) * (xa[t] - c[a]);
          }
          for (std::uint32_t t = 0; t < n; ++t) {
            const std::uint32_t j = iid[q0 + t];
            if (r2[t] <= s2 && j != i && squaredLength<D>(box.minimumImage(x[i] - x[j])) <= rc2) out.push_back(j);
          }
        }
        int a = 1;
        while (a < D && ++cc[a] > hi[a]) cc[a] = lo[a], ++a;
        if (a >= D) break;
      }
      sortNeighbourIndices(out.data(), out.size(), maxIndex, sortWork);
      out.erase(std::unique(out.begin(), out.end()), out.end());  // several images of j within reach
    }
  }
  std::vector<std::int64_t> listOf(N, -1);
  for (std::size_t q = 0; q < rows.size(); ++q)
    if (listOf[rows[q]] < 0) listOf[rows[q]] = static_cast<std::int64_t>(q), offsets_[rows[q] + 1] = lists[q].size();
  for (std::size_t i = 0; i < N; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[N]);
  for (std::size_t i = 0; i < N; ++i)
    if (listOf[i] >= 0) std::copy(lists[listOf[i]].begin(), lists[listOf[i]].end(), indices_.begin() + offsets_[i]);
  mirror_.assign(indices_.size(), kNoMirror);
}

#define GSPH_INSTANTIATE(D)                                                                                   \
  template void NeighborList<D>::buildRows(std::span<const Vec<D>>, const Box<D>&, double,                     \
                                           std::span<const std::uint32_t>);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
