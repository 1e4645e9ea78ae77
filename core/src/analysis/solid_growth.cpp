// Growth of a perturbed solid lattice run by the engine, against the solid Bloch matrix (see
// analysis/solid_growth.hpp; docs/stability.md, "Solids").
#include "gsph/analysis/solid_growth.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>

#include "gsph/analysis/growth_rate.hpp"
#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/parameters.hpp"
#include "gsph/simulation.hpp"

namespace gsph {

namespace {

// |xi_k| = |sum_j u_j exp(-i k.site_j)| / N of the displacement u for every k = 2 pi m / n, m != 0.
template <int D>
std::vector<double> modeAmplitudes(const ParticleSet<D>& p, const std::vector<Vec<D>>& site, const Box<D>& box,
                                   const std::vector<std::vector<std::complex<double>>>& phase) {
  std::vector<Vec<D>> u(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) u[i] = box.minimumImage(p.x[i] - site[i]);
  std::vector<double> amp(phase.size());
  for (std::size_t q = 0; q < phase.size(); ++q) {
    std::array<std::complex<double>, 3> xi{};
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int a = 0; a < D; ++a) xi[a] += u[i][a] * phase[q][i];
    double s = 0;
    for (int a = 0; a < D; ++a) s += std::norm(xi[a]);
    amp[q] = std::sqrt(s) / static_cast<double>(p.size());
  }
  return amp;
}

template <int D>
void runSolidLattice(const SolidGrowthSpec& g, double rhoBar, std::vector<double>& t, std::vector<std::vector<double>>& modes) {
  const SolidDispersionSpec& sc = g.scheme;
  SimulationSetup<D> s;
  s.kernel = {sc.eta, sc.kappa};
  std::size_t N = 1;
  for (int a = 0; a < D; ++a) {
    s.box.lower[a] = 0;
    s.box.length[a] = g.n;
    s.box.periodic[a] = true;
    N *= static_cast<std::size_t>(g.n);
  }
  s.eos = {1.0, rhoBar * (1.0 - sc.p0)};
  Mat<D> S0 = Mat<D>::Zero();  // uniaxial deviator along x, as the Bloch matrix's
  S0(0, 0) = sc.s0 * rhoBar;
  for (int a = 1; a < D; ++a) S0(a, a) = -sc.s0 * rhoBar / (D - 1);
  std::mt19937_64 rng(g.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Vec<D>> site(N);
  for (std::size_t q = 0; q < N; ++q) {
    std::size_t r = q;
    for (int a = 0; a < D; ++a) {
      site[q][a] = static_cast<double>(r % g.n) + 0.5;
      r /= g.n;
    }
    Vec<D> x = site[q];
    for (int a = 0; a < D; ++a) x[a] += g.displacement * uni(rng);
    s.particles.x.push_back(x);
    s.particles.v.push_back(Vec<D>::Zero());
    s.particles.m.push_back(1.0);
    s.particles.id.push_back(static_cast<std::int64_t>(q));
    s.particles.S.push_back(S0);
    s.particles.rhoEvolved.push_back(rhoBar);
  }
  s.scheme.method = Method::GodunovSPH;
  s.scheme.interpolation = interpolationRule(sc.interpolation, sc.autoRule);
  s.scheme.interfacePressure = sc.interfacePressure;
  s.scheme.reconstruction = sc.reconstruction;
  s.scheme.shearDamping = sc.shearDamping;
  s.scheme.initialSpacing = 1.0;
  // mu = E / (2 (1 + nu)); only the shear modulus enters the forces (the EoS gives the bulk part).
  if (sc.mu > 0) s.material = ElasticMaterial{rhoBar, 2.5 * sc.mu * rhoBar, 0.25};
  s.velocityGradientCorrection = sc.gradientCorrection;
  s.signalSpeed = std::sqrt(1.0 + 4.0 * sc.mu / 3.0);  // c_L, the c of the time step (§8)
  s.cfl = g.cfl;
  std::vector<std::vector<std::complex<double>>> phase;
  for (std::size_t m = 1; m < N; ++m) {
    std::vector<std::complex<double>> row(N);
    for (std::size_t i = 0; i < N; ++i) {
      double arg = 0;
      std::size_t r = m;
      for (int a = 0; a < D; ++a) {
        arg += 2.0 * std::numbers::pi * static_cast<double>(r % g.n) / g.n * (site[i][a] - 0.5);
        r /= g.n;
      }
      row[i] = std::polar(1.0, -arg);
    }
    phase.push_back(std::move(row));
  }
  Simulation<D> sim(std::move(s));
  const Box<D> box = sim.setup().box;
  auto rms = [&]() {
    double sum = 0;
    for (std::size_t i = 0; i < N; ++i) sum += box.minimumImage(sim.particles().x[i] - site[i]).squaredNorm();
    return std::sqrt(sum / static_cast<double>(N));
  };
  t.push_back(0);
  modes.push_back(modeAmplitudes<D>(sim.particles(), site, box, phase));
  while (sim.time() < g.tMax - 1e-12) {
    sim.advance(g.tMax - sim.time());
    if (sim.firstNonFinite()) break;
    t.push_back(sim.time());
    modes.push_back(modeAmplitudes<D>(sim.particles(), site, box, phase));
    if (rms() > g.saturation) break;
  }
}

}  // namespace

SolidGrowthMeasurement measureSolidGrowth(const SolidGrowthSpec& g) {
  const auto t0 = std::chrono::steady_clock::now();
  if (g.n < 4 || g.n > 64 || g.n % 2) throw InvalidArgument("n", "must be even and in [4, 64]");
  checkRange("t_max", g.tMax, 1.0, 1e4);
  SolidGrowthMeasurement out;
  out.spec = g;
  const SolidDispersion rel(g.scheme);
  // Prediction: every wave vector 2 pi m / n of the box with 0 <= m_a <= n/2 (reflections of the
  // lattice and of the uniaxial pre-stress map the others onto these), sorted m_a when s0 = 0.
  const int d = g.scheme.dimension, half = g.n / 2;
  std::array<int, 3> mm{0, 0, 0};
  const bool cubic = g.scheme.s0 == 0.0;
  auto next = [&]() {
    int a = d - 1;
    while (a >= 0 && mm[a] == half) --a;
    if (a < 0) return false;
    ++mm[a];
    for (int b = a + 1; b < d; ++b) mm[b] = cubic ? mm[a] : 0;
    return true;
  };
  std::vector<std::array<double, 3>> box;
  while (next()) {
    std::array<double, 3> kv{0, 0, 0};
    for (int a = 0; a < d; ++a) kv[a] = 2.0 * std::numbers::pi * mm[a] / g.n;
    box.push_back(kv);
  }
  const std::vector<Eigen::MatrixXcd> J = rel.blochMatrices(box);  // one impulse response on the box's slab
  out.predictedRate = -std::numeric_limits<double>::infinity();
  for (std::size_t w = 0; w < box.size(); ++w) {
    const SolidMode top = rel.modes(J[w], box[w]).front();
    if (top.growth > out.predictedRate) out.predictedRate = top.growth, out.predictedK = box[w], out.predictedKind = top.kind;
  }
  std::vector<double> t;
  std::vector<std::vector<double>> modes;
  switch (d) {
    case 1: runSolidLattice<1>(g, rel.rhoBar(), t, modes); break;
    case 2: runSolidLattice<2>(g, rel.rhoBar(), t, modes); break;
    default: runSolidLattice<3>(g, rel.rhoBar(), t, modes); break;
  }
  out.tEnd = t.back();
  // As the fluid confirmation (growth_rate.cpp): the dominant mode's slope over its last 5 e-folds,
  // from no earlier than e^2.5 its initial amplitude. Dominant: the largest final amplitude, not the
  // largest growth relative to its start as for fluids: with the Riemann P* (whose slope in the
  // relative velocity differs at second order between compression and expansion) the second
  // harmonic of the fastest mode, forced quadratically, grows at twice its rate from a smaller
  // start and would be picked instead (1-D, quintic, G = 4, P0 = -0.5: m = 20 = -12 of n = 32, 0.070
  // against the fundamental's 0.034 at m = 10).
  std::size_t kStar = 0;
  double bestFinal = -std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < modes.front().size(); ++q) {
    const double a0 = modes.front()[q];
    if (!(a0 > 0)) continue;
    double amax = a0;
    for (const auto& row : modes) amax = std::max(amax, row[q]);
    out.lnGrowth = std::max(out.lnGrowth, std::log(amax / a0));
    const double fin = modes.back()[q];
    if (fin > bestFinal) bestFinal = fin, kStar = q;
  }
  const double la0 = std::log(modes.front()[kStar]), laEnd = std::log(modes.back()[kStar]);
  const double lo = std::max(la0 + 2.5, laEnd - 5.0);
  double st = 0, sa = 0, stt = 0, sta = 0;
  int cnt = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double la = std::log(modes[i][kStar]);
    if (la < lo) continue;
    if (cnt == 0) out.fitStart = t[i];
    out.fitEnd = t[i];
    st += t[i], sa += la, stt += t[i] * t[i], sta += t[i] * la;
    ++cnt;
  }
  out.growing = cnt >= 5 && out.fitEnd > out.fitStart;
  {
    std::size_t r = kStar + 1;  // flat index m of the mode (m = 0 is not stored)
    for (int a = 0; a < d; ++a) {
      const int ma = static_cast<int>(r % g.n);
      out.dominantK[a] = 2.0 * std::numbers::pi * (ma <= half ? ma : ma - g.n) / g.n;
      r /= g.n;
    }
    out.predictedAtDominant = rel.modes(out.dominantK).front().growth;
  }
  if (out.growing) out.measuredRate = (cnt * sta - st * sa) / (cnt * stt - st * st);
  // Late growth of the dominant mode: ln(max_{t >= t_end/2} |xi_k*| / max_{t <= t_end/2} |xi_k*|). The
  // solid's state is (x, v, S, rho) and the run starts with x perturbed and rho, S unperturbed, so a
  // stable mode need not stay below its initial displacement (it oscillates about the static
  // displacement that the unperturbed rho and S balance), but it does not grow from the first half
  // of the run to the second. (The quadratically forced harmonics of a weakly growing mode grow at
  // twice its rate, which is why the dominant mode is the one judged.)
  {
    std::size_t mid = 0;
    while (mid + 1 < t.size() && t[mid + 1] <= 0.5 * out.tEnd) ++mid;
    double early = 0, late = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i <= mid) early = std::max(early, modes[i][kStar]);
      else late = std::max(late, modes[i][kStar]);
    }
    out.lnLateGrowth = early > 0 && late > 0 ? std::log(late / early) : 0.0;
  }
  if (out.predictedRate > kWeakGrowthRate) {
    out.pass = out.growing && std::abs(out.measuredRate / out.predictedRate - 1.0) <= 0.1;
    out.criterion = "measured rate within 10% of the predicted rate";
  } else {
    out.pass = out.lnLateGrowth <= std::max(0.0, out.predictedRate) * 0.5 * out.tEnd + std::log(kAmplitudeAllowance);
    out.criterion = "dominant mode: ln(max late |xi_k| / max early |xi_k|) <= predicted rate * t_end / 2 + ln 1.5";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gsph
