// The clamp ghosts as the force passes use them (elastic/clamp_ghosts.hpp; docs/elastic.md,
// "The ghost clamp"): each ghost's interpolation stencil among the free particles near its
// mirror point, its velocity view v_g = -sum_l w_gl v_l for the free particles' gradients, and
// the transfer of the force on the views back to the stencil particles.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/elastic/clamp_ghosts.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/particles.hpp"

namespace gsph {

template <int D>
class ClampGhostField {
 public:
  void setGhosts(ClampGhosts<D> ghosts);
  bool empty() const { return ghosts_.empty(); }
  std::size_t size() const { return ghosts_.ghost.size(); }

  // Stencils and weights for the current positions (the free particles within 3 h of each
  // mirror point, among its anchor and the anchor's neighbours), then the views v_g.
  void update(const ParticleSet<D>& p, const NeighborList<D>& neighbors, const Box<D>& box, double h);

  // Radius around a mirror point within which the free particles form its stencil (3 h).
  static constexpr double stencilRadius(double h) { return 3.0 * h; }

  // Ghost index of particle i, -1 for every other particle.
  std::int32_t slot(std::size_t i) const { return slot_[i]; }
  const Vec<D>& velocity(std::int32_t q) const { return velocity_[q]; }

  // Force per unit mass that the free particles' stresses put on the view of ghost q; filled by
  // the force pass, then applyViewForces moves it to the stencil particles with the weights
  // transposed and the opposite sign, so the stress power stays sum_i V_i sigma_i : L_i.
  std::vector<Vec<D>>& viewAccelerations() { return viewAcc_; }
  void applyViewForces(ParticleSet<D>& p) const;

 private:
  // Width of the ghosts' interpolation kernel, in h. Wider than the kernel (1.5 h, cut at 3 h):
  // the ghosts continue the smooth field, not its grid-scale modes. With the kernel's own h they
  // continued the pairing of the first two free layers under compression, and the root of the
  // plate cracked at V_f = 0.05 (docs/elastic.md).
  static constexpr double kFitWidth = 1.5;
  ClampGhosts<D> ghosts_;
  std::vector<std::size_t> start_;  // ghost q interpolates from source_[start_[q] .. start_[q+1])
  std::vector<std::uint32_t> source_;
  std::vector<double> weight_;
  std::vector<std::int32_t> slot_;  // per particle: its ghost index q, -1 for non-ghosts
  std::vector<Vec<D>> velocity_;    // per ghost: the view v_g
  std::vector<Vec<D>> viewAcc_;     // per ghost: force per unit mass of the free stresses on the view
};

}  // namespace gsph
