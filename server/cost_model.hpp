// CPU cost per pair evaluation, measured on this server, and the estimate of a job's CPU time
// from it (docs/service.md, "Dry run"). Runs of the same kind (dimension, fluid or solid,
// method, the interpolations and derivatives their pairs need, Riemann states) share one
// calibration: the first dry run of a kind times its own setup on one thread for about
// kCalibrationSeconds and keeps the cost for the server's lifetime; later ones count their pairs
// and steps and reuse it. gRPC-free.
#pragma once
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "gsph/any_setup.hpp"
#include "gsph/run_spec.hpp"
#include "job.hpp"

namespace gsph::server {

inline constexpr double kCalibrationSeconds = 0.3;  // CPU seconds of a calibration
inline constexpr int kCalibrationMaxSteps = 20000;

class CostModel {
 public:
  // The estimate of running setup (built from spec) to spec.tEnd; calibrates its kind if new.
  CostEstimate estimate(const AnySetup& setup, const RunSpec& spec);

 private:
  using Kind = std::tuple<int, bool, int, int, int, int, int>;
  struct Calibration {
    double secondsPerPair = 0;
    std::string description;
  };
  std::mutex mu_;
  std::map<Kind, Calibration> calibrations_;
};

}  // namespace gsph::server
