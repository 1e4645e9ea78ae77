// What every force pass reads besides the particles: the box, the kernel, the EoS, the scheme
// and the neighbour lists of the current positions (docs/equations.md §1-§8). A pass is a free
// function of a PassContext and particle arrays; ForceEvaluator runs them in order.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

struct ForceStats {
  std::uint64_t pairEvaluations = 0;  // (i, j) interactions evaluated in the acceleration pass
  double minPairDistance = 0;         // smallest |x_ij| among neighbours
  double maxDivV = 0;                 // max |div v|
  // Solids: particles whose corrected velocity gradient fell below its order in the rates pass
  // (moments near-singular, reciprocal condition <= 1e-4; elastic/corrected_gradient.hpp).
  std::uint64_t gradientOrderDrops = 0;
};

template <int D>
struct PassContext {
  const Box<D>& box;
  const KernelParams& kernel;
  const LinearEos& eos;
  const SchemeOptions& scheme;
  const NeighborList<D>& neighbors;
  double cutoff;  // interaction radius: kappa sqrt(2) h (Godunov SPH) or kappa h (§1)
  // W(x_ij, h) per neighbour entry from the density pass (valid where |x_ij| <= kappa h).
  const std::vector<double>& kernelValues;
  // Fluid passes: the rows whose outputs are needed (rows[i] != 0), null: all (pair_entries.hpp).
  const std::uint8_t* rows = nullptr;
  // Solid rates pass: the rows whose gradient-order drops are counted (a distributed run's owned
  // ones, so that the ranks' counts add up to the single-process one), null: all. Counting only.
  const std::uint8_t* countedRows = nullptr;

  GaussianKernel<D> kernelH() const { return GaussianKernel<D>(kernel.h, kernel.kappa); }
  // W(., sqrt(2) h) of the Godunov equation of motion (§3).
  GaussianKernel<D> kernelSqrt2H() const { return GaussianKernel<D>(std::sqrt(2.0) * kernel.h, kernel.kappa); }
  bool godunov() const { return scheme.method == Method::GodunovSPH; }
};

}  // namespace gsph
