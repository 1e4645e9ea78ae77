// `auto` for elastic solids from the solid stability table and the refusal of solid jobs predicted
// unstable over their pressure range (setup/solid_scheme.hpp, docs/solid_stability.md).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gsph/analysis/run_verdict.hpp"
#include "gsph/analysis/solid_growth.hpp"
#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/setup/setup.hpp"
#include "gsph/setup/solid_scheme.hpp"
#include "gsph/simulation.hpp"

namespace gsph {
namespace {

struct File {
  hid_t id;
  explicit File(const std::string& path) : id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {}
  ~File() { H5Fclose(id); }
  void dataset(const std::string& name, const std::vector<hsize_t>& dims, const std::vector<double>& v) {
    hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
    hid_t ds = H5Dcreate2(id, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(ds);
    H5Sclose(space);
  }
  void attr(const std::string& name, const std::vector<double>& v) {
    const hsize_t n = v.size();
    hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
    hid_t a = H5Acreate2(id, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, v.data());
    H5Aclose(a);
    H5Sclose(space);
  }
};

// A periodic 2-D or 3-D solid lattice (Delta x = h = Cs = rho = 1) under the isotropic pre-stress
// P0 rho Cs^2 (rho0_eos = 1 - P0, so P = Cs^2 (rho - rho0_eos) = P0), mu / K = the plate's, at rest.
std::string writePreStressedBlock(int n, double p0, int d = 2) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("gsph_solid_auto_" + std::to_string(::getpid()) + ".h5")).string();
  File f(path);
  std::vector<double> x, m, S, rho;
  const int nz = d == 3 ? n : 1;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int c = 0; c < nz; ++c) {
        x.push_back(a + 0.5), x.push_back(b + 0.5);
        if (d == 3) x.push_back(c + 0.5);
        m.push_back(1.0);
        rho.push_back(1.0);
        for (int e = 0; e < d * d; ++e) S.push_back(0.0);
      }
  const hsize_t N = static_cast<hsize_t>(n * n * nz), D = static_cast<hsize_t>(d);
  f.attr("dimension", {double(d)});
  f.dataset("position", {N, D}, x);
  f.dataset("mass", {N}, m);
  f.dataset("density", {N}, rho);
  f.dataset("stress_deviatoric", {N, D, D}, S);
  f.attr("h", {1.0});
  f.attr("cs", {1.0});
  f.attr("rho0_eos", {1.0 - p0});
  f.attr("rho0", {1.0 - p0});
  f.attr("dx", {1.0});
  f.attr("box_lower", std::vector<double>(D, 0.0));
  f.attr("box_length", std::vector<double>(D, double(n)));
  f.attr("box_periodic", std::vector<double>(D, 1.0));
  const double nu = 0.3975;
  f.attr("youngs_modulus", {2.0 * kPlateShearRatio * (1.0 + nu)});  // mu = E / (2 (1 + nu)) = 0.22 rho Cs^2
  f.attr("poisson_ratio", {nu});
  return path;
}

RunSpec blockSpec(const std::string& path) {
  RunSpec s;
  s.scene = "initial_conditions";
  s.inputFile = path;
  s.kappa = 4.05;  // as the growth runs (no lattice shell on the cut-off)
  return s;
}

// The plate's range is derived from its start: P = 0 and the largest velocity v_max (V_f c0 at the
// plate's end, the last particle half a spacing short of it), so the amplitude
// c_L v_max / Cs^2 = sqrt(1 + 4 mu / (3 K)) v_max / c0 (Cs = c0). The fluid rule (linear / cubic) is stable
// there at G = 4 and is kept, with the order.
TEST(SolidAutoRule, PlateKeepsItsSchemeOverItsDerivedRange) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = 2;
  spec.sceneParameters = {{"n_thickness", 4}};
  const AnySetup setup = buildSetup(spec);
  const auto& s = std::get<SimulationSetup<2>>(setup);
  ASSERT_TRUE(s.solidPressureRange.has_value());
  double vmax = 0;
  for (const Vec<2>& v : s.particles.v) vmax = std::max(vmax, v.norm());
  EXPECT_GT(vmax, 0.95 * 0.05 * s.eos.Cs);
  EXPECT_LE(vmax, 0.05 * s.eos.Cs);
  const double expected = std::sqrt(1.0 + 4.0 * kPlateShearRatio / 3.0) * vmax / s.eos.Cs;
  EXPECT_NEAR(s.solidPressureRange->amplitude, expected, 1e-9);
  EXPECT_NEAR(s.solidPressureRange->low, -expected, 1e-9);
  EXPECT_NEAR(s.solidPressureRange->high, expected, 1e-9);
  EXPECT_EQ(s.scheme.interpolation.positive, Interpolation::Linear);
  EXPECT_EQ(s.scheme.interpolation.nonPositive, Interpolation::Cubic);
  EXPECT_EQ(s.velocityGradientCorrection, GradientCorrection::Bilinear);
  const RunVerdict v = runVerdict(setup, InterpolationChoice::Auto, {true, true});
  EXPECT_FALSE(v.warns()) << v.warning();
  EXPECT_NE(v.note.find("solid table"), std::string::npos) << v.note;
}

