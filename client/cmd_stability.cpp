// gsph stability: the server's linear stability table (and curves with --json).
#include <iomanip>

#include "commands.hpp"

namespace gsph::client {

Command addStability(CLI::App& app, Context& ctx) {
  struct Args {
    unsigned dimension = 1;
    double p0 = -0.5, eta = 1.0;
    unsigned samples = 64;
    std::string method, interpolation;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand("stability", "linear stability of the schemes for given parameters");
  s->add_option("--dim", a->dimension, "dimension 1, 2 or 3")->capture_default_str();
  s->add_option("--p0", a->p0, "background pressure in rho Cs^2")->capture_default_str();
  s->add_option("--eta", a->eta, "h / Delta x")->capture_default_str();
  s->add_option("--samples", a->samples, "wavenumbers per curve")->capture_default_str();
  s->add_option("--method", a->method, "only this method");
  s->add_option("--interpolation", a->interpolation, "only this interpolation");
  addJsonFlag(s, ctx);
  return {s, [a, &ctx] {
            v1::AnalyzeStabilityRequest req;
            req.set_dimension(a->dimension);
            req.set_p0(a->p0);
            req.set_eta(a->eta);
            req.set_samples(a->samples);
            req.mutable_scheme()->set_method(a->method);
            req.mutable_scheme()->set_interpolation(a->interpolation);
            Connection conn(ctx.conn);
            const auto r = conn.analyzeStability(req);
            if (ctx.json) {
              *ctx.out << toJson(r) << "\n";
              return kOk;
            }
            *ctx.out << std::left << std::setw(14) << "method" << std::setw(14) << "interpolation" << std::setw(9)
                     << "stable" << "max growth rate\n";
            for (const auto& row : r.table())
              *ctx.out << std::setw(14) << row.method() << std::setw(14) << row.interpolation() << std::setw(9)
                       << (row.stable() ? "yes" : "no") << row.max_growth_rate() << "\n";
            return kOk;
          }};
}

}  // namespace gsph::client
