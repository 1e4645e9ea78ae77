// The text form of a dry run's answer (gsph submit --dry-run).
#include <cstdio>

#include "commands.hpp"

namespace gsph::client {

void printEstimate(Context& ctx, const v1::Job& j) {
  const v1::CostEstimate& e = j.estimate();
  char line[256];
  std::snprintf(line, sizeof line, "dry run: %s, %u-D, %llu particles (nothing queued)\n", j.spec().scene().c_str(),
                j.dimension(), static_cast<unsigned long long>(e.particle_count()));
  *ctx.out << line;
  std::snprintf(line, sizeof line, "  steps     ~%llu to t = %g (initial time step %.3g)\n",
                static_cast<unsigned long long>(e.steps()), j.t_end(), e.initial_dt());
  *ctx.out << line;
  std::snprintf(line, sizeof line, "  pairs     %llu pair evaluations per step\n",
                static_cast<unsigned long long>(e.pair_evaluations_per_step()));
  *ctx.out << line;
  std::snprintf(line, sizeof line, "  CPU time  ~%.3g s (%.3g s per pair evaluation, one thread)\n", e.cpu_seconds(),
                e.seconds_per_pair());
  *ctx.out << line;
  *ctx.out << "  calibrated on " << e.calibration() << "\n";
  if (j.has_stability_verdict()) printVerdict(ctx, j.stability_verdict());
}

}  // namespace gsph::client
