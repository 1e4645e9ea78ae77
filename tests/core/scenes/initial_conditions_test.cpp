// initial_conditions scene: particles from a user's HDF5 file, validated on load.
#include <gtest/gtest.h>

#include <algorithm>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>
#include <vector>

#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "gsph/scenes/solid_options.hpp"
#include "gsph/setup/setup.hpp"

namespace gsph {
namespace {

// Minimal HDF5 writer for the test files.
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

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("gsph_ic_" + std::to_string(::getpid()) + "_" + name)).string();
}

// A 2-D solid block of 12 x 12 particles with a uniform pre-stress, one clamped row.
void writeBlock(const std::string& path, bool withStress, bool withMaterial = true) {
  File f(path);
  const int n = 12;
  std::vector<double> x, v, m, fixed, S, ids;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      x.push_back(a * 0.1), x.push_back(b * 0.1);
      v.push_back(0.01 * b), v.push_back(0.0);
      m.push_back(0.01 * 1000);
      fixed.push_back(b == 0 ? 1 : 0);
      ids.push_back(1000 + a * n + b);
      for (double s : {5.0, 1.0, 1.0, -5.0}) S.push_back(s);
    }
  const hsize_t N = n * n;
  f.attr("dimension", {2});
  f.dataset("position", {N, 2}, x);
  f.dataset("velocity", {N, 2}, v);
  f.dataset("mass", {N}, m);
  f.dataset("fixed", {N}, fixed);
  f.dataset("ids", {N}, ids);
  if (withStress) f.dataset("stress_deviatoric", {N, 2, 2}, S);
  f.attr("h", {0.1});
  f.attr("cs", {50.0});
  f.attr("rho0_eos", {1000.0});
  f.attr("dx", {0.1});
  if (withMaterial) {
    f.attr("youngs_modulus", {2e6});
    f.attr("poisson_ratio", {0.3});
  }
}

RunSpec icSpec(const std::string& path) {
  RunSpec s;
  s.scene = "initial_conditions";
  s.inputFile = path;
  return s;
}

TEST(InitialConditionsScene, LoadsASolidBlockFromHdf5) {
  const std::string path = tempPath("block.h5");
  writeBlock(path, true);
  const AnySetup setup = buildSetup(icSpec(path));
  ASSERT_EQ(setup.index(), 1u);  // the file's dimension, 2
  const auto& s = std::get<SimulationSetup<2>>(setup);
  ASSERT_EQ(s.particles.size(), 144u);
  EXPECT_EQ(s.particles.x[13], Vec<2>(0.1, 0.1));
  EXPECT_EQ(s.particles.v[13], Vec<2>(0.01, 0.0));
  EXPECT_EQ(s.particles.id[13], 1013);
  EXPECT_EQ(s.particles.fixed[12], 1);
  EXPECT_EQ(s.particles.fixed[13], 0);
  EXPECT_EQ(s.particles.S[7](0, 1), 1.0);
  EXPECT_EQ(s.particles.S[7](1, 1), -5.0);
  ASSERT_TRUE(s.material.has_value());
  EXPECT_DOUBLE_EQ(s.signalSpeed, s.material->longitudinalSpeed());
  EXPECT_EQ(s.particles.rhoEvolved.size(), 144u);  // solids default to the continuity density
  EXPECT_EQ(s.kernel.h, 0.1);
  Simulation<2> sim(s);
  sim.advance();
  EXPECT_FALSE(sim.firstNonFinite().has_value());
  std::filesystem::remove(path);
}

