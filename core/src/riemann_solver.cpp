// Exact Riemann solver for the linear EoS (see riemann/riemann_solver.hpp).
#include "gsph/riemann/riemann_solver.hpp"

#include <cmath>

namespace gsph {

namespace {
inline double g(double z) { return z <= 0.0 ? z : 2.0 * std::sinh(0.5 * z); }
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

LogRiemannSolution solveRiemannLog(double yL, double uL, double yR, double uR, double Cs) {
  int it = 0;
  const double y = riemannLogDensity(yL, uL, yR, uR, Cs, &it);
  const double u = 0.5 * (uL - Cs * g(y - yL) + uR + Cs * g(y - yR));
  return {y, u, it};
}

RiemannSolution solveRiemann(const RiemannState& L, const RiemannState& R, double Cs) {
  const LogRiemannSolution s = solveRiemannLog(std::log(L.rho), L.u, std::log(R.rho), R.u, Cs);
  return {std::exp(s.y), s.u, s.iterations};
}

}  // namespace gsph
