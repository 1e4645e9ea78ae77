// gsph_study: the speed-against-accuracy study (docs/speed_accuracy.md).
//   gsph_study preset NAME --out DIR [--threads N] [--jobs J] [--scene S] [--resume] [--check]
//       runs a preset (tiny | quick | full | riemann_quick | riemann), one CSV row per run to DIR/runs.csv in the preset's
//       order; --jobs J > 1 runs J runs at once, each in its own `gsph_study run` process (so that
//       each run's CPU seconds are its own); --resume keeps the rows of DIR/runs.csv that match a
//       run of the preset (scene, method, kappa, resolution, threads, end time) and runs only the
//       others, so an interrupted or extended preset loses nothing already measured
//   gsph_study run --scene S --method M --n N [--kappa K] [--tend T] [--threads N] [--vf V] [--gradient-correction G]
//                  [--p0 P] [--amplitude A] [--noise X] [--cfl C] [--tip FILE]
//       one run, its CSV header and row on stdout (--tip: the plate's tip history as CSV)
//   gsph_study methods      the method labels
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>

#include "gsph/errors.hpp"
#include "gsph/scenes/scenes.hpp"
#include "study_runs.hpp"

using namespace gsph;
using namespace gsph::study;

namespace {

struct Block {
  SceneKind scene;
  std::vector<std::string> methods;  // empty: all
  std::vector<int> resolutions;
  std::vector<double> kappas;
  double tEnd = 0;        // 0: scene default (wave t = 5; plate 1.1 thin-plate periods)
  double tEndPeriods = 0; // plate: end time in thin-plate periods (overrides tEnd when > 0)
  double cpuBudget = 0;
};

struct Preset {
  std::vector<Block> blocks;
  // Thread scaling: this case is rerun with 1 and 2 threads.
  RunRequest scaling;
  bool hasScaling = false;
};

const std::vector<std::string> kGodunovAll = {"godunov_linear_mean",  "godunov_linear_riemann", "godunov_cubic_mean",
                                              "godunov_cubic_riemann", "godunov_quintic_mean",  "godunov_quintic_riemann",
                                              "godunov_auto_mean",     "godunov_auto_riemann"};

std::vector<std::string> allLabels() {
  std::vector<std::string> v;
  for (const Variant& x : allVariants()) v.push_back(x.label);
  return v;
}

// Presets. Costs measured on the development machine are in docs/speed_accuracy.md.
Preset makePreset(const std::string& name) {
  Preset p;
  const std::vector<std::string> all = allLabels();
  if (name == "tiny") {
    // One resolution per method, seconds in all: keeps the driver from rotting (CI).
    p.blocks.push_back({SceneKind::Wave, all, {32}, {3.0}, 0.5, 0, 0});
    p.blocks.push_back({SceneKind::Plate2D, all, {3}, {3.0}, 0.004, 0, 0});
    p.blocks.push_back({SceneKind::Plate3D, {"standard", "godunov_auto_riemann"}, {2}, {3.0}, 0.002, 0, 0});
    // The tube to the scene's end time (t_end 0), as the Riemann presets run it (--resume must match it).
    p.blocks.push_back({SceneKind::Tube, {"standard", "godunov_auto_riemann_second"}, {100}, {5.0}, 0, 0, 0});
    return p;
  }
  if (name == "riemann_quick") {
    // A minute: standard SPH with viscosity and Godunov auto with first- and second-order states.
    const std::vector<std::string> methods = {"standard", "godunov_auto_riemann", "godunov_auto_riemann_second"};
    p.blocks.push_back({SceneKind::Tube, methods, {100, 200, 400, 800}, {5.0}, 0, 0, 120});
    p.blocks.push_back({SceneKind::Collision, methods, {100, 200, 400, 800}, {5.0}, 0, 0, 120});
    // n = 500: 100 dx/Cs = 0.2 within the clean time of the pull-apart (0.22, docs/riemann_study.md).
    p.blocks.push_back({SceneKind::PullApart, methods, {500}, {5.0}, 0, 0, 120});
    return p;
  }
  if (name == "riemann") {
    // The Riemann problems (docs/equations.md (9.5)) for every method, first- and second-order
    // states side by side, kappa 5 (the scene's default): tube and collision at t = 0.1, the
    // pull-apart to t = 100 Delta x / Cs.
    std::vector<std::string> methods = all;
    for (const Variant& v : secondOrderVariants()) methods.push_back(v.label);
    // 60 CPU s per run: the second-order runs take about 2 s at N = 3200, while interpolations that
    // are unstable at P > 0 (quintic with the mean P* on the tube) shrink their step without bound.
    p.blocks.push_back({SceneKind::Tube, methods, {100, 200, 400, 800, 1600, 3200}, {5.0}, 0, 0, 60});
    p.blocks.push_back({SceneKind::Collision, methods, {100, 200, 400, 800, 1600, 3200}, {5.0}, 0, 0, 60});
    p.blocks.push_back({SceneKind::PullApart, methods, {500, 1000}, {5.0}, 0, 0, 60});
    return p;
  }
  if (name == "quick") {
    p.blocks.push_back({SceneKind::Wave, all, {50, 100, 200, 400}, {3.0, 4.0, 5.0}, 5.0, 0, 30});
    // Plates to 0.9 thin-plate periods: the first zero crossing of the tip (half a period) is
    // seen for periods up to 1.8 T_thin (coarse plates are softer).
    p.blocks.push_back({SceneKind::Plate2D, all, {3, 4, 5, 6}, {3.0}, 0, 0.9, 40});
    p.blocks.push_back({SceneKind::Plate2D, {"godunov_auto_riemann"}, {3, 4, 5, 6}, {4.0}, 0, 0.9, 40});
    p.blocks.push_back({SceneKind::Plate3D, {"standard", "godunov_auto_riemann"}, {2, 3}, {3.0}, 0, 0.9, 120});
    p.scaling.scene = SceneKind::Plate3D;  // the largest case of the preset
    p.scaling.variant = findVariant("godunov_auto_riemann");
    p.scaling.resolution = 3;
    p.scaling.tEnd = 0.005;
    p.hasScaling = true;
    return p;
  }
  if (name == "full") {
    // About 4 CPU hours (docs/speed_accuracy.md): every method at six resolutions of the wave
    // (kappa 3, 4, 5), four of the 2-D plate (kappa 3 and 4) and four of the 3-D strip (kappa 3:
    // at kappa 4 a 3-D run costs 2.4 times as much, and the strip's periods equal the 2-D
    // plate's at the same n), each plate over 1.1 thin-plate periods.
    p.blocks.push_back({SceneKind::Wave, all, {50, 100, 200, 400, 800, 1600}, {3.0, 4.0, 5.0}, 5.0, 0, 900});
    p.blocks.push_back({SceneKind::Plate2D, all, {4, 6, 8, 10}, {3.0, 4.0}, 0, 1.1, 900});
    p.blocks.push_back({SceneKind::Plate3D, all, {2, 3, 4, 5}, {3.0}, 0, 1.1, 1500});
    p.scaling.scene = SceneKind::Plate3D;  // the largest case of the preset
    p.scaling.variant = findVariant("godunov_auto_riemann");
    p.scaling.resolution = 5;
    p.scaling.tEnd = 0.01;
    p.hasScaling = true;
    return p;
  }
  throw InvalidArgument("preset", "unknown preset '" + name + "'; allowed: tiny, quick, full, riemann_quick, riemann");
}

// Thin-plate period of the study's plate (the plate scene's defaults; vf does not enter it).
double thinPlatePeriod() {
  return platePeriodPlaneStrain(resolveParameters(findScene("plate").info.parameters, {}, "scene_parameters"));
}

std::map<std::string, std::string> parseFlags(int argc, char** argv, int first) {
  std::map<std::string, std::string> f;
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) throw InvalidArgument("arguments", "expected --flag, got '" + arg + "'");
    const std::string a = arg.substr(2);
    if (a == "check" || a == "resume") {
      f[a] = std::string(1, '1');  // (= "1" draws a false -Wrestrict of GCC 12 at -O3)
      continue;
    }
    if (i + 1 >= argc) throw InvalidArgument(a, "missing value");
    f[a] = argv[++i];
  }
  return f;
}

