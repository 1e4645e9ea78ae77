// Exact Riemann solver for the linear EoS (see riemann/riemann_solver.hpp).
#include "gsph/riemann/riemann_solver.hpp"

#include <cmath>

namespace gsph {

namespace {
inline double g(double z) { return z <= 0.0 ? z : 2.0 * std::sinh(0.5 * z); }
inline double dg(double z) { return z <= 0.0 ? 1.0 : std::cosh(0.5 * z); }
}  // namespace

double waveCurve(double rhoStar, double rhoK, double Cs) { return Cs * g(std::log(rhoStar / rhoK)); }

double twoRarefactionDensity(const RiemannState& L, const RiemannState& R, double Cs) {
  return std::sqrt(L.rho * R.rho) * std::exp((L.u - R.u) / (2.0 * Cs));
}

double twoShockDensity(const RiemannState& L, const RiemannState& R, double Cs) {
  // sinh((y-yL)/2) + sinh((y-yR)/2) = (uL-uR)/(2Cs); with X = sqrt(rho*):
  // a X^2 - 2 delta X - b = 0, a = 1/sqrt(rhoL) + 1/sqrt(rhoR), b = sqrt(rhoL) + sqrt(rhoR).
  const double delta = (L.u - R.u) / (2.0 * Cs);
  const double a = 1.0 / std::sqrt(L.rho) + 1.0 / std::sqrt(R.rho);
  const double b = std::sqrt(L.rho) + std::sqrt(R.rho);
  const double X = (delta + std::sqrt(delta * delta + a * b)) / a;
  return X * X;
}

RiemannSolution solveRiemann(const RiemannState& L, const RiemannState& R, double Cs) {
  const double yL = std::log(L.rho), yR = std::log(R.rho);
  const double du = (L.u - R.u) / Cs;
  // Two rarefactions are exact when y* <= min(yL, yR).
  double y = 0.5 * (yL + yR + du);
  int it = 0;
  if (y > std::min(yL, yR)) {
    if (y > std::max(yL, yR)) y = std::max(y, std::log(twoShockDensity(L, R, Cs)));
    for (; it < 50; ++it) {
      const double F = g(y - yL) + g(y - yR) - du;
      const double dF = dg(y - yL) + dg(y - yR);
      const double step = F / dF;
      y -= step;
      if (std::abs(step) < 1e-15 * (1.0 + std::abs(y))) break;
    }
  }
  const double rho = std::exp(y);
  const double u = 0.5 * (L.u - Cs * g(y - yL) + R.u + Cs * g(y - yR));
  return {rho, u, it};
}

}  // namespace gsph
