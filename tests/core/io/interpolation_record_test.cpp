// The interpolation rule a run resolves (auto -> the stability table's sign rule, a fixed choice
// -> one interpolation without the safeguard) is the setup's, and every snapshot records it.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/engine.hpp"
#include "gsph/io/snapshot.hpp"

namespace gsph {
namespace {

RunSpec soundWave(InterpolationChoice choice) {
  RunSpec s;
  s.scene = "sound_wave";
  s.sceneParameters = {{"n", 64}, {"eta", 1.0}};
  s.interpolation = choice;
  s.kappa = 4.0;
  s.tEnd = 1e-3;
  return s;
}

std::string runAttr(const std::filesystem::path& path, const char* name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t g = H5Gopen2(f, "run", H5P_DEFAULT);
  const hid_t a = H5Aopen(g, name, H5P_DEFAULT);
  const hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(t) == H5T_STRING) {
    std::string s(H5Tget_size(t), '\0');
    H5Aread(a, t, s.data());
    out = s.c_str();
  } else {
    long long v = 0;
    H5Aread(a, H5T_NATIVE_LLONG, &v);
    out = std::to_string(v);
  }
  H5Tclose(t);
  H5Aclose(a);
  H5Gclose(g);
  H5Fclose(f);
  return out;
}

std::filesystem::path snapshotOf(const RunSpec& spec, const char* name) {
  const auto path = std::filesystem::temp_directory_path() / name;
  const Engine e = Engine::fromSpec(spec);
  io::writeSnapshot(path, e, spec, io::SnapshotKind::Snapshot, 0);
  return path;
}

TEST(InterpolationRecord, AutoIsTheTableRuleWithTheSafeguard) {
  const RunSpec spec = soundWave(InterpolationChoice::Auto);
  const auto setup = std::get<SimulationSetup<1>>(buildSetup(spec));
  const AutoRuleResult table = stableSignRule(1, 1.0, 4.0);
  ASSERT_TRUE(table.positiveStable && table.nonPositiveStable);
  EXPECT_EQ(setup.scheme.interpolation.positive, table.rule.positive);
  EXPECT_EQ(setup.scheme.interpolation.nonPositive, table.rule.nonPositive);
  EXPECT_TRUE(setup.scheme.interpolation.safeguard);
  const auto path = snapshotOf(spec, "gsph_interpolation_record_auto.h5");
  EXPECT_EQ(runAttr(path, "interpolation"), "auto");
  EXPECT_EQ(runAttr(path, "interpolation_positive"), std::string(toString(table.rule.positive)));
  EXPECT_EQ(runAttr(path, "interpolation_non_positive"), std::string(toString(table.rule.nonPositive)));
  EXPECT_EQ(runAttr(path, "interpolation_safeguard"), "1");
  std::filesystem::remove(path);
  std::filesystem::remove(std::filesystem::path(path).replace_extension(".xmf"));
}

TEST(InterpolationRecord, AFixedChoiceIsOneInterpolationWithoutTheSafeguard) {
  const std::pair<InterpolationChoice, Interpolation> cases[] = {{InterpolationChoice::Linear, Interpolation::Linear},
                                                                 {InterpolationChoice::Cubic, Interpolation::Cubic},
                                                                 {InterpolationChoice::Quintic, Interpolation::Quintic}};
  for (const auto& [choice, pure] : cases) {
    const RunSpec spec = soundWave(choice);
    const InterpolationRule rule = std::get<SimulationSetup<1>>(buildSetup(spec)).scheme.interpolation;
    EXPECT_EQ(rule, (InterpolationRule{pure, pure, false})) << toString(choice);
    const auto path = snapshotOf(spec, "gsph_interpolation_record_fixed.h5");
    EXPECT_EQ(runAttr(path, "interpolation"), std::string(toString(choice)));
    EXPECT_EQ(runAttr(path, "interpolation_positive"), std::string(toString(pure)));
    EXPECT_EQ(runAttr(path, "interpolation_non_positive"), std::string(toString(pure)));
    EXPECT_EQ(runAttr(path, "interpolation_safeguard"), "0");
    std::filesystem::remove(path);
    std::filesystem::remove(std::filesystem::path(path).replace_extension(".xmf"));
  }
}

}  // namespace
}  // namespace gsph
