// The final verdict of a job (docs/service.md, "Run health"): one line written when the job ends,
// its state and either the reason it failed or the health warnings of its run, e.g.
//   "SUCCEEDED"
//   "SUCCEEDED — warning: short-wavelength density noise grew 5.1e+04× by t = 10 (...)"
//   "FAILED — stopped (stop_on_instability) at step 812: ..."
#pragma once
#include <string>

#include "job.hpp"

namespace gsph::server {

// From the job's state, message, health summary and thresholds (its spec's).
std::string finalVerdict(const JobRecord& job);

}  // namespace gsph::server
