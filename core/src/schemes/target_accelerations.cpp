// ForceEvaluator::evaluateTargets: the accelerations of a few particles for the linear
// stability analysis (docs/equations.md §6), with the run's neighbour search, density and pair
// functions, so that each target's acceleration is bit for bit the one evaluate() gives it.
#include <vector>

#include "gsph/passes/density.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {

// Neighbour lists (NeighborList::buildRows) of the targets within the cut-off, then within kappa h
// of every particle whose density their pair terms read (the targets and their neighbours);
// densities by densityAt over those lists; each target's acceleration summed in list order with
// the pair scalar evaluated lower index first, as gatherFluidAccelerations sums it.
template <int D>
void ForceEvaluator<D>::evaluateTargets(ParticleSet<D>& p, std::span<const std::uint32_t> targets) const {
  if (p.rho.size() != p.size() || p.a.size() != p.size()) p.resizeDerived();
  if (targets.empty()) return;
  const double rc = cutoff(), rc2 = rc * rc;
  NeighborList<D> targetLists;
  targetLists.buildRows(p.x, box_, rc, targets);
  std::vector<std::uint32_t> rows;
  std::vector<std::uint8_t> listed(p.size(), 0);
  auto add = [&](std::uint32_t i) {
    if (!listed[i]) listed[i] = 1, rows.push_back(i);
  };
  for (std::uint32_t t : targets) {
    add(t);
    for (std::uint32_t j : targetLists.of(t)) add(j);
  }
  // The density pass reads the run's lists within kappa h (densityAt skips the rest): the same
  // sums from lists of radius kappa h.
  NeighborList<D> densityLists;
  densityLists.buildRows(p.x, box_, kernel_.kappa * kernel_.h, rows);
  std::vector<Mat<D>> gradVel(secondOrderStates() ? p.size() : 0, Mat<D>::Zero());
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t q = 0; q < rows.size(); ++q)
    densityAt(p, rows[q], densityLists.of(rows[q]), box_, kernel_, eos_, {needsGradient(), needsHessian()}, nullptr,
              gradVel.empty() ? nullptr : &gradVel[rows[q]]);
  const PairKernels<D> k(kernel_.h, kernel_.kappa);
  const auto pairScalar = kernels_->of<D>().fluidPairScalar;
  auto state = [&](std::size_t i) {
    return makePairParticle<D>(p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i],
                               gradVel.empty() ? nullptr : &gradVel[i]);
  };
  for (std::uint32_t i : targets) {
    Vec<D> acc = Vec<D>::Zero();
    for (std::uint32_t j : targetLists.of(i)) {
      const Vec<D> r = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = squaredLength<D>(r);
      if (r2 > rc2 || r2 == 0.0) continue;  // r = 0: no force (computeFluidPairScalarsOf)
      if (i < j) {
        acc += p.m[j] * Vec<D>(pairScalar(state(i), state(j), r, r2, k, scheme_, eos_) * r);
      } else {
        const Vec<D> rji = -r;
        acc -= p.m[j] * Vec<D>(pairScalar(state(j), state(i), rji, r2, k, scheme_, eos_) * rji);
      }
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
