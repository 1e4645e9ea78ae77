// Dispersion relation by linearisation of the engine's forces and by lattice sums
// (see analysis/dispersion.hpp; docs/equations.md §6).
#include "gsph/analysis/dispersion.hpp"

#include <cmath>
#include <numbers>
#include <numeric>

#include "gsph/errors.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/parameters.hpp"
#include "gsph/schemes/force_evaluator.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph {

namespace {

std::string latticeName(const std::array<int, 3>& v, int d) {
  std::string s = "[";
  for (int a = 0; a < d; ++a) {
    if (v[a] < 0) s += '-';  // (not "-" + to_string: a false -Wrestrict of GCC 12 at -O3)
    s += std::to_string(v[a] < 0 ? -v[a] : v[a]);
  }
  return s + "]";
}

Branch makeBranch(const std::string& prefix, std::array<int, 3> dir, std::array<int, 3> pol, int d) {
  return {prefix + latticeName(dir, d), dir, pol, prefix == "L"};
}

template <int D>
Vec<D> unit(const std::array<int, 3>& v) {
  Vec<D> u;
  for (int a = 0; a < D; ++a) u[a] = v[a];
  return u / u.norm();
}

// Smallest slab length L >= nMin along one axis holding a whole number of periods of cos(k_a x)
// for every k_a of the set.
int commensurateCells(const std::vector<double>& kas, int nMin) {
  for (int n = nMin; n <= DispersionLimits::maxAxisCells; ++n) {
    bool all = true;
    for (double ka : kas) {
      const double c = n * std::abs(ka) / (2.0 * std::numbers::pi);  // periods in n cells
      all = all && std::abs(c - std::round(c)) < 1e-9 * std::max(1.0, c);
    }
    if (all) return n;
  }
  std::string list;
  for (double ka : kas) list += (list.empty() ? "" : ", ") + std::to_string(ka);
  throw InvalidArgument("k", "k_a Delta x = " + list + " needs a periodic slab longer than " +
                                 std::to_string(DispersionLimits::maxAxisCells) +
                                 " cells; use k_a = 2 pi p / (q Delta x) with small q, e.g. the default grid pi j / (M Delta x)");
}
int commensurateCells(double ka, int nMin) { return commensurateCells(std::vector<double>{ka}, nMin); }

// -delta a / epsilon for the mode delta x_j = epsilon e cos(k.x_j) (target at the origin), from
// the engine's accelerations on a periodic slab of the given cells.
template <int D>
Vec<D> responseNumeric(const DispersionRelation& rel, const Vec<D>& kv, const Vec<D>& e, const std::array<int, 3>& cells) {
  const DispersionSpec& s = rel.spec();
  Box<D> box;
  std::size_t N = 1;
  for (int a = 0; a < D; ++a) {
    box.lower[a] = -0.5;
    box.length[a] = cells[a];
    box.periodic[a] = true;
    N *= static_cast<std::size_t>(cells[a]);
  }
  ParticleSet<D> p;
  std::vector<Vec<D>> site(N);
  p.v.assign(N, Vec<D>::Zero());
  p.m.assign(N, 1.0);
  std::vector<double> c(N);
  for (std::size_t q = 0; q < N; ++q) {
    std::size_t r = q;
    for (int a = 0; a < D; ++a) {
      site[q][a] = static_cast<double>(r % cells[a]);
      r /= cells[a];
    }
    c[q] = std::cos(kv.dot(site[q]));  // site 0 (the target) sits at the origin
  }
  const ForceEvaluator<D> f(box, {s.eta, rel.effectiveKappa()}, {1.0, rel.rho0Eos()}, dispersionScheme(s));
  const std::uint32_t target = 0;
  // Central difference in the amplitude, D(eps) = (a(eps) - a(-eps)) / (2 eps) = a' + c eps^2 + ...,
  // Richardson-extrapolated from eps and 2 eps: (4 D(eps) - D(2 eps)) / 3 = a' + O(eps^4).
  auto central = [&](double eps) {
    Vec<D> ea[2];
    for (int side = 0; side < 2; ++side) {
      const double amp = side == 0 ? eps : -eps;
      p.x.resize(N);
      for (std::size_t q = 0; q < N; ++q) p.x[q] = site[q] + (amp * c[q]) * e;
      f.evaluateTargets(p, std::span<const std::uint32_t>(&target, 1));
      ea[side] = p.a[0];
    }
    return Vec<D>((ea[0] - ea[1]) / (2.0 * eps));
  };
  const double eps = s.amplitude;
  if (!s.richardson) return -central(eps);
  return -(4.0 * central(eps) - central(2.0 * eps)) / 3.0;
}

template <int D>
double omega2Numeric(const DispersionRelation& rel, const Branch& b, double k) {
  const Vec<D> e = unit<D>(b.polarisation);
  return e.dot(responseNumeric<D>(rel, k * unit<D>(b.direction), e, rel.slabCells(b, k)));  // omega^2 = -e.delta a / eps
}

template <int D>
std::vector<double> matrixNumeric(const DispersionRelation& rel, const std::array<double, 3>& k, const std::array<int, 3>& cells) {
  Vec<D> kv;
  for (int a = 0; a < D; ++a) kv[a] = k[a];
  std::vector<double> M(D * D);
  for (int b = 0; b < D; ++b) {
    const Vec<D> col = responseNumeric<D>(rel, kv, Vec<D>::Unit(b), cells);
    for (int a = 0; a < D; ++a) M[a * D + b] = col[a];
  }
  return M;
}

// Lattice sums over n != 0 with |n| <= radius (the truncated kernels of both paths).
template <int D, class F>
void forLattice(double radius, F&& f) {
  const int n = static_cast<int>(std::ceil(radius)) + 1;
  const int ny = D >= 2 ? n : 0, nz = D >= 3 ? n : 0;
  for (int a = -n; a <= n; ++a)
    for (int bb = -ny; bb <= ny; ++bb)
      for (int cc = -nz; cc <= nz; ++cc) {
        if (a == 0 && bb == 0 && cc == 0) continue;
        Vec<D> r;
        r[0] = a;
        if constexpr (D >= 2) r[1] = bb;
        if constexpr (D >= 3) r[2] = cc;
        if (r.squaredNorm() <= radius * radius) f(r);
      }
}

template <int D>
double latticeRho(double eta, double kappa) {
  const GaussianKernel<D> W(eta, kappa);
  double rho = W.W0();
  forLattice<D>(kappa * eta, [&](const Vec<D>& n) { rho += W.W(n); });
  return rho;
}

// Closed forms: linearising rho_j = sum_l W(x_jl) for delta x = eps e cos(k.x) gives
// delta rho_j = -eps sin(k.x_j) e.T(h), T(h) = sum_n sin(k.n) grad W(n, h); the pair terms give
// the stiffness H_k(h) = sum_n (1 - cos k.n) grad grad W(n, h). With V = 1/rho_bar, Cs = 1:
//   standard SPH (§7): omega^2 = (1/rho^2 - 2 P0/rho^3) (e.T(h))^2 + 2 (P0/rho^2) e.H_k(h).e
//   Godunov, linear (§3, seed eq. 5, 10): delta(P* V2) = (delta rho_i + delta rho_j) V^2 (1/2 - P0/rho),
//     omega^2 = 2 V^2 (1/2 - P0/rho) (e.T(h)) (e.T(sqrt2 h)) + 2 P0 V^2 e.H_k(sqrt2 h).e
template <int D>
double omega2Lattice(const DispersionRelation& rel, const Branch& b, double k) {
  const DispersionSpec& s = rel.spec();
  const double kap = rel.effectiveKappa(), h = s.eta;
  const Vec<D> kv = k * unit<D>(b.direction), e = unit<D>(b.polarisation);
  auto sums = [&](double hh, double& eT, double& eHe) {
    const GaussianKernel<D> W(hh, kap);
    eT = 0;
    eHe = 0;
    forLattice<D>(kap * hh, [&](const Vec<D>& n) {
      const double kn = kv.dot(n);
      eT += std::sin(kn) * e.dot(W.gradW(n));
      eHe += (1.0 - std::cos(kn)) * e.dot(W.hessW(n) * e);
    });
  };
  // Background from the lattice sum itself (independent of the engine density code).
  const double rho = latticeRho<D>(h, kap), P0 = s.p0 * rho;
  double T1, H1;
  sums(h, T1, H1);
  if (s.method == Method::StandardSPH) return (1.0 / (rho * rho) - 2.0 * P0 / (rho * rho * rho)) * T1 * T1 + 2.0 * P0 / (rho * rho) * H1;
  double T2, H2;
  sums(std::sqrt(2.0) * h, T2, H2);
  const double V2 = 1.0 / (rho * rho);
  return 2.0 * V2 * (0.5 - P0 / rho) * T1 * T2 + 2.0 * P0 * V2 * H2;
}

template <int D>
double engineLatticeRho(const DispersionRelation& rel) {
  // The engine's own density at a site of the unperturbed lattice.
  const int n = static_cast<int>(std::ceil(2.0 * rel.cutoff())) + 1;
  Box<D> box;
  std::size_t N = 1;
  for (int a = 0; a < D; ++a) {
    box.lower[a] = -0.5;
    box.length[a] = n;
    box.periodic[a] = true;
    N *= n;
  }
  ParticleSet<D> p;
  p.v.assign(N, Vec<D>::Zero());
  p.m.assign(N, 1.0);
  p.x.resize(N);
  for (std::size_t q = 0; q < N; ++q) {
    std::size_t r = q;
    for (int a = 0; a < D; ++a) {
      p.x[q][a] = static_cast<double>(r % n);
      r /= n;
    }
  }
  const ForceEvaluator<D> f(box, {rel.spec().eta, rel.effectiveKappa()}, {1.0, 1.0}, dispersionScheme(rel.spec()));
  const std::uint32_t target = 0;
  f.evaluateTargets(p, std::span<const std::uint32_t>(&target, 1));
  return p.rho[0];
}

}  // namespace

