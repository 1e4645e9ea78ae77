// The final verdict of a job (see final_verdict.hpp).
#include "final_verdict.hpp"

namespace gsph::server {

std::string finalVerdict(const JobRecord& job) {
  std::string v = toString(job.state);
  if (job.state == JobState::Failed && !job.message.empty()) return v + " \u2014 " + job.message;
  if (!job.health) return v;
  const std::vector<std::string> warnings = job.health->warnings(job.spec.healthThresholds);
  for (std::size_t i = 0; i < warnings.size(); ++i) v += (i == 0 ? " \u2014 warning: " : "; warning: ") + warnings[i];
  return v;
}

}  // namespace gsph::server
