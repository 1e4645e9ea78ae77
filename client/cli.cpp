// Subcommand registration, connection flags and exit-code mapping of the gsph CLI.
#include "cli.hpp"

#include <CLI/CLI.hpp>
#include <google/protobuf/util/json_util.h>

#include <cstdlib>
#include <iostream>

#include "commands.hpp"

namespace gsph::client {

std::string toJson(const google::protobuf::Message& m) {
  std::string s;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(m, &s, o);
  return s;
}

const char* stateName(int state) {
  switch (state) {
    case v1::JOB_STATE_QUEUED: return "QUEUED";
    case v1::JOB_STATE_RUNNING: return "RUNNING";
    case v1::JOB_STATE_SUCCEEDED: return "SUCCEEDED";
    case v1::JOB_STATE_FAILED: return "FAILED";
    case v1::JOB_STATE_CANCELLED: return "CANCELLED";
    default: return "UNSPECIFIED";
  }
}

int exitForState(int state) { return state == v1::JOB_STATE_SUCCEEDED ? kOk : kJobFailed; }

int runCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"gsph: client of the gsphd Godunov SPH job server"};
  app.require_subcommand(1);
  Context ctx;
  ctx.out = &out;
  ctx.err = &err;
  if (const char* s = std::getenv("GSPH_SERVER")) ctx.conn.server = s;
  if (const char* t = std::getenv("GSPH_TOKEN")) ctx.conn.token = t;
  app.add_option("-s,--server", ctx.conn.server, "server address host:port (env GSPH_SERVER)")->capture_default_str();
  app.add_option("--token", ctx.conn.token, "bearer token (env GSPH_TOKEN)");
  app.add_option("--ca-cert", ctx.conn.caCert, "PEM CA certificate: connect with TLS");
  app.add_option("--timeout", ctx.conn.timeoutS, "seconds per call")->capture_default_str();
  const std::vector<Command> commands = registerCommands(app, ctx);

  std::vector<std::string> rev(args.rbegin(), args.rend());
  try {
    app.parse(rev);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);  // prints help, or the error
    return code == 0 ? kOk : kUsage;
  }
  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const UsageError& e) {
      err << "gsph " << c.app->get_name() << ": " << e.what() << "\n";
      return kUsage;
    } catch (const RpcError& e) {
      if (e.unreachable()) {
        err << "gsph: cannot reach the server at " << ctx.conn.server << ": " << e.what() << "\n";
        return kUnreachable;
      }
      err << "gsph " << c.app->get_name() << ": rejected by the server: " << e.what() << "\n";
      return kRejected;
    } catch (const std::exception& e) {
      err << "gsph " << c.app->get_name() << ": " << e.what() << "\n";
      return kInternal;
    }
  }
  err << "gsph: no subcommand\n";
  return kUsage;
}

}  // namespace gsph::client
