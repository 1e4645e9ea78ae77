// Second-order states of the pair's Riemann problem (docs/equations.md (4.10); I02 §3): along the
// pair axis e_ij, from j to i, with i at s = +ds/2 and j at s = -ds/2, ln rho and u = v . e are
// extended from each particle with its own slope to where its characteristic leaves for the
// interface s* half a time step earlier,
//   Q_R = Q_i + Q'_i (s* - ds/2 + Cs dt/2),   Q_L = Q_j + Q'_j (s* + ds/2 - Cs dt/2),
// with both slopes of a quantity set to zero where the particles' slopes differ in sign (or from
// the pair difference), scaled down where the states would cross, and first-order states in strong
// compression, 3 (u_L - u_R) >= Cs. Pure functions.
#pragma once
#include <cmath>

namespace gsph {

// One particle's state on the pair axis: ln rho, u = v . e and their slopes d/ds.
struct AxisFlowState {
  double y, u, dy, du;
};

struct RiemannStates {
  double yL, uL, yR, uR;  // left = particle j, right = particle i (4.2)
};

// s* = <s V^2> / <V^2> of the linear interpolant V = C s + D of 1/rho (3.4), Gaussian variance h^2/4.
inline double linearInterfacePosition(double Vi, double Vj, double ds, double h) {
  const double C = (Vi - Vj) / ds, D = 0.5 * (Vi + Vj), s2 = 0.25 * h * h;
  return 2.0 * C * D * s2 / (C * C * s2 + D * D);
}

// Adds the reconstruction of one quantity with slopes si (particle i) and sj (particle j) to the
// states R (i's) and L (j's): nothing where the slopes differ in sign or from the pair difference
// dQ = Q_i - Q_j; otherwise both slopes scaled by one factor f <= 1 so that (si + sj) ds/2 <= |dQ|,
// i.e. the states extended to the midpoint stay within [Q_j, Q_i] and do not cross, and their jump
// keeps the sign of dQ (no anti-dissipation in (4.6)). A parabola is not clipped: its exact slopes
// give (si + sj) ds/2 = dQ.
inline void addLimitedSlopes(double si, double sj, double dQ, double ds, double right, double left, double& R,
                             double& L) {
  if (si * sj <= 0.0 || si * dQ <= 0.0) return;
  const double reach = 0.5 * (si + sj) * ds;
  const double f = std::abs(reach) > std::abs(dQ) ? dQ / reach : 1.0;
  R += f * si * right;
  L += f * sj * left;
}

inline RiemannStates secondOrderStates(const AxisFlowState& i, const AxisFlowState& j, double ds, double sStar,
                                       double Cs, double dt) {
  RiemannStates s{j.y, j.u, i.y, i.u};
  if (3.0 * (j.u - i.u) >= Cs) return s;  // strong compression: first order
  const double right = sStar - 0.5 * ds + 0.5 * Cs * dt, left = sStar + 0.5 * ds - 0.5 * Cs * dt;
  addLimitedSlopes(i.dy, j.dy, i.y - j.y, ds, right, left, s.yR, s.yL);
  addLimitedSlopes(i.du, j.du, i.u - j.u, ds, right, left, s.uR, s.uL);
  return s;
}

}  // namespace gsph
