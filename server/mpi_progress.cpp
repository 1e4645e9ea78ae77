// The worker's event lines (see mpi_progress.hpp).
#include "mpi_progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <map>
#include <sstream>

namespace gsph::server {

namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string stepAndTime(std::int64_t index, std::int64_t step, double t) {
  return "index=" + std::to_string(index) + " step=" + std::to_string(step) + " t=" + number(t);
}

// key=value fields after the line's tag; false if a field has no '='.
bool fields(std::istringstream& in, std::map<std::string, std::string>& out) {
  std::string kv;
  while (in >> kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) return false;
    out[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return true;
}

}  // namespace

std::string progressLine(const ProgressInfo& p) {
  const Diagnostics& d = p.diagnostics;
  return "gsph-progress step=" + std::to_string(p.step) + " t=" + number(p.t) + " dt=" + number(p.dt) +
         " t_end=" + number(p.tEnd) + " wall=" + number(p.wallTime) + " mass=" + number(d.totalMass) +
         " px=" + number(d.momentum[0]) + " py=" + number(d.momentum[1]) + " pz=" + number(d.momentum[2]) +
         " ke=" + number(d.kineticEnergy) + " amax=" + number(d.maxAcceleration) + " rho_min=" + number(d.minDensity) +
         " rho_max=" + number(d.maxDensity) + " min_pair=" + number(d.minPairDistanceOverDx) +
         " pairs=" + std::to_string(d.pairEvaluations);
}

std::string snapshotLine(std::int64_t index, std::int64_t step, double t) {
  return "gsph-snapshot " + stepAndTime(index, step, t);
}

std::string checkpointLine(std::int64_t index, std::int64_t step, double t) {
  return "gsph-checkpoint " + stepAndTime(index, step, t);
}

std::string ranksLine(const std::vector<long long>& pids) {
  std::string s = "gsph-ranks pids=";
  for (std::size_t i = 0; i < pids.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(pids[i]);
  }
  return s;
}

std::string healthLine(const HealthSample& h) {
  return "gsph-health step=" + std::to_string(h.step) + " t=" + number(h.t) + " noise=" + number(h.densityNoise) +
         " noise0=" + number(h.initialDensityNoise) + " growth=" + number(h.noiseGrowth) +
         " bonds=" + (h.hasBonds ? "1" : "0") + " stretch=" + number(h.maxBondStretch) +
         " min_pair=" + number(h.minPairDistanceOverDx) + " p_min=" + number(h.minPressure) +
         " neg_vol=" + std::to_string(h.negativeVolumePairs) + " order_drops=" + std::to_string(h.gradientOrderDrops);
}

std::optional<WorkerEvent> parseWorkerLine(const std::string& line) {
  std::istringstream in(line);
  std::string tag;
  if (!(in >> tag) || tag.rfind("gsph-", 0) != 0) return std::nullopt;
  std::map<std::string, std::string> f;
  if (!fields(in, f)) return std::nullopt;
  WorkerEvent e;
  try {
    auto real = [&](const char* k) {  // strtod: std::stod refuses subnormal values (ERANGE)
      const std::string& v = f.at(k);
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || end != v.c_str() + v.size()) throw std::invalid_argument(k);
      return x;
    };
    auto integer = [&](const char* k) { return static_cast<std::int64_t>(std::stoll(f.at(k))); };
    if (tag == "gsph-ranks") {
      e.kind = WorkerEvent::Kind::Ranks;
      std::istringstream list(f.at("pids"));
      for (std::string pid; std::getline(list, pid, ',');) e.pids.push_back(std::stoll(pid));
      return e;
    }
    e.progress.step = integer("step");
    e.progress.t = real("t");
    if (tag == "gsph-snapshot" || tag == "gsph-checkpoint") {
      e.kind = tag == "gsph-snapshot" ? WorkerEvent::Kind::Snapshot : WorkerEvent::Kind::Checkpoint;
      e.index = integer("index");
      return e;
    }
    auto count = [&](const char* k) { return static_cast<std::uint64_t>(std::stoull(f.at(k))); };
    if (tag == "gsph-health") {
      e.kind = WorkerEvent::Kind::Health;
      HealthSample& h = e.health;
      h.step = e.progress.step;
      h.t = e.progress.t;
      h.densityNoise = real("noise");
      h.initialDensityNoise = real("noise0");
      h.noiseGrowth = real("growth");
      h.hasBonds = integer("bonds") != 0;
      h.maxBondStretch = real("stretch");
      h.minPairDistanceOverDx = real("min_pair");
      h.minPressure = real("p_min");
      h.negativeVolumePairs = count("neg_vol");
      h.gradientOrderDrops = count("order_drops");
      return e;
    }
    if (tag != "gsph-progress") return std::nullopt;
    ProgressInfo& p = e.progress;
    p.dt = real("dt");
    p.tEnd = real("t_end");
    p.wallTime = real("wall");
    Diagnostics& d = p.diagnostics;
    d.totalMass = real("mass");
    d.momentum = {real("px"), real("py"), real("pz")};
    d.kineticEnergy = real("ke");
    d.maxAcceleration = real("amax");
    d.minDensity = real("rho_min");
    d.maxDensity = real("rho_max");
    d.minPairDistanceOverDx = real("min_pair");
    d.pairEvaluations = count("pairs");
    return e;
  } catch (const std::exception&) {  // a missing key or a malformed number
    return std::nullopt;
  }
}

}  // namespace gsph::server
