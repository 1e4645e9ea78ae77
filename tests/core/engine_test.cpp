// Engine conformance: uniform lattices are in equilibrium, momentum is conserved, pair terms are
// antisymmetric, results (fluids and a solid plate) do not depend on the thread count, and a sound
// wave travels at Cs.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <cstring>
#include <random>
#include <stdexcept>

#include "engine_test_support.hpp"
#include "gsph/errors.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/schemes/scheme_kernels.hpp"
#include "gsph/scenes/scenes.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"

namespace gsph {
namespace {

using testing::allSchemes;
using testing::latticeSpec;
using testing::SchemeCase;
using testing::smallPlateSpec;
using testing::schemeByLabel;
using testing::smallestLattice;

template <int D>
Simulation<D>& asDim(Engine& e) {
  Simulation<D>* out = nullptr;
  e.visit([&](auto& s) {
    if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Simulation<D>>) out = &s;
  });
  return *out;
}

TEST(EngineLattice, UniformPeriodicLatticeHasNoAcceleration) {
  for (int d = 1; d <= 3; ++d)
    for (const auto& s : allSchemes())
      for (double p0 : {-0.5, 0.5}) {
        Engine e = Engine::fromSpec(latticeSpec(d, s, p0, 0.0, smallestLattice()));
        const double amax = e.diagnostics().maxAcceleration;
        // Cs = 1, Delta x = 1: relative to Cs^2 / Delta x.
        EXPECT_LT(amax, 1e-12) << s.label << " D=" << d << " p0=" << p0;
      }
}

TEST(EngineMomentum, ConservedOverHundredStepsOfPerturbedLattice) {
  for (int d = 1; d <= 3; ++d)
    for (const auto& s : allSchemes()) {
      RunSpec spec = latticeSpec(d, s, 0.5, 0.05, smallestLattice());
      Engine e = Engine::fromSpec(spec);
      double impulse = 0;  // sum over steps of dt sum_i m_i |a_i|: the scale of the round-off
      e.visit([&](auto& sim) {
        for (int q = 0; q < 100; ++q) {
          const double dt = sim.advance().dt;
          const auto& p = sim.particles();
          for (std::size_t i = 0; i < p.size(); ++i) impulse += dt * p.m[i] * p.a[i].norm();
        }
      });
      const Diagnostics dg = e.diagnostics();
      const double P = std::sqrt(dg.momentum[0] * dg.momentum[0] + dg.momentum[1] * dg.momentum[1] +
                                 dg.momentum[2] * dg.momentum[2]);
      ASSERT_GT(impulse, 1e-8) << s.label;  // the particles really were pushed
      EXPECT_LT(P / impulse, 1e-13) << s.label << " D=" << d;
    }
}

// Every registered scheme's pair function, as the passes reach it (schemes/scheme_kernels.hpp).
TEST(PairForces, EverySchemesPairTermIsAntisymmetric) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  const PairKernels<3> k(1.0, 3.0);
  const LinearEos eos{1.0, 1.2};
  for (const auto& sc : allSchemes())
    for (int t = 0; t < 20; ++t) {
      auto make = [&] {
        const Vec<3> v = Vec<3>(U(rng), U(rng), U(rng)) * 0.1;
        const double rho = 1 + 0.1 * U(rng);
        const Vec<3> gradV = Vec<3>(U(rng), U(rng), U(rng)) * 0.1;
        const Mat<3> A = Mat<3>::Random() * 0.1;
        return makePairParticle<3>(v, rho, eos.pressure(rho), gradV, Mat<3>(A + A.transpose()));
      };
      const PairParticle<3> a = make(), b = make();
      const Vec<3> r(0.9 * U(rng), 0.9 * U(rng), 0.9 * U(rng));
      SchemeOptions o;
      o.method = sc.method;
      o.interpolation = interpolationRule(sc.interpolation, paperSignRule(3));
      o.interfacePressure = sc.pstar;
      o.artificialViscosity = sc.viscosity;
      o.initialSpacing = 1.0;
      const auto pairScalar = schemeKernels(sc.method).of<3>().fluidPairScalar;
      const Vec<3> fab = pairScalar(a, b, r, r.squaredNorm(), k, o, eos) * r;
      const Vec<3> fba = pairScalar(b, a, Vec<3>(-r), r.squaredNorm(), k, o, eos) * Vec<3>(-r);
      EXPECT_LT((fab + fba).norm(), 1e-13 * (1 + fab.norm())) << sc.label;
      EXPECT_GT(fab.norm(), 0.0) << sc.label;
    }
}

// The state after `steps` steps with `threads` OpenMP threads: every field a step writes (x, v,
// rho, P; S and the continuity density for solids) as raw doubles, and the largest |S|.
struct StateDump {
  std::vector<double> values;
  double maxStress = 0;
};

