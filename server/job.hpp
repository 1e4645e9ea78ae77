// A job as the server keeps it (gRPC-free): identity, spec, state, timings, failure.
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "gsph/analysis/run_verdict.hpp"
#include "gsph/diagnostics/run_health.hpp"
#include "gsph/run_spec.hpp"

namespace gsph::server {

// Values equal the proto enum gsph.v1.JobState.
enum class JobState { Queued = 1, Running = 2, Succeeded = 3, Failed = 4, Cancelled = 5 };
inline bool isTerminal(JobState s) { return s == JobState::Succeeded || s == JobState::Failed || s == JobState::Cancelled; }
const char* toString(JobState s);

// A dry run's estimate of a job's cost (cost_model.hpp).
struct CostEstimate {
  std::uint64_t particles = 0, steps = 0, pairsPerStep = 0;
  double initialDt = 0, secondsPerPair = 0, cpuSeconds = 0;
  std::string calibration;  // what the cost per pair was measured on
};

struct JobRecord {
  std::int64_t num = 0;    // store order (1, 2, ...)
  std::string id;          // "job-" + 32 random hex digits (isValidJobId)
  std::string requestId;   // client-chosen idempotency key, may be empty
  std::string specJson;    // the submitted spec (proto JSON), as stored
  RunSpec spec;            // decoded and validated
  JobState state = JobState::Queued;
  double created = 0, started = 0, finished = 0;  // unix seconds
  std::int64_t step = 0;
  double t = 0, tEnd = 0;
  std::uint64_t particles = 0;
  int dimension = 0;
  // The interpolation rule of the run's setup (auto resolved): set when the setup is built (at
  // submission or start) and stored with the job; unset for jobs of a store from before the rule was kept.
  std::optional<InterpolationRule> interpolation;
  // The linear-stability verdict of the scheme as run (analysis/run_verdict.hpp): set at
  // submission and stored; unset for jobs of a store from before verdicts were kept.
  std::optional<RunVerdict> verdict;
  std::optional<CostEstimate> estimate;  // answers to a dry run only; never stored
  // The run health so far (diagnostics/run_health.hpp), stored at each checkpoint and at the end;
  // unset until the job first ran, and for jobs of a store from before it was kept.
  std::optional<HealthSummary> health;
  // Set when the job ends (final_verdict.hpp): the state and the reason or the health warnings,
  // e.g. "SUCCEEDED — warning: ..."; empty while it runs and for jobs of an older store.
  std::string finalVerdict;
  std::string message;
  std::int64_t failureStep = 0;
  double failureTime = 0;
  int resumes = 0;
  double maxWallTime = 0;  // seconds, 0: unlimited
};

// Job ids name result directories, so only "job-" followed by 1 to 32 lower-case hex digits is a
// job id (new ids have 32 random ones); anything else (a path, "..", a separator) is refused
// before it is used.
inline bool isValidJobId(std::string_view id) {
  if (id.size() < 5 || id.size() > 36 || id.substr(0, 4) != "job-") return false;
  for (char c : id.substr(4))
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

// Errors of the job API that are not spec errors (see status.cpp for the mapping).
class NotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class FailedPrecondition : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class Unavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gsph::server