std::vector<Branch> dispersionBranches(int d, bool all) {
  std::vector<Branch> out;
  if (d == 1) return {makeBranch("L", {1, 0, 0}, {1, 0, 0}, 1)};
  if (d == 2) {
    out.push_back(makeBranch("L", {1, 0, 0}, {1, 0, 0}, 2));
    if (!all) return out;
    out.push_back(makeBranch("T", {1, 0, 0}, {0, 1, 0}, 2));
    out.push_back(makeBranch("L", {1, 1, 0}, {1, 1, 0}, 2));
    out.push_back(makeBranch("T", {1, 1, 0}, {1, -1, 0}, 2));
    return out;
  }
  if (d != 3) throw InvalidArgument("dimension", "must be 1, 2 or 3, got " + std::to_string(d));
  out.push_back(makeBranch("L", {1, 0, 0}, {1, 0, 0}, 3));
  if (!all) return out;
  out.push_back(makeBranch("T", {1, 0, 0}, {0, 1, 0}, 3));
  out.push_back(makeBranch("L", {1, 1, 0}, {1, 1, 0}, 3));
  out.push_back(makeBranch("T1", {1, 1, 0}, {1, -1, 0}, 3));
  out.push_back(makeBranch("T2", {1, 1, 0}, {0, 0, 1}, 3));
  out.push_back(makeBranch("L", {1, 1, 1}, {1, 1, 1}, 3));
  out.push_back(makeBranch("T", {1, 1, 1}, {1, -1, 0}, 3));
  return out;
}

