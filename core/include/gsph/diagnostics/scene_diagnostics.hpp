// Diagnostics of the reference scenes (docs/equations.md §9).
// Sound wave: L2 error of rho against the linear acoustic solution, the amplitude of the
// short-wavelength content (noise) and the phase of the fundamental (for the phase speed).
// Riemann problem: L1 errors of rho and u against the exact solution.
// Plate: tip displacement, period from zero crossings, crack indicators.
#pragma once
#include <cstddef>
#include <vector>

#include "gsph/box.hpp"
#include "gsph/parameters.hpp"
#include "gsph/particles.hpp"

namespace gsph {

struct WaveMeasures {
  double l2Error = 0;     // sqrt(mean_i (rho_i/rho_bar - 1 - delta_lin(x_i, t))^2)
  double noise = 0;       // RMS of the modes of rho_i/rho_bar - 1 (particles in x order) with
                          // wavelength < 4 Delta x, i.e. mode numbers m in (N/4, N/2]
  double fundamentalAmplitude = 0;  // |2 c_1|, c_1 = (1/N) sum delta_i exp(-2 pi i x_i / L)
  double phase = 0;       // -arg c_1 in (-pi, pi]: k c t for the travelling wave A cos(k(x - ct))
};

// params: the sound_wave scene's resolved parameters; rhoBar the unperturbed lattice density.
WaveMeasures measureSoundWave(const ParticleSet<1>& p, const ParameterValues& params, double rhoBar, double t,
                              double boxLength = 1.0);

struct RiemannMeasures {
  double l1Rho = 0;  // sum_i (m_i / rho_i) |rho_i - rho_exact(x_i, t)|: ~ integral of |rho error| over the box
  double l1U = 0;    // the same for u
  double cleanUntil = 0;  // riemannProblemCleanTime: the exact solution holds for t <= cleanUntil
  bool clean = true;      // t <= cleanUntil
  // Excursions of rho above the exact solution's largest density and below its smallest (the two
  // states and the two middle states; shocks and fans are monotone between them), as fractions of
  // that range (the jump); 0 where rho stays within it. Meaningful while clean.
  double overshoot = 0, undershoot = 0;
};

// params: the riemann_problem scene's resolved parameters (docs/equations.md (9.5)). After
// cleanUntil the errors are still computed, against the two problems' solutions as if apart.
RiemannMeasures measureRiemannProblem(const ParticleSet<1>& p, const ParameterValues& params, double t);

// Grid-scale irregularity of the particle arrangement: RMS over the interior of the particles
// `set`, taken in x order, of (x_{q+1} - 2 x_q + x_{q-1}) / (x_{q+1} - x_{q-1}) (0 on a uniformly
// stretched lattice, 1 where particles pair up; unchanged by a homologous expansion, unlike the
// density's response to the same displacements, which falls with h over the spacing).
double spacingNoise(const ParticleSet<1>& p, const std::vector<std::size_t>& set);

// The pull-apart's short-wavelength noise (docs/riemann_study.md): spacingNoise of the particles
// that lie, at time t, in the centre problem's middle state at least `margin` from its two tails
// (x in (1/2 + leftTail t + margin, 1/2 + rightTail t - margin)). The exact solution is uniform
// there, so a uniformly stretched lattice gives 0 and the fans' smooth profiles do not count;
// count < 3 gives noise 0 (no plateau yet). params: the riemann_problem scene's resolved parameters.
struct PlateauNoise {
  double noise = 0;
  std::size_t count = 0;
};
PlateauNoise riemannPlateauNoise(const ParticleSet<1>& p, const ParameterValues& params, double t, double margin);

// Unwrapped phase history -> phase speed by a least-squares line through (t, phase) / k.
double phaseSpeed(const std::vector<double>& t, const std::vector<double>& phase, double k);

// Tip displacement of the plate along its thickness axis (the last axis): mean displacement of the
// particles of the last cross-section (largest initial x), from the initial configuration.
template <int D>
class PlateProbe {
 public:
  PlateProbe(const ParticleSet<D>& initial, const Box<D>& box, double dx);
  double tipDisplacement(const ParticleSet<D>& p) const;
  // Largest current length of the initial nearest-neighbour bonds (length dx), over dx: stays
  // near 1 for an intact elastic body, and jumps where a crack opens in any direction.
  double bondStretch(const ParticleSet<D>& p) const;
  // Largest distance from a particle to its nearest neighbour, over dx (docs/equations.md §9 wording;
  // detects isolated particles, not planar cracks, whose faces keep in-plane neighbours).
  static double nearestNeighbourGap(const ParticleSet<D>& p, const Box<D>& box, double dx);
  const std::vector<std::size_t>& tipParticles() const { return tip_; }

 private:
  Box<D> box_;
  double dx_;
  std::vector<std::size_t> tip_;
  double tip0_ = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds_;
};

// Period of an oscillation that starts at a zero of y at t[0] (the plate starts undeflected):
// T = 2 (t_last - t[0]) / n from the n zero crossings after t[0] (linear interpolation).
// Returns 0 if no crossing was seen.
double periodFromZeroCrossings(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace gsph
