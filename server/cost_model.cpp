// Cost per pair and job estimates (see cost_model.hpp).
#include "cost_model.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <ctime>

#include "gsph/diagnostics/cost_probe.hpp"

namespace gsph::server {

namespace {
// One thread for the probe (the cost per pair is per thread); the caller's setting is restored.
class SingleThread {
 public:
  SingleThread() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(previous_); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;

 private:
  int previous_;
};

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}
}  // namespace

CostEstimate CostModel::estimate(const AnySetup& setup, const RunSpec& spec) {
  const Kind kind = std::visit(
      [d = dimensionOf(setup)](const auto& s) {
        return Kind{d,
                    s.particles.isSolid(),
                    static_cast<int>(s.scheme.method),
                    static_cast<int>(s.scheme.interpolation.positive),
                    static_cast<int>(s.scheme.interpolation.nonPositive),
                    static_cast<int>(s.scheme.reconstruction),
                    static_cast<int>(s.scheme.interfacePressure)};
      },
      setup);
  std::optional<Calibration> known;
  {
    std::lock_guard lock(mu_);
    if (auto it = calibrations_.find(kind); it != calibrations_.end()) known = it->second;
  }
  const SingleThread oneThread;
  const CostProbe probe = probeCost(setup, known ? 0 : kCalibrationMaxSteps, kCalibrationSeconds);
  if (!known) {
    Calibration c;
    c.secondsPerPair = probe.pairsTimed > 0 ? probe.cpuSeconds / static_cast<double>(probe.pairsTimed) : 0.0;
    char b[200];
    std::snprintf(b, sizeof b, "%s, %d-D, %zu particles: %d steps, %.3g pair evaluations in %.3f CPU s, at %s",
                  spec.scene.c_str(), dimensionOf(setup), probe.particles, probe.steps,
                  static_cast<double>(probe.pairsTimed), probe.cpuSeconds, utcNow().c_str());
    c.description = b;
    std::lock_guard lock(mu_);
    known = calibrations_.emplace(kind, c).first->second;  // a concurrent first calibration may have won
  }
  CostEstimate e;
  e.particles = probe.particles;
  e.initialDt = probe.initialDt;
  e.pairsPerStep = probe.pairsPerStep;
  e.steps = estimatedSteps(probe, 0.0, spec.tEnd, spec.outputInterval);
  e.secondsPerPair = known->secondsPerPair;
  e.cpuSeconds = static_cast<double>(e.steps) * static_cast<double>(e.pairsPerStep) * e.secondsPerPair;
  e.calibration = known->description;
  return e;
}

}  // namespace gsph::server
