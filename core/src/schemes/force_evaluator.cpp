// Force evaluation driver (see schemes/force_evaluator.hpp). Each particle gathers over its own
// neighbour list in a fixed order and writes only its own outputs: results are independent of
// the thread count. Pair terms are evaluated with the lower index first, so f_ij = -f_ji holds
// bit for bit and momentum is conserved to the round-off of the sums.
#include "gsph/schemes/force_evaluator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph {

template <int D>
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme) {}

template <int D>
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme,
                                  double shearModulus, GradientCorrection gradientCorrection)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme), shearModulus_(shearModulus),
      gradientCorrection_(gradientCorrection) {}

template <int D>
void ForceEvaluator<D>::setClampGhosts(ClampGhosts<D> ghosts) {
  if (!ghosts.empty() && !isCorrected(gradientCorrection_))
    throw std::invalid_argument("clamp ghosts need a corrected velocity gradient (gradient correction 1-4)");
  clampGhosts_ = std::move(ghosts);
  ghostSlot_.clear();  // rebuilt by the next rates pass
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
bool ForceEvaluator<D>::needsGradient() const {
  return needsHessian() || uses(scheme_, Interpolation::Cubic);
}

template <int D>
void ForceEvaluator<D>::computeDensity(ParticleSet<D>& p) const {
  const std::size_t N = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) densityAt(p, i, neighbors_.of(i));
}

