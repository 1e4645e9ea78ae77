// Shared by the job-spec fuzz targets: the validation path of SubmitJob, as the service runs it
// (service.cpp SubmitJob -> JobManager::submit): toRunSpec, the particle limit, the wall-time
// limit, buildSetup. Expected outcomes are a valid setup or gsph::InvalidArgument /
// gsph::ResourceExhausted; any other exception escapes and libFuzzer reports it as a crash.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "convert.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/setup/setup.hpp"

namespace gsph::fuzz {

// Smaller than the server's default (1e6) so that one input builds in milliseconds; the code
// path is the same.
inline constexpr std::size_t kMaxParticles = 4096;

inline bool sameSpec(const RunSpec& a, const RunSpec& b) {
  auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  if (a.sceneParameters.size() != b.sceneParameters.size()) return false;
  for (const auto& [k, v] : a.sceneParameters) {
    auto it = b.sceneParameters.find(k);
    if (it == b.sceneParameters.end() || !eq(v, it->second)) return false;
  }
  return a.scene == b.scene && a.dimension == b.dimension && a.method == b.method &&
         a.interpolation == b.interpolation && a.interfacePressure == b.interfacePressure &&
         a.artificialViscosity == b.artificialViscosity && eq(a.kappa, b.kappa) && eq(a.cfl, b.cfl) &&
         eq(a.tEnd, b.tEnd) && eq(a.outputInterval, b.outputInterval) && a.allowUnstable == b.allowUnstable &&
         a.inputFile == b.inputFile;
}

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}

// Runs the submission path on one spec. Returns true if the spec was accepted.
// JobManager::submit resolves input_file inside DATA/inputs and refuses absolute paths and "..";
// the same rule here (with an empty input directory), so the fuzzer never opens files elsewhere.
inline RunSpec resolveInput(RunSpec spec) {
  if (spec.inputFile.empty()) return spec;
  const std::filesystem::path rel(spec.inputFile);
  bool ok = rel.is_relative();
  for (const auto& part : rel) ok = ok && part != "..";
  if (!ok) throw InvalidArgument("input_file", "must be relative to the input directory, without '..'");
  spec.inputFile = (std::filesystem::path("/nonexistent-gsph-fuzz-inputs") / rel).string();
  return spec;
}

inline bool submitPath(const v1::JobSpec& proto) {
  try {
    const RunSpec given = server::toRunSpec(proto);
    RunSpec spec = resolveInput(given);
    // The 3-D stability analysis behind interpolation "auto" takes tens of seconds per new
    // (h/dx, kappa) under ASan; 3-D specs run the same path with "linear" instead (the analysis
    // itself only sees D, h/dx and kappa, range-checked before it runs).
    const int dim = spec.dimension != 0 ? spec.dimension : findScene(spec.scene).info.dimensions.front();
    if (dim == 3 && spec.interpolation == InterpolationChoice::Auto) spec.interpolation = InterpolationChoice::Linear;
    // Likewise the solid stability table behind an elastic solid's rule (1-D, 2-D): several
    // seconds per new (shear modulus, h/dx, kappa, damping) under ASan; solids run the same setup
    // with an explicit interpolation and allow_unstable, which skips the table (setup/solid_scheme.cpp).
    if (spec.scene == "plate" || spec.scene == "initial_conditions") {
      if (spec.interpolation == InterpolationChoice::Auto) spec.interpolation = InterpolationChoice::Linear;
      spec.allowUnstable = true;
    }
    const std::size_t n = particleCount(spec);
    if (n > kMaxParticles) return false;  // RESOURCE_EXHAUSTED in the server
    const double wall = proto.limits().max_wall_time_s();
    if (!(wall >= 0)) return false;  // INVALID_ARGUMENT in the server
    (void)buildSetup(spec);
    // Accepted: the spec is stored as JSON and decoded again after a restart; that must give
    // the same run.
    const std::string json = server::specToJson(proto);
    const RunSpec again = server::decodeStoredSpec(json);
    if (!sameSpec(given, again)) finding("stored spec decodes to a different RunSpec");
    return true;
  } catch (const InvalidArgument& e) {
    if (e.field().empty()) finding("InvalidArgument without a field name");
    return false;
  } catch (const ResourceExhausted& e) {
    if (e.field().empty()) finding("ResourceExhausted without a field name");
    return false;
  }
}

}  // namespace gsph::fuzz