double numberFlag(const std::map<std::string, std::string>& f, const std::string& k, double def) {
  auto it = f.find(k);
  if (it == f.end()) return def;
  try {
    std::size_t pos = 0;
    const double v = std::stod(it->second, &pos);
    if (pos != it->second.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw InvalidArgument(k, "not a number: '" + it->second + "'");
  }
}

int positiveInt(const std::map<std::string, std::string>& f, const std::string& k, int def, int max) {
  const double v = numberFlag(f, k, def);
  if (!(v >= 1 && v <= max) || v != std::floor(v))
    throw InvalidArgument(k, "must be an integer in [1, " + std::to_string(max) + "]");
  return static_cast<int>(v);
}

// CI check of a preset's rows: every run reached a measured outcome, and runs that completed
// carry their cost and accuracy measures.
bool checkRow(const RunResult& r, std::string& why) {
  if (r.outcome == "crashed") return why = "crashed: " + r.message, false;
  if (r.particles == 0 || r.steps <= 0 || r.pairEvaluations == 0) return why = "no particles, steps or pairs", false;
  if (!(r.cpuSeconds > 0) || !(r.wallSeconds > 0)) return why = "no CPU or wall time", false;
  if (r.outcome == "completed") {
    if (r.request.scene == SceneKind::Wave && !(std::isfinite(r.l2Error) && r.l2Error >= 0 && r.phaseSpeedError >= 0))
      return why = "wave run without its error measures", false;
    if (isRiemannScene(r.request.scene)) {
      if (!(r.l1Rho >= 0 && r.l1U >= 0 && r.overshoot >= 0))
        return why = "Riemann run without its error measures", false;
      if (r.request.scene == SceneKind::PullApart && !(r.noiseGrowth > 0))
        return why = "pull-apart run without its noise growth", false;
    } else if (r.request.scene != SceneKind::Wave && !(r.bondStretch > 0 && r.periodAnalytic > 0)) {
      return why = "plate run without its measures", false;
    }
  } else if (!(r.failTime >= 0)) {
    return why = "failed run without its failure time", false;
  }
  return true;
}

// One preset run in a child `gsph_study run` process: its CSV row (empty if the child printed
// none) and whether the child's own check passed.
struct ChildResult {
  std::string row;
  bool ok = false;
};

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The child gets the fields a preset sets (scene, method, resolution, kappa, end time, threads,
// budget); the others keep RunRequest's defaults on both sides (tests/bench: same rows).
ChildResult runInChild(const std::string& self, const RunRequest& r, bool check) {
  const std::string cmd = "'" + self + "' run --scene " + sceneName(r.scene) + " --method " + r.variant.label +
                          " --n " + std::to_string(r.resolution) + " --kappa " + fmt(r.kappa) + " --tend " +
                          fmt(r.tEnd) + " --threads " + std::to_string(r.threads) + " --budget " + fmt(r.cpuBudget) +
                          (check ? " --check" : "");
  ChildResult out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return out;
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int status = pclose(pipe);
  std::istringstream lines(text);
  std::string header, row;
  if (std::getline(lines, header) && header == csvHeader() && std::getline(lines, row)) out.row = row;
  // Exit 0: completed or a measured failure; 1: the run crashed (its row says so); 3: check failed.
  out.ok = status != -1 && WIFEXITED(status) && (WEXITSTATUS(status) == 0 || (!check && WEXITSTATUS(status) == 1));
  return out;
}

// Rows of an earlier runs.csv by run, for --resume: the key is the CSV's scene, method, kappa,
// resolution, threads and t_end columns (numbers compared to 1e-7 relative, the CSV's precision;
// t_end as the row records it, the scene's where the request leaves it 0).
struct PreviousRow {
  std::string scene, method, line;
  double kappa = 0, tEnd = 0;
  int resolution = 0, threads = 0;
};

std::vector<PreviousRow> readPreviousRows(const std::filesystem::path& csvPath) {
  std::vector<PreviousRow> rows;
  std::ifstream in(csvPath);
  std::string line;
  if (!std::getline(in, line) || line != csvHeader()) return rows;  // none, or another layout
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (c.size() < 8) continue;
    try {
      rows.push_back({c[0], c[1], line, std::stod(c[2]), std::stod(c[7]), std::stoi(c[3]), std::stoi(c[6])});
    } catch (const std::exception&) {
      // a damaged line (an interrupted write) is run again
    }
  }
  return rows;
}

bool sameRun(const PreviousRow& row, const RunRequest& r) {
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-7 * std::max(std::abs(a), std::abs(b)); };
  return row.scene == sceneName(r.scene) && row.method == r.variant.label && row.resolution == r.resolution &&
         row.threads == r.threads && close(row.kappa, r.kappa) && close(row.tEnd, requestedEndTime(r));
}

