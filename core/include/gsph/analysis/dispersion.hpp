// Dispersion relation omega^2(k) of small lattice perturbations (docs/equations.md §6; seed §3, eqs. 8-11).
// Two paths: (a) numerical linearisation of the engine's own force code (ForceEvaluator) on a
// periodic slab holding a whole number of wavelengths, by a central difference in the
// displacement amplitude; (b) closed-form lattice sums for standard SPH and linear Godunov SPH.
// Units: Delta x = 1, Cs = 1, particle mass 1, so omega^2 is in (Cs/Delta x)^2 and k in 1/Delta x.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

struct DispersionSpec {
  int dimension = 1;
  Method method = Method::GodunovSPH;
  InterpolationChoice interpolation = InterpolationChoice::Linear;
  InterfacePressure interfacePressure = InterfacePressure::Mean;  // the analysis convention (§4)
  SignRule autoRule{};     // used when interpolation == Auto
  double eta = 1.0;        // h / Delta x
  double kappa = 4.0;      // kernel truncation in h
  double p0 = -0.5;        // background pressure P0 / (rho_bar Cs^2); sets rho0_eos = rho_bar (1 - p0)
  double amplitude = 1e-3; // displacement amplitude epsilon / Delta x of the central difference
  bool richardson = true;  // extrapolate the central difference from epsilon and 2 epsilon (error O(eps^4))
  double artificialStressEpsilon = 0.2;  // standard_as (§7)
  // Riemann P* states (4.10); the static displacement has v = 0, so only the y = ln rho slopes act.
  Reconstruction reconstruction = Reconstruction::First;
};

// Allowed ranges (InvalidArgument names the field otherwise).
struct DispersionLimits {
  static constexpr double etaMin = 0.3, etaMax = 3.0;
  static constexpr double kappaMin = 2.0, kappaMax = 8.0;
  static constexpr double p0Min = -0.95, p0Max = 10.0;
  static constexpr double amplitudeMin = 1e-9, amplitudeMax = 1e-2;
  static constexpr int maxAxisCells = 4096;
  static constexpr long maxSlabParticles = 1L << 22;
};

// A branch: wave vector along a lattice direction and a polarisation (integer lattice vectors,
// components beyond the dimension zero).
struct Branch {
  std::string name;  // "L[100]", "T[100]", "L[110]", "T1[110]" (pol. [1-10]), "T2[110]" ([001]), ...
  std::array<int, 3> direction{};
  std::array<int, 3> polarisation{};
  bool longitudinal = true;
};

// Branches of a dimension: the paper's longitudinal mode along x only, or every polarisation
// along the axis and diagonal directions ([10], [11] in 2-D; [100], [110], [111] in 3-D).
std::vector<Branch> dispersionBranches(int dimension, bool all);
const Branch& findBranch(int dimension, const std::string& name);  // InvalidArgument("branch")

// |k| Delta x at the Brillouin-zone boundary along the branch direction: pi sqrt(#non-zero components).
double zoneBoundary(const Branch& b);
// k_j = zoneBoundary * j / M, j = 1..M (each needs a slab of at most 2M cells along its axes).
std::vector<double> kGrid(const Branch& b, int M);

class DispersionRelation {
 public:
  explicit DispersionRelation(const DispersionSpec& spec);

  const DispersionSpec& spec() const { return spec_; }
  double rhoBar() const { return rhoBar_; }  // SPH density sum on the unperturbed lattice
  double P0() const { return spec_.p0 * rhoBar_; }
  double rho0Eos() const { return rhoBar_ * (1.0 - spec_.p0); }
  double cutoff() const;  // interaction radius of the scheme, Delta x

  // Numerical path (a): omega^2 = -e.delta a / epsilon for the mode
  // delta x_j = epsilon e cos(k.x_j), from the engine's accelerations at +-epsilon.
  double omega2(const Branch& b, double k) const;
  // Closed-form lattice sums (b), available for standard SPH and for Godunov SPH whose
  // interpolation at the sign of P0 is linear.
  bool hasClosedForm() const;
  double omega2ClosedForm(const Branch& b, double k) const;
  // Cells of the periodic slab per axis for (b, k); InvalidArgument("k") if none fits.
  std::array<int, 3> slabCells(const Branch& b, double k) const;
  std::array<int, 3> slabCells(const std::array<double, 3>& kVector) const;
  // The smallest slab commensurate with every wave vector of the set.
  std::array<int, 3> slabCells(const std::vector<std::array<double, 3>>& kVectors) const;
  // The full d x d dynamical matrix Omega_ab = -d a_a / d(epsilon e_b) for the wave vector k
  // (row-major), from the same engine linearisation: its eigenvalues are omega^2 of every branch
  // at k, also off the symmetry lines (where it need not be symmetric).
  std::vector<double> dynamicalMatrix(const std::array<double, 3>& kVector) const;

  // The kernel truncation used by both paths: kappa widened by 2e-3 relative so that lattice
  // shells lying exactly on the cut-off (e.g. kappa = 4, h = Delta x) count as the engine's
  // inclusive test r <= kappa h counts them on the unperturbed lattice, and the +-epsilon
  // displacements do not move them across it.
  double effectiveKappa() const { return spec_.kappa * (1.0 + 2e-3); }

 private:
  DispersionSpec spec_;
  double rhoBar_ = 0;
};

// Scheme options the analysis hands to the engine for a spec.
SchemeOptions dispersionScheme(const DispersionSpec& spec);

}  // namespace gsph