// Density of one particle from the given neighbours (those beyond kappa h are skipped).
template <int D>
void ForceEvaluator<D>::densityAt(ParticleSet<D>& p, std::size_t i, std::span<const std::uint32_t> nbrs) const {
  const GaussianKernel<D> W(kernel_.h, kernel_.kappa);
  const bool grad = needsGradient(), hess = needsHessian();
  const double invH2 = 1.0 / (kernel_.h * kernel_.h);
  // rho_i = sum_j m_j W(x_ij, h), self term included (§1).
  double rho = p.m[i] * W.W0();
  Vec<D> gradRho = Vec<D>::Zero();
  // Hessian with the self term m_i grad grad W(0) = -2 m_i W(0)/h^2 I (§2).
  Mat<D> hessRho = (-2.0 * invH2 * p.m[i] * W.W0()) * Mat<D>::Identity();
  for (std::uint32_t j : nbrs) {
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
  // Evolved (continuity) density, docs/equations.md §5: rho and P from it; grad V and grad grad V
  // above stay those of the kernel sum (§2).
  if (p.evolvesDensity()) {
    p.rho[i] = p.rhoEvolved[i];
    p.P[i] = eos_.pressure(p.rhoEvolved[i]);
  }
}

// Derived arrays sized, neighbour lists current, densities and their derivatives (§1-2).
template <int D>
void ForceEvaluator<D>::prepare(ParticleSet<D>& p) {
  if (p.rho.size() != p.size() || p.a.size() != p.size() || p.dSdt.size() != p.S.size() ||
      p.gradVel.size() != p.S.size() || p.drhodt.size() != p.rhoEvolved.size())
    p.resizeDerived();
  neighbors_.update(p.x, box_, cutoff(), skin());
  computeDensity(p);
}

template <int D>
ForceStats ForceEvaluator<D>::evaluate(ParticleSet<D>& p) {
  if (p.isSolid()) {
    const ForceStats rates = evaluateSolidRates(p);
    ForceStats st = computeSolidForces(p);
    st.pairEvaluations += rates.pairEvaluations;
    st.maxDivV = rates.maxDivV;
    return st;
  }
  prepare(p);
  const ForceStats st = scheme_.method == Method::GodunovSPH ? computeGodunov(p) : computeStandard(p);
  if (p.evolvesDensity()) computeContinuity(p);
  return st;
}

template <int D>
ForceStats ForceEvaluator<D>::evaluateSolidRates(ParticleSet<D>& p) {
  prepare(p);
  updateGhostStencils(p);
  setGhostVelocities(p);
  return computeSolidRates(p);
}

// Clamp ghosts (elastic/clamp_ghosts.hpp): the free particles within 3 h of each mirror point
// y_g, searched among the anchor and its neighbours, and their bilinear interpolation weights.
template <int D>
void ForceEvaluator<D>::updateGhostStencils(const ParticleSet<D>& p) {
  if (clampGhosts_.empty()) return;
  // The fit is wider than the kernel (1.5 h, cut at 3 h): the ghosts continue the smooth field,
  // not its grid-scale modes. With the kernel's own h they continued the pairing of the first two
  // free layers under compression, and the root of the plate cracked at V_f = 0.05 (docs/elastic.md).
  const GaussianKernel<D> W(kGhostFitWidth * kernel_.h, 3.0 / kGhostFitWidth);
  const std::size_t G = clampGhosts_.ghost.size();
  if (ghostSlot_.size() != p.size()) {  // topology: built once
    ghostSlot_.assign(p.size(), -1);
    for (std::size_t q = 0; q < G; ++q) ghostSlot_[clampGhosts_.ghost[q]] = static_cast<std::int32_t>(q);
  }
  ghostStart_.assign(G + 1, 0);
  ghostSource_.clear();
  ghostWeight_.clear();
  std::vector<Vec<D>> samples;
  std::vector<std::uint32_t> source;
  for (std::size_t q = 0; q < G; ++q) {
    const Vec<D>& y = clampGhosts_.mirrorPoint[q];
    const std::uint32_t anchor = clampGhosts_.anchor[q];
    samples.clear();
    source.clear();
    auto consider = [&](std::uint32_t j) {
      if (p.isFixed(j)) return;
      const Vec<D> d = box_.minimumImage(p.x[j] - y);
      if (d.squaredNorm() > W.cutoff2()) return;
      samples.push_back(y + d);
      source.push_back(j);
    };
    consider(anchor);
    for (std::uint32_t j : neighbors_.of(anchor)) consider(j);
    const std::vector<double> w = bilinearInterpolationWeights<D>(y, samples, W);
    for (std::size_t k = 0; k < w.size(); ++k) {
      ghostSource_.push_back(source[k]);
      ghostWeight_.push_back(w[k]);
    }
    ghostStart_[q + 1] = ghostSource_.size();
  }
}

// The ghost view v_g = -sum_j w_gj v_j of every ghost, for the free particles' velocity gradients.
template <int D>
void ForceEvaluator<D>::setGhostVelocities(const ParticleSet<D>& p) {
  const std::size_t G = clampGhosts_.ghost.size();
  ghostVelocity_.assign(G, Vec<D>::Zero());
  for (std::size_t q = 0; q < G; ++q)
    for (std::size_t k = ghostStart_[q]; k < ghostStart_[q + 1]; ++k)
      ghostVelocity_[q] -= ghostWeight_[k] * p.v[ghostSource_[k]];
}

template <int D>
ForceStats ForceEvaluator<D>::evaluateSolidForces(ParticleSet<D>& p) {
  // Positions are those of evaluateSolidRates, so the kernel sums stand; rho and P follow the
  // advanced continuity density (docs/equations.md §5).
  for (std::size_t i = 0; i < p.rhoEvolved.size(); ++i) {
    p.rho[i] = p.rhoEvolved[i];
    p.P[i] = eos_.pressure(p.rhoEvolved[i]);
  }
  return computeSolidForces(p);
}

namespace {

template <int D>
std::vector<PairParticle<D>> pairStates(const ParticleSet<D>& p) {
  std::vector<PairParticle<D>> s(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s[i] = makePairParticle<D>(p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i]);
  return s;
}

// Shared loop: pairTerm(a, b, x_ab) with a < b; divergence and minimum distance on the side.
template <int D, class PairTerm>
ForceStats gatherAccelerations(ParticleSet<D>& p, const NeighborList<D>& nl, const Box<D>& box,
                               const GaussianKernel<D>& Wh, double cutoff, PairTerm&& pairTerm) {
  const std::size_t N = p.size();
  const double rc2 = cutoff * cutoff;
  std::vector<double> minDist(N, std::numeric_limits<double>::infinity());
  std::uint64_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t i = 0; i < N; ++i) {
    Vec<D> acc = Vec<D>::Zero();
    double div = 0.0, dmin2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t j : nl.of(i)) {
      const Vec<D> r = box.minimumImage(p.x[i] - p.x[j]);
      const double r2 = r.squaredNorm();
      if (r2 > rc2) continue;  // in the Verlet skin
      ++pairs;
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
  st.pairEvaluations = pairs;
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
  return gatherAccelerations<D>(p, neighbors_, box_, Wh, cutoff(), [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    return godunovPairAcceleration<D>(s[a], s[b], r, W2, h, scheme_, eos_);
  });
}

template <int D>
ForceStats ForceEvaluator<D>::computeStandard(ParticleSet<D>& p) const {
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
  const auto s = pairStates(p);
  return gatherAccelerations<D>(p, neighbors_, box_, Wh, cutoff(), [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    return standardPairAcceleration<D>(s[a], s[b], r, Wh, scheme_, eos_);
  });
}

// Continuity density rate (docs/equations.md §5): drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W(x_ij, h).
template <int D>
void ForceEvaluator<D>::computeContinuity(ParticleSet<D>& p) const {
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < p.size(); ++i) {
    double drho = 0.0;
    for (std::uint32_t j : neighbors_.of(i)) {
      const Vec<D> r = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = r.squaredNorm();
      if (r2 <= Wh.cutoff2()) drho += p.m[j] * Wh.gradFactor(r2) * (p.v[i] - p.v[j]).dot(r);
    }
    p.drhodt[i] = drho;
  }
}

// Elastic solids (docs/equations.md §5, §7) in two passes over the same positions: the rates (velocity
// gradient L, Hooke + Jaumann dS/dt, continuity drho/dt, div v) and then the accelerations, so
// that a step can advance S and rho between them (Simulation::advance). Pair terms are
// evaluated with the lower index first, as for fluids.
template <int D>
struct ForceEvaluator<D>::SolidPairs {
  const ForceEvaluator<D>& fe;
  const ParticleSet<D>& p;
  GaussianKernel<D> Wh, W2;
  std::vector<PairParticle<D>> s;
  std::vector<Mat<D>> R;  // tensor artificial stress of GMS01 (§7), zero unless requested
  bool godunov;

  SolidPairs(const ForceEvaluator<D>& f, const ParticleSet<D>& ps)
      : fe(f), p(ps), Wh(f.kernel_.h, f.kernel_.kappa), W2(std::sqrt(2.0) * f.kernel_.h, f.kernel_.kappa),
        s(pairStates(ps)), R(ps.size(), Mat<D>::Zero()), godunov(f.scheme_.method == Method::GodunovSPH) {
    if (f.scheme_.method == Method::ArtificialStressSPH)
      for (std::size_t i = 0; i < p.size(); ++i)
        R[i] = artificialStressTensor<D>(totalStress<D>(p.P[i], p.S[i]), p.rho[i], f.scheme_.artificialStressEpsilon);
  }
  GodunovSolidScalars scalars(std::size_t a, std::size_t b, const Vec<D>& r) const {
    return godunovSolidScalars<D>(s[a], s[b], r, W2, fe.kernel_.h, fe.scheme_, fe.eos_);
  }
  // Standard SPH pair term (Godunov pairs go through scalars() and the pair cache).
  SolidPairTerm<D> pair(std::size_t a, std::size_t b, const Vec<D>& r) const {
    return standardSolidPair<D>(s[a], p.S[a], R[a], s[b], p.S[b], R[b], r, Wh, fe.scheme_, fe.eos_);
  }
  // Standard pair term seen from i (x_ij = x_i - x_j), lower index first so that f_ij = -f_ji
  // bit for bit.
  SolidPairTerm<D> from(std::size_t i, std::uint32_t j, const Vec<D>& xij) const {
    if (i < j) return pair(i, j, xij);
    SolidPairTerm<D> t = pair(j, i, Vec<D>(-xij));
    t.acceleration = -t.acceleration;
    t.gradientWeight = -t.gradientWeight;
    return t;
  }
  // L_i = rho_i sum m_j (v_j - v_i) g^T (Godunov, §5) or (1/rho_i) sum ... (standard, GMS01).
  double gradientScale(std::size_t i) const { return godunov ? p.rho[i] : 1.0 / p.rho[i]; }
};

// Godunov pair scalars (P*, V2 F) and F(x_ij, h), once per pair with the lower index first and
// stored in both particles' entries (NeighborList::mirror): the gathers below read them instead
// of evaluating every pair from both sides. The values, and so the results, are bit for bit those
// of evaluating from both sides, and the writes of different pairs never overlap.
template <int D>
void ForceEvaluator<D>::fillPairCache(const SolidPairs& sp, const ParticleSet<D>& p, bool withKernelFactor) {
  const std::size_t N = p.size();
  const double rc2 = cutoff() * cutoff();
  pairCache_.resize(neighbors_.totalPairs());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < N; ++i) {
    const auto nbrs = neighbors_.of(i);
    const std::size_t base = neighbors_.offset(i);
    for (std::size_t k = 0; k < nbrs.size(); ++k) {
      const std::uint32_t j = nbrs[k];
      const std::uint64_t mirror = neighbors_.mirror(base + k);
      if (j < i && mirror != NeighborList<D>::kNoMirror) continue;  // written from j's list
      const Vec<D> xij = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = xij.squaredNorm();
      if (r2 > rc2) continue;  // in the Verlet skin (the same test from both sides)
      SolidPairCache c;
      // Coincident particles (r = 0) have no pair axis: they get no weight (g = 0), not 0/0.
      if (r2 == 0.0) c.scalars = {0.0, 0.0};
      else c.scalars = i < j ? sp.scalars(i, j, xij) : sp.scalars(j, i, Vec<D>(-xij));
      c.kernelFactor = withKernelFactor && r2 <= sp.Wh.cutoff2() ? sp.Wh.gradFactor(r2) : 0.0;
      pairCache_[base + k] = c;
      if (mirror != NeighborList<D>::kNoMirror) pairCache_[mirror] = c;
    }
  }
}

