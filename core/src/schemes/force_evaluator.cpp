// Force evaluation driver (see schemes/force_evaluator.hpp). Each particle gathers over its own
// neighbour list in a fixed order and writes only its own outputs: results are independent of
// the thread count. Pair terms are evaluated with the lower index first, so f_ij = -f_ji holds
// bit for bit and momentum is conserved to the round-off of the sums.
#include "gsph/schemes/force_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gsph/schemes/pair_forces.hpp"

namespace gsph {

template <int D>
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme) {}

template <int D>
double ForceEvaluator<D>::cutoff() const {
  const double rc = kernel_.kappa * kernel_.h;
  return scheme_.method == Method::GodunovSPH ? std::sqrt(2.0) * rc : rc;
}

namespace {
bool uses(const SchemeOptions& o, Interpolation which) {
  if (o.method != Method::GodunovSPH) return false;
  if (o.interpolation == which) return true;
  return o.interpolation == Interpolation::Auto && (o.autoRule.positive == which || o.autoRule.nonPositive == which);
}
}  // namespace

template <int D>
bool ForceEvaluator<D>::needsHessian() const {
  return uses(scheme_, Interpolation::Quintic);
}
template <int D>
bool ForceEvaluator<D>::needsGradient() const {
  return needsHessian() || uses(scheme_, Interpolation::Cubic);
}

template <int D>
void ForceEvaluator<D>::computeDensity(ParticleSet<D>& p) const {
  const GaussianKernel<D> W(kernel_.h, kernel_.kappa);
  const std::size_t N = p.size();
  const bool grad = needsGradient(), hess = needsHessian();
  const double invH2 = 1.0 / (kernel_.h * kernel_.h);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    // rho_i = sum_j m_j W(x_ij, h), self term included (§1).
    double rho = p.m[i] * W.W0();
    Vec<D> gradRho = Vec<D>::Zero();
    // Hessian with the self term m_i grad grad W(0) = -2 m_i W(0)/h^2 I (§2).
    Mat<D> hessRho = (-2.0 * invH2 * p.m[i] * W.W0()) * Mat<D>::Identity();
    for (std::uint32_t j : neighbors_.of(i)) {
      const Vec<D> r = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = r.squaredNorm();
      if (r2 > W.cutoff2()) continue;
      const double mw = p.m[j] * W.W(r2);
      rho += mw;
      if (grad) gradRho += (-2.0 * invH2 * mw) * r;  // derivative of the density sum
      if (hess) hessRho += (4.0 * invH2 * invH2 * mw) * (r * r.transpose()) - (2.0 * invH2 * mw) * Mat<D>::Identity();
    }
    p.rho[i] = rho;
    p.P[i] = eos_.pressure(rho);
    p.gradV[i] = -gradRho / (rho * rho);
    p.hessV[i] = hess ? Mat<D>(2.0 * gradRho * gradRho.transpose() / (rho * rho * rho) - hessRho / (rho * rho))
                      : Mat<D>::Zero();
  }
}

template <int D>
ForceStats ForceEvaluator<D>::evaluate(ParticleSet<D>& p) {
  if (p.rho.size() != p.size() || p.a.size() != p.size()) p.resizeDerived();
  neighbors_.build(p.x, box_, cutoff());
  computeDensity(p);
  return scheme_.method == Method::GodunovSPH ? computeGodunov(p) : computeStandard(p);
}

namespace {

template <int D>
std::vector<PairParticle<D>> pairStates(const ParticleSet<D>& p) {
  std::vector<PairParticle<D>> s(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s[i] = {p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i]};
  return s;
}

// Shared loop: pairTerm(a, b, x_ab) with a < b; divergence and minimum distance on the side.
template <int D, class PairTerm>
ForceStats gatherAccelerations(ParticleSet<D>& p, const NeighborList<D>& nl, const Box<D>& box,
                               const GaussianKernel<D>& Wh, PairTerm&& pairTerm) {
  const std::size_t N = p.size();
  std::vector<double> minDist(N, std::numeric_limits<double>::infinity());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    Vec<D> acc = Vec<D>::Zero();
    double div = 0.0, dmin2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t j : nl.of(i)) {
      const Vec<D> r = box.minimumImage(p.x[i] - p.x[j]);
      const double r2 = r.squaredNorm();
      dmin2 = std::min(dmin2, r2);
      if (i < j) acc += p.m[j] * pairTerm(i, j, r);
      else acc -= p.m[j] * pairTerm(j, i, Vec<D>(-r));
      // div v_i = sum_j m_j / rho_j (v_j - v_i) . grad_i W(x_ij, h), for the time step (§8).
      if (r2 <= Wh.cutoff2()) div += p.m[j] / p.rho[j] * Wh.gradFactor(r2) * (p.v[j] - p.v[i]).dot(r);
    }
    p.a[i] = acc;
    p.divV[i] = div;
    minDist[i] = std::sqrt(dmin2);
  }
  ForceStats st;
  st.pairEvaluations = nl.totalPairs();
  st.minPairDistance = *std::min_element(minDist.begin(), minDist.end());
  for (double d : p.divV) st.maxDivV = std::max(st.maxDivV, std::abs(d));
  return st;
}

}  // namespace

template <int D>
ForceStats ForceEvaluator<D>::computeGodunov(ParticleSet<D>& p) const {
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
  const GaussianKernel<D> W2(std::sqrt(2.0) * kernel_.h, kernel_.kappa);
  const auto s = pairStates(p);
  const double h = kernel_.h;
  return gatherAccelerations<D>(p, neighbors_, box_, Wh, [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    return godunovPairAcceleration<D>(s[a], s[b], r, W2, h, scheme_, eos_);
  });
}

template <int D>
ForceStats ForceEvaluator<D>::computeStandard(ParticleSet<D>& p) const {
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
  const auto s = pairStates(p);
  return gatherAccelerations<D>(p, neighbors_, box_, Wh, [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    return standardPairAcceleration<D>(s[a], s[b], r, Wh, scheme_, eos_);
  });
}

template class ForceEvaluator<1>;
template class ForceEvaluator<2>;
template class ForceEvaluator<3>;

}  // namespace gsph
