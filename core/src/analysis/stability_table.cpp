// Stability table and the sign rule of `auto` (see analysis/stability_table.hpp; docs/equations.md §6).
#include "gsph/analysis/stability_table.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>

#include "gsph/errors.hpp"
#include "gsph/parameters.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {

std::string fmt(double v) {
  return formatNumber("%.10g", v);
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

// Interpolation the pairs of a uniform lattice use at the sign of P0 (all pairs share it).
std::string interpolationAt(const DispersionSpec& s) {
  if (s.method != Method::GodunovSPH) return "-";
  if (s.interpolation != InterpolationChoice::Auto) return std::string(toString(s.interpolation));
  return std::string(toString(s.p0 > 0 ? s.autoRule.positive : s.autoRule.nonPositive));
}

double omega2Of(const DispersionRelation& rel, const Branch& b, double k, bool preferClosedForm) {
  return preferClosedForm && rel.hasClosedForm() ? rel.omega2ClosedForm(b, k) : rel.omega2(b, k);
}

// Fills min, k and branch of a cell from its curves.
void summarise(StabilityCell& c) {
  c.minOmega2 = std::numeric_limits<double>::infinity();
  double minL = std::numeric_limits<double>::infinity();
  for (const BranchCurve& b : c.curves) {
    if (b.minOmega2 < c.minOmega2) {
      c.minOmega2 = b.minOmega2;
      c.kAtMin = b.kAtMin;
      c.branchAtMin = b.branch;
    }
    if (b.longitudinal) minL = std::min(minL, b.minOmega2);
  }
  c.stable = !(c.minOmega2 < -kUnstableOmega2);
  c.longitudinalStable = !(minL < -kUnstableOmega2);
  c.growthRate = std::sqrt(std::max(0.0, -c.minOmega2));
  c.transverseOnly = !c.stable && c.longitudinalStable;
  c.weak = !c.stable && c.growthRate < kWeakGrowthRate;
  if (c.stable) c.note = "stable";
  else if (c.transverseOnly) c.note = c.weak ? "only a weak transverse branch is unstable" : "only transverse branches are unstable";
  else c.note = c.weak ? "weakly unstable" : "unstable";
}

}  // namespace

// The rows of the scheme registry (schemes/scheme_registry.hpp): one per scheme, or one per
// interpolation of the schemes that take one, plus <name>_paper (the seed's sign rule).
const std::vector<StabilityMethod>& stabilityMethods() {
  using R = StabilityMethod::Rule;
  static const std::vector<StabilityMethod> m = [] {
    std::vector<StabilityMethod> rows;
    for (const SchemeInfo& s : schemeRegistry()) {
      const std::string name(s.name);
      if (!s.interpolated) {
        rows.push_back({name, s.method, InterpolationChoice::Linear, R::None});
        continue;
      }
      for (InterpolationChoice c : {InterpolationChoice::Linear, InterpolationChoice::Cubic, InterpolationChoice::Quintic})
        rows.push_back({name + "_" + std::string(toString(c)), s.method, c, R::None});
      rows.push_back({name + "_auto", s.method, InterpolationChoice::Auto, R::FromTable});
      rows.push_back({name + "_paper", s.method, InterpolationChoice::Auto, R::Paper});
    }
    return rows;
  }();
  return m;
}

const StabilityMethod& findStabilityMethod(const std::string& name) {
  std::string allowed;
  for (const auto& m : stabilityMethods()) {
    if (m.name == name) return m;
    allowed += (allowed.empty() ? "" : ", ") + m.name;
  }
  throw InvalidArgument("method", "unknown method '" + name + "'; allowed: " + allowed);
}

