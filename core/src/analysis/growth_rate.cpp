// Growth-rate measurement on a perturbed lattice (see analysis/growth_rate.hpp).
#include "gsph/analysis/growth_rate.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <chrono>
#include <complex>
#include <limits>
#include <numbers>
#include <cmath>
#include <stop_token>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/schemes/pair_forces.hpp"

namespace gsph {

namespace {

// Lattice Fourier amplitudes |xi_k| of the displacement u_i = x_i - site_i (mean removed), by
// separable DFTs over the n^D sites: xi_k = (1/N) sum_i u_i exp(-i k.site_i), k = 2 pi m / n.
template <int D>
class ModeAmplitudes {
 public:
  ModeAmplitudes(const std::vector<Vec<D>>& site, int n) : n_(n), N_(site.size()), flat_(site.size()), tw_(n * n) {
    for (std::size_t i = 0; i < N_; ++i) {
      std::size_t f = 0;
      for (int a = D - 1; a >= 0; --a) f = f * n + static_cast<std::size_t>(std::floor(site[i][a]));
      flat_[i] = f;
    }
    for (int j = 0; j < n; ++j)
      for (int m = 0; m < n; ++m) tw_[j * n + m] = std::polar(1.0, -2.0 * std::numbers::pi * j * m / n);
  }
  std::size_t modes() const { return N_; }
  // |xi_k| for every k (flat index of m), k = 0 included (zero after the mean is removed).
  std::vector<double> operator()(const ParticleSet<D>& p, const std::vector<Vec<D>>& site, const Box<D>& box) const {
    std::vector<std::complex<double>> c(N_ * D), t(N_ * D);
    Vec<D> mean = Vec<D>::Zero();
    std::vector<Vec<D>> u(N_);
    for (std::size_t i = 0; i < N_; ++i) mean += (u[i] = box.minimumImage(p.x[i] - site[i]));
    mean /= static_cast<double>(N_);
    for (std::size_t i = 0; i < N_; ++i)
      for (int a = 0; a < D; ++a) c[flat_[i] * D + a] = u[i][a] - mean[a];
    std::size_t stride = 1;
    for (int ax = 0; ax < D; ++ax) {
      for (std::size_t q = 0; q < N_; ++q) {
        const std::size_t jq = (q / stride) % n_, base = q - jq * stride;
        for (int a = 0; a < D; ++a) {
          std::complex<double> s = 0;
          for (int j = 0; j < n_; ++j) s += c[(base + j * stride) * D + a] * tw_[j * n_ + jq];
          t[q * D + a] = s;
        }
      }
      std::swap(c, t);
      stride *= n_;
    }
    std::vector<double> amp(N_);
    for (std::size_t q = 0; q < N_; ++q) {
      double s = 0;
      for (int a = 0; a < D; ++a) s += std::norm(c[q * D + a]);
      amp[q] = std::sqrt(s) / static_cast<double>(N_);
    }
    return amp;
  }

