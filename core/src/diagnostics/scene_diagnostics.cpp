// Scene diagnostics (see diagnostics/scene_diagnostics.hpp; docs/equations.md §9).
#include "gsph/diagnostics/scene_diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>

#include "gsph/neighbors/neighbor_list.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {

WaveMeasures measureSoundWave(const ParticleSet<1>& p, const ParameterValues& params, double rhoBar, double t,
                              double L) {
  const std::size_t N = p.size();
  WaveMeasures w;
  if (N == 0) return w;
  std::vector<std::size_t> order(N);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.x[a][0] < p.x[b][0]; });
  std::vector<double> delta(N);
  double e2 = 0;
  std::complex<double> c1 = 0;
  for (std::size_t q = 0; q < N; ++q) {
    const std::size_t i = order[q];
    delta[q] = p.rho[i] / rhoBar - 1.0;
    const double err = delta[q] - soundWaveRelativeDensity(params, p.x[i][0], t);
    e2 += err * err;
    c1 += delta[q] * std::exp(std::complex<double>(0, -2.0 * M_PI * p.x[i][0] / L));
  }
  c1 /= double(N);
  w.l2Error = std::sqrt(e2 / N);
  w.fundamentalAmplitude = 2.0 * std::abs(c1);
  w.phase = -std::arg(c1);
  // High band by a direct DFT over the particle index (O(N^2); N is small in 1-D).
  double high = 0;
  for (std::size_t m = N / 4 + 1; m <= N / 2; ++m) {
    std::complex<double> c = 0;
    for (std::size_t q = 0; q < N; ++q) c += delta[q] * std::exp(std::complex<double>(0, -2.0 * M_PI * double(m * q) / N));
    c /= double(N);
    // Modes m and N - m carry the same power (real signal), except the Nyquist mode.
    high += (2 * m == N ? 1.0 : 2.0) * std::norm(c);
  }
  w.noise = std::sqrt(high);
  return w;
}

double phaseSpeed(const std::vector<double>& t, const std::vector<double>& phase, double k) {
  const std::size_t n = std::min(t.size(), phase.size());
  if (n < 2) return 0;
  std::vector<double> u(n);
  u[0] = phase[0];
  for (std::size_t i = 1; i < n; ++i) {
    double d = phase[i] - phase[i - 1];
    d -= 2.0 * M_PI * std::round(d / (2.0 * M_PI));
    u[i] = u[i - 1] + d;
  }
  double st = 0, su = 0, stt = 0, stu = 0;
  for (std::size_t i = 0; i < n; ++i) st += t[i], su += u[i], stt += t[i] * t[i], stu += t[i] * u[i];
  const double slope = (n * stu - st * su) / (n * stt - st * st);
  return slope / k;
}

template <int D>
PlateProbe<D>::PlateProbe(const ParticleSet<D>& initial, const Box<D>& box, double dx) : box_(box), dx_(dx) {
  double xmax = -std::numeric_limits<double>::infinity();
  for (const auto& x : initial.x) xmax = std::max(xmax, x[0]);
  for (std::size_t i = 0; i < initial.size(); ++i)
    if (initial.x[i][0] > xmax - 0.5 * dx) tip_.push_back(i);
  tip0_ = 0;
  for (std::size_t i : tip_) tip0_ += initial.x[i][D - 1];
  tip0_ /= double(tip_.size());
  NeighborList<D> nl;
  nl.build(initial.x, box, 1.01 * dx);
  for (std::size_t i = 0; i < initial.size(); ++i)
    for (std::uint32_t j : nl.of(i))
      if (i < j) bonds_.emplace_back(static_cast<std::uint32_t>(i), j);
}

template <int D>
double PlateProbe<D>::tipDisplacement(const ParticleSet<D>& p) const {
  double s = 0;
  for (std::size_t i : tip_) s += p.x[i][D - 1];
  return s / double(tip_.size()) - tip0_;
}

template <int D>
double PlateProbe<D>::bondStretch(const ParticleSet<D>& p) const {
  double m = 0;
  for (const auto& [i, j] : bonds_) m = std::max(m, box_.minimumImage(p.x[i] - p.x[j]).norm());
  return m / dx_;
}

template <int D>
double PlateProbe<D>::nearestNeighbourGap(const ParticleSet<D>& p, const Box<D>& box, double dx) {
  NeighborList<D> nl;
  const double rc = 4.0 * dx;
  nl.build(p.x, box, rc);
  double gap = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double d2 = rc * rc;
    for (std::uint32_t j : nl.of(i)) d2 = std::min(d2, box.minimumImage(p.x[i] - p.x[j]).squaredNorm());
    gap = std::max(gap, std::sqrt(d2));
  }
  return gap / dx;
}

double periodFromZeroCrossings(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = std::min(t.size(), y.size());
  int crossings = 0;
  double last = 0;
  for (std::size_t i = 2; i < n; ++i) {
    // Skip the start: the sign is taken from the second sample on.
    if ((y[i - 1] > 0) != (y[i] > 0)) {
      const double tc = t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]);
      ++crossings;
      last = tc;
    }
  }
  return crossings ? 2.0 * (last - t[0]) / crossings : 0.0;
}

template class PlateProbe<2>;
template class PlateProbe<3>;

}  // namespace gsph