StateDump stateAfter(const RunSpec& spec, int threads, int steps) {
  const int before = omp_get_max_threads();  // restored at the end, for the tests that follow
  omp_set_num_threads(threads);
  int team = 0;
#pragma omp parallel
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_EQ(team, threads) << "the OpenMP runtime did not give the requested team";
  StateDump out;
  Engine e = Engine::fromSpec(spec);
  e.visit([&](auto& sim) {
    for (int q = 0; q < steps; ++q) sim.advance();
    const auto& p = sim.particles();
    auto put = [&](const auto& m) { out.values.insert(out.values.end(), m.data(), m.data() + m.size()); };
    for (std::size_t i = 0; i < p.size(); ++i) {
      put(p.x[i]);
      put(p.v[i]);
      out.values.push_back(p.rho[i]);
      out.values.push_back(p.P[i]);
      if (p.isSolid()) put(p.S[i]), out.maxStress = std::max(out.maxStress, p.S[i].norm());
      if (p.evolvesDensity()) out.values.push_back(p.rhoEvolved[i]);
    }
  });
  omp_set_num_threads(before);
  return out;
}

void expectSameBits(const StateDump& a, const StateDump& b, const std::string& what) {
  ASSERT_EQ(a.values.size(), b.values.size()) << what;
  ASSERT_FALSE(a.values.empty()) << what;
  EXPECT_EQ(0, std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double))) << what;
}

TEST(EngineThreads, FluidsAreBitIdenticalWithOneAndTwoThreads) {
  // The standard path and Godunov SPH with the Riemann P* (a velocity-dependent interface pressure).
  for (int d = 1; d <= 3; ++d)
    for (const char* label : {"standard_as", "godunov/auto/riemann"}) {
      const SchemeCase s = schemeByLabel(label);
      const RunSpec spec = latticeSpec(d, s, -0.5, 0.05, smallestLattice() + 1);
      expectSameBits(stateAfter(spec, 1, 20), stateAfter(spec, 2, 20), s.label + " D=" + std::to_string(d));
    }
}

TEST(EngineSchemes, AreFoundByTheirLabel) {
  const SchemeCase r = schemeByLabel("godunov/auto/riemann"), m = schemeByLabel("godunov/auto/mean");
  EXPECT_EQ(r.method, Method::GodunovSPH);
  EXPECT_EQ(r.interpolation, InterpolationChoice::Auto);
  EXPECT_EQ(r.pstar, InterfacePressure::Riemann);
  EXPECT_EQ(m.pstar, InterfacePressure::Mean);
  EXPECT_EQ(schemeByLabel("standard_as").method, Method::ArtificialStressSPH);
  EXPECT_THROW(schemeByLabel("godunov/auto"), std::invalid_argument);
}

// A small 2-D plate with the scene's defaults for solids: bilinear surface gradient, shear damping,
// ghost clamp, continuity density, Riemann P*, auto interpolation.
TEST(EngineThreads, PlateIsBitIdenticalWithOneAndTwoThreads) {
  const RunSpec spec = smallPlateSpec(0.1, 0.02);
  const auto setup = std::get<SimulationSetup<2>>(buildSetup(spec));
  ASSERT_EQ(setup.velocityGradientCorrection, GradientCorrection::Bilinear);
  ASSERT_GT(setup.scheme.shearDamping, 0.0);
  ASSERT_FALSE(setup.clampGhosts.empty());
  ASSERT_TRUE(setup.particles.evolvesDensity());
  ASSERT_EQ(setup.scheme.interfacePressure, InterfacePressure::Riemann);
  const StateDump one = stateAfter(spec, 1, 40), two = stateAfter(spec, 2, 40);
  EXPECT_GT(one.maxStress, 0.0);  // the plate is really bending
  expectSameBits(one, two, "plate");
}

// The portable path of any x86-64, forced through the dispatcher, gives the runs of the best
// instruction set of this CPU bit for bit (simd/godunov_pair_lanes.hpp): the plate and fluid
// lattices with the SIMD-covered pair states (Riemann and mean P*).
TEST(EngineSimd, BaselinePathIsBitIdenticalToTheDispatchedOne) {
  std::vector<std::pair<std::string, RunSpec>> cases = {{"plate", smallPlateSpec(0.1, 0.02)}};
  for (int d = 1; d <= 3; ++d)
    for (const char* label : {"godunov/auto/riemann", "godunov/auto/mean"})
      cases.emplace_back(std::string(label) + " D=" + std::to_string(d),
                         latticeSpec(d, schemeByLabel(label), -0.5, 0.05, smallestLattice() + 1));
  for (const auto& [what, spec] : cases) {
    restrictSimdToBaseline(false);
    const std::string best = simdTargetName();
    const StateDump dispatched = stateAfter(spec, 1, 20);
    restrictSimdToBaseline(true);
    const StateDump baseline = stateAfter(spec, 1, 20);
    restrictSimdToBaseline(false);
    expectSameBits(dispatched, baseline, what + ": " + best + " against the baseline path");
  }
}

// Fourier coefficient of the first harmonic of rho/rho_bar - 1 (box length 1).
std::complex<double> firstHarmonic(const ParticleSet<1>& p) {
  double mean = 0;
  for (double r : p.rho) mean += r;
  mean /= p.size();
  std::complex<double> c = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    c += (p.rho[i] / mean - 1.0) * std::exp(std::complex<double>(0, -2 * M_PI * p.x[i][0]));
  return 2.0 * c / static_cast<double>(p.size());
}

