// One force evaluation: neighbours, density by summation and its derivatives (physics.md §1-2),
// pressure from the EoS, accelerations of the chosen scheme (§3, §4, §7). The parallel loop
// lives here; the pair mathematics is pure (godunov_pair.hpp, pair_forces.hpp).
#pragma once
#include <cstdint>

#include "gsph/box.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/particles.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

struct ForceStats {
  std::uint64_t pairEvaluations = 0;  // (i, j) interactions evaluated in the acceleration pass
  double minPairDistance = 0;         // smallest |x_ij| among neighbours
  double maxDivV = 0;                 // max |div v|
};

template <int D>
class ForceEvaluator {
 public:
  ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme);

  // Fills rho, P, gradV, hessV, divV and a for the current positions and velocities.
  ForceStats evaluate(ParticleSet<D>& p);

  // Largest interaction radius (kappa sqrt(2) h for Godunov SPH, kappa h otherwise).
  double cutoff() const;
  const NeighborList<D>& neighbors() const { return neighbors_; }
  const Box<D>& box() const { return box_; }
  const KernelParams& kernel() const { return kernel_; }
  const LinearEos& eos() const { return eos_; }
  const SchemeOptions& scheme() const { return scheme_; }

  // Whether the derivative estimates of §2 are needed (splines) and the Hessian (quintic).
  bool needsGradient() const;
  bool needsHessian() const;

 private:
  void computeDensity(ParticleSet<D>& p) const;
  ForceStats computeGodunov(ParticleSet<D>& p) const;
  ForceStats computeStandard(ParticleSet<D>& p) const;

  Box<D> box_;
  KernelParams kernel_;
  LinearEos eos_;
  SchemeOptions scheme_;
  NeighborList<D> neighbors_;
};

}  // namespace gsph