// The range is read from the continuity density without building the engine; it equals what the
// engine's first evaluation leaves in rho and P (density pass, §5), to the last bit.
TEST(SolidAutoRule, DerivedRangeIsTheEnginesStartingState) {
  const std::string path = writePreStressedBlock(12, -0.4);
  RunSpec spec = blockSpec(path);
  spec.interpolation = InterpolationChoice::Linear;
  spec.allowUnstable = true;
  AnySetup setup = buildSetup(spec);
  auto& s = std::get<SimulationSetup<2>>(setup);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.rhoEvolved[i] *= 1.0 + 0.01 * std::sin(1.7 * double(i));
    s.particles.v[i] = Vec<2>(0.02 * std::cos(0.9 * double(i)), 0.0);
  }
  const SolidPressureRange r = solidPressureRangeOf(s, {});
  const Simulation<2> sim(s);
  const ParticleSet<2>& p = sim.particles();
  double lo = 1e300, hi = -1e300, vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.P[i] / p.rho[i]);  // Cs = 1
    hi = std::max(hi, p.P[i] / p.rho[i]);
    vmax = std::max(vmax, p.v[i].norm());
  }
  EXPECT_LT(lo, -0.405);
  EXPECT_EQ(r.initialLow, lo);
  EXPECT_EQ(r.initialHigh, hi);
  EXPECT_EQ(r.amplitude, (s.signalSpeed > 0 ? s.signalSpeed : 1.0) * vmax);
  std::filesystem::remove(path);
}

// Under P0 = -0.5 no interpolation is stable at the default order 4 (docs/solid_stability.md), so
// auto takes order 1 with quintic at P <= 0; the engine's own time integration of a perturbed
// lattice with that scheme stays bounded, while the fluid rule's choice (cubic, order 4) grows at
// the predicted rate (within 10 %).
TEST(SolidAutoRuleIntegration, PreStressedBlockIsStableWithAutoAndGrowsWithTheFluidRule) {
  const std::string path = writePreStressedBlock(12, -0.5);
  const AnySetup setup = buildSetup(blockSpec(path));
  const auto& s = std::get<SimulationSetup<2>>(setup);
  ASSERT_TRUE(s.solidPressureRange.has_value());
  EXPECT_NEAR(s.solidPressureRange->low, -0.5, 1e-9);
  EXPECT_NEAR(s.solidPressureRange->high, -0.5, 1e-9);
  EXPECT_EQ(s.velocityGradientCorrection, GradientCorrection::Linear);
  EXPECT_EQ(s.scheme.interpolation.nonPositive, Interpolation::Quintic);
  EXPECT_EQ(s.scheme.shearDamping, 5.0);
  EXPECT_FALSE(runVerdict(setup, InterpolationChoice::Auto, {true, true}).warns());
  std::filesystem::remove(path);

  SolidGrowthSpec g;
  g.scheme.dimension = 2;
  g.scheme.interfacePressure = InterfacePressure::Riemann;
  g.scheme.mu = kPlateShearRatio;
  g.scheme.shearDamping = 5.0;
  g.scheme.p0 = -0.5;
  g.scheme.kappa = 4.05;
  g.n = 16;  // at n = 12 the late growth of the stable case's oscillation came out 0.50 against 0.41
  g.tMax = 100;
  g.scheme.interpolation = InterpolationChoice::Quintic;
  g.scheme.gradientCorrection = GradientCorrection::Linear;
  const SolidGrowthMeasurement stable = measureSolidGrowth(g);
  EXPECT_LT(stable.predictedRate, kSolidUnstableRate);
  EXPECT_TRUE(stable.pass) << "late ln growth " << stable.lnLateGrowth;
  // The displacement oscillates about the balance of the unperturbed rho and S (solid_growth.hpp)
  // and exceeds its start (n = 16: ln 2.39), but does not grow from the first half to the second.

  g.n = 12;
  g.scheme.interpolation = InterpolationChoice::Cubic;
  g.scheme.gradientCorrection = GradientCorrection::Bilinear;
  const SolidGrowthMeasurement fluidRule = measureSolidGrowth(g);
  EXPECT_GT(fluidRule.predictedRate, 0.05);
  EXPECT_TRUE(fluidRule.pass) << "predicted " << fluidRule.predictedRate << " measured " << fluidRule.measuredRate;
  EXPECT_NEAR(fluidRule.measuredRate / fluidRule.predictedRate, 1.0, 0.1);
}

