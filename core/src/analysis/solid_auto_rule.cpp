// `auto` and the verdict of elastic-solid jobs from the solid stability table (see
// analysis/solid_auto_rule.hpp; docs/solid_stability.md, "auto for solids").
#include "gsph/analysis/solid_auto_rule.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <tuple>

#include "gsph/analysis/dispersion.hpp"
#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {

InterpolationChoice choiceOf(Interpolation i) {
  if (i == Interpolation::Cubic) return InterpolationChoice::Cubic;
  if (i == Interpolation::Quintic) return InterpolationChoice::Quintic;
  return InterpolationChoice::Linear;
}

SolidTableOptions rowOptions(const SolidSchemeKey& key) {
  SolidTableOptions o;
  o.eta = key.eta;
  o.kappa = key.kappa;
  o.nk = key.dimension == 3 ? solidRuleNk3d(key.eta, key.kappa) : kSolidRuleNk;
  o.dimensions = {key.dimension};
  o.shearDamping = key.shearDamping;
  o.interfacePressure = key.interfacePressure;
  o.reconstruction = key.reconstruction;
  return o;  // directions: the axis and the diagonals; P0 in [-0.9, 0.9] by 0.01
}

// Memo of a pure function of its key (not case state): a row of the solid table, computed once
// per process. `computed` counts the rows this call computed.
const SolidTableRow& cachedRow(const SolidSchemeKey& key, Interpolation interp, GradientCorrection g, int& computed) {
  using Key = std::tuple<int, double, double, double, double, int, int, int, int>;
  static std::mutex mutex;
  static std::map<Key, SolidTableRow> cache;
  const Key k{key.dimension,
              key.eta,
              key.kappa,
              std::round(key.mu * 1e9) / 1e9,
              key.shearDamping,
              static_cast<int>(key.interfacePressure),
              static_cast<int>(key.reconstruction),
              static_cast<int>(interp),
              static_cast<int>(g)};
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(k); it != cache.end()) return it->second;
  }
  // The row's Bloch columns run on this thread's OpenMP team, each column's passes on one thread
  // (solid_dispersion.cpp): coarse tasks that do not wait on each other under load, and results
  // that do not depend on the thread count.
  SolidTableRow row = computeSolidTableRow(rowOptions(key), key.dimension, choiceOf(interp), g, std::get<3>(k));
  ++computed;
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(k, std::move(row)).first->second;  // std::map: references stay valid
}

// The largest growth of a row over one side of the range, on the row's P0 grid widened outwards
// to the next grid point (P0 step 0.01).
// The row is computed only for a side the range meets.
SolidSideJudgement judgeSide(const SolidSchemeKey& key, GradientCorrection g, Interpolation interp, bool positiveSide,
                             const SolidPressureRange& r, int& computed) {
  SolidSideJudgement j;
  j.interpolation = interp;
  j.met = positiveSide ? r.high > 0 : r.low <= 0;
  if (!j.met) return j;
  const SolidTableRow& row = cachedRow(key, interp, g, computed);
  const double lo = positiveSide ? std::max(r.low, 0.0) : r.low, hi = positiveSide ? r.high : std::min(r.high, 0.0);
  const double qlo = std::floor(lo / 0.01 + 1e-9) * 0.01, qhi = std::ceil(hi / 0.01 - 1e-9) * 0.01;
  j.growth = -1e300;
  for (std::size_t q = 0; q < row.p0.size(); ++q) {
    const double p = row.p0[q];
    if ((p > 1e-12) != positiveSide || p < qlo - 1e-9 || p > qhi + 1e-9) continue;
    if (row.growth[q] > j.growth) j.growth = row.growth[q], j.where = row.where[q];
  }
  j.growth = std::max(j.growth, 0.0);
  j.stable = j.growth <= kSolidUnstableRate;
  j.tolerated = !j.stable && j.growth < kWeakGrowthRate;
  return j;
}

// The first stable interpolation at one sign (the preferred one first), else the least unstable.
SolidSideJudgement pickSide(const SolidSchemeKey& key, GradientCorrection g, Interpolation preferred, bool positiveSide,
                            const SolidPressureRange& r, int& computed) {
  std::vector<Interpolation> order{preferred};
  for (Interpolation i : {Interpolation::Linear, Interpolation::Cubic, Interpolation::Quintic})
    if (i != preferred) order.push_back(i);
  SolidSideJudgement best;
  bool have = false;
  for (Interpolation i : order) {
    const SolidSideJudgement j = judgeSide(key, g, i, positiveSide, r, computed);
    if (!j.met || j.stable) return j;
    if (!have || j.growth < best.growth) best = j, have = true;
  }
  return best;
}

bool allStable(const SolidRuleResult& r) {
  return (!r.positive.met || r.positive.stable) && (!r.nonPositive.met || r.nonPositive.stable);
}

std::string gName(GradientCorrection g) { return std::to_string(static_cast<int>(g)); }

}  // namespace

int solidRuleNk3d(double eta, double kappa) {
  DispersionSpec d;
  d.dimension = 3;
  d.method = Method::GodunovSPH;
  d.eta = eta;
  d.kappa = kappa;
  const int nMin = static_cast<int>(std::ceil(2.0 * DispersionRelation(d).cutoff() + 1e-9));
  return (nMin + 1) / 2;  // k = pi j / nk per axis: the slab of 2 nk >= nMin cells
}

bool SolidRuleResult::acceptable() const {
  if (!covered) return true;
  for (const SolidSideJudgement* s : {&positive, &nonPositive})
    if (s->met && !s->stable && !s->tolerated) return false;
  return true;
}