const Branch& findBranch(int dimension, const std::string& name) {
  static const std::array<std::vector<Branch>, 3> all = {dispersionBranches(1, true), dispersionBranches(2, true),
                                                         dispersionBranches(3, true)};
  if (dimension < 1 || dimension > 3) throw InvalidArgument("dimension", "must be 1, 2 or 3");
  std::string allowed;
  for (const Branch& b : all[dimension - 1]) {
    if (b.name == name) return b;
    allowed += (allowed.empty() ? "" : ", ") + b.name;
  }
  throw InvalidArgument("branch", "unknown branch '" + name + "' in " + std::to_string(dimension) + "-D; allowed: " + allowed);
}

double zoneBoundary(const Branch& b) {
  int nz = 0;
  for (int c : b.direction) nz += c != 0;
  return std::numbers::pi * std::sqrt(static_cast<double>(nz));
}

std::vector<double> kGrid(const Branch& b, int M) {
  if (M < 1 || M > DispersionLimits::maxAxisCells / 2)
    throw InvalidArgument("nk", "number of k values must be in [1, " + std::to_string(DispersionLimits::maxAxisCells / 2) + "]");
  std::vector<double> k(M);
  for (int j = 1; j <= M; ++j) k[j - 1] = zoneBoundary(b) * j / M;
  return k;
}

SchemeOptions dispersionScheme(const DispersionSpec& s) {
  SchemeOptions o;
  o.method = s.method;
  o.interpolation = interpolationRule(s.interpolation, s.autoRule);
  o.interfacePressure = s.interfacePressure;
  o.artificialViscosity = false;  // velocity terms do not enter omega^2 of a static displacement
  o.artificialStressEpsilon = s.artificialStressEpsilon;
  o.initialSpacing = 1.0;
  o.reconstruction = s.reconstruction;
  return o;
}

