// gsph stability: the server's linear stability table (and curves with --json).
#include <algorithm>
#include <iomanip>
#include <string>
#include <vector>

#include "commands.hpp"

namespace gsph::client {

Command addStability(CLI::App& app, Context& ctx) {
  struct Args {
    unsigned dimension = 1;
    double p0 = 0.5, eta = 1.0;
    bool curves = false, all = false;
    unsigned samples = 64;
    std::string method, interpolation, pstar;
    bool solid = false;
    std::vector<double> mus;
    std::vector<unsigned> corrections;
    double shearDamping = -1, kappa = 0;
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
  s->add_flag("--solid", a->solid,
              "the elastic-solid table (docs/solid_stability.md): stable |P0| per interpolation, "
              "gradient_correction and mu; --dim 0 gives 1-D and 2-D, a 3-D row costs 5-20 CPU s");
  s->add_option("--mu", a->mus, "solid: mu / (rho Cs^2) values (default 0 and the plate's 0.22)");
  s->add_option("--correction", a->corrections, "solid: gradient_correction orders (default 0 and 4)");
  s->add_option("--shear-damping", a->shearDamping, "solid: alpha_s where G > 0 and mu > 0 (default 5)");
  s->add_option("--pstar", a->pstar, "interface pressure: mean (default) or riemann");
  s->add_option("--kappa", a->kappa, "kernel truncation in h (default 4)");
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
            if (!a->pstar.empty()) req.mutable_scheme()->set_interface_pressure(a->pstar);
            if (a->kappa > 0) req.mutable_scheme()->set_kappa(a->kappa);
            ConnectionOptions opts = ctx.conn;
            if (a->solid) {
              req.set_solid(true);
              if (a->samples == 64) req.set_samples(0);  // the solid table's default (8 k per direction)
              for (double mu : a->mus) req.add_solid_mu(mu);
              for (unsigned g : a->corrections) req.add_solid_corrections(g);
              if (a->shearDamping >= 0) req.set_shear_damping(a->shearDamping);
              opts.timeoutS = std::max(opts.timeoutS, 900.0);  // the rows take seconds to minutes
            }
            Connection conn(opts);
            const auto r = conn.analyzeStability(req);
            if (ctx.json) {
              *ctx.out << toJson(r) << "\n";
              return kOk;
            }
            if (a->solid) {
              auto range = [](double v) { return v < 0 ? std::string("-") : std::to_string(v).substr(0, 4); };
              *ctx.out << "stable |P0| / (rho Cs^2) from 0 (all modes / longitudinal / growth < 0.05), "
                          "growth rate at P0 = -0.5 [Cs/dx]\n";
              *ctx.out << std::left << std::setw(4) << "D" << std::setw(9) << "interp" << std::setw(3) << "G"
                       << std::setw(7) << "mu/K" << std::setw(9) << "alpha_s" << std::setw(20) << "P0 < 0"
                       << std::setw(20) << "P0 > 0" << "growth at -0.5\n";
              for (const auto& row : r.solid_table())
                *ctx.out << std::setw(4) << row.dimension() << std::setw(9) << row.interpolation() << std::setw(3)
                         << row.gradient_correction() << std::setw(7) << std::to_string(row.mu()).substr(0, 5)
                         << std::setw(9) << row.shear_damping() << std::setw(20)
                         << (range(row.stable_negative()) + " / " + range(row.longitudinal_negative()) + " / " +
                             range(row.weak_negative()))
                         << std::setw(20)
                         << (range(row.stable_positive()) + " / " + range(row.longitudinal_positive()) + " / " +
                             range(row.weak_positive()))
                         << row.growth_at_minus_half() << " (" << row.where_at_minus_half() << ")\n";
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
