// gsph stability: the server's linear stability table (and curves with --json).
#include <iomanip>

#include "commands.hpp"

namespace gsph::client {

Command addStability(CLI::App& app, Context& ctx) {
  struct Args {
    unsigned dimension = 1;
    double p0 = 0.5, eta = 1.0;
    bool curves = false, all = false;
    unsigned samples = 64;
    std::string method, interpolation;
  };
  auto a = std::make_shared<Args>();
  CLI::App* s = app.add_subcommand("stability", "linear stability of the schemes for given parameters");
  s->add_option("--dim", a->dimension, "dimension 1, 2 or 3; 0: all")->capture_default_str();
  s->add_option("--p0", a->p0, "|P0| in rho Cs^2 (both signs are analysed)")->capture_default_str();
  s->add_flag("--curves", a->curves, "also the dispersion curves omega^2(k) (with --json)");
  s->add_flag("--all-branches", a->all, "every branch, not only the longitudinal mode along x");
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
            req.set_include_curves(a->curves);
            req.set_all_branches(a->all);
            req.mutable_scheme()->set_method(a->method);
            req.mutable_scheme()->set_interpolation(a->interpolation);
            Connection conn(ctx.conn);
            const auto r = conn.analyzeStability(req);
            if (ctx.json) {
              *ctx.out << toJson(r) << "\n";
              return kOk;
            }
            *ctx.out << std::left << std::setw(17) << "method" << std::setw(4) << "D" << std::setw(6) << "P0"
                     << std::setw(14) << "interpolation" << std::setw(8) << "stable" << std::setw(14)
                     << "min omega^2" << "growth rate [Cs/dx]\n";
            for (const auto& row : r.table())
              *ctx.out << std::setw(17) << row.method() << std::setw(4) << row.dimension() << std::setw(6)
                       << (row.sign() < 0 ? "<0" : ">0") << std::setw(14) << row.interpolation() << std::setw(8)
                       << (row.stable() ? "yes" : "no") << std::setw(14) << row.min_omega2() << row.max_growth_rate()
                       << (row.note().empty() ? "" : "  " + row.note()) << "\n";
            return kOk;
          }};
}

}  // namespace gsph::client
