// gsph health: grpc.health.v1 Check of the server (exit 0 when SERVING).
#include "commands.hpp"

namespace gsph::client {

Command addHealth(CLI::App& app, Context& ctx) {
  auto service = std::make_shared<std::string>();
  CLI::App* s = app.add_subcommand("health", "ask the server's standard health service");
  s->add_option("--service", *service, "service name ('' = the whole server, or gsph.v1.Gsph)");
  addJsonFlag(s, ctx);
  return {s, [service, &ctx] {
            Connection conn(ctx.conn);
            std::string status;
            const bool ok = conn.healthy(*service, &status);
            if (ctx.json) *ctx.out << "{\"status\":\"" << status << "\"}\n";
            else *ctx.out << status << "\n";
            return ok ? kOk : kUnreachable;
          }};
}

}  // namespace gsph::client
