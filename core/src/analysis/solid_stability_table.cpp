// The solid stability table (see analysis/solid_stability_table.hpp; docs/stability.md, "Solids").
#include "gsph/analysis/solid_stability_table.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "gsph/errors.hpp"
#include "gsph/format_number.hpp"

namespace gsph {

namespace {

std::string directionName(const std::array<int, 3>& d, int dim) {
  std::string s = "[";
  for (int a = 0; a < dim; ++a) s += std::to_string(d[a]);
  return s + "]";
}

// The contiguous range of stable P0 from 0 outwards on one side (-1 if P0 = 0 itself grows).
double stableRange(const std::vector<double>& p0, const std::vector<double>& growth, int sign, double threshold) {
  double range = -1;
  const std::size_t zero = p0.size() / 2;  // the grid is symmetric about 0
  for (std::size_t s = 0; s <= zero; ++s) {
    const std::size_t i = sign > 0 ? zero + s : zero - s;
    if (growth[i] > threshold) break;
    range = std::abs(p0[i]);
  }
  return range;
}

int dimension3(const SolidTableOptions& o) {
  for (int d : o.dimensions)
    if (d == 3) return 3;
  return 0;
}

}  // namespace

std::vector<std::array<int, 3>> solidTableDirections(int dimension, bool diagonals) {
  if (dimension == 1) return {{1, 0, 0}};
  if (dimension == 2) return diagonals ? std::vector<std::array<int, 3>>{{1, 0, 0}, {1, 1, 0}} : std::vector<std::array<int, 3>>{{1, 0, 0}};
  if (dimension == 3)
    return diagonals ? std::vector<std::array<int, 3>>{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}} : std::vector<std::array<int, 3>>{{1, 0, 0}};
  throw InvalidArgument("dimension", "must be 1, 2 or 3, got " + std::to_string(dimension));
}

