// Particle state, structure of arrays. Fields a scene does not need stay empty.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/types.hpp"

namespace gsph {

template <int D>
struct ParticleSet {
  // Primary state (integrated in time).
  std::vector<Vec<D>> x, v;
  std::vector<double> m;
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> fixed;  // 1: clamped, takes part in sums but never moves (may be empty)
  // Elastic solids only (empty for fluids; docs/equations.md §5): deviatoric stress S. Non-empty S
  // selects the solid equation of motion sigma = -P I + S.
  std::vector<Mat<D>> S;
  // Continuity density (docs/equations.md §5), primary state when non-empty: rho is then taken from it
  // instead of the kernel sum, which still supplies grad V and grad grad V.
  std::vector<double> rhoEvolved;

  // Derived each force evaluation.
  std::vector<Vec<D>> a;
  std::vector<double> rho, P;
  std::vector<Vec<D>> gradV;  // grad(1/rho) = -grad rho / rho^2 (docs/equations.md §2)
  std::vector<Mat<D>> hessV;  // grad grad(1/rho) = 2 grad rho grad rho^T / rho^3 - hess rho / rho^2
  std::vector<double> divV;   // SPH estimate of div v, for the time step (docs/equations.md §8)
  // Rates of the evolved fields (sized like S / rhoEvolved, empty otherwise).
  std::vector<Mat<D>> dSdt;       // Hooke + Jaumann rate of S
  std::vector<Mat<D>> gradVel;    // velocity gradient L^{ab} = d v^a / d x^b (solids)
  std::vector<double> drhodt;     // continuity rate of rhoEvolved

  bool isSolid() const { return !S.empty(); }
  bool evolvesDensity() const { return !rhoEvolved.empty(); }

  std::size_t size() const { return x.size(); }
  bool isFixed(std::size_t i) const { return !fixed.empty() && fixed[i]; }

  void resizeDerived() {
    const std::size_t n = size();
    a.assign(n, Vec<D>::Zero());
    rho.assign(n, 0.0);
    P.assign(n, 0.0);
    gradV.assign(n, Vec<D>::Zero());
    hessV.assign(n, Mat<D>::Zero());
    divV.assign(n, 0.0);
    dSdt.assign(isSolid() ? n : 0, Mat<D>::Zero());
    gradVel.assign(isSolid() ? n : 0, Mat<D>::Zero());
    drhodt.assign(evolvesDensity() ? n : 0, 0.0);
  }
};

}  // namespace gsph