int runPreset(const std::string& name, const std::map<std::string, std::string>& f) {
  const Preset p = makePreset(name);
  auto it = f.find("out");
  if (it == f.end()) throw InvalidArgument("out", "output directory required");
  const std::filesystem::path dir = it->second;
  std::filesystem::create_directories(dir);
  const int threads = positiveInt(f, "threads", 1, 256);
  const int jobs = positiveInt(f, "jobs", 1, 256);
  const std::string onlyScene = f.count("scene") ? f.at("scene") : "";
  if (!onlyScene.empty()) parseSceneKind(onlyScene);
  const bool check = f.count("check") != 0;
  std::vector<RunRequest> requests;
  for (const Block& b : p.blocks) {
    if (!onlyScene.empty() && sceneName(b.scene) != onlyScene) continue;
    for (double kappa : b.kappas)
      for (int res : b.resolutions)
        for (const std::string& m : b.methods) {
          RunRequest r;
          r.scene = b.scene;
          r.variant = findVariant(m);
          r.resolution = res;
          r.kappa = kappa;
          r.tEnd = b.tEndPeriods > 0 ? b.tEndPeriods * thinPlatePeriod() : b.tEnd;
          r.threads = threads;
          r.cpuBudget = b.cpuBudget;
          requests.push_back(r);
        }
  }
  // --resume: rows measured before, by request (empty: to run).
  std::vector<std::string> kept(requests.size());
  if (f.count("resume")) {
    const std::vector<PreviousRow> previous = readPreviousRows(dir / "runs.csv");
    std::size_t reused = 0;
    for (std::size_t k = 0; k < requests.size(); ++k)
      for (const PreviousRow& row : previous)
        if (sameRun(row, requests[k])) {
          kept[k] = row.line;
          ++reused;
          break;
        }
    std::cerr << "resume: " << reused << " of " << requests.size() << " runs kept from " << (dir / "runs.csv").string()
              << "\n";
  }
  std::ofstream csv(dir / "runs.csv");
  csv << csvHeader() << "\n";
  int bad = 0;
  if (jobs == 1) {
    for (std::size_t k = 0; k < requests.size(); ++k) {
      const RunRequest& r = requests[k];
      if (!kept[k].empty()) {
        csv << kept[k] << "\n" << std::flush;
        continue;
      }
      const RunResult res = runOne(r);
      csv << csvRow(res) << "\n" << std::flush;
      std::cerr << sceneName(r.scene) << " " << r.variant.label << " kappa=" << r.kappa << " res=" << r.resolution
                << " threads=" << r.threads << ": " << res.outcome << " cpu " << res.cpuSeconds << " s, steps "
                << res.steps << "\n";
      std::string why;
      if (check && !checkRow(res, why)) {
        ++bad;
        std::cerr << "  CHECK FAILED: " << why << "\n";
      }
    }
  } else {
    // A pool of `jobs` workers, each running one child at a time; rows are written in the
    // preset's order as soon as all earlier ones are in.
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<ChildResult> results(requests.size());
    std::vector<bool> done(requests.size(), false);
    for (std::size_t k = 0; k < requests.size(); ++k)
      if (!kept[k].empty()) results[k] = {kept[k], true}, done[k] = true;
    std::atomic<std::size_t> next{0};
    std::mutex lock;
    std::size_t written = 0;
    auto worker = [&] {
      for (std::size_t k; (k = next++) < requests.size();) {
        if (!kept[k].empty()) continue;
        ChildResult c = runInChild(self, requests[k], check);
        const std::lock_guard<std::mutex> g(lock);
        results[k] = std::move(c);
        done[k] = true;
        const RunRequest& r = requests[k];
        std::cerr << sceneName(r.scene) << " " << r.variant.label << " kappa=" << r.kappa << " res=" << r.resolution
                  << (results[k].ok ? ": done\n" : ": FAILED (no row or check failed)\n");
        for (; written < requests.size() && done[written]; ++written)
          if (!results[written].row.empty()) csv << results[written].row << "\n" << std::flush;
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    for (; written < requests.size(); ++written)  // rows kept by --resume after the last run
      if (!results[written].row.empty()) csv << results[written].row << "\n";
    for (const ChildResult& c : results)
      if (!c.ok || c.row.empty()) ++bad;
  }
  const bool scalingDone = f.count("resume") && std::filesystem::exists(dir / "threads.csv");
  if (p.hasScaling && !scalingDone && (onlyScene.empty() || sceneName(p.scaling.scene) == onlyScene)) {
    // The largest case's OpenMP scaling, in its own file (its end time differs from the study's):
    // 1 and 2 threads alternately, three times each (the summary takes medians).
    std::ofstream tcsv(dir / "threads.csv");
    tcsv << csvHeader() << "\n";
    for (int t : {1, 2, 1, 2, 1, 2}) {
      RunRequest r = p.scaling;
      r.threads = t;
      const RunResult res = runOne(r);
      tcsv << csvRow(res) << "\n" << std::flush;
      std::cerr << "threads=" << t << ": cpu " << res.cpuSeconds << " s, wall " << res.wallSeconds << " s\n";
    }
  }
  std::cerr << "wrote " << (dir / "runs.csv").string() << " (" << requests.size() << " runs)\n";
  if (bad && (check || jobs > 1)) {
    std::cerr << bad << " run(s) failed" << (check ? " the check" : "") << "\n";
    return 1;
  }
  return 0;
}

int runSingle(const std::map<std::string, std::string>& f) {
  RunRequest r;
  if (!f.count("scene")) throw InvalidArgument("scene", "required: wave, plate2d, plate3d, tube, collision or pullapart");
  if (!f.count("method")) throw InvalidArgument("method", "required (see `gsph_study methods`)");
  r.scene = parseSceneKind(f.at("scene"));
  r.variant = findVariant(f.at("method"));
  r.resolution = positiveInt(f, "n", r.scene == SceneKind::Wave ? 100 : isRiemannScene(r.scene) ? 400 : 10, 100000000);
  r.kappa = numberFlag(f, "kappa", 3.0);
  r.tEnd = numberFlag(f, "tend", 0.0);
  r.threads = positiveInt(f, "threads", 1, 256);
  r.vf = numberFlag(f, "vf", r.vf);
  if (f.count("gradient-correction")) {
    const double g = numberFlag(f, "gradient-correction", 0);
    if (!(g >= 0 && g <= 4) || g != std::floor(g))
      throw InvalidArgument("gradient-correction", "must be 0, 1, 2, 3 or 4 (the plate scene's gradient_correction)");
    r.gradientCorrection = static_cast<int>(g);
  }
  r.p0 = numberFlag(f, "p0", r.p0);
  r.amplitude = numberFlag(f, "amplitude", r.amplitude);
  r.noise = numberFlag(f, "noise", r.noise);
  r.cfl = numberFlag(f, "cfl", r.cfl);
  r.cpuBudget = numberFlag(f, "budget", 0.0);
  r.crackStretch = numberFlag(f, "crack", r.crackStretch);
  const bool tip = f.count("tip") != 0;
  const RunResult res = runOne(r, tip);
  std::cout << csvHeader() << "\n" << csvRow(res) << "\n" << std::flush;
  if (f.count("check")) {
    std::string why;
    if (!checkRow(res, why)) {
      std::cerr << "  CHECK FAILED: " << why << "\n";
      return 3;
    }
  }
  if (tip) {
    std::ofstream o(f.at("tip"));
    o << "t,tip\n";
    o.precision(10);
    for (std::size_t i = 0; i < res.tipTime.size(); ++i) o << res.tipTime[i] << ',' << res.tipDisplacement[i] << "\n";
  }
  return res.outcome == "crashed" ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "methods") {
      for (const Variant& v : allVariants()) std::cout << v.label << "\n";
      for (const Variant& v : secondOrderVariants()) std::cout << v.label << "\n";
      return 0;
    }
    if (cmd == "preset" && argc > 2) return runPreset(argv[2], parseFlags(argc, argv, 3));
    if (cmd == "run") return runSingle(parseFlags(argc, argv, 2));
    std::cerr << "usage: gsph_study preset tiny|quick|full|riemann_quick|riemann --out DIR [--threads N] [--jobs J] [--scene S] [--resume] [--check]\n"
                 "       gsph_study run --scene wave|plate2d|plate3d|tube|collision|pullapart --method M [--n N] [--kappa K] [--tend T]\n"
                 "                      [--threads N] [--vf V] [--gradient-correction G] [--p0 P] [--amplitude A]\n"
                 "                      [--noise X] [--cfl C]\n"
                 "                      [--budget CPU_S] [--crack STRETCH (0: off)] [--tip FILE] [--check]\n"
                 "       gsph_study methods\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