StabilityTable computeStabilityTable(const TableOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  checkRange("p0", opt.p0, 1e-6, DispersionLimits::p0Max);
  if (opt.p0 > -DispersionLimits::p0Min) throw InvalidArgument("p0", "|P0| must be <= 0.95 rho Cs^2 (P0 < 0 side)");
  StabilityTable table;
  table.options = opt;
  std::vector<const StabilityMethod*> methods;
  if (opt.methods.empty())
    for (const auto& m : stabilityMethods()) methods.push_back(&m);
  else
    for (const auto& n : opt.methods) methods.push_back(&findStabilityMethod(n));

  struct Work {
    std::unique_ptr<DispersionRelation> rel;
    std::vector<Branch> branches;
  };
  std::vector<Work> work;
  for (int d : opt.dimensions) {
    for (const StabilityMethod* m : methods) {
      for (int sign : {1, -1}) {
        DispersionSpec s;
        s.dimension = d;
        s.method = m->method;
        s.interpolation = m->interpolation;
        s.interfacePressure = opt.interfacePressure;
        s.eta = opt.eta;
        s.kappa = opt.kappa;
        s.p0 = sign * opt.p0;
        if (m->rule == StabilityMethod::Rule::Paper) s.autoRule = paperSignRule(d);
        if (m->rule == StabilityMethod::Rule::FromTable) s.autoRule = stableSignRule(d, opt.eta, opt.kappa).rule;
        StabilityCell c;
        c.method = m->name;
        c.dimension = d;
        c.sign = sign;
        c.interpolationUsed = interpolationAt(s);
        table.cells.push_back(c);
        work.push_back({std::make_unique<DispersionRelation>(s), dispersionBranches(d, opt.allBranches)});
      }
    }
  }
  struct Task {
    std::size_t cell, branch, k;
  };
  std::vector<Task> tasks;
  std::vector<std::vector<std::vector<double>>> ks(work.size()), w2(work.size());
  for (std::size_t c = 0; c < work.size(); ++c) {
    for (std::size_t b = 0; b < work[c].branches.size(); ++b) {
      ks[c].push_back(kGrid(work[c].branches[b], opt.nk));
      w2[c].emplace_back(opt.nk, 0.0);
      for (int j = 0; j < opt.nk; ++j) tasks.push_back({c, b, static_cast<std::size_t>(j)});
    }
  }
  std::string error;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const Task& q = tasks[t];
    try {
      w2[q.cell][q.branch][q.k] = work[q.cell].rel->omega2(work[q.cell].branches[q.branch], ks[q.cell][q.branch][q.k]);
    } catch (const std::exception& e) {
#pragma omp critical
      error = e.what();
    }
  }
  if (!error.empty()) throw InvalidArgument("stability_table", error);
  for (std::size_t c = 0; c < work.size(); ++c) {
    StabilityCell& cell = table.cells[c];
    for (std::size_t b = 0; b < work[c].branches.size(); ++b) {
      BranchCurve bc;
      bc.branch = work[c].branches[b].name;
      bc.longitudinal = work[c].branches[b].longitudinal;
      bc.k = ks[c][b];
      bc.omega2 = w2[c][b];
      bc.minOmega2 = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < bc.k.size(); ++j)
        if (bc.omega2[j] < bc.minOmega2) bc.minOmega2 = bc.omega2[j], bc.kAtMin = bc.k[j];
      cell.curves.push_back(std::move(bc));
    }
    summarise(cell);
    if (!opt.keepCurves) cell.curves.clear();
  }
  table.omega2Evaluations = static_cast<long>(tasks.size());
  table.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return table;
}

