// Dispersion relation of the elastic-solid scheme as it runs (docs/equations.md §5, §6;
// docs/stability.md, "Solids"): the state of a solid particle is (x, v, S, rho) — position,
// velocity, deviatoric stress, continuity density — and the engine's solid passes
// (ForceEvaluator::evaluate: rates then accelerations) give its time derivative
// (v, a, dS/dt, drho/dt). Linearised about a periodic lattice under a uniform pre-stress
// sigma0 = -P0 I + S0, a Bloch mode exp(i k.x_j) of this state obeys d(y)/dt = J(k) y with a
// complex matrix J(k) of size 2d + n_S + 1 (n_S = 1, 3, 5 stress components in 1-, 2-, 3-D).
// J(k) is found by central differences of the engine's own rates on a periodic slab (the
// response of every particle to one particle's state, summed with Bloch phases); its
// eigenvalues lambda give the growth rate Re lambda and the frequency |Im lambda| of every mode,
// velocity-dependent terms (Riemann P*, shear damping) included. For a conservative scheme
// lambda = +-i omega, and omega^2 = Re(-lambda^2) is the fluid table's omega^2.
// Units: Delta x = 1, Cs = 1, particle mass 1; pressures and mu in rho_bar Cs^2.
#pragma once
#include "gsph/eigen.hpp"  // first: Core under its pragmas

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "gsph/elastic/gradient_correction.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

struct SolidDispersionSpec {
  int dimension = 2;
  InterpolationChoice interpolation = InterpolationChoice::Cubic;
  SignRule autoRule{};  // used when interpolation == Auto (per pair from the sign of P*)
  InterfacePressure interfacePressure = InterfacePressure::Mean;
  Reconstruction reconstruction = Reconstruction::First;  // of the Riemann P* (4.10)
  GradientCorrection gradientCorrection = GradientCorrection::Bilinear;
  double shearDamping = 0.0;  // alpha_s (needs a corrected gradient, as in the scenes)
  double mu = 0.0;            // shear modulus / (rho_bar Cs^2)
  double p0 = -0.5;           // isotropic pre-stress P0 / (rho_bar Cs^2): rho0_eos = rho_bar (1 - p0)
  double s0 = 0.0;            // uniaxial deviatoric pre-stress S0_xx / (rho_bar Cs^2) (S0_yy = S0_zz = -S0_xx/2; 2-D: -S0_xx)
  double eta = 1.0, kappa = 4.0;
  double amplitude = 1e-5;    // central-difference amplitude (Delta x, Cs, rho_bar Cs^2, rho_bar)
};

struct SolidDispersionLimits {
  static constexpr double muMin = 0.0, muMax = 10.0;
  static constexpr double p0Min = -0.95, p0Max = 0.95;
  static constexpr double s0Min = -0.95, s0Max = 0.95;
  static constexpr double shearDampingMin = 0.0, shearDampingMax = 10.0;
};

// One eigenmode of J(k).
struct SolidMode {
  double growth = 0;        // Re lambda, Cs / Delta x
  double frequency = 0;     // |Im lambda|
  double omega2 = 0;        // Re(-lambda^2), the omega^2 of a conservative mode
  double longitudinal = 0;  // |k.u|^2 / |u|^2 of the displacement part u (0 if it has none)
  double displacementShare = 0;  // (|x|^2 + |v|^2) / |y|^2 of the eigenvector
  std::string kind;          // "L", "T" (displacement modes) or "S" (stress / density modes at rest)
};

class SolidDispersion {
 public:
  explicit SolidDispersion(const SolidDispersionSpec& spec);
  const SolidDispersionSpec& spec() const { return spec_; }
  double rhoBar() const { return rhoBar_; }  // the engine's density sum on the lattice
  int stateSize() const;                     // 2d + n_S + 1

  // J(k) for a wave vector commensurate with a periodic slab (as DispersionRelation::slabCells).
  Eigen::MatrixXcd blochMatrix(const std::array<double, 3>& k) const;
  // J(k) for each wave vector, all from one impulse response on the smallest slab commensurate
  // with all of them (the cost of one J on that slab).
  std::vector<Eigen::MatrixXcd> blochMatrices(const std::vector<std::array<double, 3>>& kVectors) const;
  // Eigenmodes of J, sorted by growth rate (largest first).
  std::vector<SolidMode> modes(const Eigen::MatrixXcd& J, const std::array<double, 3>& k) const;
  std::vector<SolidMode> modes(const std::array<double, 3>& k) const { return modes(blochMatrix(k), k); }

 private:
  SolidDispersionSpec spec_;
  double rhoBar_ = 0;
};

// Eigenmodes of a Bloch matrix (shared with the table, which interpolates J in P0).
std::vector<SolidMode> solidModes(const Eigen::MatrixXcd& J, const std::array<double, 3>& k, int dimension);

// The wave vector |k| along a lattice direction (integers, e.g. {1, 1, 0}).
std::array<double, 3> waveVector(const std::array<int, 3>& direction, double k);

}  // namespace gsph