// 3-D: the solid table's rows (5 k along [100], [110], [111] at kappa = 3.5) at job start. Under
// P0 = -0.3 no interpolation is stable at order 4 (cubic to |P0| = 0.11, quintic to 0.23, linear
// at no tension; docs/solid_stability.md), so auto takes order 1 with the quintic (stable to 0.74),
// as in 2-D at -0.5. A fixed cubic at order 4 is tolerated at -0.3 (growth below 0.05 Cs/dx to 0.39)
// and refused at -0.6.
TEST(SolidAutoRuleIntegration, PreStressedBlockIn3dTakesTheQuintic) {
  const std::string path = writePreStressedBlock(10, -0.3, 3);
  RunSpec spec = blockSpec(path);
  spec.kappa = 3.5;  // no lattice shell on the cut-off (sqrt(2) kappa h = 4.95: a box of 10)
  const AnySetup setup = buildSetup(spec);
  const auto& s = std::get<SimulationSetup<3>>(setup);
  ASSERT_TRUE(s.solidPressureRange.has_value());
  EXPECT_NEAR(s.solidPressureRange->low, -0.3, 1e-9);
  EXPECT_EQ(s.velocityGradientCorrection, GradientCorrection::Linear);
  EXPECT_EQ(s.scheme.interpolation.nonPositive, Interpolation::Quintic);
  const RunVerdict v = runVerdict(setup, InterpolationChoice::Auto, {true, true});
  EXPECT_FALSE(v.warns()) << v.warning();
  EXPECT_NE(v.note.find("3-D"), std::string::npos) << v.note;
  spec.interpolation = InterpolationChoice::Cubic;
  EXPECT_TRUE(runVerdict(buildSetup(spec), InterpolationChoice::Cubic, {true, true}).signs[1].tolerated);
  std::filesystem::remove(path);
  spec.inputFile = writePreStressedBlock(10, -0.6, 3);
  try {
    buildSetup(spec);
    ADD_FAILURE() << "cubic at order 4 under P0 = -0.6 in 3-D must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "interpolation");
    EXPECT_NE(std::string(e.what()).find("cubic"), std::string::npos) << e.what();
  }
  std::filesystem::remove(spec.inputFile);
}

// A fixed interpolation predicted unstable over the job's range is refused, naming the field,
// unless allow_unstable; a declared range is checked.
TEST(SolidAutoRule, RefusesASolidPredictedUnstableOverItsRange) {
  const std::string path = writePreStressedBlock(12, -0.5);
  RunSpec spec = blockSpec(path);
  spec.interpolation = InterpolationChoice::Cubic;
  try {
    buildSetup(spec);
    ADD_FAILURE() << "cubic at order 4 under P0 = -0.5 must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "interpolation");
    EXPECT_NE(std::string(e.what()).find("allow_unstable"), std::string::npos) << e.what();
  }
  spec.allowUnstable = true;
  const AnySetup setup = buildSetup(spec);
  EXPECT_TRUE(runVerdict(setup, InterpolationChoice::Cubic, {true, true}).warns());
  spec.allowUnstable = false;
  spec.interpolation = InterpolationChoice::Auto;
  spec.pressureRange = {-0.5, 0.95};
  try {
    buildSetup(spec);
    ADD_FAILURE() << "a range beyond 0.9 must be refused";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "pressure_range");
  }
  spec.pressureRange = {0.1, -0.1};
  EXPECT_THROW(buildSetup(spec), InvalidArgument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gsph
