// Diagnostics of the riemann_problem scene (see diagnostics/scene_diagnostics.hpp; docs/equations.md (9.5)).
#include <algorithm>
#include <cmath>

#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {

RiemannMeasures measureRiemannProblem(const ParticleSet<1>& p, const ParameterValues& params, double t) {
  const RiemannBoxSolution exactSolution = riemannProblemSolution(params);
  RiemannMeasures r;
  r.cleanUntil = exactSolution.cleanTime();
  r.clean = t <= r.cleanUntil;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const RiemannState exact = exactSolution.at(p.x[i][0], t);
    const double volume = p.m[i] / p.rho[i];  // the particle's share of the box
    r.l1Rho += volume * std::abs(p.rho[i] - exact.rho);
    r.l1U += volume * std::abs(p.v[i][0] - exact.u);
  }
  const double levels[] = {exactSolution.centre.problem.left.rho, exactSolution.centre.problem.right.rho,
                           exactSolution.centre.rhoStar, exactSolution.ends.rhoStar};
  const double hi = *std::max_element(std::begin(levels), std::end(levels));
  const double lo = *std::min_element(std::begin(levels), std::end(levels));
  if (p.size() > 0 && hi > lo) {
    const auto [rhoMin, rhoMax] = std::minmax_element(p.rho.begin(), p.rho.end());
    r.overshoot = std::max(0.0, *rhoMax - hi) / (hi - lo);
    r.undershoot = std::max(0.0, lo - *rhoMin) / (hi - lo);
  }
  return r;
}

double spacingNoise(const ParticleSet<1>& p, const std::vector<std::size_t>& set) {
  std::vector<double> x;
  for (std::size_t i : set) x.push_back(p.x[i][0]);
  std::sort(x.begin(), x.end());
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t q = 1; q + 1 < x.size(); ++q) {
    const double r = (x[q + 1] - 2.0 * x[q] + x[q - 1]) / (x[q + 1] - x[q - 1]);
    sum += r * r;
    ++count;
  }
  return count ? std::sqrt(sum / double(count)) : 0.0;
}

PlateauNoise riemannPlateauNoise(const ParticleSet<1>& p, const ParameterValues& params, double t, double margin) {
  const RiemannWaves& centre = riemannProblemSolution(params).centre;
  const double lo = 0.5 + centre.leftTail * t + margin, hi = 0.5 + centre.rightTail * t - margin;
  std::vector<std::size_t> inside;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i][0] > lo && p.x[i][0] < hi) inside.push_back(i);
  if (inside.size() < 3) return {0.0, inside.size()};
  return {spacingNoise(p, inside), inside.size()};
}

}  // namespace gsph
