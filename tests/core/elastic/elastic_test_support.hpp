// Helpers of the elastic tests: open lattice blocks of an elastic material.
#pragma once
#include "gsph/simulation.hpp"

namespace gsph::testing {

// Open square/cubic block of n^D particles, spacing dx = 1, centred on the origin, density rho0,
// zero stress, continuity density; Godunov SPH with the given interpolation and mean P*.
template <int D>
SimulationSetup<D> elasticBlock(int n, const ElasticMaterial& mat, InterpolationChoice interp = InterpolationChoice::Auto,
                                Method method = Method::GodunovSPH, double kappa = 3.0) {
  SimulationSetup<D> s;
  const double dx = 1.0;
  s.kernel = {dx, kappa};
  s.eos = {mat.bulkSoundSpeed(), mat.rho0};
  s.material = mat;
  s.signalSpeed = mat.longitudinalSpeed();
  s.scheme.method = method;
  s.scheme.interpolation = interpolationRule(interp, paperSignRule(D));
  s.scheme.interfacePressure = InterfacePressure::Mean;
  s.scheme.initialSpacing = dx;
  s.dx = dx;
  std::size_t total = 1;
  for (int k = 0; k < D; ++k) total *= n;
  for (std::size_t q = 0; q < total; ++q) {
    Vec<D> x;
    std::size_t r = q;
    for (int k = 0; k < D; ++k) {
      x[k] = (double(r % n) - 0.5 * (n - 1)) * dx;
      r /= n;
    }
    s.particles.x.push_back(x);
    s.particles.v.push_back(Vec<D>::Zero());
    s.particles.m.push_back(mat.rho0 * std::pow(dx, D));
    s.particles.id.push_back(std::int64_t(q));
    s.particles.S.push_back(Mat<D>::Zero());
    s.particles.rhoEvolved.push_back(mat.rho0);
  }
  return s;
}

// Index of the particle closest to the origin.
template <int D>
std::size_t centreParticle(const ParticleSet<D>& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p.x[i].norm() < p.x[best].norm()) best = i;
  return best;
}

}  // namespace gsph::testing
