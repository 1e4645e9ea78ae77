// gsph resume JOB: a FAILED job (a rank that died, the wall time limit) goes on from its last checkpoint.
#include "commands.hpp"

namespace gsph::client {

Command addResume(CLI::App& app, Context& ctx) {
  auto job = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("resume", "queue a FAILED job again from its last checkpoint");
  s->add_option("job", *job, "job id")->required();
  addJsonFlag(s, ctx);
  return {s, [job, &ctx] {
            Connection conn(ctx.conn);
            printJob(ctx, conn.resume(*job));
            return kOk;
          }};
}

}  // namespace gsph::client