std::string SolidRuleResult::explanation() const {
  if (!covered) return note;
  std::string out = note;
  for (const SolidSideJudgement* s : {&positive, &nonPositive}) {
    if (!s->met) continue;
    out += std::string("; ") + (s == &positive ? "P > 0: " : "P <= 0: ") + std::string(toString(s->interpolation)) +
           (s->stable ? " stable" : (s->tolerated ? " weakly unstable" : " unstable"));
    if (!s->stable) out += ", growth rate " + formatNumber("%.3g", s->growth) + " Cs/dx on " + s->where;
  }
  return out;
}

std::string solidRuleCoverage(const SolidSchemeKey& key, const SolidPressureRange& range) {
  if (key.eta < DispersionLimits::etaMin || key.eta > DispersionLimits::etaMax ||
      key.kappa < DispersionLimits::kappaMin || key.kappa > DispersionLimits::kappaMax)
    return "the solid analysis covers h/dx in [" + formatNumber("%g", DispersionLimits::etaMin) + ", " +
           formatNumber("%g", DispersionLimits::etaMax) + "] and kappa in [" + formatNumber("%g", DispersionLimits::kappaMin) + ", " +
           formatNumber("%g", DispersionLimits::kappaMax) + "]; this job has h/dx = " + formatNumber("%g", key.eta) +
           ", kappa = " + formatNumber("%g", key.kappa);
  if (!(key.mu >= SolidDispersionLimits::muMin && key.mu <= SolidDispersionLimits::muMax))
    return "mu / K = " + formatNumber("%g", key.mu) + " is outside the solid analysis' [0, 10]";
  if (!(range.low >= -0.9 - 1e-9 && range.high <= 0.9 + 1e-9))
    return "the pressure range [" + formatNumber("%.3g", range.low) + ", " + formatNumber("%.3g", range.high) +
           "] rho Cs^2 reaches beyond the solid table's |P| <= 0.9 rho Cs^2";
  return "";
}

SolidRuleResult judgeSolidRule(const SolidSchemeKey& key, GradientCorrection correction, const SignRule& rule,
                               const SolidPressureRange& range) {
  const auto t0 = std::chrono::steady_clock::now();
  SolidRuleResult r;
  r.correction = correction;
  r.rule = rule;
  if (const std::string why = solidRuleCoverage(key, range); !why.empty()) {
    r.covered = false;
    r.note = why;
    return r;
  }
  r.positive = judgeSide(key, correction, rule.positive, true, range, r.rowsComputed);
  r.nonPositive = judgeSide(key, correction, rule.nonPositive, false, range, r.rowsComputed);
  r.note = "elastic solid judged by the solid table (" + std::to_string(key.dimension) +
           "-D, gradient_correction " + gName(correction) + ", mu/K " + formatNumber("%.3g", key.mu) + ", alpha_s " +
           formatNumber("%g", key.shearDamping) + ", P* " + std::string(toString(key.interfacePressure)) +
           (key.reconstruction != Reconstruction::First ? ", " + std::string(toString(key.reconstruction)) + "-order states"
                                                        : std::string()) +
           ") over P / (rho Cs^2) in [" + formatNumber("%.3g", range.low) + ", " + formatNumber("%.3g", range.high) + "] (" +
           (range.declared ? "declared pressure_range" : "initial pressures +- c_L max|v| / Cs^2 = " +
                                                              formatNumber("%.3g", range.amplitude)) +
           ")";
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

SolidRuleResult solidAutoRule(const SolidSchemeKey& key, GradientCorrection jobCorrection,
                              const SolidPressureRange& range, const SignRule& fluidRule, bool plainAllowed,
                              bool orderFixed) {
  const auto t0 = std::chrono::steady_clock::now();
  if (const std::string why = solidRuleCoverage(key, range); !why.empty()) {
    SolidRuleResult r = judgeSolidRule(key, jobCorrection, fluidRule, range);
    return r;
  }
  std::vector<GradientCorrection> orders{jobCorrection};
  if (!orderFixed)
    for (GradientCorrection g : {GradientCorrection::Linear, GradientCorrection::SignAware, GradientCorrection::Quadratic,
                               GradientCorrection::Bilinear, GradientCorrection::Plain})
      if (g != jobCorrection && (g != GradientCorrection::Plain || plainAllowed)) orders.push_back(g);
  int computed = 0;
  SolidRuleResult first;
  for (std::size_t n = 0; n < orders.size(); ++n) {
    const GradientCorrection g = orders[n];
    SignRule rule;
    rule.positive = pickSide(key, g, fluidRule.positive, true, range, computed).interpolation;
    rule.nonPositive = pickSide(key, g, fluidRule.nonPositive, false, range, computed).interpolation;
    SolidRuleResult r = judgeSolidRule(key, g, rule, range);
    r.correctionChanged = g != jobCorrection;
    if (r.correctionChanged)
      r.note += "; auto changed gradient_correction from " + gName(jobCorrection) + " (no interpolation stable there)";
    if (n == 0) first = r;
    if (allStable(r)) {
      r.rowsComputed = computed;
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }
  }
  // None stable anywhere: the job's order, and at a sign with no stable interpolation the fluid
  // rule's choice (what runs under allow_unstable, as the fluid auto keeps the paper's choice).
  SignRule keep = first.rule;
  if (first.positive.met && !first.positive.stable) keep.positive = fluidRule.positive;
  if (first.nonPositive.met && !first.nonPositive.stable) keep.nonPositive = fluidRule.nonPositive;
  SolidRuleResult out = judgeSolidRule(key, jobCorrection, keep, range);
  std::string tried;
  for (GradientCorrection g : orders) tried += (tried.empty() ? "" : ", ") + gName(g);
  out.note += "; auto found no interpolation stable over the range at gradient_correction " + tried;
  out.rowsComputed = computed;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gsph
