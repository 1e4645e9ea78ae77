// gsph-stability: the linear stability analyser offline (docs/equations.md §6; docs/stability.md).
//   table    the stability table (text, JSON, CSV)
//   omega2   omega^2(k) of one scheme as JSON, for scripted studies
//   rule     the sign rule `auto` uses for a dimension, h/dx and kappa
//   confirm  perturbed-lattice simulations: measured against predicted growth rates
//   study    how the table changes with h/dx and kappa
//   solid    eigenmodes of the elastic-solid scheme at given wave vectors (table --solid: its table)
//   solid-confirm  perturbed solid lattices run by the engine against the solid prediction
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "gsph/setup/growth_run.hpp"
#include "gsph/analysis/solid_growth.hpp"
#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/analysis/stability_table.hpp"
#include "gsph/errors.hpp"
#include "gsph/memory_policy.hpp"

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
  gsph::useTransparentHugePages(argv);
  gsph::keepFreedMemoryForReuse();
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
  bool solidTable = false;
  SolidTableOptions sopt;
  std::vector<int> solidCorrections{0, 4};
  table->add_flag("--solid", solidTable, "the elastic-solid table (continuity density, gradient_correction, mu, shear damping)");
  table->add_option("--solid-nk", sopt.nk, "solid table: k values per direction")->capture_default_str();
  table->add_option("--mus", sopt.mus, "solid table: mu / (rho Cs^2) values")->capture_default_str();
  table->add_option("--corrections", solidCorrections, "solid table: gradient_correction orders")->capture_default_str();
  table->add_option("--shear-damping", sopt.shearDamping, "solid table: alpha_s where G > 0 and mu > 0")->capture_default_str();
  table->add_option("--p0-max", sopt.p0Max, "solid table: largest |P0|")->capture_default_str();
  table->add_flag("!--axis-only", sopt.diagonals, "solid table: only k along x");
  table->add_option("--max-diagonal", sopt.maxNonZero, "solid table: skip directions with more non-zero components (2: no [111])")
      ->capture_default_str();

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
  std::string recon = "first";
  om->add_option("--reconstruction", recon, "Riemann P* states: first, second or second_centred (docs/equations.md (4.10))")
      ->capture_default_str();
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

  // solid
  SolidDispersionSpec sd;
  std::string sInterp = "cubic", sPstar = "mean";
  int sCorrection = 4;
  std::vector<int> sDir{1, 0, 0};
  std::vector<double> sks;
  auto* sol = app.add_subcommand("solid", "eigenmodes (growth, frequency, kind) of the solid scheme, as JSON");
  sol->add_option("--dim", sd.dimension, "dimension")->capture_default_str();
  sol->add_option("--interpolation", sInterp, "linear, cubic or quintic")->capture_default_str();
  sol->add_option("--pstar", sPstar, "interface pressure: mean or riemann")->capture_default_str();
  sol->add_option("--correction", sCorrection, "gradient_correction order 0-4")->capture_default_str();
  sol->add_option("--shear-damping", sd.shearDamping, "alpha_s")->capture_default_str();
  sol->add_option("--mu", sd.mu, "shear modulus / (rho Cs^2)")->capture_default_str();
  sol->add_option("--p0", sd.p0, "isotropic pre-stress P0 / (rho Cs^2)")->capture_default_str();
  sol->add_option("--s0", sd.s0, "uniaxial deviatoric pre-stress S0_xx / (rho Cs^2)")->capture_default_str();
  sol->add_option("--eta", sd.eta, "h / dx")->capture_default_str();
  sol->add_option("--kappa", sd.kappa, "kernel truncation in h")->capture_default_str();
  sol->add_option("--direction", sDir, "lattice direction of k")->expected(1, 3)->capture_default_str();
  sol->add_option("--amplitude", sd.amplitude, "central-difference amplitude")->capture_default_str();
  sol->add_option("--k", sks, "|k| values in 1/dx")->required();

  // solid-confirm
  SolidGrowthSpec sg;
  sg.scheme.kappa = 4.05;
  std::string sgInterp = "cubic", sgPstar = "mean";
  int sgCorrection = 4;
  bool sgCases = false;
  auto* sconf = app.add_subcommand("solid-confirm", "perturbed solid lattice run by the engine: measured against predicted growth");
  sconf->add_option("--dim", sg.scheme.dimension, "dimension")->capture_default_str();
  sconf->add_option("--interpolation", sgInterp, "linear, cubic or quintic")->capture_default_str();
  sconf->add_option("--pstar", sgPstar, "interface pressure: mean or riemann")->capture_default_str();
  sconf->add_option("--correction", sgCorrection, "gradient_correction order 0-4")->capture_default_str();
  sconf->add_option("--shear-damping", sg.scheme.shearDamping, "alpha_s")->capture_default_str();
  sconf->add_option("--mu", sg.scheme.mu, "shear modulus / (rho Cs^2)")->capture_default_str();
  sconf->add_option("--p0", sg.scheme.p0, "isotropic pre-stress P0 / (rho Cs^2)")->capture_default_str();
  sconf->add_option("--s0", sg.scheme.s0, "uniaxial deviatoric pre-stress S0_xx / (rho Cs^2)")->capture_default_str();
  sconf->add_option("--kappa", sg.scheme.kappa, "kernel truncation (4.05: no lattice shell on the cut-off)")->capture_default_str();
  sconf->add_option("--n", sg.n, "particles per axis")->capture_default_str();
  sconf->add_option("--tmax", sg.tMax, "run length, dx/Cs")->capture_default_str();
  sconf->add_option("--cfl", sg.cfl, "C_cfl of the time step")->capture_default_str();
  sconf->add_flag("--cases", sgCases, "the documented set of cases (docs/stability.md) instead of one");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*sconf) {
      std::vector<SolidGrowthSpec> runs;
      if (sgCases) {
        auto mk = [&](int d, InterpolationChoice i, int G, double mu, double alpha, double p0, InterfacePressure ps, int n) {
          SolidGrowthSpec r = sg;
          r.scheme.dimension = d, r.scheme.interpolation = i, r.scheme.gradientCorrection = static_cast<GradientCorrection>(G);
          r.scheme.mu = mu, r.scheme.shearDamping = alpha, r.scheme.p0 = p0, r.scheme.interfacePressure = ps, r.n = n;
          return r;
        };
        using IC = InterpolationChoice;
        const double mu = kPlateShearRatio;
        const InterfacePressure M = InterfacePressure::Mean, R = InterfacePressure::Riemann;
        runs = {mk(1, IC::Quintic, 4, 0, 0, -0.5, M, 32),  mk(1, IC::Quintic, 4, 0, 0, -0.2, M, 32),
                mk(1, IC::Quintic, 4, mu, 5, -0.5, R, 32), mk(2, IC::Cubic, 4, 0, 0, -0.5, M, 16),
                mk(2, IC::Cubic, 4, mu, 5, -0.5, M, 16),   mk(2, IC::Cubic, 4, mu, 5, -0.5, R, 16),
                mk(2, IC::Linear, 4, mu, 5, 0.5, M, 16),   mk(2, IC::Cubic, 0, 0, 0, -0.5, M, 16)};
      } else {
        sg.scheme.interpolation = lookup<InterpolationChoice>(interpolationTable(), sgInterp, "interpolation");
        sg.scheme.interfacePressure = lookup<InterfacePressure>(interfacePressureTable(), sgPstar, "pstar");
        if (sgCorrection < 0 || sgCorrection > 4) throw InvalidArgument("correction", "gradient_correction is 0-4");
        sg.scheme.gradientCorrection = static_cast<GradientCorrection>(sgCorrection);
        runs = {sg};
      }
      int failures = 0;
      std::printf("| dim | interp | P* | G | mu/K | alpha_s | P0 | n | predicted (box) | kind | measured | (k; predicted there) | max ln growth | late ln growth | t_end | result | s |\n"
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
      for (const SolidGrowthSpec& r : runs) {
        const SolidGrowthMeasurement m = measureSolidGrowth(r);
        failures += !m.pass;
        std::printf("| %d | %s | %s | %d | %.3f | %g | %+.2f | %d | %.4f | %s | %.4f | (%.3f %.3f %.3f; %.4f) | %.3f | %.3f | %.2f | %s | %.1f |\n",
                    r.scheme.dimension, std::string(toString(r.scheme.interpolation)).c_str(),
                    std::string(toString(r.scheme.interfacePressure)).c_str(), static_cast<int>(r.scheme.gradientCorrection),
                    r.scheme.mu, r.scheme.shearDamping, r.scheme.p0, r.n, m.predictedRate, m.predictedKind.c_str(),
                    m.measuredRate, m.dominantK[0], m.dominantK[1], m.dominantK[2], m.predictedAtDominant, m.lnGrowth, m.lnLateGrowth, m.tEnd, m.pass ? "pass" : "FAIL", m.seconds);
        std::fflush(stdout);
      }
      std::printf("%d of %zu runs failed their criterion\n", failures, runs.size());
      return failures ? 1 : 0;
    } else if (*table && solidTable) {
      sopt.eta = topt.eta;
      sopt.kappa = topt.kappa;
      sopt.dimensions = topt.dimensions;
      sopt.interfacePressure = lookup<InterfacePressure>(interfacePressureTable(), pstar, "pstar");
      sopt.corrections.clear();
      for (int g : solidCorrections) {
        if (g < 0 || g > 4) throw InvalidArgument("corrections", "gradient_correction orders are 0-4");
        sopt.corrections.push_back(static_cast<GradientCorrection>(g));
      }
      const SolidStabilityTable t = computeSolidStabilityTable(sopt);
      std::cout << solidStabilityTableText(t);
      if (!outDir.empty()) {
        const std::string base = prefix.empty() ? "solid_stability_table" : prefix;
        writeFile(std::filesystem::path(outDir) / (base + ".md"), solidStabilityTableText(t));
        writeFile(std::filesystem::path(outDir) / (base + ".csv"), solidStabilityTableCsv(t));
      }
    } else if (*sol) {
      sd.interpolation = lookup<InterpolationChoice>(interpolationTable(), sInterp, "interpolation");
      sd.interfacePressure = lookup<InterfacePressure>(interfacePressureTable(), sPstar, "pstar");
      if (sCorrection < 0 || sCorrection > 4) throw InvalidArgument("correction", "gradient_correction is 0-4");
      sd.gradientCorrection = static_cast<GradientCorrection>(sCorrection);
      std::array<int, 3> dir{0, 0, 0};
      for (std::size_t a = 0; a < sDir.size(); ++a) dir[a] = sDir[a];
      const SolidDispersion rel(sd);
      std::ostringstream o;
      o << "{\"dimension\": " << sd.dimension << ", \"interpolation\": \"" << sInterp << "\", \"pstar\": \"" << sPstar
        << "\", \"correction\": " << sCorrection << ", \"shear_damping\": " << num(sd.shearDamping) << ", \"mu\": "
        << num(sd.mu) << ", \"p0\": " << num(sd.p0) << ", \"s0\": " << num(sd.s0) << ", \"rho_bar\": " << num(rel.rhoBar())
        << ",\n \"k\": [";
      for (std::size_t j = 0; j < sks.size(); ++j) {
        const std::array<double, 3> kv = waveVector(dir, sks[j]);
        o << (j ? ",\n  " : "") << "{\"k\": " << num(sks[j]) << ", \"modes\": [";
        const std::vector<SolidMode> ms = rel.modes(kv);
        for (std::size_t m = 0; m < ms.size(); ++m)
          o << (m ? ", " : "") << "{\"growth\": " << num(ms[m].growth) << ", \"frequency\": " << num(ms[m].frequency)
            << ", \"omega2\": " << num(ms[m].omega2) << ", \"kind\": \"" << ms[m].kind << "\", \"longitudinal\": "
            << num(ms[m].longitudinal) << "}";
        o << "]}";
        std::cout << o.str();
        o.str("");
        std::cout.flush();
      }
      std::cout << "]}\n";
    } else if (*table) {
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
      ds.reconstruction = parseReconstruction(recon, "reconstruction");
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
        << "\", \"pstar\": \"" << pstar << "\", \"reconstruction\": \"" << recon << "\", \"eta\": " << num(ds.eta) << ", \"kappa\": " << num(ds.kappa)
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
