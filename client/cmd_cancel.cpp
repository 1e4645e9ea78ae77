// gsph cancel JOB: queued jobs end at once, running ones within one step.
#include "commands.hpp"

namespace gsph::client {

Command addCancel(CLI::App& app, Context& ctx) {
  auto job = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("cancel", "cancel a job");
  s->add_option("job", *job, "job id")->required();
  addJsonFlag(s, ctx);
  return {s, [job, &ctx] {
            Connection conn(ctx.conn);
            printJob(ctx, conn.cancel(*job));
            return kOk;
          }};
}

}  // namespace gsph::client
