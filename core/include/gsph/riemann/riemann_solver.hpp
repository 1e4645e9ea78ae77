// Exact Riemann solver for P = Cs^2 (rho - rho0) (physics.md §4).
// In y = ln rho the wave curves are u* = u_L - Cs g(y* - y_L), u* = u_R + Cs g(y* - y_R) with
// g(z) = z (rarefaction, z <= 0) and g(z) = 2 sinh(z/2) (shock, z > 0): the shock relation
// u* - u_K = -+ (P* - P_K)/W_K with W_K = Cs sqrt(rho_K rho*) and the rarefaction relation
// u* = u_K -+ Cs ln(rho*/rho_K). g is increasing and C^2, so Newton in y converges from the
// two-rarefaction closed form.
#pragma once

namespace gsph {

struct RiemannState {
  double rho;  // density
  double u;    // velocity along the pair axis e_ij
};

struct RiemannSolution {
  double rho;  // rho* (both sides; the EoS is barotropic)
  double u;    // u*
  int iterations;
};

// Left = particle j, right = particle i (physics.md §4). Cs > 0, densities > 0.
RiemannSolution solveRiemann(const RiemannState& left, const RiemannState& right, double Cs);

// The same in y = ln rho, for callers that keep ln rho per particle (the pair loop).
struct LogRiemannSolution {
  double y;  // ln rho*
  double u;
  int iterations;
};
LogRiemannSolution solveRiemannLog(double yL, double uL, double yR, double uR, double Cs);
// ln rho* only (all the pair force needs: P* = Cs^2 (rho* - rho0)).
double riemannLogDensity(double yL, double uL, double yR, double uR, double Cs, int* iterations = nullptr);

// Closed forms used to check the iteration.
double twoRarefactionDensity(const RiemannState& left, const RiemannState& right, double Cs);
double twoShockDensity(const RiemannState& left, const RiemannState& right, double Cs);

// Wave-curve velocity change f_K(rho*) = Cs g(ln(rho*/rho_K)) (shock or rarefaction).
double waveCurve(double rhoStar, double rhoK, double Cs);

}  // namespace gsph