std::string stabilityTableJson(const StabilityTable& t) {
  std::ostringstream o;
  const TableOptions& p = t.options;
  o << "{\n  \"parameters\": {\"eta\": " << fmt(p.eta) << ", \"kappa\": " << fmt(p.kappa) << ", \"p0_abs\": " << fmt(p.p0)
    << ", \"nk\": " << p.nk << ", \"branches\": " << jsonString(p.allBranches ? "all" : "longitudinal")
    << ", \"pstar\": " << jsonString(std::string(toString(p.interfacePressure)))
    << ", \"unstable_below\": " << fmt(-kUnstableOmega2) << ", \"weak_growth_rate\": " << fmt(kWeakGrowthRate)
    << ", \"units\": \"omega^2 in (Cs/dx)^2, k in 1/dx\"},\n";
  o << "  \"seconds\": " << fmt(t.seconds) << ",\n  \"omega2_evaluations\": " << t.omega2Evaluations << ",\n  \"cells\": [";
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    const StabilityCell& c = t.cells[i];
    o << (i ? "," : "") << "\n    {\"method\": " << jsonString(c.method) << ", \"dimension\": " << c.dimension
      << ", \"sign\": " << jsonString(c.sign > 0 ? "P0>0" : "P0<0") << ", \"interpolation\": " << jsonString(c.interpolationUsed)
      << ", \"stable\": " << (c.stable ? "true" : "false") << ", \"min_omega2\": " << fmt(c.minOmega2)
      << ", \"k_at_min\": " << fmt(c.kAtMin) << ", \"branch_at_min\": " << jsonString(c.branchAtMin)
      << ", \"growth_rate\": " << fmt(c.growthRate) << ", \"longitudinal_stable\": " << (c.longitudinalStable ? "true" : "false")
      << ", \"transverse_only\": " << (c.transverseOnly ? "true" : "false") << ", \"weak\": " << (c.weak ? "true" : "false")
      << ", \"note\": " << jsonString(c.note) << ", \"curves\": [";
    for (std::size_t b = 0; b < c.curves.size(); ++b) {
      const BranchCurve& bc = c.curves[b];
      o << (b ? ", " : "") << "{\"branch\": " << jsonString(bc.branch) << ", \"longitudinal\": " << (bc.longitudinal ? "true" : "false")
        << ", \"min_omega2\": " << fmt(bc.minOmega2) << ", \"k_at_min\": " << fmt(bc.kAtMin) << ", \"k\": [";
      for (std::size_t j = 0; j < bc.k.size(); ++j) o << (j ? ", " : "") << fmt(bc.k[j]);
      o << "], \"omega2\": [";
      for (std::size_t j = 0; j < bc.omega2.size(); ++j) o << (j ? ", " : "") << fmt(bc.omega2[j]);
      o << "]}";
    }
    o << "]}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

std::string stabilityTableCsv(const StabilityTable& t) {
  std::ostringstream o;
  o << "method,dimension,sign,interpolation,stable,min_omega2,k_at_min,branch_at_min,growth_rate,longitudinal_stable,"
       "transverse_only,weak,note,eta,kappa,p0_abs,nk,branches\n";
  for (const StabilityCell& c : t.cells) {
    o << c.method << ',' << c.dimension << ',' << (c.sign > 0 ? "+" : "-") << ',' << c.interpolationUsed << ','
      << (c.stable ? 1 : 0) << ',' << fmt(c.minOmega2) << ',' << fmt(c.kAtMin) << ',' << c.branchAtMin << ','
      << fmt(c.growthRate) << ',' << (c.longitudinalStable ? 1 : 0) << ',' << (c.transverseOnly ? 1 : 0) << ','
      << (c.weak ? 1 : 0) << ',' << c.note << ',' << fmt(t.options.eta) << ',' << fmt(t.options.kappa) << ','
      << fmt(t.options.p0) << ',' << t.options.nk << ',' << (t.options.allBranches ? "all" : "longitudinal") << '\n';
  }
  return o.str();
}

std::string stabilityTableText(const StabilityTable& t) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "Stability table: h/dx = %g, kappa = %g, |P0| = %g rho Cs^2, %d k per branch, %s, P* = %s\n",
                t.options.eta, t.options.kappa, t.options.p0, t.options.nk,
                t.options.allBranches ? "all branches" : "longitudinal [100] only",
                std::string(toString(t.options.interfacePressure)).c_str());
  o << line;
  std::snprintf(line, sizeof line, "%-16s %3s %5s %-8s %-9s %14s %9s %-9s %s\n", "method", "dim", "sign", "interp", "result",
                "min omega^2", "k dx", "branch", "note");
  o << line;
  for (const StabilityCell& c : t.cells) {
    std::snprintf(line, sizeof line, "%-16s %3d %5s %-8s %-9s %14.6g %9.4f %-9s %s\n", c.method.c_str(), c.dimension,
                  c.sign > 0 ? "P0>0" : "P0<0", c.interpolationUsed.c_str(), c.stable ? "stable" : "UNSTABLE", c.minOmega2,
                  c.kAtMin, c.branchAtMin.c_str(), c.note.c_str());
    o << line;
  }
  std::snprintf(line, sizeof line, "%ld omega^2 evaluations in %.2f s\n", t.omega2Evaluations, t.seconds);
  o << line;
  return o.str();
}

