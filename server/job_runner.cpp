// One run of a spec into a result directory (see job_runner.hpp).
#include "job_runner.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>
#include <cstdio>
#include <optional>

#include "gsph/engine.hpp"
#include "gsph/io/snapshot.hpp"
#include "health_sampling.hpp"

namespace gsph::server {

namespace fs = std::filesystem;

std::string snapshotName(std::int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot_%06lld.h5", static_cast<long long>(index));
  return buf;
}

std::vector<std::string> resultFiles(const fs::path& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("snapshot_", 0) == 0 &&
        (e.path().extension() == ".h5" || e.path().extension() == ".xmf"))
      files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::shared_ptr<const FieldFrameData> newestSnapshotFields(const fs::path& dir, std::uint32_t stride) {
  std::string newest;  // snapshot_NNNNNN.h5: the name order is the index order
  for (const std::string& name : resultFiles(dir))
    if (fs::path(name).extension() == ".h5") newest = name;
  if (newest.empty()) return nullptr;
  const fs::path path = dir / newest;
  const io::SnapshotHeader h = io::readHeader(path);
  const std::size_t n = static_cast<std::size_t>(h.particleCount), d = static_cast<std::size_t>(h.dimension);
  const std::vector<std::string> names = io::datasetNames(path);
  auto read = [&](const char* name, std::size_t width) {
    io::Dataset ds = io::readDataset(path, name);
    if (ds.values.size() != n * width) throw std::runtime_error(path.string() + ": dataset " + name + " has the wrong size");
    return std::move(ds.values);
  };
  const std::vector<double> x = read("position", d), v = read("velocity", d), rho = read("density", 1),
                            P = read("pressure", 1);
  std::vector<double> ids;  // absent when the run has no ids: the index is the id (as in captureFields)
  if (std::find(names.begin(), names.end(), "ids") != names.end()) ids = read("ids", 1);
  auto f = std::make_shared<FieldFrameData>();
  f->step = h.step;
  f->t = h.time;
  f->dimension = h.dimension;
  f->stride = std::max<std::uint32_t>(1, stride);
  for (std::size_t i = 0; i < n; i += f->stride) {
    f->ids.push_back(ids.empty() ? std::int64_t(i) : static_cast<std::int64_t>(ids[i]));
    for (std::size_t k = 0; k < d; ++k) {
      f->position.push_back(x[i * d + k]);
      f->velocity.push_back(v[i * d + k]);
    }
    f->density.push_back(rho[i]);
    f->pressure.push_back(P[i]);
  }
  return f;
}

namespace {

template <int D>
std::shared_ptr<const FieldFrameData> captureFields(const Simulation<D>& sim, std::uint32_t stride) {
  auto f = std::make_shared<FieldFrameData>();
  const auto& p = sim.particles();
  f->step = sim.step();
  f->t = sim.time();
  f->dimension = D;
  f->stride = stride;
  for (std::size_t i = 0; i < p.size(); i += stride) {
    f->ids.push_back(p.id.empty() ? std::int64_t(i) : p.id[i]);
    for (int k = 0; k < D; ++k) {
      f->position.push_back(p.x[i][k]);
      f->velocity.push_back(p.v[i][k]);
    }
    f->density.push_back(p.rho[i]);
    f->pressure.push_back(p.P[i]);
  }
  return f;
}

void clearResults(const fs::path& dir) {
  for (const std::string& name : resultFiles(dir)) fs::remove(dir / name);
  fs::remove(dir / kCheckpointName);
}

}  // namespace

RunResult runSpec(const RunSpec& spec, const fs::path& dir, bool resume, std::stop_token stop, const RunHooks& hooks,
                  std::optional<AnySetup> setup) {
  fs::create_directories(dir);
  const fs::path ckpt = dir / kCheckpointName;
  std::int64_t index = 0;
  std::optional<Engine> engine;
  std::optional<Engine> initial;  // a resumed run's t = 0 state, the health baseline
  // Before the engine is built: its set-up (stability probe, first evaluation) would otherwise
  // start the default team, whose idle threads then spin beside a one-thread run (CPU time).
  if (hooks.threads > 0) omp_set_num_threads(hooks.threads);
  const bool resuming = resume && fs::exists(ckpt);
  if (resuming) {
    initial.emplace(setup ? Engine(AnySetup(*setup)) : Engine::fromSpec(spec));
    engine.emplace(setup ? io::loadCheckpoint(ckpt, std::move(*setup)) : io::loadCheckpoint(ckpt, spec));
    index = io::readHeader(ckpt).snapshotIndex;
  } else {
    clearResults(dir);
    engine.emplace(setup ? Engine(std::move(*setup)) : Engine::fromSpec(spec));
    io::writeSnapshot(dir / snapshotName(0), *engine, spec, io::SnapshotKind::Snapshot, 0);
    index = 1;
  }

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto lastCheckpoint = start;
  std::int64_t checkpointStep = -1;
  const double t0 = engine->time();
  bool wallExceeded = false;
  HealthSampling health(spec, resuming ? hooks.health : HealthSummary{}, start);
  std::stop_source internal;
  std::stop_callback forward(stop, [&] { internal.request_stop(); });

  const RunOutcome outcome = engine->visit([&](auto& sim) {
    constexpr int D = std::decay_t<decltype(sim.particles().x[0])>::RowsAtCompileTime;
    std::optional<HealthMonitor<D>> monitor;
    if (initial) initial->visit([&](const auto& s0) {
        if constexpr (std::is_same_v<std::decay_t<decltype(s0)>, Simulation<D>>) monitor.emplace(s0);
      });
    else monitor.emplace(sim);
    initial.reset();
    auto sampleHealth = [&](const Simulation<D>& s) -> const HealthSample& {
      const HealthSample& h = health.at(s.step(), [&] { return monitor->sample(s); });
      if (!health.unhealthy().empty()) internal.request_stop();
      return h;
    };
    sampleHealth(sim);  // t = 0 (growth 1), or where a resumed run goes on: last() is never empty
    auto writeCheckpoint = [&](const Simulation<D>& s) {
      io::writeSnapshot(ckpt, s, spec, io::SnapshotKind::Checkpoint, index);
      checkpointStep = s.step();
    };
    double lastProgress = -std::numeric_limits<double>::infinity();
    std::int64_t progressStep = -1, snapshotStep = resuming ? -1 : sim.step();
    std::optional<ProgressInfo> latest;  // the newest step's progress
    Observer<D> obs;
    obs.onStep = [&](const StepReport& r) {
      const auto now = Clock::now();
      const double wall = std::chrono::duration<double>(now - start).count();
      ProgressInfo p{r.step, r.t, r.tEnd, r.dt, wall, 0.0, r.diagnostics, {}};
      if (r.t > t0) p.eta = wall * (r.tEnd - r.t) / (r.t - t0);
      latest = p;
      if (hooks.onStep) hooks.onStep(p);
      if (wall - lastProgress >= hooks.progressPeriod.count()) {
        lastProgress = wall;
        progressStep = r.step;
        // The newest sample when a new one is not due (its step says how old it is).
        p.health = health.dueAt(wall) ? sampleHealth(sim) : *health.last();
        if (hooks.onProgress) hooks.onProgress(p);
      }
      if (hooks.wantFields && hooks.onFields)
        if (const std::uint32_t stride = hooks.wantFields()) hooks.onFields(captureFields(sim, stride));
      if (hooks.checkpointInterval.count() > 0 && now - lastCheckpoint >= hooks.checkpointInterval) {
        writeCheckpoint(sim);
        lastCheckpoint = now;
        if (hooks.onCheckpoint) hooks.onCheckpoint(p, health.summary());
      }
      if (hooks.maxWallTime.count() > 0 && wall > hooks.maxWallTime.count()) {
        wallExceeded = true;
        internal.request_stop();
      }
    };
    obs.onOutput = [&](const Simulation<D>& s) {
      sampleHealth(s);
      io::writeSnapshot(dir / snapshotName(index), s, spec, io::SnapshotKind::Snapshot, index);
      snapshotStep = s.step();
      ++index;
      // A checkpoint of this very step was written before this output: give it the new index.
      if (checkpointStep == s.step()) writeCheckpoint(s);
    };
    RunOutcome o = sim.run(spec.tEnd, spec.outputInterval, internal.get_token(), obs);
    if (o.status == RunStatus::Stopped && !health.unhealthy().empty()) {
      // The state at the moment of stopping is kept as a last snapshot; the run never resumes.
      if (snapshotStep != sim.step()) {
        io::writeSnapshot(dir / snapshotName(index), sim, spec, io::SnapshotKind::Snapshot, index);
        ++index;
      }
      fs::remove(ckpt);
    } else if (o.status == RunStatus::Stopped) {
      writeCheckpoint(sim);
    }
    if (latest && progressStep != latest->step) {  // the last step is always published, with its health
      if (o.status != RunStatus::Failed) latest->health = sampleHealth(sim);  // (a failed state is not finite)
      else latest->health = *health.last();
      if (hooks.onProgress) hooks.onProgress(*latest);
    }
    return o;
  });

  RunResult res{RunEnd::Completed, outcome.message, outcome.step, outcome.time, health.summary()};
  switch (outcome.status) {
    case RunStatus::Completed:
      fs::remove(ckpt);
      break;
    case RunStatus::Failed:
      res.end = RunEnd::Failed;
      res.message = "step " + std::to_string(outcome.step) + ", t = " + std::to_string(outcome.time) + ": " +
                    outcome.message + (outcome.particle >= 0 ? " (particle " + std::to_string(outcome.particle) + ")" : "");
      break;
    case RunStatus::Stopped:
      res.end = wallExceeded ? RunEnd::WallTimeExceeded : RunEnd::Stopped;
      if (!health.unhealthy().empty()) {
        res.end = RunEnd::Unhealthy;
        res.message = unhealthyMessage(outcome.step, health.unhealthy());
      } else if (wallExceeded) {
        res.message = "wall time limit of " + std::to_string(hooks.maxWallTime.count()) + " s exceeded at step " +
                      std::to_string(outcome.step);
      }
      break;
  }
  return res;
}

}  // namespace gsph::server
