// When a run samples its health and what follows from a sample (docs/service.md, "Run health"),
// shared by the single-process run (job_runner.cpp) and the multi-rank worker (mpi_worker.cpp):
// one sample per step at most, the summary over the run, the reason a stop_on_instability run
// stops, and the wall-time budget of the samples at progress events. gRPC-free.
#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "gsph/diagnostics/run_health.hpp"
#include "gsph/run_spec.hpp"

namespace gsph::server {

// Health samples on progress events take at most 1/kHealthBudgetShare of the run's wall time (5 %).
inline constexpr double kHealthBudgetShare = 20;

class HealthSampling {
 public:
  using Clock = std::chrono::steady_clock;
  // summary: that of the run before this resume (empty for a fresh run); start: the run's clock.
  HealthSampling(const RunSpec& spec, HealthSummary summary, Clock::time_point start)
      : spec_(spec), summary_(std::move(summary)), start_(start) {}

  // The sample of `step`: the newest if it is of that step, else take() (a HealthSample), timed:
  // its cost, whatever take() spends (a gather included), sets when the next progress sample is due.
  template <class Take>
  const HealthSample& at(std::int64_t step, Take&& take) {
    if (last_ && last_->step == step) return *last_;
    const auto before = Clock::now();
    last_ = take();
    const auto after = Clock::now();
    lastWall_ = std::chrono::duration<double>(after - start_).count();
    lastCost_ = std::chrono::duration<double>(after - before).count();
    ++samples_;
    sampleSeconds_ += lastCost_;
    if (summary_.add(*last_, spec_.healthThresholds) && spec_.stopOnInstability && unhealthy_.empty())
      unhealthy_ = crossingReason(*last_, spec_.healthThresholds);
    return *last_;
  }

  // Whether a progress event at `wall` seconds into the run takes a sample: not if that would
  // take more than 1/kHealthBudgetShare of the time since the last sample (large runs whose
  // every step is a progress step); the event then carries the newest sample.
  bool dueAt(double wall) const { return wall - lastWall_ >= kHealthBudgetShare * lastCost_; }

  const std::optional<HealthSample>& last() const { return last_; }
  const HealthSummary& summary() const { return summary_; }
  // The crossing that stops a stop_on_instability run ("" while none).
  const std::string& unhealthy() const { return unhealthy_; }
  // Samples taken and the wall seconds they cost in all (this run, not the run before a resume).
  std::int64_t samples() const { return samples_; }
  double sampleSeconds() const { return sampleSeconds_; }

 private:
  const RunSpec& spec_;
  HealthSummary summary_;
  Clock::time_point start_;
  std::optional<HealthSample> last_;
  double lastWall_ = 0, lastCost_ = 0;  // when the newest sample was taken and what it cost (wall s)
  std::int64_t samples_ = 0;
  double sampleSeconds_ = 0;
  std::string unhealthy_;
};

// RunResult::message of a run that stop_on_instability ended at `step` for `reason`.
inline std::string unhealthyMessage(std::int64_t step, const std::string& reason) {
  return "stopped (stop_on_instability) at step " + std::to_string(step) + ": " + reason;
}

}  // namespace gsph::server
