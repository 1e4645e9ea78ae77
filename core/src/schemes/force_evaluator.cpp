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
ForceEvaluator<D>::ForceEvaluator(const Box<D>& box, KernelParams kernel, LinearEos eos, SchemeOptions scheme,
                                  double shearModulus, bool correctGradient)
    : box_(box), kernel_(kernel), eos_(eos), scheme_(scheme), shearModulus_(shearModulus),
      correctGradient_(correctGradient) {}

template <int D>
double ForceEvaluator<D>::cutoff() const {
  const double rc = kernel_.kappa * kernel_.h;
  return scheme_.method == Method::GodunovSPH ? std::sqrt(2.0) * rc : rc;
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
  // Evolved (continuity) density, physics.md §5: rho and P from it; grad V and grad grad V
  // above stay those of the kernel sum (§2).
  if (p.evolvesDensity()) {
    p.rho[i] = p.rhoEvolved[i];
    p.P[i] = eos_.pressure(p.rhoEvolved[i]);
  }
}

template <int D>
ForceStats ForceEvaluator<D>::evaluate(ParticleSet<D>& p) {
  if (p.rho.size() != p.size() || p.a.size() != p.size() || p.dSdt.size() != p.S.size() ||
      p.gradVel.size() != p.S.size() || p.drhodt.size() != p.rhoEvolved.size())
    p.resizeDerived();
  neighbors_.update(p.x, box_, cutoff(), skin());
  computeDensity(p);
  if (p.isSolid()) return computeSolid(p);
  const ForceStats st = scheme_.method == Method::GodunovSPH ? computeGodunov(p) : computeStandard(p);
  if (p.evolvesDensity()) computeContinuity(p);
  return st;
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

// Continuity density rate (physics.md §5): drho_i/dt = sum_j m_j (v_i - v_j) . grad_i W(x_ij, h).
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

// Elastic solids (physics.md §5, §7): acceleration, velocity gradient L, Hooke + Jaumann dS/dt
// and, for an evolved density, the continuity rate, in one gather per particle. Pair terms
// are evaluated with the lower index first, as for fluids.
template <int D>
ForceStats ForceEvaluator<D>::computeSolid(ParticleSet<D>& p) const {
  const GaussianKernel<D> Wh(kernel_.h, kernel_.kappa);
  const GaussianKernel<D> W2(std::sqrt(2.0) * kernel_.h, kernel_.kappa);
  const auto s = pairStates(p);
  const double h = kernel_.h;
  const bool godunov = scheme_.method == Method::GodunovSPH;
  const bool cont = p.evolvesDensity();
  const std::size_t N = p.size();
  // Tensor artificial stress R_i of GMS01 (§7), zero unless requested.
  std::vector<Mat<D>> R(N, Mat<D>::Zero());
  if (scheme_.method == Method::ArtificialStressSPH) {
    for (std::size_t i = 0; i < N; ++i)
      R[i] = artificialStressTensor<D>(totalStress<D>(p.P[i], p.S[i]), p.rho[i], scheme_.artificialStressEpsilon);
  }
  auto pair = [&](std::size_t a, std::size_t b, const Vec<D>& r) {
    if (godunov) return godunovSolidPair<D>(s[a], p.S[a], s[b], p.S[b], r, W2, h, scheme_, eos_);
    return standardSolidPair<D>(s[a], p.S[a], R[a], s[b], p.S[b], R[b], r, Wh, scheme_, eos_);
  };
  std::vector<double> minDist(N, std::numeric_limits<double>::infinity());
  const double rc2 = cutoff() * cutoff();
  std::uint64_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs)
  for (std::size_t i = 0; i < N; ++i) {
    Vec<D> acc = Vec<D>::Zero();
    Mat<D> L = Mat<D>::Zero(), B = Mat<D>::Zero();
    double div = 0.0, drho = 0.0, dmin2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t j : neighbors_.of(i)) {
      const Vec<D> r = box_.minimumImage(p.x[i] - p.x[j]);
      const double r2 = r.squaredNorm();
      if (r2 > rc2) continue;  // in the Verlet skin
      ++pairs;
      dmin2 = std::min(dmin2, r2);
      SolidPairTerm<D> t;
      if (i < j) {
        t = pair(i, j, r);
      } else {
        t = pair(j, i, Vec<D>(-r));
        t.acceleration = -t.acceleration;
        t.gradientWeight = -t.gradientWeight;
      }
      acc += p.m[j] * t.acceleration;
      L += p.m[j] * (p.v[j] - p.v[i]) * t.gradientWeight.transpose();
      if (correctGradient_) B -= p.m[j] * r * t.gradientWeight.transpose();
      if (r2 <= Wh.cutoff2()) {
        const double F = Wh.gradFactor(r2);
        div += p.m[j] / p.rho[j] * F * (p.v[j] - p.v[i]).dot(r);
        if (cont) drho += p.m[j] * F * (p.v[i] - p.v[j]).dot(r);
      }
    }
    p.a[i] = acc;
    p.divV[i] = div;
    // L_i = rho_i sum m_j (v_j - v_i) g^T (Godunov, §5) or (1/rho_i) sum ... (standard, GMS01).
    p.gradVel[i] = godunov ? Mat<D>(p.rho[i] * L) : Mat<D>(L / p.rho[i]);
    if (correctGradient_) {
      // Same sum applied to v = x gives B (= I in the bulk up to the lattice-sum error); a
      // linear field v = A x gives L = A B, hence A = L B^-1. Skipped where B is degenerate
      // (a particle with too few neighbours).
      const Mat<D> Bc = godunov ? Mat<D>(p.rho[i] * B) : Mat<D>(B / p.rho[i]);
      if (std::abs(Bc.determinant()) > 1e-2) {
        p.gradVel[i] = p.gradVel[i] * Bc.inverse();
        if (cont) drho = -p.rho[i] * p.gradVel[i].trace();  // continuity with the corrected div v
      }
    }
    p.dSdt[i] = jaumannStressRate<D>(p.gradVel[i], p.S[i], shearModulus_);
    if (cont) p.drhodt[i] = drho;
    minDist[i] = std::sqrt(dmin2);
  }
  ForceStats st;
  st.pairEvaluations = pairs;
  st.minPairDistance = N ? *std::min_element(minDist.begin(), minDist.end()) : 0.0;
  for (double d : p.divV) st.maxDivV = std::max(st.maxDivV, std::abs(d));
  return st;
}

// Accelerations of a few target particles only (linear stability analysis, physics.md §6):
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
