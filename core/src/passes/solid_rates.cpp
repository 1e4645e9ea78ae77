// Solid rates pass (see passes/solid_forces.hpp). The plain velocity gradient is
// L_i = s_i sum_j m_j (v_j - v_i) g_ij^T, s_i = rho_i (Godunov) or 1/rho_i (standard),
// g_ij = gamma_ij r, r = x_j - x_i. With a corrected gradient (elastic/corrected_gradient.hpp) one
// sweep gives both the moments M_i = sum_j m_j gamma_ij phi phi^T and
// Y_i = sum_j m_j gamma_ij (v_j - v_i) phi^T, and L_i = s_i Y_i Q_i^T. In the bulk of a lattice the
// quadratic moments vanish, so every order agrees there and differs from the plain weights only by
// the lattice-sum error; near a surface order 1 restores the missing half of the kernel and the
// higher orders also remove the one-sided bias that softens bending. Under tension the quadratic
// weights bring the tensile instability back (2-D plate, 10 particles across H, V_f = 0.05:
// particles pair in the stretched layers near the root from t = 0.026, with linear, cubic or auto
// alike), hence order 3 (quadratic only where P > 0); order 4 (bilinear, the default of solids)
// keeps of the quadratic terms only the mixed products r_a r_b, a != b: bending, v_x = -z theta(x),
// is such a field, so it is exact where order 1 is not, and the plate stays intact under tension
// (docs/elastic.md).
#include "gsph/elastic/stress.hpp"
#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/solid_forces.hpp"
#include "solid_pair_term.hpp"

namespace gsph {

template <int D>
ForceStats computeSolidRates(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                             const std::vector<SolidPairCache>& cache,
                             std::vector<typename CorrectedGradient<D>::Weights>& correctionQ,
                             std::vector<Vec<D>>* logDensityGradient) {
  using CG = CorrectedGradient<D>;
  const GaussianKernel<D> Wh = ctx.kernelH();
  const PairKernels<D> pairKernels(ctx.kernel.h, ctx.kernel.kappa);
  const bool godunov = ctx.godunov();
  const bool cont = p.evolvesDensity(), corrected = isCorrected(in.correction);
  const std::size_t N = p.size();
  const double rc2 = ctx.cutoff * ctx.cutoff, h = ctx.kernel.h, invH = 1.0 / h;
  if (corrected) correctionQ.resize(N);
  if (logDensityGradient) logDensityGradient->resize(N);
  const ClampGhostField<D>& ghosts = in.ghosts;
  const bool withGhosts = !ghosts.empty();
  std::uint64_t pairs = 0, orderDrops = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs, orderDrops)
  for (std::size_t i = 0; i < N; ++i) {
    const bool seesGhosts = withGhosts && !p.isFixed(i);  // a free particle sees the ghosts' view
    Mat<D> L = Mat<D>::Zero();
    typename CG::Moments M = CG::Moments::Zero();
    typename CG::Weights Y = CG::Weights::Zero();
    // The same sums for rho (second-order states): Yrho = sum m_j gamma (rho_j - rho_i) phi^T, or
    // the plain sum m_j (rho_j - rho_i) g.
    Eigen::Matrix<double, 1, CG::K> Yrho = Eigen::Matrix<double, 1, CG::K>::Zero();
    Vec<D> gradRhoPlain = Vec<D>::Zero();
    double div = 0.0, drho = 0.0;
    forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, rc2, [&](std::size_t e, std::uint32_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
      ++pairs;
      const SolidPairCache* c = godunov ? &cache[e] : nullptr;
      const Vec<D> g = c ? Vec<D>(c->scalars.gradientFactor * xij)
                         : solidPairTermFrom<D>(p, ctx, in, pairKernels, i, j, xij).gradientWeight;
      // A free particle sees a ghost's mirrored velocity, every other pair the particles' own.
      const std::int32_t slot = seesGhosts ? ghosts.slot(j) : -1;
      const Vec<D> dv = (slot >= 0 ? ghosts.velocity(slot) : p.v[j]) - p.v[i];
      if (corrected) {
        // g = gamma r with r = x_j - x_i; for Godunov gamma = -V2 F (as in the force pass).
        const double gamma = c ? -c->scalars.gradientFactor : (r2 > 0 ? -g.dot(xij) / r2 : 0.0);
        const typename CG::Basis phi = CG::basis(Vec<D>(-xij), invH);
        CG::accumulateMoments(M, p.m[j] * gamma, phi, in.correction);
        Y.noalias() += (p.m[j] * gamma) * (dv * phi.transpose());
        if (logDensityGradient) Yrho += ((p.m[j] * gamma) * (p.rho[j] - p.rho[i])) * phi.transpose();
      } else {
        L += p.m[j] * dv * g.transpose();
        if (logDensityGradient) gradRhoPlain += (p.m[j] * (p.rho[j] - p.rho[i])) * g;
      }
      if (r2 <= Wh.cutoff2()) {
        const double F = Wh.gradFactorOfW(ctx.kernelValues[e]);
        div += p.m[j] / p.rho[j] * F * dv.dot(xij);
        if (cont && !corrected) drho -= p.m[j] * F * dv.dot(xij);
      }
    });
    const double s = gradientScale(godunov, p.rho[i]);
    if (corrected) {
      GradientCorrection used = in.correction;
      const typename CG::Weights Q = CG::weights(M, in.correction, p.P[i], s, h, &used);
      if (used != CG::intendedOrder(in.correction, p.P[i]) && (!ctx.countedRows || ctx.countedRows[i])) ++orderDrops;
      correctionQ[i] = Q;
      p.gradVel[i] = s * (Y * Q.transpose());
      if (cont) drho = -p.rho[i] * p.gradVel[i].trace();  // continuity with the corrected div v
      if (logDensityGradient) (*logDensityGradient)[i] = (s / p.rho[i]) * (Q * Yrho.transpose());
    } else {
      p.gradVel[i] = godunov ? Mat<D>(p.rho[i] * L) : Mat<D>(L / p.rho[i]);
      if (logDensityGradient) (*logDensityGradient)[i] = (s / p.rho[i]) * gradRhoPlain;
    }
    p.divV[i] = div;
    p.dSdt[i] = jaumannStressRate<D>(p.gradVel[i], p.S[i], in.shearModulus);
    if (cont) p.drhodt[i] = drho;
  }
  ForceStats st;
  st.pairEvaluations = pairs;
  st.gradientOrderDrops = orderDrops;
  for (double d : p.divV) st.maxDivV = std::max(st.maxDivV, std::abs(d));
  return st;
}

#define GSPH_INSTANTIATE(D)                                                                                     \
  template ForceStats computeSolidRates<D>(ParticleSet<D>&, const PassContext<D>&, const SolidPassInputs<D>&,  \
                                           const std::vector<SolidPairCache>&,                                 \
                                           std::vector<typename CorrectedGradient<D>::Weights>&,              \
                                           std::vector<Vec<D>>*);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