TEST(EngineSoundWave, PositivePressureWavePropagatesAtCsAndKeepsItsShape) {
  // kappa = 4: with h = Delta x a cut-off of 3h sits exactly on a lattice shell, and neighbours
  // crossing it make the density sum jump by 2 m W(3h)/rho ~ 1.4e-4, a square wave of 8 % of a
  // 1e-3 amplitude; at 4h the jump is 2e-7 (docs/equations.md §1: kappa is an accuracy knob).
  RunSpec spec;
  spec.scene = "sound_wave";
  spec.sceneParameters = {{"n", 100}, {"p0", 0.5}, {"amplitude", 1e-3}};
  spec.method = Method::GodunovSPH;
  spec.interpolation = InterpolationChoice::Linear;
  spec.interfacePressure = InterfacePressure::Riemann;
  spec.kappa = 4.0;
  Engine e = Engine::fromSpec(spec);
  auto& sim = asDim<1>(e);
  const std::complex<double> c0 = firstHarmonic(sim.particles());
  EXPECT_NEAR(std::abs(c0), 1e-3, 1e-5);  // SPH smoothing reduces it by O((kh)^2) = 4e-3
  // Track the phase of the first harmonic through one period (T = 1): phase speed = -dphi/dt / k.
  double unwrapped = 0, lastPhase = std::arg(c0);
  const std::vector<double> rho0 = sim.particles().rho;
  while (sim.time() < 1.0 - 1e-12) {
    sim.advance(1.0 - sim.time());
    const double ph = std::arg(firstHarmonic(sim.particles()));
    double dph = ph - lastPhase;
    while (dph > M_PI) dph -= 2 * M_PI;
    while (dph < -M_PI) dph += 2 * M_PI;
    unwrapped += dph;
    lastPhase = ph;
  }
  const double speed = -unwrapped / (2 * M_PI * sim.time());
  EXPECT_NEAR(speed, 1.0, 0.01) << "phase speed / Cs";
  // Shape after one period: each particle is back at its place; compare the density perturbation
  // normalised by its first-harmonic amplitude (the Riemann solver's dissipation damps the wave,
  // which is reported separately), relative L2.
  const std::complex<double> c1 = firstHarmonic(sim.particles());
  auto meanOf = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  const double m0 = meanOf(rho0), m1 = meanOf(sim.particles().rho);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < rho0.size(); ++i) {
    const double a = (rho0[i] / m0 - 1) / std::abs(c0), b = (sim.particles().rho[i] / m1 - 1) / std::abs(c1);
    num += (a - b) * (a - b);
    den += a * a;
  }
  const double shapeError = std::sqrt(num / den);
  const double damping = std::abs(c1) / std::abs(c0);
  EXPECT_LT(shapeError, 0.05) << "relative L2 change of the normalised density profile after one period";
  EXPECT_GT(damping, 0.5);
  EXPECT_LT(damping, 1.0);  // the Riemann solver dissipates, it never amplifies
  std::printf("sound wave P0>0: phase speed %.5f Cs, shape change %.4f, amplitude ratio %.4f after one period\n",
              speed, shapeError, damping);
}

TEST(EngineInput, InvalidParametersNameTheField) {
  auto expectField = [](RunSpec spec, const std::string& field) {
    try {
      (void)buildSetup(spec);
      ADD_FAILURE() << "accepted invalid " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos);
    }
  };
  RunSpec base;
  base.sceneParameters = {{"n", 100}};
  RunSpec s = base;
  s.sceneParameters["eta"] = 0.0;  // non-positive h
  expectField(s, "scene_parameters.eta");
  s = base;
  s.sceneParameters["n"] = -5;
  expectField(s, "scene_parameters.n");
  s = base;
  s.sceneParameters["cs"] = -1;
  expectField(s, "scene_parameters.cs");
  s = base;
  s.tEnd = 0;
  expectField(s, "t_end");
  s = base;
  s.tEnd = std::nan("");
  expectField(s, "t_end");
  s = base;
  s.sceneParameters["amplitude"] = std::nan("");
  expectField(s, "scene_parameters.amplitude");
  s = base;
  s.kappa = 1.5;
  expectField(s, "kappa");
  s = base;
  s.scene = "no_such_scene";
  expectField(s, "scene");
  s = base;
  s.sceneParameters["bogus"] = 1;
  expectField(s, "scene_parameters.bogus");
  s = base;
  s.dimension = 3;  // sound_wave is 1-D only
  expectField(s, "dimension");
  s = base;
  s.sceneParameters["n"] = 16;  // box of 16 particles, cut-off 4.24 dx at kappa = 3: still fits
  EXPECT_NO_THROW((void)buildSetup(s));
  s.kappa = 6;  // 2 * 6 sqrt(2) dx > 16 dx: box too small for the cut-off
  expectField(s, "scene");
  try {
    (void)parseMethod("sph2000");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "method");
  }
  try {
    (void)parseInterpolation("septic");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "interpolation");
  }
}

}  // namespace
}  // namespace gsph
