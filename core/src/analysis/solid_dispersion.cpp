// Bloch matrix J(k) of the solid scheme by central differences of the engine's own solid passes
// (see analysis/solid_dispersion.hpp; docs/equations.md §5, §6; docs/stability.md, "Solids").
#include "gsph/analysis/solid_dispersion.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include <omp.h>

#include "gsph/analysis/dispersion.hpp"
#include "gsph/errors.hpp"
#include "gsph/parameters.hpp"
#include "gsph/schemes/force_evaluator.hpp"

namespace gsph {

namespace {

// Orthonormal (Frobenius) basis of the stored deviatoric stress: 1-D S_xx; 2-D (plane strain, S_zz
// implied) S_xx, S_yy, S_xy; 3-D the five traceless symmetric tensors.
template <int D>
std::vector<Mat<D>> stressBasis() {
  std::vector<Mat<D>> b;
  auto sym = [](int a, int c) {
    Mat<D> m = Mat<D>::Zero();
    m(a, c) = m(c, a) = 1.0 / std::sqrt(2.0);
    return m;
  };
  if constexpr (D == 1) {
    b.push_back(Mat<D>::Identity());
  } else if constexpr (D == 2) {
    Mat<D> xx = Mat<D>::Zero(), yy = Mat<D>::Zero();
    xx(0, 0) = 1;
    yy(1, 1) = 1;
    b = {xx, yy, sym(0, 1)};
  } else {
    Mat<D> d1 = Mat<D>::Zero(), d2 = Mat<D>::Zero();
    d1(0, 0) = 1 / std::sqrt(2.0), d1(1, 1) = -1 / std::sqrt(2.0);
    d2(0, 0) = d2(1, 1) = 1 / std::sqrt(6.0), d2(2, 2) = -2 / std::sqrt(6.0);
    b = {d1, d2, sym(0, 1), sym(0, 2), sym(1, 2)};
  }
  return b;
}

// Uniaxial deviatoric pre-stress along x: S0_xx = s0, the other diagonal entries sharing -s0.
template <int D>
Mat<D> uniaxialDeviator(double s0) {
  Mat<D> S = Mat<D>::Zero();
  S(0, 0) = s0;
  for (int a = 1; a < D; ++a) S(a, a) = -s0 / (D - 1);
  return S;
}

// J(k) for every k of `ks` (each commensurate with the periodic slab `cells`) from the impulse
// response of the slab: particle 0's state component col is moved by +-eps and every particle's
// rates are differenced. The linearised rates are invariant under lattice translations, so the
// response R(q) of particle q to particle 0 is the coupling of any pair at separation x_q, and a
// Bloch mode y_j = Y exp(i k.x_j) has rates (sum_q R(q) exp(-i k.x_q)) Y exp(i k.x_j): one set of
// 2n evaluations serves every k commensurate with the slab (images of particle 0 add terms with
// exp(-i k.L) = 1).
template <int D>
std::vector<Eigen::MatrixXcd> blochNumeric(const SolidDispersionSpec& s, double rhoBar, double kappa,
                                           const std::vector<std::array<double, 3>>& ks,
                                           const std::array<int, 3>& cells) {
  Box<D> box;
  std::size_t N = 1;
  for (int a = 0; a < D; ++a) {
    box.lower[a] = -0.5;
    box.length[a] = cells[a];
    box.periodic[a] = true;
    N *= static_cast<std::size_t>(cells[a]);
  }
  std::vector<Vec<D>> site(N);
  for (std::size_t q = 0; q < N; ++q) {
    std::size_t r = q;
    for (int a = 0; a < D; ++a) {
      site[q][a] = static_cast<double>(r % cells[a]);
      r /= cells[a];
    }
  }
  SchemeOptions o;
  o.method = Method::GodunovSPH;
  o.interpolation = interpolationRule(s.interpolation, s.autoRule);
  o.interfacePressure = s.interfacePressure;
  o.reconstruction = s.reconstruction;
  o.shearDamping = s.shearDamping;
  o.initialSpacing = 1.0;
  const std::vector<Mat<D>> basis = stressBasis<D>();
  const int nS = static_cast<int>(basis.size()), n = 2 * D + nS + 1;
  const Mat<D> S0 = uniaxialDeviator<D>(s.s0 * rhoBar);
  const double eps = s.amplitude;
  // d(rates of every particle) / d(component col of particle 0), by central differences; the
  // columns are independent (one evaluator each) and run on the caller's threads, each column's
  // passes on one thread, so the result does not depend on the thread count.
  std::vector<Eigen::MatrixXd> response(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic, 1)
  for (int col = 0; col < n; ++col) {
    omp_set_num_threads(1);  // this column's task only: its passes' loops stay serial
    // The material of (5.1)-(5.2) in these units: Cs = 1, rho0_eos = rho_bar (1 - p0), mu absolute.
    ForceEvaluator<D> f(box, {s.eta, kappa}, {1.0, rhoBar * (1.0 - s.p0)}, o, s.mu * rhoBar, s.gradientCorrection);
    ParticleSet<D> p;
    p.m.assign(N, 1.0);
    auto rates = [&](double d) {
      p.x = site;
      p.v.assign(N, Vec<D>::Zero());
      p.S.assign(N, S0);
      p.rhoEvolved.assign(N, rhoBar);
      if (col < D) p.x[0][col] += d;
      else if (col < 2 * D) p.v[0][col - D] = d;
      else if (col < 2 * D + nS) p.S[0] += d * basis[col - 2 * D];
      else p.rhoEvolved[0] += d;
      f.evaluate(p);
      Eigen::MatrixXd r(n, N);
      for (std::size_t q = 0; q < N; ++q) {
        for (int a = 0; a < D; ++a) r(a, q) = p.v[q][a], r(D + a, q) = p.a[q][a];
        for (int b = 0; b < nS; ++b) r(2 * D + b, q) = (p.dSdt[q].array() * basis[b].array()).sum();
        r(n - 1, q) = p.drhodt[q];
      }
      return r;
    };
    response[static_cast<std::size_t>(col)] = (rates(eps) - rates(-eps)) / (2.0 * eps);
  }
  // exp(-i k.x_q) for each k and particle.
  std::vector<Eigen::VectorXcd> phase(ks.size(), Eigen::VectorXcd(static_cast<Eigen::Index>(N)));
  for (std::size_t w = 0; w < ks.size(); ++w)
    for (std::size_t q = 0; q < N; ++q) {
      double kx = 0;
      for (int a = 0; a < D; ++a) kx += ks[w][a] * site[q][a];
      phase[w][static_cast<Eigen::Index>(q)] = {std::cos(kx), -std::sin(kx)};
    }
  std::vector<Eigen::MatrixXcd> J(ks.size(), Eigen::MatrixXcd(n, n));
  for (int col = 0; col < n; ++col)
    for (std::size_t w = 0; w < ks.size(); ++w)
      J[w].col(col) = response[static_cast<std::size_t>(col)].cast<std::complex<double>>() * phase[w];
  return J;
}

}  // namespace

std::array<double, 3> waveVector(const std::array<int, 3>& direction, double k) {
  const double norm = std::sqrt(static_cast<double>(direction[0] * direction[0] + direction[1] * direction[1] +
                                                    direction[2] * direction[2]));
  if (norm == 0) throw InvalidArgument("direction", "must not be zero");
  return {k * direction[0] / norm, k * direction[1] / norm, k * direction[2] / norm};
}

// The fluid analyser's relation for the same kernel: rho_bar and the commensurate slab.
static DispersionSpec fluidSpec(const SolidDispersionSpec& s) {
  DispersionSpec d;
  d.dimension = s.dimension;
  d.method = Method::GodunovSPH;
  d.interpolation = InterpolationChoice::Linear;
  d.eta = s.eta;
  d.kappa = s.kappa;
  d.p0 = 0.0;
  return d;
}

SolidDispersion::SolidDispersion(const SolidDispersionSpec& spec) : spec_(spec) {
  if (spec.dimension < 1 || spec.dimension > 3)
    throw InvalidArgument("dimension", "must be 1, 2 or 3, got " + std::to_string(spec.dimension));
  checkRange("mu", spec.mu, SolidDispersionLimits::muMin, SolidDispersionLimits::muMax);
  checkRange("p0", spec.p0, SolidDispersionLimits::p0Min, SolidDispersionLimits::p0Max);
  checkRange("s0", spec.s0, SolidDispersionLimits::s0Min, SolidDispersionLimits::s0Max);
  checkRange("shear_damping", spec.shearDamping, SolidDispersionLimits::shearDampingMin, SolidDispersionLimits::shearDampingMax);
  checkRange("amplitude", spec.amplitude, DispersionLimits::amplitudeMin, DispersionLimits::amplitudeMax);
  if (spec.shearDamping > 0 && !isCorrected(spec.gradientCorrection))
    throw InvalidArgument("shear_damping", "must be 0 with gradient_correction 0 (plain), as the scenes require");
  rhoBar_ = DispersionRelation(fluidSpec(spec)).rhoBar();  // checks eta and kappa
}

int SolidDispersion::stateSize() const {
  const int d = spec_.dimension;
  return 2 * d + (d == 1 ? 1 : d == 2 ? 3 : 5) + 1;
}

Eigen::MatrixXcd SolidDispersion::blochMatrix(const std::array<double, 3>& k) const { return blochMatrices({k}).front(); }

std::vector<Eigen::MatrixXcd> SolidDispersion::blochMatrices(const std::vector<std::array<double, 3>>& ks) const {
  if (ks.empty()) return {};
  const DispersionRelation rel(fluidSpec(spec_));
  const std::array<int, 3> cells = rel.slabCells(ks);
  const double kappa = rel.effectiveKappa();  // lattice shells on the cut-off count, as in the fluid analysis
  switch (spec_.dimension) {
    case 1: return blochNumeric<1>(spec_, rhoBar_, kappa, ks, cells);
    case 2: return blochNumeric<2>(spec_, rhoBar_, kappa, ks, cells);
    default: return blochNumeric<3>(spec_, rhoBar_, kappa, ks, cells);
  }
}

std::vector<SolidMode> solidModes(const Eigen::MatrixXcd& J, const std::array<double, 3>& k, int d) {
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(J);
  double kn = 0;
  for (int a = 0; a < d; ++a) kn += k[a] * k[a];
  kn = std::sqrt(kn);
  std::vector<SolidMode> out;
  for (int m = 0; m < J.rows(); ++m) {
    const std::complex<double> lambda = es.eigenvalues()[m];
    const Eigen::VectorXcd w = es.eigenvectors().col(m);
    SolidMode mode;
    mode.growth = lambda.real();
    mode.frequency = std::abs(lambda.imag());
    mode.omega2 = (-lambda * lambda).real();
    const double disp = w.head(2 * d).squaredNorm(), total = w.squaredNorm();
    mode.displacementShare = total > 0 ? disp / total : 0;
    std::complex<double> kx = 0;
    double x2 = 0;
    for (int a = 0; a < d; ++a) kx += k[a] / kn * w[a], x2 += std::norm(w[a]);
    mode.longitudinal = x2 > 0 ? std::norm(kx) / x2 : 0;
    // (one character appended: a string literal assigned through ?: trips a false -Wrestrict of GCC 12)
    mode.kind.push_back(mode.displacementShare < 1e-3 ? 'S' : mode.longitudinal > 0.5 ? 'L' : 'T');
    out.push_back(mode);
  }
  std::sort(out.begin(), out.end(), [](const SolidMode& a, const SolidMode& b) { return a.growth > b.growth; });
  return out;
}

std::vector<SolidMode> SolidDispersion::modes(const Eigen::MatrixXcd& J, const std::array<double, 3>& k) const {
  return solidModes(J, k, spec_.dimension);
}

}  // namespace gsph