namespace {

constexpr int kRuleNk = 16;
constexpr double kRuleP0 = 0.5;

struct Probe {
  bool acceptable = true;   // growth rate below kRuleTolerableRate on every branch
  bool stable = true;       // every branch stable
  double omega2 = 0, k = 0; // worst value seen and where
  std::string branch;
};

// Scans the branches from the zone boundary inwards; with stopEarly, stops as soon as the growth
// rate exceeds kRuleTolerableRate (the worst value is then a lower bound).
Probe probe(int d, Method method, InterpolationChoice interp, int sign, double eta, double kappa, bool stopEarly) {
  DispersionSpec s;
  s.dimension = d;
  s.method = method;
  s.interpolation = interp;
  s.eta = eta;
  s.kappa = kappa;
  s.p0 = sign * kRuleP0;
  s.richardson = false;  // plain central difference: error O(eps^2) = 1e-6, ample for a sign
  const DispersionRelation rel(s);
  Probe worst;
  worst.omega2 = std::numeric_limits<double>::infinity();
  const double limit = -kRuleTolerableRate * kRuleTolerableRate;
  for (const Branch& b : dispersionBranches(d, true)) {
    const std::vector<double> ks = kGrid(b, kRuleNk);
    std::vector<double> w(ks.size(), std::numeric_limits<double>::infinity());
    bool found = false;
#pragma omp parallel for schedule(dynamic, 1)
    for (int j = static_cast<int>(ks.size()) - 1; j >= 0; --j) {
      bool skip;
#pragma omp atomic read
      skip = found;
      if (skip && stopEarly) continue;
      w[j] = omega2Of(rel, b, ks[j], true);  // closed form where it exists (agrees to 1e-6, tested)
      if (w[j] < limit) {
#pragma omp atomic write
        found = true;
      }
    }
    for (std::size_t j = 0; j < ks.size(); ++j)
      if (w[j] < worst.omega2) worst.omega2 = w[j], worst.k = ks[j], worst.branch = b.name;
    if (worst.omega2 < -kUnstableOmega2) worst.stable = false;
    if (found) worst.acceptable = false;
    if (found && stopEarly) return worst;
  }
  return worst;
}

Probe probe(int d, InterpolationChoice interp, int sign, double eta, double kappa) {
  return probe(d, Method::GodunovSPH, interp, sign, eta, kappa, true);
}

AutoRuleResult computeRule(int d, double eta, double kappa) {
  AutoRuleResult r;
  const SignRule paper = paperSignRule(d);
  for (int sign : {1, -1}) {
    std::string tried;
    int chosen = -1;
    std::vector<Probe> probes;
    const InterpolationChoice order[] = {InterpolationChoice::Linear, InterpolationChoice::Cubic,
                                         InterpolationChoice::Quintic};
    const Interpolation pure[] = {Interpolation::Linear, Interpolation::Cubic, Interpolation::Quintic};
    for (int q = 0; q < 3; ++q) {
      probes.push_back(probe(d, order[q], sign, eta, kappa));
      const Probe& p = probes.back();
      if (p.acceptable && chosen < 0) chosen = q;
      if (p.acceptable && p.stable) {
        chosen = q;  // stable on every branch beats an earlier, merely tolerable choice
        break;
      }
      char b[200];
      std::snprintf(b, sizeof b, "%s%s: omega^2 = %.3g (Cs/dx)^2 at k = %.3f/dx on %s", tried.empty() ? "" : "; ",
                    std::string(toString(order[q])).c_str(), p.omega2, p.k, p.branch.c_str());
      tried += b;
    }
    const bool ok = chosen >= 0;
    const Interpolation pick = ok ? pure[chosen] : (sign > 0 ? paper.positive : paper.nonPositive);
    const double rate = ok ? std::sqrt(std::max(0.0, -probes[chosen].omega2)) : 0.0;
    if (sign > 0) {
      r.rule.positive = pick;
      r.positiveStable = ok;
      r.positiveMinOmega2 = ok ? probes[chosen].omega2 : 0;
      r.positiveRate = rate;
    } else {
      r.rule.nonPositive = pick;
      r.nonPositiveStable = ok;
      r.nonPositiveMinOmega2 = ok ? probes[chosen].omega2 : 0;
      r.nonPositiveRate = rate;
    }
    if (!ok) {
      char b[200];
      std::snprintf(b, sizeof b, "no interpolation of Godunov SPH is linearly stable for %s pressure in %d-D at h/dx = %g, kappa = %g (",
                    sign > 0 ? "positive" : "negative", d, eta, kappa);
      r.explanation += (r.explanation.empty() ? "" : "; ") + std::string(b) + tried +
                       "; tolerated: growth below " + fmt(kRuleTolerableRate) + " Cs/dx on every branch)";
    }
  }
  return r;
}

}  // namespace