// Rates. With gradientCorrection_ > 0 the velocity gradient uses corrected weights for free
// surfaces, where the kernel support is cut. The plain gradient is
// L_i = s_i sum_j m_j (v_j - v_i) g_ij^T, s_i = rho_i (Godunov) or 1/rho_i (standard),
// g_ij = gamma_ij r, r = x_j - x_i. The corrected weights are moving-least-squares weights with
// the same pair weight: u_ij = gamma_ij Q_i phi(r), phi = [r; upper triangle of r r^T] in units
// of h (the quadratic part for order 2 only) and Q_i = E (sum_j m_j gamma_ij phi phi^T)^-1 / (s_i h),
// E the first D rows, so that linear (order 1) or quadratic (order 2) velocity fields give the
// exact gradient at every particle. In the bulk of a lattice the quadratic moments vanish, so
// both orders agree there and differ from the plain weights only by the lattice-sum error; near
// a surface order 1 restores the missing half of the kernel and order 2 also removes the
// one-sided bias that softens bending. One pass gives both the moments and
// Y_i = sum_j m_j gamma_ij (v_j - v_i) phi^T, and L_i = s_i Y_i Q_i^T. Where the moment matrix is
// near-singular (too few neighbours) a particle falls back to order 1, then to the plain weights.
// Order 3 is sign-aware, like the interpolation (§3): order 2 where P_i > 0, order 1 where
// P_i <= 0. Under tension the quadratic weights bring the tensile instability back (2-D plate,
// 10 particles across H, V_f = 0.05: particles pair in the stretched layers near the root from
// t = 0.026, with linear, cubic or auto alike); order 1 there stays intact. Order 4 (bilinear,
// the default of solids) keeps of the quadratic terms only the mixed products r_a r_b, a != b:
// bending, v_x = -z theta(x), is such a field, so it is exact where order 1 is not, and the plate
// stays intact under tension (docs/elastic.md).
template <int D>
ForceStats ForceEvaluator<D>::computeSolidRates(ParticleSet<D>& p) {
  const SolidPairs sp(*this, p);
  constexpr int K = kBasisSize;
  const bool cont = p.evolvesDensity(), corrected = isCorrected(gradientCorrection_);
  const std::size_t N = p.size();
  const double rc2 = cutoff() * cutoff(), h = kernel_.h, invH = 1.0 / h;
  if (corrected) correctionQ_.resize(N);
  if (sp.godunov) fillPairCache(sp, p, true);
  const bool ghosts = !clampGhosts_.empty();
  std::uint64_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t i = 0; i < N; ++i) {
    const bool seesGhosts = ghosts && !p.isFixed(i);  // a free particle sees the ghosts' view
    Mat<D> L = Mat<D>::Zero();
    Eigen::Matrix<double, K, K> M = Eigen::Matrix<double, K, K>::Zero();
    Eigen::Matrix<double, D, K> Y = Eigen::Matrix<double, D, K>::Zero();
    double div = 0.0, drho = 0.0;
    const auto nbrs = neighbors_.of(i);
    const std::size_t base = neighbors_.offset(i);
    for (std::size_t k = 0; k < nbrs.size(); ++k) {
      const std::uint32_t j = nbrs[k];
      const Vec<D> xij = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = xij.squaredNorm();
      if (r2 > rc2) continue;  // in the Verlet skin
      ++pairs;
      const SolidPairCache* c = sp.godunov ? &pairCache_[base + k] : nullptr;
      const Vec<D> g = c ? Vec<D>(c->scalars.gradientFactor * xij) : sp.from(i, j, xij).gradientWeight;
      // A free particle sees a ghost's mirrored velocity, every other pair the particles' own.
      const std::int32_t slot = seesGhosts ? ghostSlot_[j] : -1;
      const Vec<D> dv = (slot >= 0 ? ghostVelocity_[slot] : p.v[j]) - p.v[i];
      if (corrected) {
        // g = gamma r with r = x_j - x_i; for Godunov gamma = -V2 F (as in computeSolidForces).
        const double gamma = c ? -c->scalars.gradientFactor : (r2 > 0 ? -g.dot(xij) / r2 : 0.0);
        const Basis phi = basis(Vec<D>(-xij), invH);
        M.noalias() += (p.m[j] * gamma) * (phi * phi.transpose());
        Y.noalias() += (p.m[j] * gamma) * (dv * phi.transpose());
      } else {
        L += p.m[j] * dv * g.transpose();
      }
      if (r2 <= sp.Wh.cutoff2()) {
        const double F = c ? c->kernelFactor : sp.Wh.gradFactor(r2);
        div += p.m[j] / p.rho[j] * F * dv.dot(xij);
        if (cont && !corrected) drho -= p.m[j] * F * dv.dot(xij);
      }
    }
    const double s = sp.gradientScale(i);
    if (corrected) {
      Eigen::Matrix<double, D, K> Q = Eigen::Matrix<double, D, K>::Zero();
      Q.template leftCols<D>() = Mat<D>::Identity() * h;  // plain weights: u = gamma r = g
      bool done = false;
      // Order 4 (bilinear): the fit on the basis [r, r_a r_b (a < b)] only, exact for
      // v = v0 + B r + sum_{a<b} c_ab r_a r_b; its moments are the sub-matrix of M on those
      // monomials (D + D(D-1)/2 of them: 3 in 2-D, 6 in 3-D), and the diagonal monomials get no weight.
      if (gradientCorrection_ == GradientCorrection::Bilinear) {
        constexpr int KB = D + D * (D - 1) / 2;
        std::array<int, KB> index{};
        int q = D, n = 0;
        for (int a = 0; a < D; ++a) index[n++] = a;
        for (int a = 0; a < D; ++a)
          for (int b = a; b < D; ++b, ++q)
            if (a != b) index[n++] = q;
        Eigen::Matrix<double, KB, KB> MB;
        for (int r = 0; r < KB; ++r)
          for (int c = 0; c < KB; ++c) MB(r, c) = M(index[r], index[c]);
        const Eigen::FullPivLU<Eigen::Matrix<double, KB, KB>> lu(MB);
        if (lu.rank() == KB && lu.rcond() > 1e-4) {  // threshold as for order 2 below
          const Eigen::Matrix<double, D, KB> QB = lu.inverse().template topRows<D>() / (s * h);
          Q.setZero();
          for (int c = 0; c < KB; ++c) Q.col(index[c]) = QB.col(c);
          done = true;
        }
      } else if (gradientCorrection_ == GradientCorrection::Quadratic ||
                 (gradientCorrection_ == GradientCorrection::SignAware && p.P[i] > 0.0)) {
        const Eigen::FullPivLU<Eigen::Matrix<double, K, K>> lu(M);
        // The quadratic fit needs three layers of neighbours along every axis: the estimated
        // reciprocal condition number of the (h-scaled) moments is 5e-3 to 9e-3 in plates of 3 or
        // more layers and 1e-15 with 2 layers, where it grows to spurious values once the layers
        // deform; 1e-4 separates the two.
        if (lu.rank() == K && lu.rcond() > 1e-4) {
          Q = lu.inverse().template topRows<D>() / (s * h);
          done = true;
        }
      }
      if (!done) {
        const Mat<D> M1 = M.template topLeftCorner<D, D>();
        if (std::abs(M1.determinant()) > 1e-2 * std::pow(std::abs(M1.trace()) / D, D))
          Q.template leftCols<D>() = M1.inverse() / (s * h);
      }
      correctionQ_[i] = Q;
      p.gradVel[i] = s * (Y * Q.transpose());
      if (cont) drho = -p.rho[i] * p.gradVel[i].trace();  // continuity with the corrected div v
    } else {
      p.gradVel[i] = sp.godunov ? Mat<D>(p.rho[i] * L) : Mat<D>(L / p.rho[i]);
    }
    p.divV[i] = div;
    p.dSdt[i] = jaumannStressRate<D>(p.gradVel[i], p.S[i], shearModulus_);
    if (cont) p.drhodt[i] = drho;
  }
  ForceStats st;
  st.pairEvaluations = pairs;
  for (double d : p.divV) st.maxDivV = std::max(st.maxDivV, std::abs(d));
  return st;
}

