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
  if (!j.message().empty()) *ctx.out << "  (" << j.message() << ")";
  *ctx.out << "\n";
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
            if (!ctx.json)
              for (const auto& f : j.result_files()) *ctx.out << "  " << f << "\n";
            return kOk;
          }};
}

}  // namespace gsph::client
