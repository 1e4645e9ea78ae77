// Solid force pass (see passes/solid_forces.hpp). With the correction, the adjoint of the rates'
// gradient (same weights Q_i), so that the stress power sum_i V_i sigma_i : L_i is exactly minus
// the kinetic-energy rate and momentum is conserved pair by pair:
//   a_i = sum_j m_j (sigmaHat_i u_ij - sigmaHat_j u_ji + M'_ij g_ij),
// with the pair's stress factor M_ij = sigmaHat_i + sigmaHat_j + M'_ij (sigmaHat = sigma for
// Godunov, sigma / rho^2 for standard SPH; M' = 2 (Pbar - P*) I, artificial stress, viscosity).
// M' keeps the plain weight g_ij, parallel to x_ij, so the Riemann solver's term stays
// dissipative; with the corrected weights its power is an indefinite form of the relative
// velocity and the plate grew unstable at order 2 (cubic where P < 0).
// Without correction u_ji = -u_ij = -g_ij and this is the plain a_i = sum_j m_j M_ij g_ij.
#include <omp.h>

#include <algorithm>
#include <array>
#include <limits>

#include "gsph/elastic/stress.hpp"
#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/solid_forces.hpp"
#include "gsph/simd/solid_acceleration_lanes.hpp"
#include "solid_pair_term.hpp"

