// ForceEvaluator::evaluateTargets: the accelerations of a few particles for the linear
// stability analysis (docs/equations.md §6), with the same density and pair functions as the run.
#include <algorithm>
#include <array>
#include <cmath>

#include "gsph/passes/density.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {

// Accelerations of a few target particles only (linear stability analysis, docs/equations.md §6):
// neighbours by direct search among the particles within cutoff + kappa h of a target, the
// densities of the targets and their neighbours by densityAt, the pair terms by the same pair
// functions as evaluate(), lower index first.
template <int D>
void ForceEvaluator<D>::evaluateTargets(ParticleSet<D>& p, std::span<const std::uint32_t> targets) const {
  if (p.rho.size() != p.size() || p.a.size() != p.size()) p.resizeDerived();
  const std::size_t N = p.size();
  const double rc = cutoff(), rd = kernel_.kappa * kernel_.h;
  // Local frame around the first target: every periodic image of every particle within reach
  // (targets' spread + cut-off + kappa h) of it, stored by coordinate so the searches vectorise.
  // A separation <= rd <= L/2 found in this frame is the minimum image, and each particle has at
  // most one image within rd of a point (L > 2 rc >= 2 rd along periodic axes).
  if (targets.empty()) return;
  const Vec<D> origin = p.x[targets[0]];
  std::vector<Vec<D>> local(targets.size());
  double spread = 0;
  for (std::size_t q = 0; q < targets.size(); ++q) {
    local[q] = box_.minimumImage(p.x[targets[q]] - origin);
    spread = std::max(spread, local[q].norm());
  }
  const double reach = spread + rc + rd;
  std::array<int, D> shifts{};
  for (int a = 0; a < D; ++a)
    shifts[a] = box_.periodic[a] ? static_cast<int>(std::ceil((reach - 0.5 * box_.length[a]) / box_.length[a])) : 0;
  std::vector<Vec<D>> img;
  std::vector<std::uint32_t> imgId;
  for (std::size_t j = 0; j < N; ++j) {
    const Vec<D> d = box_.minimumImage(p.x[j] - origin);
    std::array<int, D> m{};
    for (int a = 0; a < D; ++a) m[a] = -std::max(shifts[a], 0);
    while (true) {
      Vec<D> e = d;
      for (int a = 0; a < D; ++a) e[a] += m[a] * box_.length[a];
      if (e.squaredNorm() <= reach * reach) img.push_back(e), imgId.push_back(static_cast<std::uint32_t>(j));
      int a = 0;
      while (a < D && ++m[a] > std::max(shifts[a], 0)) m[a] = -std::max(shifts[a], 0), ++a;
      if (a == D) break;
    }
  }
  // Images sorted into cells of side rd/2 over [-reach, reach]^D, coordinates stored per axis.
  const double cell = 0.5 * rd;
  const int nc = std::max(1, static_cast<int>(std::ceil(2.0 * reach / cell)));
  auto cellOf = [&](double x) { return std::clamp(static_cast<int>(std::floor((x + reach) / cell)), 0, nc - 1); };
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
  // Particles (by index) whose image lies within radius (<= rd) of the local point c, excluding self.
  auto within = [&](std::size_t self, const Vec<D>& c, double radius, std::vector<Vec<D>>* where) {
    std::vector<std::uint32_t> out;
    const double r2max = radius * radius;
    const int span = static_cast<int>(std::ceil(radius / cell));
    std::array<int, D> lo, hi, cc;
    for (int a = 0; a < D; ++a) {
      lo[a] = std::max(0, cellOf(c[a]) - span);
      hi[a] = std::min(nc - 1, cellOf(c[a]) + span);
      cc[a] = lo[a];
    }
    double r2[64];
    while (true) {
      // Cells contiguous along axis 0: one run from lo[0] to hi[0].
      std::array<int, D> first = cc, last = cc;
      first[0] = lo[0];
      last[0] = hi[0];
      const std::uint32_t b = start[flat(first)], e = start[flat(last) + 1];
      for (std::uint32_t q0 = b; q0 < e; q0 += 64) {
        const std::uint32_t n = std::min<std::uint32_t>(64, e - q0);
        for (std::uint32_t t = 0; t < n; ++t) r2[t] = 0;
        for (int a = 0; a < D; ++a) {
          const double* xa = ix[a].data() + q0;
          const double ca = c[a];
          for (std::uint32_t t = 0; t < n; ++t) r2[t] += (xa[t] - ca) * (xa[t] - ca);
        }
        for (std::uint32_t t = 0; t < n; ++t) {
          if (r2[t] <= r2max && iid[q0 + t] != self) {
            out.push_back(iid[q0 + t]);
            if (where) {
              Vec<D> v;
              for (int a = 0; a < D; ++a) v[a] = ix[a][q0 + t];
              where->push_back(v);
            }
          }
        }
      }
      int a = 1;
      while (a < D && ++cc[a] > hi[a]) cc[a] = lo[a], ++a;
      if (a >= D) break;
    }
    return out;
  };
  std::vector<std::vector<std::uint32_t>> force(targets.size());
  std::vector<std::uint32_t> dens;
  std::vector<Vec<D>> densAt;
  std::vector<std::uint8_t> need(N, 0);
  for (std::size_t q = 0; q < targets.size(); ++q) {
    std::vector<Vec<D>> at;
    force[q] = within(targets[q], local[q], rc, &at);
    if (!need[targets[q]]) need[targets[q]] = 1, dens.push_back(targets[q]), densAt.push_back(local[q]);
    for (std::size_t n = 0; n < force[q].size(); ++n)
      if (!need[force[q][n]]) need[force[q][n]] = 1, dens.push_back(force[q][n]), densAt.push_back(at[n]);
  }
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t q = 0; q < dens.size(); ++q) densityAt(p, dens[q], within(dens[q], densAt[q], rd, nullptr), box_, kernel_, eos_,
                                                 {needsGradient(), needsHessian()});
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
  const GaussianKernel<D> W2(std::sqrt(2.0) * kernel_.h, kernel_.kappa);
  auto state = [&](std::size_t i) { return makePairParticle<D>(p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i]); };
  for (std::size_t q = 0; q < targets.size(); ++q) {
    const std::size_t i = targets[q];
    Vec<D> acc = Vec<D>::Zero();
    for (std::uint32_t j : force[q]) {
      const Vec<D> r = box_.minimumImage(p.x[i] - p.x[j]);
      const std::size_t a = std::min<std::size_t>(i, j), b = std::max<std::size_t>(i, j);
      const Vec<D> rab = a == i ? r : Vec<D>(-r);
      const Vec<D> f = scheme_.method == Method::GodunovSPH
                           ? godunovPairAcceleration<D>(state(a), state(b), rab, W2, kernel_.h, scheme_, eos_)
                           : standardPairAcceleration<D>(state(a), state(b), rab, Wh, scheme_, eos_);
      acc += a == i ? Vec<D>(p.m[j] * f) : Vec<D>(-p.m[j] * f);
    }
    p.a[i] = acc;
  }
}

#define GSPH_INSTANTIATE(D) \
  template void ForceEvaluator<D>::evaluateTargets(ParticleSet<D>&, std::span<const std::uint32_t>) const;
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
