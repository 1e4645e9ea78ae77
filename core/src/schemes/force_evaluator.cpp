// Force evaluation driver (see schemes/force_evaluator.hpp): the passes in order. Each particle
// gathers over its own neighbour list in a fixed order and writes only its own outputs, and pair
// terms are evaluated once, with the lower index first: results are independent of the thread
// count, and f_ij = -f_ji holds bit for bit, so momentum is conserved to the round-off of the sums.
#include "gsph/schemes/force_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gsph/diagnostics/negative_volume.hpp"
#include "gsph/passes/density.hpp"
#include "gsph/passes/fluid_forces.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph {

namespace {
SchemeOptions firstOrder(SchemeOptions o) {
  o.reconstruction = Reconstruction::First;
  return o;
}
}  // namespace

template <int D>
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme), firstOrderScheme_(firstOrder(scheme)),
      kernels_(&schemeKernels(scheme.method)) {}

template <int D>
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme,
                                  double shearModulus, GradientCorrection gradientCorrection)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme), firstOrderScheme_(firstOrder(scheme)),
      kernels_(&schemeKernels(scheme.method)), shearModulus_(shearModulus),
      gradientCorrection_(gradientCorrection) {}

template <int D>
void ForceEvaluator<D>::setClampGhosts(ClampGhosts<D> ghosts) {
  if (!ghosts.empty() && !isCorrected(gradientCorrection_))
    throw std::invalid_argument("clamp ghosts need a corrected velocity gradient (gradient correction 1-4)");
  ghosts_.setGhosts(std::move(ghosts));
}

template <int D>
double ForceEvaluator<D>::cutoff() const {
  return cutoffRadius(scheme_.method, kernel_.h, kernel_.kappa);
}

// Verlet skin: 10 % of the cut-off, less where a periodic box cannot hold cutoff + skin twice.
template <int D>
double ForceEvaluator<D>::skin() const {
  const double rc = cutoff();
  double skin = 0.1 * rc;
  for (int k = 0; k < D; ++k)
    if (box_.periodic[k]) skin = std::min(skin, 0.5 * box_.length[k] - rc);
  return std::max(skin, 0.0);
}

namespace {
bool uses(const SchemeOptions& o, Interpolation which) {
  if (o.method != Method::GodunovSPH) return false;
  return o.interpolation.positive == which || o.interpolation.nonPositive == which;
}
}  // namespace

template <int D>
bool ForceEvaluator<D>::needsHessian() const {
  return uses(scheme_, Interpolation::Quintic);
}
template <int D>
bool ForceEvaluator<D>::secondOrderStates() const {
  return scheme_.method == Method::GodunovSPH && scheme_.interfacePressure == InterfacePressure::Riemann &&
         scheme_.reconstruction != Reconstruction::First;
}
template <int D>
bool ForceEvaluator<D>::needsGradient() const {
  return needsHessian() || uses(scheme_, Interpolation::Cubic) || secondOrderStates();
}

template <int D>
void ForceEvaluator<D>::prepare(ParticleSet<D>& p) {
  if (p.rho.size() != p.size() || p.a.size() != p.size() || p.dSdt.size() != p.S.size() ||
      p.gradVel.size() != p.S.size() || p.drhodt.size() != p.rhoEvolved.size())
    p.resizeDerived();
  neighbors_.update(p.x, box_, cutoff(), skin(), rows_);  // with needed rows: lists of those rows only
  computeDensity(p, context(), {needsGradient(), needsHessian()}, kernelValues_,
                 secondOrderStates() && !p.isSolid() ? &velocityGradient_ : nullptr);
}

template <int D>
ForceStats ForceEvaluator<D>::evaluate(ParticleSet<D>& p) {
  if (p.isSolid()) {
    const ForceStats rates = evaluateSolidRates(p);
    ForceStats st = evaluateSolidForces(p);
    st.pairEvaluations += rates.pairEvaluations;
    st.maxDivV = rates.maxDivV;
    return st;
  }
  prepare(p);
  if (afterDensity_) afterDensity_(p, secondOrderStates() ? &velocityGradient_ : nullptr);
  const PassContext<D> ctx = context();
  fillPairStates(p, states_, secondOrderStates() ? &velocityGradient_ : nullptr);
  kernels_->of<D>().fluidPairScalars(p, ctx, states_, fluidPairScalar_);
  const ForceStats st = gatherFluidAccelerations(p, ctx, fluidPairScalar_);
  if (p.evolvesDensity()) computeContinuityRate(p, ctx);
  return st;
}

// The pair states and the artificial stress of the current rho, P, S; the Godunov pair scalars.
// secondOrder: P* from second-order states (4.10) with the slopes of the rates pass (§5): the
// corrected velocity gradient L, copied so that the states own what they point to, and the
// corrected gradient of ln rho of the continuity density (the kernel sum's grad V, which the
// summation density's slope uses, is not the continuity density's gradient at a free surface).
template <int D>
void ForceEvaluator<D>::prepareSolidPairs(const ParticleSet<D>& p, bool secondOrder) {
  if (secondOrder) velocityGradient_ = p.gradVel;
  fillPairStates(p, states_, secondOrder ? &velocityGradient_ : nullptr, secondOrder ? &logDensityGradient_ : nullptr);
  fillArtificialStress(p, scheme_, artificialStress_);
  if (scheme_.method == Method::GodunovSPH)
    computeSolidPairState(p, context(!secondOrder), solidInputs(), solidPairCache_);
}

// The rates pass computes L itself, so its pair weights take the interpolation from the sign of
// the first-order P* (docs/equations.md §5); the acceleration pass uses the scheme's states.
template <int D>
ForceStats ForceEvaluator<D>::evaluateSolidRates(ParticleSet<D>& p) {
  prepare(p);
  if (afterDensity_) afterDensity_(p, nullptr);
  ghosts_.update(p, neighbors_, box_, kernel_.h);
  prepareSolidPairs(p, false);
  return computeSolidRates(p, context(), solidInputs(), solidPairCache_, correctionQ_,
                           secondOrderStates() ? &logDensityGradient_ : nullptr);
}

template <int D>
ForceStats ForceEvaluator<D>::evaluateSolidForces(ParticleSet<D>& p) {
  // Positions are those of evaluateSolidRates, so the kernel sums stand; rho and P follow the
  // advanced continuity density (§5).
  for (std::size_t i = 0; i < p.rhoEvolved.size(); ++i) {
    p.rho[i] = p.rhoEvolved[i];
    p.P[i] = eos_.pressure(p.rhoEvolved[i]);
  }
  prepareSolidPairs(p, secondOrderStates());
  return computeSolidAccelerations(p, context(), solidInputs(), solidPairCache_, correctionQ_);
}

template <int D>
void ForceEvaluator<D>::setNeededRows(const std::uint8_t* rows, AfterDensity afterDensity) {
  rows_ = rows;
  afterDensity_ = std::move(afterDensity);
}

template <int D>
std::uint64_t ForceEvaluator<D>::negativeVolumePairs(const ParticleSet<D>& p, const std::uint8_t* rows) const {
  return countNegativeVolumePairs<D>(states_, p.x, box_, neighbors_, cutoff(), kernel_.h, scheme_, eos_, rows);
}

template class ForceEvaluator<1>;
template class ForceEvaluator<2>;
template class ForceEvaluator<3>;

}  // namespace gsph
