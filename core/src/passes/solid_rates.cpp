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
#include <omp.h>

#include <array>

#include "gsph/elastic/stress.hpp"
#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/solid_forces.hpp"
#include "gsph/simd/solid_rate_lanes.hpp"
#include "solid_pair_term.hpp"

namespace gsph {

namespace {

template <int D, int NC>
ForceStats rateRows(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                    const std::vector<SolidPairCache>& cache,
                    std::vector<typename CorrectedGradient<D>::Weights>& correctionQ,
                    std::vector<Vec<D>>* logDensityGradient) {
  using CG = CorrectedGradient<D>;
  using Columns = Eigen::Matrix<double, NC, 1>;
  using ColumnRow = Eigen::Matrix<double, 1, NC>;
  using Factor = Eigen::Matrix<double, D, NC>;
  using PackedMoments = Eigen::Matrix<double, NC * (NC + 1) / 2, 1>;
  // The monomials the order uses (usedCorrectionColumns): the others' moments and weights are 0.
  constexpr std::array<int, NC> cols = usedCorrectionColumns<D, NC>();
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
  std::vector<double> volume(N);  // m_j / rho_j of the div v sum
  for (std::size_t j = 0; j < N; ++j) volume[j] = p.m[j] / p.rho[j];
  // Godunov with the correction in 2-D and 3-D: the pair sums in lanes, one batch per thread.
  const bool lanes = godunov && corrected && solidRateLanesCover(D);
  std::vector<SolidRateBatch> batches(lanes ? omp_get_max_threads() : 0);
  std::vector<SolidRateLaneSums> laneSums(batches.size());
  std::uint64_t pairs = 0, orderDrops = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs, orderDrops)
  for (std::size_t i = 0; i < N; ++i) {
    if (!rowNeeded(ctx.rows, i)) continue;  // a distributed run's halo row: from its owner
    const bool seesGhosts = withGhosts && !p.isFixed(i);  // a free particle sees the ghosts' view
    Mat<D> L = Mat<D>::Zero();
    // The moments' upper triangle on the used columns, packed row by row (mirrored below).
    PackedMoments Mpacked = PackedMoments::Zero();
    Factor Y = Factor::Zero();
    // The same sums for rho (second-order states): Yrho = sum m_j gamma (rho_j - rho_i) phi^T, or
    // the plain sum m_j (rho_j - rho_i) g.
    ColumnRow Yrho = ColumnRow::Zero();
    Vec<D> gradRhoPlain = Vec<D>::Zero();
    double div = 0.0, drho = 0.0;
    if (lanes) {
      // Godunov with the correction: the pairs in batches through the lanes (simd/solid_rate_lanes.hpp).
      SolidRateBatch& B = batches[omp_get_thread_num()];
      SolidRateLaneSums& sums = laneSums[omp_get_thread_num()];
      clearSolidRateSums(sums, D, NC);
      forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, rc2, [&](std::size_t e, std::uint32_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
        ++pairs;
        const std::int32_t slot = seesGhosts ? ghosts.slot(j) : -1;
        const Vec<D> dv = (slot >= 0 ? ghosts.velocity(slot) : p.v[j]) - p.v[i];
        const std::size_t k = B.size++;
        for (int a = 0; a < D; ++a) B.x[a][k] = xij[a], B.dv[a][k] = dv[a];
        B.weight[k] = p.m[j] * -cache[e].scalars.gradientFactor;
        B.divWeight[k] = r2 <= Wh.cutoff2() ? volume[j] * Wh.gradFactorOfW(ctx.kernelValues[e]) : 0.0;
        if (logDensityGradient) B.rhoDiff[k] = p.rho[j] - p.rho[i];
        if (B.size == kSolidRateBatch) accumulateSolidRateBatch(B, D, NC, invH, logDensityGradient, sums);
      });
      accumulateSolidRateBatch(B, D, NC, invH, logDensityGradient, sums);
      for (int q = 0; q < PackedMoments::RowsAtCompileTime; ++q) Mpacked[q] = solidLaneTotal(sums.moments[q]);
      for (int a = 0; a < D; ++a)
        for (int k = 0; k < NC; ++k) Y(a, k) = solidLaneTotal(sums.Y[a][k]);
      if (logDensityGradient)
        for (int k = 0; k < NC; ++k) Yrho[k] = solidLaneTotal(sums.Yrho[k]);
      div = solidLaneTotal(sums.div);
    } else {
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
          const typename CG::Basis phiAll = CG::basis(Vec<D>(-xij), invH);
          Columns phi;
          for (int k = 0; k < NC; ++k) phi[k] = phiAll[cols[k]];
          const double w = p.m[j] * gamma;
          const Columns wphi = w * phi;
          int q = 0;
          for (int r = 0; r < NC; ++r)
            for (int k = r; k < NC; ++k) Mpacked[q++] += wphi[r] * phi[k];
          Y.noalias() += dv * wphi.transpose();
          if (logDensityGradient) Yrho += (p.rho[j] - p.rho[i]) * wphi.transpose();
        } else {
          L += p.m[j] * dv * g.transpose();
          if (logDensityGradient) gradRhoPlain += (p.m[j] * (p.rho[j] - p.rho[i])) * g;
        }
        if (r2 <= Wh.cutoff2()) {
          const double F = Wh.gradFactorOfW(ctx.kernelValues[e]);
          div += volume[j] * F * dv.dot(xij);
          if (cont && !corrected) drho -= p.m[j] * F * dv.dot(xij);
        }
      });
    }
    const double s = gradientScale(godunov, p.rho[i]);
    if (corrected) {
      typename CG::Moments M = CG::Moments::Zero();
      int q = 0;
      for (int r = 0; r < NC; ++r)
        for (int k = r; k < NC; ++k, ++q) M(cols[r], cols[k]) = M(cols[k], cols[r]) = Mpacked[q];
      GradientCorrection used = in.correction;
      const typename CG::Weights Q = CG::weights(M, in.correction, p.P[i], s, h, &used);
      if (used != CG::intendedOrder(in.correction, p.P[i]) && (!ctx.countedRows || ctx.countedRows[i])) ++orderDrops;
      correctionQ[i] = Q;
      Factor Qused;
      for (int k = 0; k < NC; ++k) Qused.col(k) = Q.col(cols[k]);
      p.gradVel[i] = s * (Y * Qused.transpose());
      if (cont) drho = -p.rho[i] * p.gradVel[i].trace();  // continuity with the corrected div v
      if (logDensityGradient) (*logDensityGradient)[i] = (s / p.rho[i]) * (Qused * Yrho.transpose());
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

}  // namespace

template <int D>
ForceStats computeSolidRates(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                             const std::vector<SolidPairCache>& cache,
                             std::vector<typename CorrectedGradient<D>::Weights>& correctionQ,
                             std::vector<Vec<D>>* logDensityGradient) {
  using CG = CorrectedGradient<D>;
  if (in.correction == GradientCorrection::Bilinear)
    return rateRows<D, CG::KB>(p, ctx, in, cache, correctionQ, logDensityGradient);
  return rateRows<D, CG::K>(p, ctx, in, cache, correctionQ, logDensityGradient);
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
