// Solid options by name through the service (JobSpec.scene_options): a name runs the same job as
// its number in scene_parameters, bad keys and names are INVALID_ARGUMENT naming the field, the
// spec JSON of `gsphd run` takes them, ListScenes lists the names, and the stored spec keeps them
// (with the job's interpolation rule) across a restart.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include "service_util.hpp"
#include "status.hpp"

namespace gsph::server {
namespace {

using namespace svctest;

// The smallest plate: 2-D, 4 particles across (200 particles), a few steps.
v1::JobSpec tinyPlate() {
  v1::JobSpec s;
  s.set_scene("plate");
  s.set_dimension(2);
  (*s.mutable_scene_parameters())["n_thickness"] = 4;
  s.mutable_scheme()->set_method("godunov");
  s.mutable_scheme()->set_interpolation("linear");
  s.set_t_end(2e-4);
  return s;
}

// A double attribute of the snapshot's /run group (io/snapshot.cpp writes every resolved scene parameter).
double runAttribute(const fs::path& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  const hid_t a = H5Aopen_by_name(f, "run", name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  double v = -99;
  EXPECT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, &v), 0) << name;
  H5Aclose(a);
  H5Fclose(f);
  return v;
}

fs::path finalSnapshot(const fs::path& dir) {
  fs::path last;
  for (const auto& f : resultFiles(dir))
    if (fs::path(f).extension() == ".h5") last = dir / f;  // sorted: the last is the final state
  return last;
}

TEST(SceneOptionsIntegration, NameRunsTheSameJobAsItsNumber) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  v1::JobSpec byName = tinyPlate(), byNumber = tinyPlate(), byDefault = tinyPlate();
  (*byName.mutable_scene_options())["gradient_correction"] = "linear";
  (*byNumber.mutable_scene_parameters())["gradient_correction"] = 1;
  std::string idName, idNumber, idDefault;
  {
    Server s(options(data));
    idName = submit(*s.stub, byName).id();
    idNumber = submit(*s.stub, byNumber).id();
    idDefault = submit(*s.stub, byDefault).id();
    for (const std::string& id : {idName, idNumber, idDefault})
      ASSERT_EQ(waitDone(*s.stub, id).state(), v1::JOB_STATE_SUCCEEDED) << id;
  }
  const fs::path a = finalSnapshot(data / "jobs" / idName), b = finalSnapshot(data / "jobs" / idNumber);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(runAttribute(a, "scene_parameters.gradient_correction"), 1);  // linear is 1
  EXPECT_EQ(runAttribute(b, "scene_parameters.gradient_correction"), 1);
  // The default (bilinear, 4) is another run: the option was not dropped on the way.
  EXPECT_EQ(runAttribute(finalSnapshot(data / "jobs" / idDefault), "scene_parameters.gradient_correction"), 4);
  testing::expectSameDatasets(a, b);
  EXPECT_EQ(testing::readBytes(a), testing::readBytes(b));

  // After a restart the stored spec still holds the name, and the job its interpolation rule.
  Server s(options(data));
  const v1::Job j = getJob(*s.stub, idName);
  ASSERT_EQ(j.spec().scene_options().count("gradient_correction"), 1u);
  EXPECT_EQ(j.spec().scene_options().at("gradient_correction"), "linear");
  EXPECT_EQ(j.spec().scene_parameters().count("gradient_correction"), 0u);
  ASSERT_TRUE(j.has_interpolation_rule());  // stored at submission, not rebuilt (the job had ended)
  EXPECT_EQ(j.interpolation_rule().positive(), "linear");  // a fixed choice: both signs, no safeguard
  EXPECT_EQ(j.interpolation_rule().non_positive(), "linear");
  EXPECT_FALSE(j.interpolation_rule().safeguard());
}

TEST(SceneOptionsIntegration, BadKeysAndNamesAreRejectedNamingTheField) {
  TempDir tmp;
  Server s(options(tmp.path() / "data"));
  struct Case {
    const char* what;
    std::function<void(v1::JobSpec&)> edit;
    const char* field;
    const char* listed;  // in the message
  };
  const std::vector<Case> cases = {
      {"unknown name", [](v1::JobSpec& j) { (*j.mutable_scene_options())["gradient_correction"] = "cubic"; },
       "scene_options.gradient_correction", "sign_aware (3)"},
      {"unknown key", [](v1::JobSpec& j) { (*j.mutable_scene_options())["gradient"] = "linear"; },
       "scene_options.gradient", "clamp_ghosts"},
      {"a number parameter", [](v1::JobSpec& j) { (*j.mutable_scene_options())["vf"] = "0.1"; },
       "scene_options.vf", "scene_parameters"},
      {"key in both maps",
       [](v1::JobSpec& j) {
         (*j.mutable_scene_options())["clamp_ghosts"] = "off";
         (*j.mutable_scene_parameters())["clamp_ghosts"] = 0;
       },
       "scene_options.clamp_ghosts", "off (0)"},
      {"number out of range", [](v1::JobSpec& j) { (*j.mutable_scene_options())["shear_damping"] = "12"; },
       "scene_options.shear_damping", "[0, 10]"},
  };
  for (const Case& c : cases) {
    v1::JobSpec spec = tinyPlate();
    c.edit(spec);
    grpc::Status st;
    submit(*s.stub, spec, &st);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what << ": " << st.error_message();
    EXPECT_EQ(st.error_message().rfind(std::string(c.field) + ":", 0), 0u) << c.what << ": " << st.error_message();
    EXPECT_NE(st.error_message().find(c.listed), std::string::npos) << c.what << ": " << st.error_message();
  }
  // A scene without solid options takes no names.
  v1::JobSpec wave = soundSpec(100, 0.01, 0);
  (*wave.mutable_scene_options())["gradient_correction"] = "linear";
  grpc::Status st;
  submit(*s.stub, wave, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("scene_options.gradient_correction:", 0), 0u) << st.error_message();
  // A name and a number of two different options together are accepted and mean what they say.
  v1::JobSpec both = tinyPlate();
  (*both.mutable_scene_options())["clamp_ghosts"] = "off";
  (*both.mutable_scene_parameters())["gradient_correction"] = 0;
  (*both.mutable_scene_parameters())["shear_damping"] = 0;  // plain needs no damping (scene_helpers.cpp)
  const RunSpec r = toRunSpec(both);
  EXPECT_EQ(r.sceneParameters.at("clamp_ghosts"), 0);
  EXPECT_EQ(r.sceneParameters.at("gradient_correction"), 0);
  EXPECT_EQ(waitDone(*s.stub, submit(*s.stub, both).id()).state(), v1::JOB_STATE_SUCCEEDED);
}

