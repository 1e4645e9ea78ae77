// The verdict of a run (see analysis/run_verdict.hpp): rows of the stability table (§6) for the
// interpolation the run's pairs use at each sign.
#include "gsph/analysis/run_verdict.hpp"

#include <cmath>
#include <cstdio>

#include "gsph/analysis/stability_table.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "gsph/setup/solid_scheme.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {
template <int D>
PressureSigns signsOf(const SimulationSetup<D>& setup) {
  if (setup.particles.isSolid()) return {true, true};
  const Simulation<D> sim(setup);  // the density pass gives P_i = Cs^2 (rho_i - rho0) (§3)
  PressureSigns s;
  for (double P : sim.particles().P) {
    s.positive = s.positive || P > 0;
    s.nonPositive = s.nonPositive || !(P > 0);
  }
  return s;
}

InterpolationChoice choiceOf(Interpolation i) {
  switch (i) {
    case Interpolation::Linear:
      return InterpolationChoice::Linear;
    case Interpolation::Cubic:
      return InterpolationChoice::Cubic;
    case Interpolation::Quintic:
      return InterpolationChoice::Quintic;
  }
  return InterpolationChoice::Linear;
}

}  // namespace

PressureSigns initialPressureSigns(const AnySetup& setup) {
  return std::visit([](const auto& s) { return signsOf(s); }, setup);
}

RunVerdict runVerdict(const AnySetup& setup, InterpolationChoice choice, const PressureSigns& met) {
  return std::visit(
      [&](const auto& s) {
        RunVerdict v;
        v.dimension = dimensionOf(setup);
        v.eta = std::round(s.kernel.h / s.dx * 1e9) / 1e9;  // as the auto rule rounds it (setup.cpp)
        v.kappa = s.kernel.kappa;
        const SchemeInfo& info = schemeInfo(s.scheme.method);
        v.field = info.interpolated ? "scheme.interpolation" : "scheme.method";
        const Interpolation used[2] = {s.scheme.interpolation.positive, s.scheme.interpolation.nonPositive};
        for (int k = 0; k < 2; ++k) {
          SignVerdict sv;
          sv.sign = k == 0 ? 1 : -1;
          sv.met = k == 0 ? met.positive : met.nonPositive;
          sv.interpolation = info.interpolated ? std::string(toString(used[k])) : "-";
          sv.chosenByAuto = info.interpolated && choice == InterpolationChoice::Auto;
          v.signs.push_back(sv);
        }
        if (v.eta < DispersionLimits::etaMin || v.eta > DispersionLimits::etaMax ||
            v.kappa < DispersionLimits::kappaMin || v.kappa > DispersionLimits::kappaMax) {
          v.covered = false;
          v.note = "the stability analysis covers h/dx in [" + formatNumber("%g", DispersionLimits::etaMin) + ", " +
                   formatNumber("%g", DispersionLimits::etaMax) + "] and kappa in [" + formatNumber("%g", DispersionLimits::kappaMin) +
                   ", " + formatNumber("%g", DispersionLimits::kappaMax) + "]; this run has h/dx = " + formatNumber("%g", v.eta) +
                   ", kappa = " + formatNumber("%g", v.kappa);
          return v;
        }
        const double timeUnit = s.dx / s.eos.Cs;  // Delta x / Cs
        for (int k = 0; k < 2; ++k) {
          SignVerdict& sv = v.signs[static_cast<std::size_t>(k)];
          const SignStability r =
              signStability(v.dimension, s.scheme.method, choiceOf(used[k]), sv.sign, v.eta, v.kappa);
          sv.stable = r.stable;
          sv.tolerated = !r.stable && r.tolerable;
          sv.growthRate = r.stable ? 0.0 : r.growthRate;
          sv.eFoldingTime = r.stable || !(r.growthRate > 0) ? 0.0 : timeUnit / r.growthRate;
          sv.branch = r.branch;
          sv.kAtMin = r.kAtMin;
        }
        if (isJudgedSolid(s)) {
          // The solid table over the job's pressure range (setup/solid_scheme.hpp) replaces the fluid rows.
          const SolidRuleResult j = solidJudgementOf(setup);
          if (j.covered) {
            const SolidSideJudgement* side[2] = {&j.positive, &j.nonPositive};
            for (int k = 0; k < 2; ++k) {
              SignVerdict& sv = v.signs[static_cast<std::size_t>(k)];
              const SolidSideJudgement& js = *side[k];
              sv.met = js.met;
              sv.stable = js.stable;
              sv.tolerated = js.tolerated;
              sv.growthRate = js.stable ? 0.0 : js.growth;
              sv.eFoldingTime = js.stable || !(js.growth > 0) ? 0.0 : timeUnit / js.growth;
              sv.branch = js.stable ? "" : js.where;
              sv.kAtMin = 0;
            }
            v.note = j.note;
            return v;
          }
        }
        if (s.particles.isSolid())
          v.note =
              "an elastic solid: the analysis judges the pressure term on a fluid lattice; the shear stress "
              "(which stiffens the lattice) is not in it";
        return v;
      },
      setup);
}

bool RunVerdict::warns() const {
  if (!covered) return true;
  for (const SignVerdict& s : signs)
    if (s.met && !s.stable && !s.tolerated) return true;
  return false;
}

std::string RunVerdict::warning() const {
  if (!warns()) return "";
  if (!covered) return "not judged: " + note;
  std::string out;
  for (const SignVerdict& s : signs) {
    if (!s.met || s.stable || s.tolerated) continue;
    char b[320];
    std::snprintf(b, sizeof b,
                  "%s%s is predicted unstable for %s pressure in %d-D (h/dx = %g, kappa = %g): growth rate %.3g Cs/dx "
                  "on %s, e-folding time %.3g",
                  out.empty() ? "" : "; ", s.interpolation == "-" ? "the method" : s.interpolation.c_str(),
                  s.sign > 0 ? "positive" : "negative", dimension, eta, kappa, s.growthRate, s.branch.c_str(),
                  s.eFoldingTime);
    out += b;
  }
  return out;
}

}  // namespace gsph

namespace gsph {

std::string RunVerdict::summary() const {
  if (!covered) return "not judged (" + note + ")";
  std::string out;
  for (const SignVerdict& s : signs) {
    out += std::string(out.empty() ? "" : "; ") + (s.sign > 0 ? "P* > 0: " : "P* <= 0: ") +
           (s.interpolation == "-" ? "the method" : s.interpolation) + (s.chosenByAuto ? " (auto)" : "") + " " +
           (s.stable ? "stable" : s.tolerated ? "weakly unstable" : "UNSTABLE");
    if (!s.stable) out += ", growth rate " + formatNumber("%.3g", s.growthRate) + " Cs/dx on " + s.branch;
    if (!s.met) out += " (not met)";
  }
  return note.empty() ? out : out + " -- " + note;
}

}  // namespace gsph
