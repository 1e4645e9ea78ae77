// Runs one spec into a result directory: snapshot files (initial state, every output time, final
// state), periodic checkpoints, progress callbacks. gRPC-free; shared by the job manager and the
// offline mode `gsphd run`, so both write identical files for the same spec.
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "gsph/any_setup.hpp"
#include "gsph/diagnostics/run_health.hpp"
#include "gsph/run_spec.hpp"
#include "gsph/simulation.hpp"

namespace gsph::server {

struct ProgressInfo {
  std::int64_t step = 0;
  double t = 0, tEnd = 0, dt = 0;
  double wallTime = 0;  // seconds since this run (or resume) began
  double eta = 0;       // seconds to t_end, extrapolated from this run's rate
  Diagnostics diagnostics;
  HealthSample health;  // the run health at this step (diagnostics/run_health.hpp); set on onProgress only
};

// Downsampled particle fields, vectors flattened particle-major.
struct FieldFrameData {
  std::int64_t step = 0;
  double t = 0;
  int dimension = 1;
  std::uint32_t stride = 1;
  std::vector<std::int64_t> ids;
  std::vector<double> position, velocity, density, pressure;
};

struct RunHooks {
  std::function<void(const ProgressInfo&)> onStep;  // every step, without health; keep it cheap
  // Every progressPeriod wall seconds and at the last step of the run, with the run health
  // sampled at that step (the health is sampled at this cadence and at every snapshot only).
  std::function<void(const ProgressInfo&)> onProgress;
  std::chrono::duration<double> progressPeriod{0.1};
  // Called each step: return a stride > 0 to capture a field frame (passed to onFields).
  std::function<std::uint32_t()> wantFields;
  std::function<void(std::shared_ptr<const FieldFrameData>)> onFields;
  // After a checkpoint file was written, with the health summary so far (stored with the job).
  std::function<void(const ProgressInfo&, const HealthSummary&)> onCheckpoint;
  // The summary of the run before this resume (stored with the job); empty: a fresh one.
  HealthSummary health;
  std::chrono::duration<double> checkpointInterval{0};  // 0: no periodic checkpoints
  std::chrono::duration<double> maxWallTime{0};         // 0: unlimited
  int threads = 0;                                       // OpenMP threads; 0: the default
};

// Unhealthy: spec.stopOnInstability and a health indicator crossed its threshold (message says which).
enum class RunEnd { Completed, Failed, Stopped, WallTimeExceeded, Unhealthy };

struct RunResult {
  RunEnd end = RunEnd::Completed;
  std::string message;
  std::int64_t step = 0;
  double time = 0;
  HealthSummary health;  // over the whole run (resumes included)
};

// File names inside a result directory.
std::string snapshotName(std::int64_t index);  // snapshot_000000.h5
inline constexpr const char* kCheckpointName = "checkpoint.h5";

// Runs spec into dir. With resume and a checkpoint in dir, continues from it; otherwise starts
// fresh (removing old snapshots). On a stop request, writes a checkpoint and returns Stopped.
// With spec.stopOnInstability, an indicator crossing its threshold ends the run Unhealthy with a
// snapshot of that step (unless one was written at it) and no checkpoint.
// Throws gsph::InvalidArgument for a bad spec and std::runtime_error for an unusable checkpoint.
// setup: the setup already built from spec (buildSetup), run instead of building it again.
RunResult runSpec(const RunSpec& spec, const std::filesystem::path& dir, bool resume, std::stop_token stop,
                  const RunHooks& hooks, std::optional<AnySetup> setup = std::nullopt);

// The result files of a directory (snapshots and XDMF sidecars), sorted by name.
std::vector<std::string> resultFiles(const std::filesystem::path& dir);

// A field frame (every stride-th particle) of the newest snapshot in dir, the same values a frame
// captured from the run at that step holds; nullptr when dir holds no snapshot. Throws
// std::runtime_error for an unreadable file.
std::shared_ptr<const FieldFrameData> newestSnapshotFields(const std::filesystem::path& dir, std::uint32_t stride);

}  // namespace gsph::server