 private:
  int n_;
  std::size_t N_;
  std::vector<std::size_t> flat_;
  std::vector<std::complex<double>> tw_;
};

template <int D>
double rmsDisplacement(const ParticleSet<D>& p, const std::vector<Vec<D>>& site, const Box<D>& box) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += box.minimumImage(p.x[i] - site[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(p.size()));
}

template <int D>
void runLattice(SimulationSetup<D> setup, const GrowthRunSpec& g, const StabilityMethod& m, GrowthMeasurement& out,
                std::vector<std::vector<double>>& modes) {
  // Sites (i + 1/2) Delta x of the scene (Delta x = 1).
  std::vector<Vec<D>> site(setup.particles.size());
  for (std::size_t i = 0; i < site.size(); ++i)
    for (int a = 0; a < D; ++a) site[i][a] = std::floor(setup.particles.x[i][a]) + 0.5;
  Simulation<D> sim(std::move(setup));
  out.interpolationUsed = m.method == Method::GodunovSPH
                              ? std::string(toString(resolveInterpolation(sim.setup().scheme, g.sign * 1.0)))
                              : "-";
  const Box<D>& box = sim.setup().box;
  const ModeAmplitudes<D> fourier(site, g.n);
  out.t.push_back(0);
  out.amplitude.push_back(rmsDisplacement<D>(sim.particles(), site, box));
  modes.push_back(fourier(sim.particles(), site, box));
  while (sim.time() < g.tMax - 1e-12) {
    sim.advance(g.tMax - sim.time());
    if (sim.firstNonFinite()) break;
    out.t.push_back(sim.time());
    out.amplitude.push_back(rmsDisplacement<D>(sim.particles(), site, box));
    modes.push_back(fourier(sim.particles(), site, box));
    if (out.amplitude.back() > g.saturation) break;
  }
}

}  // namespace

const StabilityMethod& checkGrowthRunSpec(const GrowthRunSpec& g) {
  const StabilityMethod& m = findStabilityMethod(g.method);
  if (g.sign != 1 && g.sign != -1) throw InvalidArgument("sign", "must be +1 or -1");
  return m;
}

GrowthMeasurement measureGrowth(const GrowthRunSpec& g, AnySetup lattice) {
  const auto t0 = std::chrono::steady_clock::now();
  const StabilityMethod& m = checkGrowthRunSpec(g);
  if (dimensionOf(lattice) != g.dimension) throw InvalidArgument("dimension", "the lattice is not of the spec's dimension");
  GrowthMeasurement out;
  out.spec = g;
  // Prediction: every branch, every k of the box (k_a = 2 pi j / n, j = 1..n/2 along the axes used).
  {
    DispersionSpec s;
    s.dimension = g.dimension;
    s.method = m.method;
    s.interpolation = m.interpolation;
    s.eta = g.eta;
    s.kappa = g.kappa;
    s.p0 = g.sign * g.p0;
    if (m.rule == StabilityMethod::Rule::Paper) s.autoRule = paperSignRule(g.dimension);
    if (m.rule == StabilityMethod::Rule::FromTable) s.autoRule = stableSignRule(g.dimension, g.eta, g.kappa).rule;
    const DispersionRelation rel(s);
    // Along the symmetry lines (the table's branches), k_a = 2 pi j / n.
    for (const Branch& b : dispersionBranches(g.dimension, true)) {
      for (double k : kGrid(b, g.n / 2)) {
        const double rate = std::sqrt(std::max(0.0, -rel.omega2(b, k)));
        if (rate > out.predictedLineRate) out.predictedLineRate = rate;
      }
    }
    // Every wave vector of the box, k = 2 pi m / n: eigenvalues lambda of the d x d dynamical
    // matrix, growth Re sqrt(-lambda). The cubic symmetry of the lattice leaves them unchanged
    // under permutations and sign changes of m, so 0 <= m_0 <= m_1 <= m_2 <= n/2 suffices.
    const int d = g.dimension, half = g.n / 2;
    std::array<int, 3> mm{0, 0, 0};
    auto next = [&]() {
      int a = d - 1;
      while (a >= 0 && mm[a] == half) --a;
      if (a < 0) return false;
      ++mm[a];
      for (int b = a + 1; b < d; ++b) mm[b] = mm[a];
      return true;
    };
    while (next()) {
      std::array<double, 3> kv{0, 0, 0};
      for (int a = 0; a < d; ++a) kv[a] = 2.0 * std::numbers::pi * mm[a] / g.n;
      const std::vector<double> M = rel.dynamicalMatrix(kv);
      Eigen::MatrixXd A(d, d);
      for (int a = 0; a < d; ++a)
        for (int b = 0; b < d; ++b) A(a, b) = M[a * d + b];
      const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
      for (int q = 0; q < d; ++q) {
        const double rate = std::sqrt(-lambda[q]).real();
        if (rate > out.predictedRate) {
          out.predictedRate = rate;
          out.predictedK = kv;
          out.predictedOmega2 = lambda[q].real();
        }
      }
    }
  }
  std::vector<std::vector<double>> modes;  // [sample][k]
  std::visit([&]<int D>(SimulationSetup<D>& s) { runLattice<D>(std::move(s), g, m, out, modes); }, lattice);
  out.tEnd = out.t.back();
  {
    const double A0 = out.amplitude.front();
    double Amax = A0;
    for (double a : out.amplitude) Amax = std::max(Amax, a);
    out.lnGrowthRms = std::log(Amax / A0);
  }
  // Growth of every lattice mode: ln(max_t |xi_k| / |xi_k(0)|); the largest is lnGrowth.
  const std::size_t nk = modes.front().size();
  std::size_t kStar = 0;
  double bestFinal = -std::numeric_limits<double>::infinity();
  out.lnGrowth = 0;
  for (std::size_t q = 1; q < nk; ++q) {
    const double a0 = modes.front()[q];
    if (!(a0 > 0)) continue;
    double amax = a0;
    for (const auto& row : modes) amax = std::max(amax, row[q]);
    out.lnGrowth = std::max(out.lnGrowth, std::log(amax / a0));
    const double fin = std::log(modes.back()[q] / a0);
    if (fin > bestFinal) bestFinal = fin, kStar = q;
  }
  // Rate of the dominant mode: least-squares slope of ln |xi_k*| over its last 5 e-folds,
  // from no earlier than e^2.5 its initial amplitude (its unstable component dominates there).
  {
    const double la0 = std::log(modes.front()[kStar]), laEnd = std::log(modes.back()[kStar]);
    const double lo = std::max(la0 + 2.5, laEnd - 5.0);
    double st = 0, sa = 0, stt = 0, sta = 0;
    int cnt = 0;
    for (std::size_t i = 0; i < out.t.size(); ++i) {
      const double la = std::log(modes[i][kStar]);
      if (la < lo) continue;
      if (cnt == 0) out.fitStart = out.t[i];
      out.fitEnd = out.t[i];
      st += out.t[i], sa += la, stt += out.t[i] * out.t[i], sta += out.t[i] * la;
      ++cnt;
    }
    out.growing = cnt >= 5 && out.fitEnd > out.fitStart;
    if (out.growing) out.measuredRate = (cnt * sta - st * sa) / (cnt * stt - st * st);
    out.dominantMode = static_cast<long>(kStar);
  }
  if (out.predictedRate > kWeakGrowthRate) {
    out.pass = out.growing && std::abs(out.measuredRate / out.predictedRate - 1.0) <= 0.1;
    out.criterion = "measured rate within 10% of the predicted rate";
  } else {
    out.pass = out.lnGrowth <= out.predictedRate * out.tEnd + std::log(kAmplitudeAllowance);
    out.criterion = "max over modes of ln(max_t |xi_k| / |xi_k(0)|) <= predicted rate * t + ln 1.5";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gsph
