// One force evaluation: neighbours, density by summation and its derivatives (docs/equations.md §1-2),
// pressure from the EoS, accelerations of the chosen scheme (§3, §4, §7). The parallel loop
// lives here; the pair mathematics is pure (godunov_pair.hpp, pair_forces.hpp).
#pragma once
#include <cstdint>

#include "gsph/box.hpp"
#include "gsph/elastic/clamp_ghosts.hpp"
#include "gsph/elastic/gradient_correction.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/particles.hpp"
#include "gsph/schemes/pair_forces.hpp"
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
  // Elastic solids (docs/equations.md §5): shear modulus mu of Hooke's law. Particle sets with a
  // non-empty S then get the solid equation of motion, the velocity gradient and dS/dt;
  // sets with a non-empty rhoEvolved get rho from it and drho/dt by continuity.
  // gradientCorrection: 0 the plain velocity gradient of §5; 1 or 2 corrected weights that make
  // linear (1) or quadratic (2) velocity fields give the exact gradient also where a free
  // surface cuts the kernel support, 3 choosing 2 where P > 0 and 1 where P <= 0, 4 exact for
  // bilinear fields (linear plus x_a x_b, a != b); the force is their adjoint and drho/dt = -rho tr(L)
  // (computeSolidRates and computeSolidForces in force_evaluator.cpp).
  ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme, double shearModulus,
                 GradientCorrection gradientCorrection = GradientCorrection::Plain);

  // Fills rho, P, gradV, hessV, divV and a for the current positions and velocities
  // (and gradVel, dSdt for solids, drhodt for an evolved density).
  ForceStats evaluate(ParticleSet<D>& p);
  // evaluate() for solids in two halves, so that S and rho can be advanced in between
  // (Simulation::advance): the rates for the current x, v, S, rho, then the accelerations for
  // the same positions and the updated S and rhoEvolved.
  ForceStats evaluateSolidRates(ParticleSet<D>& p);
  ForceStats evaluateSolidForces(ParticleSet<D>& p);

  // Largest interaction radius (kappa sqrt(2) h for Godunov SPH, kappa h otherwise).
  double cutoff() const;
  // Verlet skin of the neighbour lists (rebuilt when a particle moved more than skin/2).
  double skin() const;
  const NeighborList<D>& neighbors() const { return neighbors_; }
  const Box<D>& box() const { return box_; }
  const KernelParams& kernel() const { return kernel_; }
  const LinearEos& eos() const { return eos_; }
  const SchemeOptions& scheme() const { return scheme_; }
  double shearModulus() const { return shearModulus_; }
  // Clamped particles whose mirrored velocity view the free particles' gradients take
  // (elastic/clamp_ghosts.hpp); they need a corrected gradient (gradientCorrection > 0), whose
  // force is separable into the two particles' stresses.
  void setClampGhosts(ClampGhosts<D> ghosts);  // before the first evaluation

  // Whether the derivative estimates of §2 are needed (splines) and the Hessian (quintic).
  bool needsGradient() const;
  bool needsHessian() const;

  // Accelerations a of the target particles only, for the linear stability analysis (§6):
  // rho, P, gradV, hessV are filled for the targets and their neighbours, nothing else changes.
  void evaluateTargets(ParticleSet<D>& p, std::span<const std::uint32_t> targets) const;

 private:
  void prepare(ParticleSet<D>& p);  // derived arrays sized, neighbour lists, densities
  // Density by summation and the derivatives of V at particle i from the given neighbours (§1-2).
  void densityAt(ParticleSet<D>& p, std::size_t i, std::span<const std::uint32_t> nbrs) const;
  void computeDensity(ParticleSet<D>& p) const;
  ForceStats computeGodunov(ParticleSet<D>& p) const;
  ForceStats computeStandard(ParticleSet<D>& p) const;
  void computeContinuity(ParticleSet<D>& p) const;   // drho/dt for an evolved fluid density (§5)

  // Solids: rates (gradVel, dSdt, drhodt, divV) and accelerations, as two passes.
  ForceStats computeSolidRates(ParticleSet<D>& p);
  ForceStats computeSolidForces(ParticleSet<D>& p);
  struct SolidPairs;  // pair states and the solid pair term seen from either particle
  // Godunov pair scalars and F(x_ij, h) per neighbour entry, computed once per pair.
  struct SolidPairCache {
    GodunovSolidScalars scalars;
    double kernelFactor;
  };
  void fillPairCache(const SolidPairs& sp, const ParticleSet<D>& p, bool withKernelFactor);
  void updateGhostStencils(const ParticleSet<D>& p);
  void setGhostVelocities(const ParticleSet<D>& p);

  // Monomials of the corrected gradient: [r/h; upper triangle of r r^T / h^2].
  static constexpr int kBasisSize = D + D * (D + 1) / 2;
  using Basis = Eigen::Matrix<double, kBasisSize, 1>;
  static Basis basis(const Vec<D>& r, double invH) {
    Basis phi;
    int q = D;
    for (int a = 0; a < D; ++a) phi[a] = r[a] * invH;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b) phi[q++] = r[a] * r[b] * invH * invH;
    return phi;
  }

  Box<D> box_;
  KernelParams kernel_;
  LinearEos eos_;
  SchemeOptions scheme_;
  NeighborList<D> neighbors_;
  double shearModulus_ = 0.0;
  GradientCorrection gradientCorrection_ = GradientCorrection::Plain;
  std::vector<Eigen::Matrix<double, D, kBasisSize>> correctionQ_;  // weights Q_i of the last rates pass
  std::vector<SolidPairCache> pairCache_;                           // per neighbour entry, the current pass
  static constexpr double kGhostFitWidth = 1.5;  // width of the ghosts' interpolation kernel, in h
  ClampGhosts<D> clampGhosts_;
  std::vector<std::size_t> ghostStart_;  // ghost q interpolates from ghostSource_[ghostStart_[q] .. ghostStart_[q+1])
  std::vector<std::uint32_t> ghostSource_;
  std::vector<double> ghostWeight_;
  std::vector<std::int32_t> ghostSlot_;  // per particle: its ghost index q, -1 for non-ghosts
  std::vector<Vec<D>> ghostVelocity_;    // per ghost: the view v_g
  std::vector<Vec<D>> ghostViewAcc_;     // per ghost: force per unit mass of the free stresses on the view
};

}  // namespace gsph