// `gsphd run SPEC.json` and stored specs: the JSON mapping of JobSpec (snake or camel case keys).
TEST(SceneOptionsSpec, SpecJsonTakesNames) {
  for (const char* json :
       {R"({"scene": "plate", "dimension": 2, "scene_options": {"gradient_correction": "linear", "clamp_ghosts": "on"}})",
        R"({"scene": "plate", "dimension": 2, "sceneOptions": {"gradient_correction": "linear", "clamp_ghosts": "on"}})"}) {
    const v1::JobSpec spec = specFromJson(json);
    const RunSpec r = toRunSpec(spec);
    EXPECT_EQ(r.sceneParameters.at("gradient_correction"), 1) << json;
    EXPECT_EQ(r.sceneParameters.at("clamp_ghosts"), 1) << json;
    EXPECT_EQ(specFromJson(specToJson(spec)).scene_options().at("gradient_correction"), "linear");  // as stored
  }
  const grpc::Status st = guarded([] {
    toRunSpec(specFromJson(R"({"scene": "plate", "scene_options": {"clamp_ghosts": "sometimes"}})"));
    return grpc::Status::OK;
  });
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("scene_options.clamp_ghosts:", 0), 0u) << st.error_message();
  EXPECT_NE(st.error_message().find("auto (-1), off (0), on (1)"), std::string::npos) << st.error_message();
}

// scheme.reconstruction (docs/equations.md (4.10)) from spec JSON; unset is first; a bad name is
// refused naming the field.
TEST(SceneOptionsSpec, ReconstructionFromTheSpec) {
  // Empty: second-order states where they apply (Godunov SPH, Riemann P*), first elsewhere.
  EXPECT_EQ(toRunSpec(specFromJson(R"({"scene": "sound_wave"})")).reconstruction, Reconstruction::Second);
  EXPECT_EQ(toRunSpec(specFromJson(R"({"scene": "sound_wave", "scheme": {"interfacePressure": "mean"}})")).reconstruction,
            Reconstruction::First);
  EXPECT_EQ(toRunSpec(specFromJson(R"({"scene": "sound_wave", "scheme": {"method": "standard"}})")).reconstruction,
            Reconstruction::First);
  EXPECT_EQ(toRunSpec(specFromJson(R"({"scene": "sound_wave", "scheme": {"reconstruction": "first"}})")).reconstruction,
            Reconstruction::First);
  EXPECT_EQ(toRunSpec(specFromJson(R"({"scene": "sound_wave", "scheme": {"reconstruction": "second"}})")).reconstruction,
            Reconstruction::Second);
  const grpc::Status st = guarded([] {
    toRunSpec(specFromJson(R"({"scene": "sound_wave", "scheme": {"reconstruction": "third"}})"));
    return grpc::Status::OK;
  });
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("scheme.reconstruction:", 0), 0u) << st.error_message();
}

TEST(SceneOptionsSpec, ListScenesGivesTheNamesOfChoices) {
  v1::ListScenesResponse r;
  listScenes(&r);
  const v1::SceneInfo* plate = nullptr;
  for (const auto& sc : r.scenes())
    if (sc.name() == "plate") plate = &sc;
  ASSERT_NE(plate, nullptr);
  std::map<std::string, const v1::ParameterInfo*> byName;
  for (const auto& p : plate->parameters()) byName[p.name()] = &p;
  ASSERT_TRUE(byName.count("gradient_correction"));
  const auto& g = *byName["gradient_correction"];
  const std::vector<std::pair<std::string, double>> expected = {
      {"plain", 0}, {"linear", 1}, {"quadratic", 2}, {"sign_aware", 3}, {"bilinear", 4}};
  ASSERT_EQ(g.choices_size(), int(expected.size()));
  for (int i = 0; i < g.choices_size(); ++i) {
    EXPECT_EQ(g.choices(i).name(), expected[i].first);
    EXPECT_EQ(g.choices(i).value(), expected[i].second);
    EXPECT_FALSE(g.choices(i).doc().empty());
  }
  ASSERT_TRUE(byName.count("clamp_ghosts"));
  EXPECT_EQ(byName["clamp_ghosts"]->choices_size(), 3);
  EXPECT_EQ(byName["shear_damping"]->choices_size(), 0);  // a number in a range
  EXPECT_EQ(byName["n_thickness"]->choices_size(), 0);
}

}  // namespace
}  // namespace gsph::server
