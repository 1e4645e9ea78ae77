// Grid-scale shear damping of the Godunov solid scheme (shearDampingAcceleration): the pair
// function alone, then in the engine on a plate body: it leaves every linear velocity field
// untouched and takes energy out of the particle-scale shear mode.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gsph/engine.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "gsph/schemes/pair_forces.hpp"

namespace gsph {
namespace {

constexpr double kRho = 1000.0, kMu = 7.157e5, kAlpha = 5.0;

Mat<3> randomMatrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat<3> A;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) A(r, c) = u(rng);
  return A;
}

Vec<3> randomVector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

TEST(ShearDampingPair, VanishesForEveryLinearVelocityField) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat<3> A = randomMatrix(rng);  // any gradient: strain, shear, rigid rotation
    const Vec<3> v0 = randomVector(rng), xi = randomVector(rng), xj = randomVector(rng);
    const Vec<3> vi = v0 + A * xi, vj = v0 + A * xj;
    const Vec<3> a = shearDampingAcceleration<3>(vi, vj, A, A, Vec<3>(xi - xj), -0.7, kRho, kMu, kAlpha);
    const double scale = kAlpha * kRho * std::sqrt(kMu / kRho) * 0.7 * (xi - xj).norm() * (vj - vi).norm();
    EXPECT_LT(a.norm(), 1e-13 * scale) << trial;
  }
}

TEST(ShearDampingPair, AntisymmetricTangentialAndDissipative) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec<3> vi = randomVector(rng), vj = randomVector(rng), xij = randomVector(rng);
    const Mat<3> Li = randomMatrix(rng), Lj = randomMatrix(rng);
    const double F = -0.3 - trial * 0.01;
    const Vec<3> aij = shearDampingAcceleration<3>(vi, vj, Li, Lj, xij, F, kRho, kMu, kAlpha);
    const Vec<3> aji = shearDampingAcceleration<3>(vj, vi, Lj, Li, Vec<3>(-xij), F, kRho, kMu, kAlpha);
    EXPECT_LT((aij + aji).norm(), 1e-12 * aij.norm()) << trial;  // momentum conserved pair by pair
    EXPECT_LT(std::abs(aij.dot(xij)), 1e-12 * aij.norm() * xij.norm()) << trial;  // normal to the pair axis
    // Without the reconstruction (L = 0) the pair's power m (v_i . a_ij + v_j . a_ji) is
    // -alpha rho c_T |x| |F| |dv_t|^2 <= 0, with dv_t the tangential relative velocity.
    const Vec<3> a0 = shearDampingAcceleration<3>(vi, vj, Mat<3>::Zero(), Mat<3>::Zero(), xij, F, kRho, kMu, kAlpha);
    const Vec<3> a0ji =
        shearDampingAcceleration<3>(vj, vi, Mat<3>::Zero(), Mat<3>::Zero(), Vec<3>(-xij), F, kRho, kMu, kAlpha);
    Vec<3> dvt = vj - vi;
    dvt -= (dvt.dot(xij) / xij.squaredNorm()) * xij;
    const double expected = -kAlpha * kRho * std::sqrt(kMu / kRho) * xij.norm() * std::abs(F) * dvt.squaredNorm();
    EXPECT_NEAR(vi.dot(a0) + vj.dot(a0ji), expected, 1e-12 * std::abs(expected)) << trial;
  }
  // A purely normal relative velocity is not damped (the Riemann P* handles it).
  const Vec<3> x{0.3, -0.2, 0.1};
  EXPECT_EQ(shearDampingAcceleration<3>(Vec<3>::Zero(), Vec<3>(2.0 * x), Mat<3>::Zero(), Mat<3>::Zero(), x, -0.5, kRho,
                                        kMu, kAlpha)
                .norm(),
            0.0);
}

// A free 2-D block (the plate scene without clamp) with a prescribed velocity field: the
// accelerations with and without the damping, from the engine's first evaluation.
struct DampingPair {
  std::vector<Vec<2>> withDamping, without;
  ParticleSet<2> particles;
};