DispersionRelation::DispersionRelation(const DispersionSpec& spec) : spec_(spec) {
  if (spec.dimension < 1 || spec.dimension > 3)
    throw InvalidArgument("dimension", "must be 1, 2 or 3, got " + std::to_string(spec.dimension));
  checkRange("eta", spec.eta, DispersionLimits::etaMin, DispersionLimits::etaMax);
  checkRange("kappa", spec.kappa, DispersionLimits::kappaMin, DispersionLimits::kappaMax);
  checkRange("p0", spec.p0, DispersionLimits::p0Min, DispersionLimits::p0Max);
  checkRange("amplitude", spec.amplitude, DispersionLimits::amplitudeMin, DispersionLimits::amplitudeMax);
  switch (spec.dimension) {
    case 1: rhoBar_ = engineLatticeRho<1>(*this); break;
    case 2: rhoBar_ = engineLatticeRho<2>(*this); break;
    default: rhoBar_ = engineLatticeRho<3>(*this); break;
  }
}

double DispersionRelation::cutoff() const {
  return cutoffRadius(spec_.method, spec_.eta, effectiveKappa());
}

std::array<int, 3> DispersionRelation::slabCells(const Branch& b, double k) const {
  if (!(k > 0) || !std::isfinite(k) || k > zoneBoundary(b) * (1 + 1e-12))
    throw InvalidArgument("k", "must be in (0, " + std::to_string(zoneBoundary(b)) + "] / Delta x along " + b.name +
                                   ", got " + std::to_string(k));
  // Periodic axes must hold twice the cut-off (minimum image).
  const int nMin = static_cast<int>(std::ceil(2.0 * cutoff() + 1e-9));
  std::array<int, 3> cells{1, 1, 1};
  double norm = 0;
  for (int a = 0; a < spec_.dimension; ++a) norm += b.direction[a] * b.direction[a];
  norm = std::sqrt(norm);
  long total = 1;
  for (int a = 0; a < spec_.dimension; ++a) {
    cells[a] = commensurateCells(k * b.direction[a] / norm, nMin);
    total *= cells[a];
  }
  if (total > DispersionLimits::maxSlabParticles)
    throw InvalidArgument("k", "k = " + std::to_string(k) + " along " + b.name + " needs a slab of " + std::to_string(total) +
                                   " particles (limit " + std::to_string(DispersionLimits::maxSlabParticles) + ")");
  return cells;
}

std::array<int, 3> DispersionRelation::slabCells(const std::array<double, 3>& k) const {
  return slabCells(std::vector<std::array<double, 3>>{k});
}

std::array<int, 3> DispersionRelation::slabCells(const std::vector<std::array<double, 3>>& ks) const {
  const int nMin = static_cast<int>(std::ceil(2.0 * cutoff() + 1e-9));
  std::array<int, 3> cells{1, 1, 1};
  long total = 1;
  for (int a = 0; a < spec_.dimension; ++a) {
    std::vector<double> kas;
    for (const std::array<double, 3>& k : ks) kas.push_back(k[a]);
    cells[a] = commensurateCells(kas, nMin);
    total *= cells[a];
  }
  if (total > DispersionLimits::maxSlabParticles)
    throw InvalidArgument("k", "the wave vectors need a slab of " + std::to_string(total) + " particles (limit " +
                                   std::to_string(DispersionLimits::maxSlabParticles) + ")");
  return cells;
}

std::vector<double> DispersionRelation::dynamicalMatrix(const std::array<double, 3>& k) const {
  const std::array<int, 3> cells = slabCells(k);
  switch (spec_.dimension) {
    case 1: return matrixNumeric<1>(*this, k, cells);
    case 2: return matrixNumeric<2>(*this, k, cells);
    default: return matrixNumeric<3>(*this, k, cells);
  }
}

double DispersionRelation::omega2(const Branch& b, double k) const {
  switch (spec_.dimension) {
    case 1: return omega2Numeric<1>(*this, b, k);
    case 2: return omega2Numeric<2>(*this, b, k);
    default: return omega2Numeric<3>(*this, b, k);
  }
}

bool DispersionRelation::hasClosedForm() const {
  if (spec_.method == Method::StandardSPH) return true;
  if (spec_.method != Method::GodunovSPH) return false;
  SchemeOptions o = dispersionScheme(spec_);
  return resolveInterpolation(o, P0()) == Interpolation::Linear;
}

double DispersionRelation::omega2ClosedForm(const Branch& b, double k) const {
  if (!hasClosedForm())
    throw InvalidArgument("method", "closed-form lattice sums exist for standard SPH and linear Godunov SPH only");
  slabCells(b, k);  // same k range check as the numerical path
  switch (spec_.dimension) {
    case 1: return omega2Lattice<1>(*this, b, k);
    case 2: return omega2Lattice<2>(*this, b, k);
    default: return omega2Lattice<3>(*this, b, k);
  }
}

}  // namespace gsph