namespace gsph {

namespace {

template <int D, int NC>
ForceStats accelerationRows(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                            const std::vector<SolidPairCache>& cache,
                            const std::vector<typename CorrectedGradient<D>::Weights>& correctionQ) {
  using CG = CorrectedGradient<D>;
  using Columns = Eigen::Matrix<double, NC, 1>;
  using Factor = Eigen::Matrix<double, D, NC>;
  constexpr std::array<int, NC> cols = usedCorrectionColumns<D, NC>();
  const PairKernels<D> pairKernels(ctx.kernel.h, ctx.kernel.kappa);
  const bool godunov = ctx.godunov();
  const std::size_t N = p.size();
  const bool corrected = isCorrected(in.correction);
  const double rc2 = ctx.cutoff * ctx.cutoff, invH = 1.0 / ctx.kernel.h;
  std::vector<Mat<D>> sigmaHat;
  // Godunov with the correction, reassociated per particle (docs/equations.md §5):
  //   sum_j m_j sigma_i u_ij = A_i b_i,  A_i = sigma_i Q_i,  b_i = sum_j m_j gamma_ij phi_ij;
  //   sigma_j u_ji = gamma_ij B_j phi_ij,  B_j = sigma_j Q_j S  (phi_ji = S phi_ij, S flips the
  //   linear part), on the columns `cols` that Q uses.
  std::vector<Factor> ownFactor, neighbourFactor;
  if (corrected) {
    sigmaHat.resize(N);
    for (std::size_t i = 0; i < N; ++i) {
      sigmaHat[i] = totalStress<D>(p.P[i], p.S[i]);
      if (!godunov) sigmaHat[i] /= p.rho[i] * p.rho[i];
    }
    if (godunov) {
      ownFactor.resize(N);
      neighbourFactor.resize(N);
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < N; ++i) {
        Factor Qc;
        for (int c = 0; c < NC; ++c) Qc.col(c) = correctionQ[i].col(cols[c]);
        ownFactor[i].noalias() = sigmaHat[i] * Qc;
        neighbourFactor[i] = ownFactor[i];
        neighbourFactor[i].template leftCols<D>() = -neighbourFactor[i].template leftCols<D>();
      }
    }
  }
  const double shearDamping = godunov ? ctx.scheme.shearDamping : 0.0;
  ClampGhostField<D>& ghosts = in.ghosts;
  const bool withGhosts = !ghosts.empty();
  std::vector<Vec<D>>& viewAcc = ghosts.viewAccelerations();
  viewAcc.assign(ghosts.size(), Vec<D>::Zero());
  double minDist2 = std::numeric_limits<double>::infinity();
  std::uint64_t pairs = 0;
  // Godunov with the correction in 2-D and 3-D: the pair sums in lanes, one batch per thread.
  const bool lanes = godunov && corrected && solidRateLanesCover(D);
  std::vector<SolidAccelerationBatch> batches(lanes ? omp_get_max_threads() : 0);
  std::vector<SolidAccelerationLaneSums> laneSums(batches.size());
  // Rows in chunks handed out as threads free up: clamped rows (fixed-fixed pairs skipped) cost
  // less, and lie together. Each row's sums are its own, so the results do not depend on it.
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : pairs) reduction(min : minDist2)
  for (std::size_t i = 0; i < N; ++i) {
    if (!rowNeeded(ctx.rows, i)) continue;  // a distributed run's halo row
    Vec<D> acc = Vec<D>::Zero(), rowViewAcc = Vec<D>::Zero();
    Vec<D> neighbourSum = Vec<D>::Zero(), pressureSum = Vec<D>::Zero();  // sum m gamma B_j phi; sum m (P_i+P_j-2P*) F x
    Columns ownSum = Columns::Zero();                                     // b_i
    double dmin2 = std::numeric_limits<double>::infinity();
    const bool fixedRow = p.isFixed(i);
    const std::int32_t ghostRow = withGhosts ? ghosts.slot(i) : -1;  // a ghost's free neighbours j see its view
    if (lanes) {
      SolidAccelerationBatch& B = batches[omp_get_thread_num()];
      SolidAccelerationLaneSums& sums = laneSums[omp_get_thread_num()];
      clearSolidAccelerationSums(sums, D, NC);
      SolidAccelerationRow row;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) row.gradVel[a * D + b] = p.gradVel[i](a, b);
      row.rho = p.rho[i], row.pressure = p.P[i], row.invH = invH;
      row.shearModulus = in.shearModulus, row.shearDamping = shearDamping;
      forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, rc2, [&](std::size_t e, std::uint32_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
        ++pairs;
        dmin2 = std::min(dmin2, r2);
        if (fixedRow && p.isFixed(j)) return;  // moves nothing
        const std::size_t k = B.size++;
        for (int a = 0; a < D; ++a) B.x[a][k] = xij[a];
        if (shearDamping > 0.0) {  // the damping's inputs only
          const Vec<D> dv = p.v[j] - p.v[i];
          for (int a = 0; a < D; ++a) B.dv[a][k] = dv[a];
          for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) B.gradVel[a * D + b][k] = p.gradVel[j](a, b);
          B.r2[k] = r2, B.rho[k] = p.rho[j];
        }
        const double* factor = neighbourFactor[j].data();
        for (int q = 0; q < D * NC; ++q) B.factor[q][k] = factor[q];
        const GodunovSolidScalars& s = cache[e].scalars;
        B.mass[k] = p.m[j], B.pressure[k] = p.P[j];
        B.Pstar[k] = s.Pstar, B.gradientFactor[k] = s.gradientFactor;
        if (B.size == kSolidAccelerationBatch) accumulateSolidAccelerationBatch(B, D, NC, row, sums);
      });
      accumulateSolidAccelerationBatch(B, D, NC, row, sums);
      for (int c = 0; c < NC; ++c) ownSum[c] = solidLaneTotal(sums.own[c]);
      for (int a = 0; a < D; ++a) {
        neighbourSum[a] = solidLaneTotal(sums.neighbour[a]);
        pressureSum[a] = solidLaneTotal(sums.pressure[a]);
        acc[a] = solidLaneTotal(sums.damping[a]);
      }
    } else {
      forEachPairOf<D>(i, ctx.neighbors, ctx.box, p, rc2, [&](std::size_t e, std::uint32_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
        ++pairs;
        dmin2 = std::min(dmin2, r2);
        if (fixedRow && p.isFixed(j)) return;  // moves nothing
        if (godunov) {
          const GodunovSolidScalars& s = cache[e].scalars;
          if (shearDamping > 0.0)
            acc += p.m[j] * shearDampingAcceleration<D>(p.v[i], p.v[j], p.gradVel[i], p.gradVel[j], xij,
                                                        s.gradientFactor, 0.5 * (p.rho[i] + p.rho[j]), in.shearModulus,
                                                        shearDamping);
          if (!corrected) {
            acc += p.m[j] * godunovSolidPairTerm<D>(s, p.S[i], p.S[j], xij).acceleration;
            return;
          }
          // gamma_ij = -V2 F. The S parts of 2 sigma* and sigmaHat_i + sigmaHat_j cancel, so
          // M'_ij = (P_i + P_j - 2 P*) I exactly.
          const Columns phiUsed = usedBasis<D, NC>(xij, invH);
          const double mGamma = -p.m[j] * s.gradientFactor;
          ownSum += mGamma * phiUsed;
          neighbourSum.noalias() += mGamma * (neighbourFactor[j] * phiUsed);
          pressureSum += (p.m[j] * ((p.P[i] + p.P[j] - 2.0 * s.Pstar) * s.gradientFactor)) * xij;
          return;
        }
        const SolidPairTerm<D> t = solidPairTermFrom<D>(p, ctx, in, pairKernels, i, j, xij);
        if (corrected) {
          const double gamma = r2 > 0 ? -t.gradientWeight.dot(xij) / r2 : 0.0;
          const Vec<D> uij = gamma * (correctionQ[i] * CG::basis(Vec<D>(-xij), invH));
          const Vec<D> uji = gamma * (correctionQ[j] * CG::basis(xij, invH));
          const Mat<D> remainder = t.stressFactor - sigmaHat[i] - sigmaHat[j];
          acc += p.m[j] * (sigmaHat[i] * uij - sigmaHat[j] * uji + remainder * t.gradientWeight);
          if (ghostRow >= 0) rowViewAcc -= p.m[j] * (sigmaHat[j] * uji);
        } else {
          acc += p.m[j] * t.acceleration;
        }
      });
    }
    if (godunov && corrected) {
      acc += ownFactor[i] * ownSum - neighbourSum + pressureSum;
      rowViewAcc = -neighbourSum;
    }
    p.a[i] = acc;
    if (ghostRow >= 0) viewAcc[ghostRow] = rowViewAcc;
    minDist2 = std::min(minDist2, dmin2);
  }
  ghosts.applyViewForces(p);
  ForceStats st;
  st.pairEvaluations = pairs;
  st.minPairDistance = N ? std::sqrt(minDist2) : 0.0;
  return st;
}

}  // namespace

template <int D>
ForceStats computeSolidAccelerations(ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                                     const std::vector<SolidPairCache>& cache,
                                     const std::vector<typename CorrectedGradient<D>::Weights>& correctionQ) {
  using CG = CorrectedGradient<D>;
  if (in.correction == GradientCorrection::Bilinear) return accelerationRows<D, CG::KB>(p, ctx, in, cache, correctionQ);
  return accelerationRows<D, CG::K>(p, ctx, in, cache, correctionQ);
}

#define GSPH_INSTANTIATE(D)                                                                                      \
  template ForceStats computeSolidAccelerations<D>(ParticleSet<D>&, const PassContext<D>&,                      \
                                                   const SolidPassInputs<D>&, const std::vector<SolidPairCache>&, \
                                                   const std::vector<typename CorrectedGradient<D>::Weights>&);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
