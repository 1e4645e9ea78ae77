// Long runs of the seed's two test problems (docs/equations.md §9), for docs/elastic.md and the figures:
//   gsph_elastic_runs wave  interpolation=quintic p0=-0.5 n=100 t_end=10 out=DIR [profiles=1.15,5.25,10]
//   gsph_elastic_runs plate interpolation=auto method=godunov dimension=3 n_thickness=10 vf=0.05 t_end=0.6 out=DIR
// Every other key=value is passed to the scene (scene_parameters) or the spec (kappa, cfl,
// interface_pressure, artificial_viscosity). Writes CSV time series and particle dumps to DIR and
// prints a summary with the measured figures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "gsph/diagnostics/scene_diagnostics.hpp"
#include "gsph/engine.hpp"
#include "gsph/scenes/scenes.hpp"

using namespace gsph;

namespace {

struct Args {
  std::map<std::string, std::string> kv;
  std::string get(const std::string& k, const std::string& d) const {
    auto it = kv.find(k);
    return it == kv.end() ? d : it->second;
  }
  double num(const std::string& k, double d) const { return kv.count(k) ? std::stod(kv.at(k)) : d; }
};

const char* kSpecKeys[] = {"interpolation", "method", "interface_pressure", "reconstruction", "artificial_viscosity",
                           "kappa", "cfl", "t_end", "out", "dimension", "profiles", "sample", "tag"};

RunSpec specFrom(const Args& a, const std::string& scene) {
  RunSpec s;
  s.scene = scene;
  s.interpolation = parseInterpolation(a.get("interpolation", "auto"));
  s.method = parseMethod(a.get("method", "godunov"));
  s.interfacePressure = parseInterfacePressure(a.get("interface_pressure", "riemann"));
  s.reconstruction = parseReconstruction(a.get("reconstruction", "first"));
  s.artificialViscosity = a.num("artificial_viscosity", 0) != 0;
  s.kappa = a.num("kappa", 3.0);
  s.cfl = a.num("cfl", 0.0);  // 0: the scene's default
  s.tEnd = a.num("t_end", 1.0);
  s.dimension = static_cast<int>(a.num("dimension", 0));
  s.allowUnstable = true;
  for (const auto& [k, v] : a.kv) {
    bool spec = false;
    for (const char* sk : kSpecKeys) spec = spec || k == sk;
    if (!spec) s.sceneParameters[k] = std::stod(v);
  }
  return s;
}

std::string tagOf(const Args& a, const std::string& scene) {
  if (a.kv.count("tag")) return a.get("tag", "");
  std::string t = scene + "_" + a.get("method", "godunov") + "_" + a.get("interpolation", "auto");
  for (const auto& [k, v] : a.kv) {
    bool spec = false;
    for (const char* sk : kSpecKeys) spec = spec || k == sk;
    if (!spec || k == "dimension" || k == "kappa") t += "_" + k + v;
  }
  return t;
}

double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

int runWave(const Args& a) {
  const RunSpec spec = specFrom(a, "sound_wave");
  const std::filesystem::path out = a.get("out", ".");
  std::filesystem::create_directories(out);
  const std::string tag = tagOf(a, "sound_wave");
  const ParameterValues params = resolveParameters(findScene("sound_wave").info.parameters, spec.sceneParameters, "p");
  const int N = static_cast<int>(params.at("n"));
  const double dx = 1.0 / N;
  const double rhoBar = latticeDensity(1, dx, dx, params.at("eta") * dx, spec.kappa);
  Simulation<1> sim(std::get<SimulationSetup<1>>(buildSetup(spec)));
  std::vector<double> profiles;
  {
    std::stringstream ss(a.get("profiles", ""));
    for (std::string item; std::getline(ss, item, ',');) profiles.push_back(std::stod(item));
  }
  const double sample = a.num("sample", 0.01);
  std::ofstream series(out / (tag + "_series.csv"));
  series << "t,l2_error,noise,fundamental_amplitude,phase\n" << std::setprecision(10);
  std::vector<double> ts, phases;
  const WaveMeasures w0 = measureSoundWave(sim.particles(), params, rhoBar, 0.0);
  double growthTime = -1, maxNoise = w0.noise;
  auto record = [&](const Simulation<1>& s) {
    const WaveMeasures w = measureSoundWave(s.particles(), params, rhoBar, s.time());
    series << s.time() << "," << w.l2Error << "," << w.noise << "," << w.fundamentalAmplitude << "," << w.phase << "\n";
    ts.push_back(s.time());
    phases.push_back(w.phase);
    maxNoise = std::max(maxNoise, w.noise);
    if (growthTime < 0 && w.noise > 100 * w0.noise) growthTime = s.time();
  };
  record(sim);
  const double t0 = cpuSeconds();
  double nextProfile = 0;
  std::size_t pi = 0;
  auto dumpProfile = [&](const Simulation<1>& s) {
    std::ostringstream name;
    name << tag << "_profile_t" << std::fixed << std::setprecision(3) << s.time() << ".csv";
    std::ofstream f(out / name.str());
    f << "x,delta_rho,delta_linear\n" << std::setprecision(10);
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      f << s.particles().x[i][0] << "," << s.particles().rho[i] / rhoBar - 1 << ","
        << soundWaveRelativeDensity(params, s.particles().x[i][0], s.time()) << "\n";
  };
  (void)nextProfile;
  RunOutcome r{};
  double t = 0;
  const double tEnd = spec.tEnd;
  while (t < tEnd - 1e-12) {
    double target = std::min(tEnd, t + sample);
    if (pi < profiles.size() && profiles[pi] < target - 1e-12) target = profiles[pi];
    r = sim.run(target, 0.0, {}, {});
    t = sim.time();
    if (r.status == RunStatus::Failed) break;
    record(sim);
    if (pi < profiles.size() && std::abs(t - profiles[pi]) < 1e-9) dumpProfile(sim), ++pi;
  }
  const WaveMeasures wf = measureSoundWave(sim.particles(), params, rhoBar, sim.time());
  const double c = phaseSpeed(ts, phases, 2.0 * M_PI);
  std::cout << std::setprecision(6) << "wave " << tag << ": t_end " << sim.time() << (r.status == RunStatus::Failed ? " FAILED" : "")
            << "  noise(0) " << w0.noise << "  noise(end) " << wf.noise << "  max noise/noise(0) " << maxNoise / w0.noise
            << "  t(noise > 100x) " << growthTime << "  phase speed/Cs " << c / params.at("cs") << "  L2(end) "
            << wf.l2Error << "  amplitude(end) " << wf.fundamentalAmplitude << "  cpu_s " << cpuSeconds() - t0 << "\n";
  return 0;
}

template <int D>
int runPlateD(const Args& a, const RunSpec& spec) {
  const std::filesystem::path out = a.get("out", ".");
  std::filesystem::create_directories(out);
  const std::string tag = tagOf(a, "plate");
  const ParameterValues params = resolveParameters(findScene("plate").info.parameters, spec.sceneParameters, "p");
  const double T0 = platePeriodPlaneStrain(params);
  Simulation<D> sim(std::get<SimulationSetup<D>>(buildSetup(spec)));
  const double dx = sim.setup().dx;
  PlateProbe<D> probe(sim.particles(), sim.setup().box, dx);
  std::ofstream series(out / (tag + "_series.csv"));
  series << "t,tip,bond_stretch,nn_gap,p_min,p_max,kinetic,elastic\n" << std::setprecision(10);
  std::vector<double> ts, tips;
  double maxBond = 1, crackTime = -1, prevTip = 0;
  bool dumpedMax = false;
  const double sample = a.num("sample", T0 / 200);
  auto dump = [&](const Simulation<D>& s, const std::string& what) {
    std::ofstream f(out / (tag + "_" + what + ".csv"));
    f << "x,y,z,pressure,fixed\n" << std::setprecision(8);
    const auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      f << p.x[i][0] << "," << (D == 3 ? p.x[i][1] : 0.0) << "," << p.x[i][D - 1] << "," << p.P[i] << ","
        << int(p.isFixed(i)) << "\n";
  };
  const double t0 = cpuSeconds();
  const auto w0 = std::chrono::steady_clock::now();
  RunOutcome r{};
  // One row of the series per sample, from t = 0 (the tip at rest): periodFromZeroCrossings
  // measures the crossings from the first sample. Returns the tip displacement and bond stretch.
  // Energy of the free and clamped particles: kinetic sum m v^2 / 2 and the elastic energy
  // sum (m / rho) (P^2 / (2 K) + S:S / (4 mu)) of linear elasticity (K = rho0 Cs^2, equations.md §5).
  const double K = sim.setup().eos.rho0 * sim.setup().eos.Cs * sim.setup().eos.Cs;
  const double mu = sim.setup().material ? sim.setup().material->shearModulus() : 0.0;
  auto energies = [&](const ParticleSet<D>& p) {
    double kin = 0, el = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      kin += 0.5 * p.m[i] * p.v[i].squaredNorm();
      double ss = 0;
      if (!p.S.empty() && mu > 0) ss = (p.S[i].cwiseProduct(p.S[i])).sum() / (4.0 * mu);
      el += p.m[i] / p.rho[i] * (p.P[i] * p.P[i] / (2.0 * K) + ss);
    }
    return std::pair{kin, el};
  };
  double energy0 = -1, energyEnd = 0;
  auto record = [&](const ParticleSet<D>& p) {
    const double tip = probe.tipDisplacement(p), bond = probe.bondStretch(p);
    const auto [kin, el] = energies(p);
    if (energy0 < 0) energy0 = kin + el;
    energyEnd = kin + el;
    const auto [pmin, pmax] = std::minmax_element(p.P.begin(), p.P.end());
    const double gap = PlateProbe<D>::nearestNeighbourGap(p, sim.setup().box, dx);
    series << sim.time() << "," << tip << "," << bond << "," << gap << "," << *pmin << "," << *pmax << "," << kin
           << "," << el << "\n"
           << std::flush;
    return std::pair{tip, bond};
  };
  ts.push_back(sim.time());
  tips.push_back(record(sim.particles()).first);
  while (sim.time() < spec.tEnd - 1e-12) {
    r = sim.run(std::min(spec.tEnd, sim.time() + sample), 0.0, {}, {});
    const auto [tip, bond] = record(sim.particles());
    ts.push_back(sim.time());
    tips.push_back(tip);
    maxBond = std::max(maxBond, bond);
    if (crackTime < 0 && bond > 1.5) {
      crackTime = sim.time();
      dump(sim, "crack");
    }
    if (!dumpedMax && ts.size() > 2 && tip < prevTip) {
      dump(sim, "max_bending");
      dumpedMax = true;
    }
    prevTip = tip;
    if (r.status == RunStatus::Failed) break;
  }
  const double cpu = cpuSeconds() - t0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const double T = periodFromZeroCrossings(ts, tips);
  double amp = 0;
  for (double y : tips) amp = std::max(amp, std::abs(y));
  std::cout << std::setprecision(6) << "plate " << tag << ": D " << D << "  N " << sim.particles().size() << "  dx "
            << dx << "  t_end " << sim.time() << (r.status == RunStatus::Failed ? " FAILED: " + r.message : "")
            << "  steps " << sim.step() << "  tip amplitude " << amp << "  period " << T << "  plane-strain period "
            << T0 << "  period error " << (T > 0 ? T / T0 - 1 : NAN) << "  max bond stretch " << maxBond
            << "  crack(bond>1.5) at t " << crackTime << "  cpu_s " << cpu << "  wall_s " << wall
            << "  cpu_s per plane-strain period " << cpu / sim.time() * T0 << "  energy(0) " << energy0
            << "  energy(end) " << energyEnd << "  energy change per plane-strain period "
            << (energyEnd / energy0 - 1) / sim.time() * T0 << "  gradient_correction "
            << static_cast<int>(sim.setup().velocityGradientCorrection) << "  interpolation "
            << toString(sim.setup().scheme.interpolation.positive) << "/"
            << toString(sim.setup().scheme.interpolation.nonPositive) << "\n";
  return 0;
}

int runPlate(const Args& a) {
  const RunSpec spec = specFrom(a, "plate");
  if (spec.dimension == 2) return runPlateD<2>(a, spec);
  return runPlateD<3>(a, spec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: gsph_elastic_runs wave|plate key=value ...\n";
    return 2;
  }
  Args a;
  for (int i = 2; i < argc; ++i) {
    std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::cerr << "argument '" << s << "' is not key=value\n";
      return 2;
    }
    a.kv[s.substr(0, eq)] = s.substr(eq + 1);
  }
  try {
    const std::string mode = argv[1];
    if (mode == "wave") return runWave(a);
    if (mode == "plate") return runPlate(a);
    std::cerr << "unknown mode " << mode << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