template <class VelocityField>
DampingPair accelerations(VelocityField field) {
  DampingPair out;
  for (double alpha : {kAlpha, 0.0}) {
    RunSpec spec;
    spec.scene = "plate";
    spec.dimension = 2;
    spec.allowUnstable = true;
    spec.sceneParameters = {{"n_thickness", 6}, {"length", 0.04}, {"clamp", 0.0}, {"vf", 0.0}, {"shear_damping", alpha}};
    auto s = std::get<SimulationSetup<2>>(buildSetup(spec));
    for (std::size_t i = 0; i < s.particles.size(); ++i) s.particles.v[i] = field(s.particles.x[i], i);
    Simulation<2> sim(s);
    (alpha > 0 ? out.withDamping : out.without) = sim.particles().a;
    out.particles = sim.particles();
  }
  return out;
}

TEST(ShearDampingEngine, LinearVelocityFieldsAreNotDamped) {
  // Rotation plus stretch plus shear: the surface-corrected gradient is exact for it (G = 3 gives
  // order 1 or 2 everywhere), so the reconstruction explains every pair's relative velocity.
  Mat<2> A;
  A << 0.8, -2.5, 3.1, -0.4;
  const DampingPair r = accelerations([&](const Vec<2>& x, std::size_t) { return Vec<2>(Vec<2>(0.1, 0.2) + A * x); });
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < r.without.size(); ++i) {
    diff = std::max(diff, (r.withDamping[i] - r.without[i]).norm());
    scale = std::max(scale, r.without[i].norm());
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(diff, 1e-9 * scale);
}

TEST(ShearDampingEngine, ParticleScaleShearLosesEnergy) {
  // v_x alternating layer by layer across the thickness: a shear mode at the particle scale.
  const double dx = 0.02 / 6;
  const DampingPair r = accelerations([&](const Vec<2>& x, std::size_t) {
    const long layer = std::lround(std::floor((x[1] + 0.01) / dx));
    return Vec<2>(layer % 2 == 0 ? 0.01 : -0.01, 0.0);
  });
  double power = 0, scale = 0;
  for (std::size_t i = 0; i < r.particles.size(); ++i) {
    power += r.particles.m[i] * r.particles.v[i].dot(r.withDamping[i] - r.without[i]);
    scale += r.particles.m[i] * r.particles.v[i].norm() * (r.withDamping[i] - r.without[i]).norm();
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(power, -0.5 * scale);  // the damping force opposes the noise almost everywhere
}

TEST(ShearDampingEngine, ExplicitLimitIsRefusedWithTheField) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = 2;
  spec.allowUnstable = true;
  spec.cfl = 0.7;
  spec.sceneParameters = {{"n_thickness", 4}, {"shear_damping", 10.0}};
  try {
    buildSetup(spec);
    FAIL() << "alpha_s C_cfl c_T / c_L = 2.9 must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "scene_parameters.shear_damping");
  }
  spec.cfl = 0.5;
  EXPECT_NO_THROW(buildSetup(spec));  // 2.07: measured stable (docs/elastic.md)
}

// The damping subtracts the gradient's own field from the pair jump, so it needs a gradient that
// is right at the free surfaces: with the plain sum (gradient_correction 0) it is refused.
TEST(ShearDampingEngine, PlainGradientWithDampingIsRefusedWithTheField) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = 2;
  spec.sceneParameters = {{"n_thickness", 4}, {"gradient_correction", 0}};
  try {
    buildSetup(spec);
    FAIL() << "shear_damping 5 with gradient_correction 0 must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "scene_parameters.shear_damping");
  }
  spec.sceneParameters["shear_damping"] = 0.0;
  spec.sceneParameters["clamp_ghosts"] = 0.0;  // the ghost clamp needs the corrected gradient too
  EXPECT_NO_THROW(buildSetup(spec));
  // Standard SPH has no shear damping (and by default no ghost clamp), so neither default matters there.
  spec.sceneParameters.erase("clamp_ghosts");
  spec.sceneParameters.erase("shear_damping");
  spec.method = Method::StandardSPH;
  EXPECT_NO_THROW(buildSetup(spec));
}

}  // namespace
}  // namespace gsph
