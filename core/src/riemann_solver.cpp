// Exact Riemann solver for the linear EoS (see riemann/riemann_solver.hpp).
#include "gsph/riemann/riemann_solver.hpp"

#include <cmath>
#include <initializer_list>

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

double riemannLogDensity(double yL, double uL, double yR, double uR, double Cs, int* iterations) {
  const double du = (uL - uR) / Cs;
  // Two rarefactions are exact when y* <= min(yL, yR). F(y) = g(y-yL) + g(y-yR) - du is convex
  // and increasing with F >= 0 at this guess (g(z) >= z), so Newton decreases monotonically.
  double y = 0.5 * (yL + yR + du);
  int it = 0;
  if (y > std::min(yL, yR)) {
    for (; it < 50; ++it) {
      double F = -du, dF = 0;
      for (double z : {y - yL, y - yR}) {
        if (z <= 0.0) {
          F += z;
          dF += 1.0;
        } else {  // 2 sinh(z/2) and cosh(z/2) from one exponential
          const double e = std::exp(0.5 * z), ie = 1.0 / e;
          F += e - ie;
          dF += 0.5 * (e + ie);
        }
      }
      const double step = F / dF;
      y -= step;
      // Quadratic convergence: the error after this step is O(step^2 F''/F') with F''/F' <= 1/2.
      if (std::abs(step) < 1e-9) break;
    }
  }
  if (iterations) *iterations = it;
  return y;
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
