// gsph-stability: the linear stability analyser offline (docs/equations.md §6; docs/stability.md).
//   table    the stability table (text, JSON, CSV)
//   omega2   omega^2(k) of one scheme as JSON, for scripted studies
//   rule     the sign rule `auto` uses for a dimension, h/dx and kappa
//   confirm  perturbed-lattice simulations: measured against predicted growth rates
//   study    how the table changes with h/dx and kappa
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "gsph/setup/growth_run.hpp"
#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"

using namespace gsph;

namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path().empty() ? "." : p.parent_path());
  std::ofstream f(p);
  if (!f) throw std::runtime_error("cannot write " + p.string());
  f << text;
  std::cerr << "wrote " << p.string() << "\n";
}

template <class T, class Table>
T lookup(const Table& table, const std::string& name, const char* field) {
  std::string allowed;
  for (const auto& e : table) {
    if (e.name == name) {
      if constexpr (std::is_same_v<T, InterpolationChoice>) return e.interpolation;
      else return e.value;
    }
    allowed += (allowed.empty() ? "" : ", ") + std::string(e.name);
  }
  throw InvalidArgument(field, "unknown value '" + name + "'; allowed: " + allowed);
}

std::string confirmJson(const std::vector<GrowthMeasurement>& ms) {
  std::ostringstream o;
  o << "{\"runs\": [";
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const GrowthMeasurement& m = ms[i];
    o << (i ? "," : "") << "\n  {\"method\": \"" << m.spec.method << "\", \"dimension\": " << m.spec.dimension
      << ", \"sign\": \"" << (m.spec.sign > 0 ? "P0>0" : "P0<0") << "\", \"interpolation\": \"" << m.interpolationUsed
      << "\", \"n\": " << m.spec.n << ", \"eta\": " << num(m.spec.eta) << ", \"kappa\": " << num(m.spec.kappa)
      << ", \"p0_abs\": " << num(m.spec.p0) << ", \"displacement\": " << num(m.spec.displacement)
      << ", \"predicted_rate\": " << num(m.predictedRate) << ", \"predicted_line_rate\": " << num(m.predictedLineRate)
      << ", \"predicted_k\": [" << num(m.predictedK[0]) << ", " << num(m.predictedK[1]) << ", " << num(m.predictedK[2])
      << "], \"predicted_omega2\": " << num(m.predictedOmega2) << ", \"measured_rate\": " << num(m.measuredRate)
      << ", \"ln_growth\": " << num(m.lnGrowth) << ", \"ln_growth_rms\": " << num(m.lnGrowthRms)
      << ", \"dominant_mode\": " << m.dominantMode << ", \"t_end\": " << num(m.tEnd) << ", \"fit_start\": " << num(m.fitStart)
      << ", \"fit_end\": " << num(m.fitEnd) << ", \"growing\": " << (m.growing ? "true" : "false")
      << ", \"pass\": " << (m.pass ? "true" : "false") << ", \"criterion\": \"" << m.criterion
      << "\", \"seconds\": " << num(m.seconds) << "}";
  }
  o << "\n]}\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gsph-stability: dispersion relation, stability table and its confirmation by simulation"};
  app.require_subcommand(1);

  // table
  TableOptions topt;
  std::string branches = "longitudinal", pstar = "mean", outDir, prefix;
  bool asJson = false;
  auto* table = app.add_subcommand("table", "print the stability table and write JSON + CSV");
  table->add_option("--eta", topt.eta, "h / dx")->capture_default_str();
  table->add_option("--kappa", topt.kappa, "kernel truncation in h")->capture_default_str();
  table->add_option("--p0", topt.p0, "|P0| in rho_bar Cs^2 (each cell uses +p0 and -p0)")->capture_default_str();
  table->add_option("--nk", topt.nk, "k values per branch")->capture_default_str();
  table->add_option("--branches", branches, "longitudinal (the paper's mode along x) or all")
      ->check(CLI::IsMember({"longitudinal", "all"}))->capture_default_str();
  table->add_option("--dims", topt.dimensions, "dimensions")->capture_default_str();
  table->add_option("--methods", topt.methods, "rows (default: all)");
  table->add_option("--pstar", pstar, "interface pressure: mean or riemann")->capture_default_str();
  table->add_option("--out", outDir, "directory for <prefix>.json and <prefix>.csv");
  table->add_option("--prefix", prefix, "file name prefix (default stability_table[_all])");
  table->add_flag("--json", asJson, "print JSON instead of text");

  // omega2
  DispersionSpec ds;
  std::string method = "godunov", interp = "linear", branch, ruleName = "table";
  std::vector<double> ks;
  int nk = 32;
  double rho0eos = std::numeric_limits<double>::quiet_NaN();
  bool closedForm = false;
  auto* om = app.add_subcommand("omega2", "omega^2(k) of one scheme as JSON");
  om->add_option("--dim", ds.dimension, "dimension")->capture_default_str();
  om->add_option("--method", method, "standard, standard_as or godunov")->capture_default_str();
  om->add_option("--interpolation", interp, "linear, cubic, quintic or auto")->capture_default_str();
  om->add_option("--rule", ruleName, "sign rule of auto: table or paper")->capture_default_str();
  om->add_option("--pstar", pstar, "interface pressure: mean or riemann")->capture_default_str();
  om->add_option("--p0", ds.p0, "P0 in rho_bar Cs^2 (sets rho0_eos)")->capture_default_str();
  om->add_option("--rho0-eos", rho0eos, "rho0_eos in m/dx^d instead of --p0");
  om->add_option("--eta", ds.eta, "h / dx")->capture_default_str();
  om->add_option("--kappa", ds.kappa, "kernel truncation in h")->capture_default_str();
  om->add_option("--branch", branch, "branch, e.g. L[100], T[100], L[110], T1[110], T2[110], L[111], T[111] (default: longitudinal along x)");
  om->add_option("--k", ks, "k values in 1/dx (default: --nk values up to the zone boundary)");
  om->add_option("--nk", nk, "number of default k values")->capture_default_str();
  om->add_option("--amplitude", ds.amplitude, "central-difference amplitude in dx")->capture_default_str();
  om->add_flag("--closed-form", closedForm, "also give the closed-form lattice sum where it exists");

  // rule
  int rdim = 3;
  double reta = 1.0, rkappa = 3.0;
  auto* rule = app.add_subcommand("rule", "the sign rule of the auto interpolation, found from the table");
  rule->add_option("--dim", rdim, "dimension")->capture_default_str();
  rule->add_option("--eta", reta, "h / dx")->capture_default_str();
  rule->add_option("--kappa", rkappa, "kernel truncation in h")->capture_default_str();

  // confirm
  bool coarse = false;
  std::vector<int> cdims{1, 2, 3};
  std::vector<std::string> cmethods;
  std::vector<int> nPerDim{64, 24, 12};
  double tmax = 100, ceta = 1.0, ckappa = 4.05, cp0 = 0.5, cdisp = 1e-6;
  auto* conf = app.add_subcommand("confirm", "perturbed_lattice simulations: measured vs predicted growth rates");
  conf->add_flag("--coarse", coarse, "the coarse CI version: 1-D and 2-D only, small boxes");
  conf->add_option("--dims", cdims, "dimensions")->capture_default_str();
  conf->add_option("--methods", cmethods, "rows (default: all)");
  conf->add_option("--n", nPerDim, "particles per axis for 1-D, 2-D, 3-D")->expected(3)->capture_default_str();
  conf->add_option("--tmax", tmax, "run length, dx/Cs")->capture_default_str();
  conf->add_option("--eta", ceta, "h / dx")->capture_default_str();
  conf->add_option("--kappa", ckappa, "kernel truncation in h")->capture_default_str();
  conf->add_option("--p0", cp0, "|P0| in rho_bar Cs^2")->capture_default_str();
  conf->add_option("--displacement", cdisp, "initial random displacement, dx")->capture_default_str();
  conf->add_option("--out", outDir, "directory for confirm.json / confirm.csv");

  // study
  std::vector<double> etas{0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0}, kappas{3, 4, 5, 6};
  auto* study = app.add_subcommand("study", "the table for each h/dx and kappa (CSV)");
  study->add_option("--etas", etas, "h / dx values")->capture_default_str();
  study->add_option("--kappas", kappas, "kappa values")->capture_default_str();
  study->add_option("--nk", topt.nk, "k values per branch")->capture_default_str();
  study->add_option("--dims", topt.dimensions, "dimensions")->capture_default_str();
  study->add_option("--methods", topt.methods, "rows (default: all)");
  study->add_option("--branches", branches, "longitudinal or all")->check(CLI::IsMember({"longitudinal", "all"}))->capture_default_str();
  study->add_option("--out", outDir, "directory for study.csv");
  study->add_option("--prefix", prefix, "file name (without .csv)");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*table) {
      topt.allBranches = branches == "all";
      topt.interfacePressure = lookup<InterfacePressure>(interfacePressureTable(), pstar, "pstar");
      const StabilityTable t = computeStabilityTable(topt);
      std::cout << (asJson ? stabilityTableJson(t) : stabilityTableText(t));
      if (!outDir.empty()) {
        const std::string base = prefix.empty() ? (topt.allBranches ? "stability_table_all" : "stability_table") : prefix;
        writeFile(std::filesystem::path(outDir) / (base + ".json"), stabilityTableJson(t));
        writeFile(std::filesystem::path(outDir) / (base + ".csv"), stabilityTableCsv(t));
      }
    } else if (*om) {
      ds.method = parseMethod(method, "method");
      ds.interpolation = lookup<InterpolationChoice>(interpolationTable(), interp, "interpolation");
      ds.interfacePressure = lookup<InterfacePressure>(interfacePressureTable(), pstar, "pstar");
      if (ruleName == "paper") ds.autoRule = paperSignRule(ds.dimension);
      else if (ruleName == "table") {
        if (ds.interpolation == InterpolationChoice::Auto) ds.autoRule = stableSignRule(ds.dimension, ds.eta, ds.kappa).rule;
      } else throw InvalidArgument("rule", "must be table or paper");
      if (!std::isnan(rho0eos)) {
        // p0 = 1 - rho0_eos / rho_bar needs rho_bar, which depends only on the kernel.
        const DispersionRelation probe(ds);
        ds.p0 = 1.0 - rho0eos / probe.rhoBar();
      }
      const DispersionRelation rel(ds);
      const Branch b = branch.empty() ? dispersionBranches(ds.dimension, false).front() : findBranch(ds.dimension, branch);
      if (ks.empty()) ks = kGrid(b, nk);
      std::ostringstream o;
      o << "{\"dimension\": " << ds.dimension << ", \"method\": \"" << method << "\", \"interpolation\": \"" << interp
        << "\", \"pstar\": \"" << pstar << "\", \"eta\": " << num(ds.eta) << ", \"kappa\": " << num(ds.kappa)
        << ", \"p0\": " << num(ds.p0) << ", \"rho_bar\": " << num(rel.rhoBar()) << ", \"rho0_eos\": " << num(rel.rho0Eos())
        << ", \"branch\": \"" << b.name << "\", \"zone_boundary\": " << num(zoneBoundary(b)) << ",\n \"k\": [";
      for (std::size_t j = 0; j < ks.size(); ++j) o << (j ? ", " : "") << num(ks[j]);
      o << "],\n \"omega2\": [";
      for (std::size_t j = 0; j < ks.size(); ++j) o << (j ? ", " : "") << num(rel.omega2(b, ks[j]));
      o << "]";
      if (closedForm && rel.hasClosedForm()) {
        o << ",\n \"omega2_closed_form\": [";
        for (std::size_t j = 0; j < ks.size(); ++j) o << (j ? ", " : "") << num(rel.omega2ClosedForm(b, ks[j]));
        o << "]";
      }
      o << "}\n";
      std::cout << o.str();
    } else if (*rule) {
      const AutoRuleResult r = stableSignRule(rdim, reta, rkappa);
      std::cout << "{\"dimension\": " << rdim << ", \"eta\": " << num(reta) << ", \"kappa\": " << num(rkappa)
                << ", \"positive\": \"" << toString(r.rule.positive) << "\", \"positive_stable\": " << (r.positiveStable ? "true" : "false")
                << ", \"non_positive\": \"" << toString(r.rule.nonPositive) << "\", \"non_positive_stable\": "
                << (r.nonPositiveStable ? "true" : "false") << ", \"positive_growth_rate\": " << num(r.positiveRate)
                << ", \"non_positive_growth_rate\": " << num(r.nonPositiveRate) << ", \"explanation\": \"" << r.explanation
                << "\"}\n";
    } else if (*conf) {
      if (coarse) {
        cdims = {1, 2};
        nPerDim = {32, 16, 12};
        tmax = std::min(tmax, 60.0);
      }
      std::vector<std::string> rows = cmethods;
      if (rows.empty())
        for (const auto& m : stabilityMethods()) rows.push_back(m.name);
      std::vector<GrowthMeasurement> ms;
      int failures = 0;
      std::printf("%-16s %3s %5s %-8s %4s %10s %10s %10s %9s %7s %s\n", "method", "dim", "sign", "interp", "n", "pred(box)",
                  "pred(line)", "measured", "lnGrowth", "t_end", "result");
      for (int d : cdims) {
        for (const std::string& r : rows) {
          for (int sign : {1, -1}) {
            GrowthRunSpec g;
            g.method = r;
            g.dimension = d;
            g.sign = sign;
            g.p0 = cp0;
            g.n = nPerDim.at(d - 1);
            g.eta = ceta;
            g.kappa = ckappa;
            g.tMax = tmax;
            g.displacement = cdisp;
            GrowthMeasurement m = measureGrowth(g);
            failures += !m.pass;
            std::printf("%-16s %3d %5s %-8s %4d %10.4f %10.4f %10.4f %9.3f %7.2f %s (%.1f s)\n", r.c_str(), d,
                        sign > 0 ? "P0>0" : "P0<0", m.interpolationUsed.c_str(), g.n, m.predictedRate, m.predictedLineRate,
                        m.measuredRate, m.lnGrowth, m.tEnd,
                        m.pass ? "pass" : "FAIL", m.seconds);
            std::fflush(stdout);
            m.t.clear();
            m.amplitude.clear();
            ms.push_back(std::move(m));
          }
        }
      }
      if (!outDir.empty()) {
        writeFile(std::filesystem::path(outDir) / (coarse ? "confirm_coarse.json" : "confirm.json"), confirmJson(ms));
      }
      std::printf("%d of %zu runs failed their criterion\n", failures, ms.size());
      return failures ? 1 : 0;
    } else if (*study) {
      std::ostringstream csv;
      bool header = true;
      for (double k : kappas) {
        for (double e : etas) {
          TableOptions o = topt;
          o.eta = e;
          o.kappa = k;
          o.allBranches = branches == "all";
          o.keepCurves = false;
          const StabilityTable t = computeStabilityTable(o);
          std::string c = stabilityTableCsv(t);
          if (!header) c = c.substr(c.find('\n') + 1);
          header = false;
          csv << c;
          std::fprintf(stderr, "eta %.2f kappa %.1f: %.1f s\n", e, k, t.seconds);
        }
      }
      std::cout << csv.str();
      if (!outDir.empty())
        writeFile(std::filesystem::path(outDir) / (prefix.empty() ? (branches == "all" ? "study_all.csv" : "study.csv") : prefix + ".csv"),
                  csv.str());
    }
  } catch (const InvalidArgument& e) {
    std::cerr << "invalid argument: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
