// gsph scenes: the server's scene table (names, dimensions, parameters with defaults and ranges).
#include <iomanip>

#include "commands.hpp"

namespace gsph::client {

Command addScenes(CLI::App& app, Context& ctx) {
  CLI::App* s = app.add_subcommand("scenes", "list scenes and their parameters");
  addJsonFlag(s, ctx);
  return {s, [&ctx] {
            Connection conn(ctx.conn);
            const auto r = conn.scenes();
            if (ctx.json) {
              *ctx.out << toJson(r) << "\n";
              return kOk;
            }
            for (const auto& sc : r.scenes()) {
              *ctx.out << sc.name() << ": " << sc.doc() << "\n  dimensions:";
              for (auto d : sc.dimensions()) *ctx.out << " " << d;
              *ctx.out << " (default " << (sc.dimensions_size() ? sc.dimensions(0) : 0) << "), default t_end "
                       << sc.default_t_end() << "\n";
              for (int k = 0; k < sc.dimension_docs_size() && k < sc.dimensions_size(); ++k)
                *ctx.out << "  " << sc.dimensions(k) << "-D: " << sc.dimension_docs(k) << "\n";
              for (const auto& p : sc.parameters()) {
                *ctx.out << "  " << std::left << std::setw(22) << p.name() << " default " << std::setw(10)
                         << p.default_value() << " range [" << p.min() << ", " << p.max() << "]"
                         << (p.integer() ? " integer" : "") << (p.unit().empty() ? "" : " [" + p.unit() + "]")
                         << "  " << p.doc() << "\n";
                if (p.choices_size() > 0) {  // the names --param NAME=VALUE takes
                  *ctx.out << "  " << std::setw(22) << "" << " names:";
                  for (const auto& c : p.choices()) *ctx.out << " " << c.name() << " (" << c.value() << ")";
                  *ctx.out << "\n";
                }
              }
            }
            return kOk;
          }};
}

}  // namespace gsph::client
