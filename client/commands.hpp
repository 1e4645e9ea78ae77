// One function per subcommand (one file each: cmd_<name>.cpp), registered by registerCommands.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <vector>

#include "cli.hpp"

namespace gsph::client {

// Bad input found after flag parsing (unreadable spec file, malformed JSON, ...): exit kUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command addSubmit(CLI::App& app, Context& ctx);
Command addWatch(CLI::App& app, Context& ctx);
Command addStatus(CLI::App& app, Context& ctx);
Command addList(CLI::App& app, Context& ctx);
Command addCancel(CLI::App& app, Context& ctx);
Command addResume(CLI::App& app, Context& ctx);
Command addFetch(CLI::App& app, Context& ctx);
Command addStability(CLI::App& app, Context& ctx);
Command addScenes(CLI::App& app, Context& ctx);
Command addSchemes(CLI::App& app, Context& ctx);
Command addHealth(CLI::App& app, Context& ctx);
Command addUpload(CLI::App& app, Context& ctx);
Command addInputs(CLI::App& app, Context& ctx);
Command addDeleteInput(CLI::App& app, Context& ctx);

inline std::vector<Command> registerCommands(CLI::App& app, Context& ctx) {
  return {addSubmit(app, ctx), addWatch(app, ctx),     addStatus(app, ctx),  addList(app, ctx),
          addCancel(app, ctx), addFetch(app, ctx),     addStability(app, ctx), addScenes(app, ctx),
          addSchemes(app, ctx), addHealth(app, ctx),     addUpload(app, ctx),  addInputs(app, ctx),
          addDeleteInput(app, ctx), addResume(app, ctx)};
}

// Adds --json to a subcommand.
inline void addJsonFlag(CLI::App* sub, Context& ctx) {
  sub->add_flag("--json", ctx.json, "machine-readable output (JSON, one object per line)");
}

// Prints one job (status line or JSON).
void printJob(Context& ctx, const v1::Job& job);
// The stability verdict of a job, one line per pressure sign (text output).
void printVerdict(Context& ctx, const v1::StabilityVerdict& verdict);
// A dry run's answer: particles, estimated steps and CPU time, verdict (text output).
void printEstimate(Context& ctx, const v1::Job& job);

}  // namespace gsph::client