std::string errorOf(const RunSpec& spec) {
  try {
    buildSetup(spec);
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), spec.dimension ? "dimension" : "input_file");
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(InitialConditionsScene, BadFilesGetErrorsNamingTheProblem) {
  EXPECT_NE(errorOf(icSpec("")).find("needs input_file"), std::string::npos);
  EXPECT_NE(errorOf(icSpec(tempPath("missing.h5"))).find("no such file"), std::string::npos);
  const std::string path = tempPath("bad.h5");
  {
    File f(path);
    f.attr("dimension", {2});
    f.dataset("position", {4, 2}, std::vector<double>(8, 0.0));
  }
  EXPECT_NE(errorOf(icSpec(path)).find("missing dataset 'mass'"), std::string::npos);
  {
    File f(path);
    f.attr("dimension", {2});
    f.dataset("position", {4, 2}, {0, 0, 1, 0, 0, 1, 1, 1});
    f.dataset("mass", {3}, {1, 1, 1});
  }
  EXPECT_NE(errorOf(icSpec(path)).find("dataset 'mass' has shape [3], expected [4]"), std::string::npos);
  {
    File f(path);
    f.attr("dimension", {2});
    f.dataset("position", {4, 3}, std::vector<double>(12, 0.0));
  }
  EXPECT_NE(errorOf(icSpec(path)).find("'position' has shape [4, 3], expected [4, 2]"), std::string::npos);
  {
    File f(path);
    f.attr("dimension", {2});
    f.dataset("position", {4, 2}, {0, 0, 1, 0, 0, 1, 1, 1});
    f.dataset("mass", {4}, {1, 1, 1, 1});
  }
  EXPECT_NE(errorOf(icSpec(path)).find("missing attribute 'h'"), std::string::npos);
  writeBlock(path, true, false);
  EXPECT_NE(errorOf(icSpec(path)).find("missing attribute 'youngs_modulus'"), std::string::npos);
  {
    File f(path);
    f.attr("dimension", {4});
  }
  EXPECT_NE(errorOf(icSpec(path)).find("'dimension' must be 1, 2 or 3"), std::string::npos);
  {
    std::ofstream(path) << "not hdf5";
  }
  EXPECT_NE(errorOf(icSpec(path)).find("not a readable HDF5 file"), std::string::npos);
  writeBlock(path, false);
  RunSpec wrongDim = icSpec(path);
  wrongDim.dimension = 3;
  EXPECT_NE(errorOf(wrongDim).find("2-D configuration"), std::string::npos);
  std::filesystem::remove(path);
}

// Solid options in the file: a name (string attribute) or the number (scenes/solid_options.hpp).
void writeStringAttr(const std::string& path, const char* name, const std::string& value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.data());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
}

TEST(InitialConditionsScene, SolidOptionsTakeNamesOrNumbers) {
  const std::string path = tempPath("options.h5");
  writeBlock(path, true);
  EXPECT_EQ(std::get<SimulationSetup<2>>(buildSetup(icSpec(path))).velocityGradientCorrection,
            GradientCorrection::Bilinear);  // the solids' default
  writeStringAttr(path, "gradient_correction", "linear");
  EXPECT_EQ(std::get<SimulationSetup<2>>(buildSetup(icSpec(path))).velocityGradientCorrection, GradientCorrection::Linear);
  writeBlock(path, true);
  writeStringAttr(path, "gradient_correction", "cubic");
  // The error names the attribute and lists the allowed names with their numbers.
  auto expectRefused = [&](const char* listed) {
    try {
      buildSetup(icSpec(path));
      ADD_FAILURE() << "accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.field(), "input_file.gradient_correction");
      EXPECT_NE(std::string(e.what()).find(listed), std::string::npos) << e.what();
    }
  };
  expectRefused("bilinear (4)");
  {
    writeBlock(path, true);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "gradient_correction", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    const double seven = 7;
    H5Awrite(a, H5T_NATIVE_DOUBLE, &seven);
    H5Aclose(a);
    H5Sclose(space);
    H5Fclose(f);
  }
  expectRefused("plain (0)");
  std::filesystem::remove(path);
}

// The plate's parameters are the declarations: defaults, ranges and the listed names.
TEST(SolidOptions, PlateParametersComeFromTheDeclarations) {
  const auto& params = findScene("plate").info.parameters;
  for (const SolidOption* o : {&gradientCorrectionOption(), &clampGhostsOption(), &shearDampingOption()}) {
    const auto it = std::find_if(params.begin(), params.end(), [&](const ParameterInfo& p) { return p.name == o->name; });
    ASSERT_NE(it, params.end()) << o->name;
    EXPECT_EQ(it->defaultValue, o->defaultValue);
    for (const OptionValue& v : o->values) {
      EXPECT_NE(it->doc.find(std::string(v.name)), std::string::npos) << v.name;
      EXPECT_EQ(o->fromName(v.name, "f"), v.number);
      EXPECT_GE(v.number, it->min);
      EXPECT_LE(v.number, it->max);
    }
  }
  EXPECT_EQ(gradientCorrectionOption().defaultValue, 4);  // bilinear, as before
  EXPECT_EQ(clampGhostsOption().fromName("auto", "f"), -1);
  EXPECT_EQ(toString(GradientCorrection::SignAware), "sign_aware");
  EXPECT_THROW(shearDampingOption().fromNumber(11, "shear_damping"), InvalidArgument);
}

}  // namespace
}  // namespace gsph
