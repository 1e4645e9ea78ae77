// gsph status JOB: one job's state, progress and result files.
#include <iomanip>

#include "commands.hpp"

namespace gsph::client {

void printJob(Context& ctx, const v1::Job& j) {
  if (ctx.json) {
    *ctx.out << toJson(j) << "\n";
    return;
  }
  *ctx.out << std::left << std::setw(10) << j.id() << " " << std::setw(9) << stateName(j.state()) << " "
           << std::setw(18) << j.spec().scene() << " step " << j.step() << "  t " << j.t() << "/" << j.t_end()
           << "  " << j.particle_count() << " particles";
  if (j.spec().has_ranks()) *ctx.out << "  " << j.spec().ranks() << (j.spec().ranks() == 1 ? " rank" : " ranks");
  if (!j.message().empty()) *ctx.out << "  (" << j.message() << ")";
  *ctx.out << "\n";
}

void printVerdict(Context& ctx, const v1::StabilityVerdict& v) {
  if (!v.covered()) {
    *ctx.out << "  stability: not judged (" << v.note() << ")\n";
    return;
  }
  for (const v1::SignVerdict& s : v.signs()) {
    *ctx.out << "  stability " << (s.sign() > 0 ? "P* > 0 " : "P* <= 0") << ": " << s.interpolation()
             << (s.chosen_by_auto() ? " (auto)" : "") << ", ";
    if (s.stable()) *ctx.out << "stable";
    else
      *ctx.out << (s.tolerated() ? "weakly unstable (tolerated)" : "UNSTABLE") << ", growth rate " << s.growth_rate()
               << " Cs/dx on " << s.branch() << ", e-folding time " << s.e_folding_time();
    *ctx.out << (s.met() ? "" : " (not met by this run)") << "\n";
  }
  *ctx.out << "    (" << v.dimension() << "-D, h/dx = " << v.eta() << ", kappa = " << v.kappa() << ", |P0| = " << v.p0()
           << " rho Cs^2, every branch)\n";
  if (!v.note().empty()) *ctx.out << "    note: " << v.note() << "\n";
}

Command addStatus(CLI::App& app, Context& ctx) {
  auto job = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("status", "show one job");
  s->add_option("job", *job, "job id")->required();
  addJsonFlag(s, ctx);
  return {s, [job, &ctx] {
            Connection conn(ctx.conn);
            const v1::Job j = conn.get(*job);
            printJob(ctx, j);
            if (!ctx.json && j.has_interpolation_rule()) {
              const v1::InterpolationRule& r = j.interpolation_rule();
              *ctx.out << "  interpolation: " << r.positive() << " for P* > 0, " << r.non_positive() << " for P* <= 0"
                       << (r.safeguard() ? ", safeguard on" : "") << "\n";
            }
            if (!ctx.json && j.has_stability_verdict()) printVerdict(ctx, j.stability_verdict());
            if (!ctx.json && !j.final_verdict().empty()) *ctx.out << "  verdict: " << j.final_verdict() << "\n";
            else if (!ctx.json)  // a job still running: what its health indicators crossed so far
              for (const std::string& w : j.health_warnings()) *ctx.out << "  health warning: " << w << "\n";
            if (!ctx.json)
              for (const auto& f : j.result_files()) *ctx.out << "  " << f << "\n";
            return kOk;
          }};
}

}  // namespace gsph::client