// Accelerations for the current S and rho; with the correction, the adjoint of the gradient of
// computeSolidRates (same weights Q_i), so that the stress power sum_i V_i sigma_i : L_i is
// exactly minus the kinetic-energy rate and momentum is conserved pair by pair:
//   a_i = sum_j m_j (sigmaHat_i u_ij - sigmaHat_j u_ji + M'_ij g_ij),
// with the pair's stress factor M_ij = sigmaHat_i + sigmaHat_j + M'_ij (sigmaHat = sigma for
// Godunov, sigma / rho^2 for standard SPH; M' = 2 (Pbar - P*) I, artificial stress, viscosity).
// M' keeps the plain weight g_ij, parallel to x_ij, so the Riemann solver's term stays
// dissipative; with the corrected weights its power is an indefinite form of the relative
// velocity and the plate grew unstable at order 2 (cubic where P < 0).
// Without correction u_ji = -u_ij = -g_ij and this is the plain a_i = sum_j m_j M_ij g_ij.
template <int D>
ForceStats ForceEvaluator<D>::computeSolidForces(ParticleSet<D>& p) {
  const SolidPairs sp(*this, p);
  if (sp.godunov) fillPairCache(sp, p, false);
  const std::size_t N = p.size();
  const bool corrected = isCorrected(gradientCorrection_);
  const double rc2 = cutoff() * cutoff(), invH = 1.0 / kernel_.h;
  std::vector<Mat<D>> sigmaHat;
  if (corrected) {
    sigmaHat.resize(N);
    for (std::size_t i = 0; i < N; ++i) {
      sigmaHat[i] = totalStress<D>(p.P[i], p.S[i]);
      if (!sp.godunov) sigmaHat[i] /= p.rho[i] * p.rho[i];
    }
  }
  const double shearDamping = sp.godunov ? scheme_.shearDamping : 0.0;
  const bool ghosts = !clampGhosts_.empty();
  ghostViewAcc_.assign(clampGhosts_.ghost.size(), Vec<D>::Zero());
  std::vector<double> minDist(N, std::numeric_limits<double>::infinity());
  std::uint64_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t i = 0; i < N; ++i) {
    Vec<D> acc = Vec<D>::Zero(), viewAcc = Vec<D>::Zero();
    double dmin2 = std::numeric_limits<double>::infinity();
    const auto nbrs = neighbors_.of(i);
    const std::size_t base = neighbors_.offset(i);
    const bool fixedRow = p.isFixed(i);
    const std::int32_t ghostRow = ghosts ? ghostSlot_[i] : -1;  // a ghost's free neighbours j see its view
    for (std::size_t k = 0; k < nbrs.size(); ++k) {
      const std::uint32_t j = nbrs[k];
      const Vec<D> xij = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = xij.squaredNorm();
      if (r2 > rc2) continue;  // in the Verlet skin
      ++pairs;
      dmin2 = std::min(dmin2, r2);
      if (fixedRow && p.isFixed(j)) continue;  // moves nothing
      if (sp.godunov) {
        const GodunovSolidScalars& s = pairCache_[base + k].scalars;
        if (shearDamping > 0.0)
          acc += p.m[j] * shearDampingAcceleration<D>(p.v[i], p.v[j], p.gradVel[i], p.gradVel[j], xij,
                                                      s.gradientFactor, 0.5 * (p.rho[i] + p.rho[j]), shearModulus_,
                                                      shearDamping);
        if (!corrected) {
          acc += p.m[j] * godunovSolidPairTerm<D>(s, p.S[i], p.S[j], xij).acceleration;
          continue;
        }
        // gamma_ij = -V2 F. The S parts of 2 sigma* and sigmaHat_i + sigmaHat_j cancel, so
        // M'_ij = (P_i + P_j - 2 P*) I exactly.
        const double gamma = -s.gradientFactor;
        const Basis phiIJ = basis(Vec<D>(-xij), invH);
        Basis phiJI = phiIJ;
        phiJI.template head<D>() = -phiJI.template head<D>();  // phi(x_i - x_j): the linear part flips
        const Vec<D> uij = gamma * (correctionQ_[i] * phiIJ);
        const Vec<D> uji = gamma * (correctionQ_[j] * phiJI);
        acc += p.m[j] * (sigmaHat[i] * uij - sigmaHat[j] * uji +
                         ((p.P[i] + p.P[j] - 2.0 * s.Pstar) * s.gradientFactor) * xij);
        if (ghostRow >= 0) viewAcc -= p.m[j] * (sigmaHat[j] * uji);
        continue;
      }
      const SolidPairTerm<D> t = sp.from(i, j, xij);
      if (corrected) {
        const double gamma = r2 > 0 ? -t.gradientWeight.dot(xij) / r2 : 0.0;
        const Vec<D> uij = gamma * (correctionQ_[i] * basis(Vec<D>(-xij), invH));
        const Vec<D> uji = gamma * (correctionQ_[j] * basis(xij, invH));
        const Mat<D> remainder = t.stressFactor - sigmaHat[i] - sigmaHat[j];
        acc += p.m[j] * (sigmaHat[i] * uij - sigmaHat[j] * uji + remainder * t.gradientWeight);
        if (ghostRow >= 0) viewAcc -= p.m[j] * (sigmaHat[j] * uji);
      } else {
        acc += p.m[j] * t.acceleration;
      }
    }
    p.a[i] = acc;
    if (ghostRow >= 0) ghostViewAcc_[ghostRow] = viewAcc;
    minDist[i] = std::sqrt(dmin2);
  }
  // The free particles' gradients see the ghost view v_g = -sum_l w_gl v_l, so the force their
  // stresses put on a ghost (-sum_j m_j sigmaHat_j u_jg) acts on those l with the weights
  // transposed and the opposite sign: the stress power stays sum_i V_i sigma_i : L_i.
  for (std::size_t q = 0; q < clampGhosts_.ghost.size(); ++q) {
    const std::uint32_t g = clampGhosts_.ghost[q];
    for (std::size_t k = ghostStart_[q]; k < ghostStart_[q + 1]; ++k) {
      const std::uint32_t l = ghostSource_[k];
      p.a[l] -= (ghostWeight_[k] * p.m[g] / p.m[l]) * ghostViewAcc_[q];
    }
  }
  ForceStats st;
  st.pairEvaluations = pairs;
  st.minPairDistance = N ? *std::min_element(minDist.begin(), minDist.end()) : 0.0;
  return st;
}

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
  for (std::size_t q = 0; q < dens.size(); ++q) densityAt(p, dens[q], within(dens[q], densAt[q], rd, nullptr));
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

template class ForceEvaluator<1>;
template class ForceEvaluator<2>;
template class ForceEvaluator<3>;

}  // namespace gsph