AutoRuleResult stableSignRule(int dimension, double eta, double kappa) {
  if (dimension < 1 || dimension > 3) throw InvalidArgument("dimension", "must be 1, 2 or 3");
  checkRange("eta", eta, DispersionLimits::etaMin, DispersionLimits::etaMax);
  checkRange("kappa", kappa, DispersionLimits::kappaMin, DispersionLimits::kappaMax);
  // Memo of a pure function of its key (not case state): every job with the same
  // (dimension, h/dx, kappa) gets the same rule, computed once per process.
  static std::mutex mutex;
  static std::map<std::tuple<int, double, double>, AutoRuleResult> cache;
  const auto key = std::make_tuple(dimension, eta, kappa);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  AutoRuleResult r = computeRule(dimension, eta, kappa);
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(r)).first->second;
}

SignStability signStability(int dimension, Method method, InterpolationChoice interpolation, int sign, double eta,
                            double kappa) {
  if (dimension < 1 || dimension > 3) throw InvalidArgument("dimension", "must be 1, 2 or 3");
  if (interpolation == InterpolationChoice::Auto) throw InvalidArgument("interpolation", "a fixed interpolation");
  checkRange("eta", eta, DispersionLimits::etaMin, DispersionLimits::etaMax);
  checkRange("kappa", kappa, DispersionLimits::kappaMin, DispersionLimits::kappaMax);
  if (method != Method::GodunovSPH) interpolation = InterpolationChoice::Linear;  // not read by the others
  // Memo of a pure function of its key, as stableSignRule's.
  static std::mutex mutex;
  static std::map<std::tuple<int, int, int, int, double, double>, SignStability> cache;
  const auto key = std::make_tuple(dimension, static_cast<int>(method), static_cast<int>(interpolation), sign > 0 ? 1 : -1,
                                   eta, kappa);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  const Probe p = probe(dimension, method, interpolation, sign > 0 ? 1 : -1, eta, kappa, false);
  SignStability r;
  r.stable = p.stable;
  r.tolerable = p.acceptable;
  r.minOmega2 = p.omega2;
  r.growthRate = std::sqrt(std::max(0.0, -p.omega2));
  r.kAtMin = p.k;
  r.branch = p.branch;
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(r)).first->second;
}

}  // namespace gsph