SolidTableRow computeSolidTableRow(const SolidTableOptions& o, int dimension, InterpolationChoice interpolation,
                                   GradientCorrection correction, double mu) {
  if (interpolation == InterpolationChoice::Auto)
    throw InvalidArgument("interpolation", "the solid table has rows for linear, cubic and quintic; auto combines two of them");
  if (!(o.p0Step > 0) || !(o.p0Max > 0) || o.p0Max > SolidDispersionLimits::p0Max)
    throw InvalidArgument("p0_max", "must be in (0, " + std::to_string(SolidDispersionLimits::p0Max) + "] with p0_step > 0");
  if (o.nk < 1 || o.nk > 64) throw InvalidArgument("nk", "must be in [1, 64]");
  const auto t0 = std::chrono::steady_clock::now();
  SolidTableRow row;
  row.dimension = dimension;
  row.interpolation = std::string(toString(interpolation));
  row.correction = static_cast<int>(correction);
  row.mu = mu;
  row.shearDamping = (isCorrected(correction) && mu > 0) ? o.shearDamping : 0.0;
  const int steps = static_cast<int>(std::round(o.p0Max / o.p0Step));
  for (int s = -steps; s <= steps; ++s) row.p0.push_back(s * o.p0Step);
  row.growth.assign(row.p0.size(), -1e300);
  row.growthLongitudinal.assign(row.p0.size(), 0.0);
  row.where.assign(row.p0.size(), "");
  SolidDispersionSpec spec;
  spec.dimension = dimension;
  spec.interpolation = interpolation;
  spec.interfacePressure = o.interfacePressure;
  spec.reconstruction = o.reconstruction;
  spec.gradientCorrection = correction;
  spec.shearDamping = row.shearDamping;
  spec.mu = mu;
  spec.eta = o.eta;
  spec.kappa = o.kappa;
  spec.p0 = -0.5;
  const SolidDispersion minus(spec);
  spec.p0 = 0.5;
  const SolidDispersion plus(spec);
  // Every (direction, k) of the row, and J at P0 = -1/2 and +1/2 for all of them from one impulse
  // response each (solid_dispersion.cpp).
  struct Wave {
    std::string direction;
    double kn;
    std::array<double, 3> k;
  };
  std::vector<Wave> waves;
  for (const std::array<int, 3>& dir : solidTableDirections(dimension, o.diagonals)) {
    int nz = 0;
    for (int c : dir) nz += c != 0;
    if (nz > o.maxNonZero) continue;
    const double zone = std::numbers::pi * std::sqrt(static_cast<double>(nz));
    for (int j = 1; j <= o.nk; ++j) waves.push_back({directionName(dir, dimension), zone * j / o.nk, waveVector(dir, zone * j / o.nk)});
  }
  std::vector<std::array<double, 3>> ks;
  for (const Wave& w : waves) ks.push_back(w.k);
  const std::vector<Eigen::MatrixXcd> Jminus = minus.blochMatrices(ks), Jplus = plus.blochMatrices(ks);
  row.blochMatrices = 2 * static_cast<int>(ks.size());
  double best = -1e300;
  for (std::size_t w = 0; w < waves.size(); ++w) {
    const Eigen::MatrixXcd& Jm = Jminus[w];
    const Eigen::MatrixXcd& Jp = Jplus[w];
    const double kn = waves[w].kn;
    for (std::size_t q = 0; q < row.p0.size(); ++q) {
      // J affine in P0 (header): J(P0) = J(-1/2) + (P0 + 1/2) (J(1/2) - J(-1/2)).
      const Eigen::MatrixXcd J = Jm + (row.p0[q] + 0.5) * (Jp - Jm);
      const std::vector<SolidMode> modes = solidModes(J, ks[w], dimension);
      const SolidMode& top = modes.front();
      for (const SolidMode& m : modes)
        if (m.kind == "L") row.growthLongitudinal[q] = std::max(row.growthLongitudinal[q], m.growth);
      if (top.growth > row.growth[q]) {
        row.growth[q] = top.growth;
        row.where[q] = waves[w].direction + " k=" + formatNumber("%.3f", kn) + " " + top.kind;
      }
      if (std::abs(row.p0[q] + 0.5) < 1e-12 && top.growth > best) {
        best = top.growth;
        row.omega2AtMinusHalf = top.omega2;
        row.kAtMinusHalf = kn;
        row.kindAtMinusHalf = waves[w].direction + " " + top.kind;
      }
    }
  }
  for (std::size_t q = 0; q < row.p0.size(); ++q) {
    if (std::abs(row.p0[q] + 0.5) < 1e-12) row.growthAtMinusHalf = row.growth[q];
    if (std::abs(row.p0[q] - 0.5) < 1e-12) row.growthAtPlusHalf = row.growth[q];
  }
  row.stableNegative = stableRange(row.p0, row.growth, -1, kSolidUnstableRate);
  row.stablePositive = stableRange(row.p0, row.growth, 1, kSolidUnstableRate);
  row.longitudinalNegative = stableRange(row.p0, row.growthLongitudinal, -1, kSolidUnstableRate);
  row.longitudinalPositive = stableRange(row.p0, row.growthLongitudinal, 1, kSolidUnstableRate);
  row.weakNegative = stableRange(row.p0, row.growth, -1, kWeakGrowthRate);
  row.weakPositive = stableRange(row.p0, row.growth, 1, kWeakGrowthRate);
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

SolidStabilityTable computeSolidStabilityTable(const SolidTableOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  SolidStabilityTable t;
  t.options = o;
  for (int d : o.dimensions)
    for (double mu : o.mus)
      for (GradientCorrection g : o.corrections)
        for (InterpolationChoice i : o.interpolations) t.rows.push_back(computeSolidTableRow(o, d, i, g, mu));
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.cpuSeconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return t;
}

std::string solidStabilityTableText(const SolidStabilityTable& t) {
  std::ostringstream s;
  const SolidTableOptions& o = t.options;
  s << "Solid stability table: h/dx = " << o.eta << ", kappa = " << o.kappa << ", " << o.nk << " k per direction ("
    << (!o.diagonals ? "axis only" : o.maxNonZero < dimension3(o) ? "[100] and [110]" : "axis and diagonals") << "), P* = " << toString(o.interfacePressure)
    << ", continuity density. Stable |P0| from 0 to: all modes with growth <= " << kSolidUnstableRate
    << " / longitudinal modes only / all modes with growth < " << kWeakGrowthRate << " Cs/dx (-: not at P0 = 0)\n";
  s << "| dim | interpolation | G | mu/K | alpha_s | P0 < 0: all / L / weak | P0 > 0: all / L / weak "
       "| growth at P0 = -0.5 (where) | omega^2 there | growth at P0 = +0.5 (where) | wall s |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto range = [](double r) { return r < 0 ? std::string("-") : formatNumber("%.2f", r); };
  for (const SolidTableRow& r : t.rows) {
    const std::size_t im = r.p0.size() / 2 - static_cast<std::size_t>(std::round(0.5 / o.p0Step));
    const std::size_t ip = r.p0.size() / 2 + static_cast<std::size_t>(std::round(0.5 / o.p0Step));
    s << "| " << r.dimension << " | " << r.interpolation << " | " << r.correction << " | " << formatNumber("%.3f", r.mu) << " | "
      << r.shearDamping << " | " << range(r.stableNegative) << " / " << range(r.longitudinalNegative) << " / "
      << range(r.weakNegative) << " | " << range(r.stablePositive) << " / " << range(r.longitudinalPositive) << " / "
      << range(r.weakPositive) << " | " << formatNumber("%.4f", r.growthAtMinusHalf) << " (" << r.where[im] << ") | "
      << formatNumber("%.4f", r.omega2AtMinusHalf) << " | " << formatNumber("%.4f", r.growthAtPlusHalf) << " (" << r.where[ip] << ") | "
      << formatNumber("%.1f", r.seconds) << " |\n";
  }
  // The rule `auto` resolves to at job start today (the fluid table's, stableSignRule), read off the rows.
  s << "\nauto as resolved from the fluid table (P > 0 / P <= 0): stable |P0| from 0 to (all / L / weak)\n";
  for (const SolidTableRow& r : t.rows) {
    const SignRule rule = stableSignRule(r.dimension, o.eta, o.kappa).rule;
    if (r.interpolation != toString(rule.nonPositive)) continue;
    for (const SolidTableRow& q : t.rows) {
      if (q.dimension != r.dimension || q.correction != r.correction || q.mu != r.mu || q.interpolation != toString(rule.positive))
        continue;
      s << "| " << r.dimension << "-D | " << q.interpolation << " / " << r.interpolation << " | G " << r.correction
        << " | mu/K " << formatNumber("%.3f", r.mu) << " | P0 < 0: " << range(r.stableNegative) << " / " << range(r.longitudinalNegative)
        << " / " << range(r.weakNegative) << " | P0 > 0: " << range(q.stablePositive) << " / " << range(q.longitudinalPositive)
        << " / " << range(q.weakPositive) << " |\n";
    }
  }
  s << "total " << formatNumber("%.1f", t.seconds) << " s wall, " << formatNumber("%.1f", t.cpuSeconds) << " s CPU\n";
  return s.str();
}

std::string solidStabilityTableCsv(const SolidStabilityTable& t) {
  std::ostringstream s;
  s << "dimension,interpolation,correction,mu,shear_damping,pstar,p0,growth,growth_longitudinal,where\n";
  for (const SolidTableRow& r : t.rows)
    for (std::size_t q = 0; q < r.p0.size(); ++q)
      s << r.dimension << "," << r.interpolation << "," << r.correction << "," << formatNumber("%.6g", r.mu) << ","
        << r.shearDamping << "," << toString(t.options.interfacePressure) << "," << formatNumber("%.4f", r.p0[q]) << ","
        << formatNumber("%.6g", r.growth[q]) << "," << formatNumber("%.6g", r.growthLongitudinal[q]) << "," << r.where[q] << "\n";
  return s.str();
}

}  // namespace gsph
