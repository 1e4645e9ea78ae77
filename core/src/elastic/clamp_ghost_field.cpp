// Clamp ghosts in the force passes (see elastic/clamp_ghost_field.hpp).
#include "gsph/elastic/clamp_ghost_field.hpp"

namespace gsph {

template <int D>
void ClampGhostField<D>::setGhosts(ClampGhosts<D> ghosts) {
  ghosts_ = std::move(ghosts);
  slot_.clear();  // rebuilt by the next update
}

template <int D>
void ClampGhostField<D>::update(const ParticleSet<D>& p, const NeighborList<D>& neighbors, const Box<D>& box,
                                double h) {
  if (ghosts_.empty()) return;
  const GaussianKernel<D> W(kFitWidth * h, 3.0 / kFitWidth);
  const std::size_t G = ghosts_.ghost.size();
  if (slot_.size() != p.size()) {  // topology: built once
    slot_.assign(p.size(), -1);
    for (std::size_t q = 0; q < G; ++q) slot_[ghosts_.ghost[q]] = static_cast<std::int32_t>(q);
  }
  start_.assign(G + 1, 0);
  source_.clear();
  weight_.clear();
  std::vector<Vec<D>> samples;
  std::vector<std::uint32_t> source;
  for (std::size_t q = 0; q < G; ++q) {
    const Vec<D>& y = ghosts_.mirrorPoint[q];
    const std::uint32_t anchor = ghosts_.anchor[q];
    samples.clear();
    source.clear();
    auto consider = [&](std::uint32_t j) {
      if (p.isFixed(j)) return;
      const Vec<D> d = box.minimumImage(p.x[j] - y);
      if (squaredLength<D>(d) > W.cutoff2()) return;
      samples.push_back(y + d);
      source.push_back(j);
    };
    consider(anchor);
    for (std::uint32_t j : neighbors.of(anchor)) consider(j);
    const std::vector<double> w = bilinearInterpolationWeights<D>(y, samples, W);
    for (std::size_t k = 0; k < w.size(); ++k) {
      source_.push_back(source[k]);
      weight_.push_back(w[k]);
    }
    start_[q + 1] = source_.size();
  }
  // The ghost view v_g = -sum_j w_gj v_j of every ghost, for the free particles' velocity gradients.
  velocity_.assign(G, Vec<D>::Zero());
  for (std::size_t q = 0; q < G; ++q)
    for (std::size_t k = start_[q]; k < start_[q + 1]; ++k) velocity_[q] -= weight_[k] * p.v[source_[k]];
  viewAcc_.assign(G, Vec<D>::Zero());
}

// The free particles' gradients see the ghost view v_g = -sum_l w_gl v_l, so the force their
// stresses put on a ghost (-sum_j m_j sigmaHat_j u_jg) acts on those l with the weights
// transposed and the opposite sign: the stress power stays sum_i V_i sigma_i : L_i.
template <int D>
void ClampGhostField<D>::applyViewForces(ParticleSet<D>& p) const {
  for (std::size_t q = 0; q < ghosts_.ghost.size(); ++q) {
    const std::uint32_t g = ghosts_.ghost[q];
    for (std::size_t k = start_[q]; k < start_[q + 1]; ++k) {
      const std::uint32_t l = source_[k];
      p.a[l] -= (weight_[k] * p.m[g] / p.m[l]) * viewAcc_[q];
    }
  }
}

template class ClampGhostField<1>;
template class ClampGhostField<2>;
template class ClampGhostField<3>;

}  // namespace gsph
