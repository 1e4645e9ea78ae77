// gsph-mpi-worker: one job spec run across the ranks of MPI_COMM_WORLD (core/mpi), the same
// snapshots as `gsphd run SPEC -o DIR` (docs/hdf5_schema.md): with more than one rank and a
// parallel HDF5 every rank writes its block of rows into the one file (mpi/parallel_snapshot.hpp),
// otherwise (or with --gathered-output) they are gathered to and written by rank 0.
//
//   mpirun -n R gsph-mpi-worker SPEC.json OUTDIR [--threads T] [--rebuild-displacement F]
//                               [--halo-depth K] [--deep-halo] [--checkpoint FILE] [--stop-after-output K]
//                               [--stats FILE] [--progress] [--progress-period S] [--checkpoint-interval S]
//                               [--gathered-output] [--balance work|particles]
//
// --checkpoint FILE continues a run from a checkpoint of any rank count (or of gsphd);
// --stop-after-output K writes OUTDIR/checkpoint.h5 after snapshot K and stops (exit 5);
// --checkpoint-interval S writes OUTDIR/checkpoint.h5 every S wall seconds (rank 0's clock);
// --progress: rank 0 writes gsphd's event lines on stdout (mpi_progress.hpp) every
// --progress-period S wall seconds (default 0.1), at the last step and per snapshot / checkpoint.
// SIGTERM (mpirun forwards it to every rank) stops the run after the current step on all ranks
// (they agree through one reduction per step): checkpoint.h5 is written and the exit status is 5.
// With --progress (or the spec's stop_on_instability) the run health is sampled as gsphd samples
// a single-process run's (health_sampling.hpp): the particles gathered to rank 0 by global index,
// HealthMonitor there, a gsph-health line per sample. A stop_on_instability run whose health
// crossed a threshold stops on all ranks with a snapshot of that step, no checkpoint, exit status 6.
//
// Open MPI refuses to start as root unless asked (--allow-run-as-root, or the environment
// OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1); the tests' launcher and gsphd set them.
#include <mpi.h>
#include <omp.h>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "convert.hpp"
#include "gsph/io/snapshot.hpp"
#include "gsph/memory_policy.hpp"
#include "gsph/mpi/distributed_simulation.hpp"
#include "gsph/mpi/parallel_snapshot.hpp"
#include "gsph/setup/setup.hpp"
#include "health_sampling.hpp"
#include "mpi_progress.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gsph;

struct WorkerOptions {
  std::string spec, out, checkpoint, stats;
  int threads = 1;
  double rebuildDisplacement = 0.1;
  int haloDepth = 0;
  bool balanceParticles = false;  // the bisection by particle count instead of the particles' work
  bool deepHalo = false;  // every pass on every local particle (the halo of docs/scaling.md before the per-pass one)
  std::int64_t stopAfterOutput = -1;
  bool progress = false;
  bool gatheredOutput = false;  // rank 0 writes the gathered particles even where parallel HDF5 is built
  double progressPeriod = 0.1, checkpointInterval = 0;  // wall seconds; 0: no periodic checkpoints
};

std::string snapshotName(std::int64_t index) {  // as the job runner names them
  char buf[32];
  std::snprintf(buf, sizeof buf, "snapshot_%06lld.h5", static_cast<long long>(index));
  return buf;
}

WorkerOptions parse(int argc, char** argv) {
  WorkerOptions o;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    auto number = [&](auto parse) {
      const std::string v = value();
      std::size_t used = 0;
      try {
        const auto x = parse(v, &used);
        if (used == v.size()) return x;
      } catch (const std::exception&) {
      }
      throw std::invalid_argument(a + ": not a number: '" + v + "'");
    };
    auto integer = [](const std::string& v, std::size_t* used) { return std::stoll(v, used); };
    auto real = [](const std::string& v, std::size_t* used) { return std::stod(v, used); };
    if (a == "--threads") o.threads = static_cast<int>(std::clamp<long long>(number(integer), -1, 1 << 20));
    else if (a == "--rebuild-displacement") o.rebuildDisplacement = number(real);
    else if (a == "--halo-depth") o.haloDepth = static_cast<int>(std::clamp<long long>(number(integer), -1, 1 << 20));
    else if (a == "--stop-after-output") o.stopAfterOutput = number(integer);
    else if (a == "--checkpoint") o.checkpoint = value();
    else if (a == "--progress") o.progress = true;
    else if (a == "--progress-period") o.progressPeriod = number(real);
    else if (a == "--checkpoint-interval") o.checkpointInterval = number(real);
    else if (a == "--stats") o.stats = value();
    else if (a == "--deep-halo") o.deepHalo = true;
    else if (a == "--balance") {
      const std::string v = value();
      if (v != "work" && v != "particles") throw std::invalid_argument("--balance must be work or particles, got '" + v + "'");
      o.balanceParticles = v == "particles";
    }
    else if (a == "--gathered-output") o.gatheredOutput = true;
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option " + a);
    else if (positional == 0) o.spec = a, ++positional;
    else if (positional == 1) o.out = a, ++positional;
    else throw std::invalid_argument("extra argument " + a);
  }
  if (positional != 2)
    throw std::invalid_argument("usage: gsph-mpi-worker SPEC.json OUTDIR [--threads T] [--rebuild-displacement F] "
                                "[--halo-depth K] [--deep-halo] [--checkpoint FILE] [--stop-after-output K] [--stats FILE] "
                                "[--progress] [--progress-period S] [--checkpoint-interval S] [--gathered-output] "
                                "[--balance work|particles]");
  if (o.threads < 1 || o.threads > 1024) throw std::invalid_argument("--threads must be in [1, 1024]");
  if (!(o.rebuildDisplacement > 0 && o.rebuildDisplacement <= 1))
    throw std::invalid_argument("--rebuild-displacement must be in (0, 1] cut-offs");
  if (o.haloDepth < 0 || o.haloDepth > 16) throw std::invalid_argument("--halo-depth must be in [0, 16] cut-offs");
  if (o.stopAfterOutput == 0 || o.stopAfterOutput < -1)
    throw std::invalid_argument("--stop-after-output must be a snapshot index >= 1");
  if (!(o.progressPeriod >= 0 && o.progressPeriod <= 1e6)) throw std::invalid_argument("--progress-period must be in [0, 1e6] s");
  if (!(o.checkpointInterval >= 0 && o.checkpointInterval <= 1e9))
    throw std::invalid_argument("--checkpoint-interval must be in [0, 1e9] s");
  return o;
}

// True once this process received SIGTERM (blocked in main, so it stays pending).
bool termRequested() {
  sigset_t pending;
  sigpending(&pending);
  return sigismember(&pending, SIGTERM) == 1;
}

void emit(const std::string& line) { std::cout << line << std::endl; }  // rank 0; flushed: gsphd reads it live

template <int D>
int runOn(SimulationSetup<D> setup, const RunSpec& spec, const WorkerOptions& o, std::int64_t firstIndex) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const bool root = rank == 0;
  const bool sampleHealth = o.progress || spec.stopOnInstability;
  // The t = 0 baseline, as a single-process run takes it (a resumed one from the spec's setup).
  std::optional<HealthMonitor<D>> monitor;
  if (root && sampleHealth)
    monitor.emplace(Simulation<D>(o.checkpoint.empty() ? setup : std::get<SimulationSetup<D>>(buildSetup(spec))));
  mpi::DistributedOptions options{o.rebuildDisplacement, o.haloDepth, !o.deepHalo};
  if (o.balanceParticles) options.balance = mpi::DistributedOptions::Balance::Particles;
  mpi::DistributedSimulation<D> sim(std::move(setup), MPI_COMM_WORLD, options);
  const fs::path dir = o.out;
  std::int64_t index = firstIndex;
  const fs::path checkpoint = dir / "checkpoint.h5";  // the job runner's name (docs/hdf5_schema.md)
  server::HealthSampling health(spec, {}, start);
  bool unhealthy = false;  // every rank: rank 0's samples crossed a threshold of a stop_on_instability run
  // Collective: the health of this step, once; `gathered`: the set already gathered at rank 0.
  auto sample = [&](const mpi::DistributedSimulation<D>& s, const ParticleSet<D>* gathered = nullptr) {
    if (!sampleHealth || (health.last() && health.last()->step == s.step())) return;
    health.at(s.step(), [&] {
      const ParticleSet<D> all = gathered ? ParticleSet<D>{} : s.gather();
      const HealthFallbacks fallbacks = s.healthFallbacks();
      HealthSample h;
      if (root) h = monitor->sample(gathered ? *gathered : all, s.step(), s.time(), fallbacks);
      h.step = s.step();
      h.t = s.time();
      return h;
    });
    if (root && o.progress) emit(server::healthLine(*health.last()));
    if (!spec.stopOnInstability) return;
    int stop = root && !health.unhealthy().empty() ? 1 : 0;
    MPI_Bcast(&stop, 1, MPI_INT, 0, MPI_COMM_WORLD);
    unhealthy = stop != 0;
  };
  {  // the ranks' process ids, for gsphd's log (which rank is which process)
    const long long pid = getpid();
    std::vector<long long> pids(static_cast<std::size_t>(sim.ranks()));
    MPI_Gather(&pid, 1, MPI_LONG_LONG, pids.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    if (root && o.progress) emit(server::ranksLine(pids));
  }
  // Snapshots and checkpoints from every rank (parallel HDF5), or gathered to rank 0.
  const bool parallelOutput = !o.gatheredOutput && sim.ranks() > 1 && mpi::parallelSnapshotsAvailable();
  double outputWall = 0;  // this rank's wall seconds in writeFile (the gather included)
  auto writeFile = [&](const mpi::DistributedSimulation<D>& s, const fs::path& path, io::SnapshotKind kind,
                       std::int64_t at, const ParticleSet<D>* gathered) {
    const double t0 = MPI_Wtime();
    if (parallelOutput) {
      mpi::writeParallelSnapshot(path, s, spec, kind, at);
    } else {
      const ParticleSet<D> all = gathered ? ParticleSet<D>{} : s.gather();
      const io::SnapshotState<D> state{gathered ? *gathered : all, s.setup(), s.time(), s.step(), s.maxDivV()};
      if (root) io::writeSnapshot(path, state, spec, kind, at);
    }
    outputWall += MPI_Wtime() - t0;
  };
  auto writeCheckpoint = [&](const mpi::DistributedSimulation<D>& s) {
    writeFile(s, checkpoint, io::SnapshotKind::Checkpoint, index, nullptr);
    if (root && o.progress) emit(server::checkpointLine(index, s.step(), s.time()));
  };
  std::int64_t snapshotStep = -1;
  auto write = [&](const mpi::DistributedSimulation<D>& s) {
    // The health sample of a snapshot's step reads the gathered set; the file then reuses it.
    const ParticleSet<D> all = sampleHealth || !parallelOutput ? s.gather() : ParticleSet<D>{};
    const ParticleSet<D>* gathered = sampleHealth || !parallelOutput ? &all : nullptr;
    sample(s, gathered);
    snapshotStep = s.step();
    writeFile(s, dir / snapshotName(index), io::SnapshotKind::Snapshot, index, gathered);
    if (root && o.progress) emit(server::snapshotLine(index, s.step(), s.time()));
    ++index;
    if (index - 1 != o.stopAfterOutput) return true;
    writeFile(s, checkpoint, io::SnapshotKind::Checkpoint, index, gathered);
    return false;
  };
  if (firstIndex == 0) write(sim);
  sample(sim);  // t = 0 (done by the write), or where a resumed run goes on
  std::int64_t progressStep = -1;
  auto publish = [&](const mpi::DistributedSimulation<D>& s) {  // collective
    const Diagnostics d = s.diagnostics();
    progressStep = s.step();
    if (!root) return;
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    emit(server::progressLine({s.step(), s.time(), spec.tEnd, s.lastDt(), wall, 0.0, d, {}}));
  };
  auto lastProgress = start, lastCheckpoint = start;
  // A health crossing at the last step ends the run as completed, as on one process (whose run
  // checks for a stop before each step).
  const double lastStepTime = spec.tEnd - 1e-12 * std::max(1.0, spec.tEnd);
  // Once per step, one reduction: any rank asked to stop; rank 0's clock says progress / checkpoint
  // are due, and whether the progress event takes a health sample (the budget, health_sampling.hpp).
  auto onStep = [&](const mpi::DistributedSimulation<D>& s) {
    const auto now = Clock::now();
    int flags[4] = {termRequested() ? 1 : 0, 0, 0, 0};
    if (root && o.progress && now - lastProgress >= std::chrono::duration<double>(o.progressPeriod)) {
      flags[1] = 1;
      flags[3] = health.dueAt(std::chrono::duration<double>(now - start).count()) ? 1 : 0;
    }
    if (root && o.checkpointInterval > 0 && now - lastCheckpoint >= std::chrono::duration<double>(o.checkpointInterval))
      flags[2] = 1;
    MPI_Allreduce(MPI_IN_PLACE, flags, 4, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (flags[1]) {
      lastProgress = now;
      if (flags[3]) sample(s);
      publish(s);
    }
    if (unhealthy && s.time() < lastStepTime) return false;
    if (flags[0]) {
      writeCheckpoint(s);
      return false;
    }
    if (flags[2]) {
      lastCheckpoint = now;
      writeCheckpoint(s);
    }
    return true;
  };
  const std::int64_t step0 = sim.step();
  const RunOutcome r = sim.run(spec.tEnd, spec.outputInterval, write, onStep);
  if (o.progress && progressStep != sim.step() && r.status != RunStatus::Failed) {  // the last step, with its health
    sample(sim);
    publish(sim);
  }
  const bool stoppedUnhealthy = r.status == RunStatus::Stopped && unhealthy;
  if (stoppedUnhealthy && snapshotStep != sim.step()) write(sim);  // the state it stopped at; it never resumes
  if (sim.rank() == 0 && (r.status == RunStatus::Completed || stoppedUnhealthy)) fs::remove(checkpoint);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Exchange figures over all ranks (docs/scaling.md).
  const auto& c = sim.counters();
  const std::uint64_t owned = mpi::sumOverRanks(MPI_COMM_WORLD, c.ownedAtRebuilds);
  const std::uint64_t halo = mpi::sumOverRanks(MPI_COMM_WORLD, c.haloAtRebuilds);
  const std::uint64_t bytes = mpi::sumOverRanks(MPI_COMM_WORLD, c.bytesSent);
  const std::uint64_t migrated = mpi::sumOverRanks(MPI_COMM_WORLD, c.migrated);
  const double evalMax = mpi::maxOverRanks(MPI_COMM_WORLD, c.evaluationCpuSeconds);
  double evalSum = 0;
  MPI_Allreduce(&c.evaluationCpuSeconds, &evalSum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  // The pair evaluations of each rank's last step (halo pairs included): the work balance.
  const auto pairs = static_cast<double>(sim.lastPairEvaluations());
  const double pairsMax = mpi::maxOverRanks(MPI_COMM_WORLD, pairs);
  double pairsSum = 0;
  MPI_Allreduce(&pairs, &pairsSum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double exchangeWallMax = mpi::maxOverRanks(MPI_COMM_WORLD, c.exchangeWallSeconds);
  const double exchangeCpuMax = mpi::maxOverRanks(MPI_COMM_WORLD, c.exchangeCpuSeconds);
  const double stepWallMax = mpi::maxOverRanks(MPI_COMM_WORLD, c.stepWallSeconds);
  const double stepExchangeMax = mpi::maxOverRanks(MPI_COMM_WORLD, c.stepExchangeWallSeconds);
  const double outputWallMax = mpi::maxOverRanks(MPI_COMM_WORLD, outputWall);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const long long peakRssKb = usage.ru_maxrss;
  std::vector<long long> peakRss(static_cast<std::size_t>(sim.ranks()));
  MPI_Gather(&peakRssKb, 1, MPI_LONG_LONG, peakRss.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  const int rc = r.status == RunStatus::Completed ? 0 : stoppedUnhealthy ? 6 : (r.status == RunStatus::Stopped ? 5 : 4);
  if (sim.rank() != 0) return rc;
  const std::int64_t steps = sim.step() - step0;
  const double haloFraction = owned ? double(halo) / double(owned) : 0.0;
  std::ostringstream js;
  js << "{\"ranks\": " << sim.ranks() << ", \"particles\": " << sim.setup().particles.size() << ", \"steps\": " << steps
     << ", \"wall_seconds\": " << wall << ", \"rebuilds\": " << c.rebuilds << ", \"migrated\": " << migrated
     << ", \"halo_per_owned\": " << haloFraction << ", \"halo_depth_cutoffs\": " << sim.haloDepth()
     << ", \"per_pass_halo\": " << (sim.perPassHalo() ? "true" : "false")
     << ", \"exchange_wall_seconds_max_rank\": " << exchangeWallMax
     << ", \"exchange_cpu_seconds_max_rank\": " << exchangeCpuMax
     << ", \"steps_wall_seconds_max_rank\": " << stepWallMax
     << ", \"steps_exchange_wall_seconds_max_rank\": " << stepExchangeMax
     << ", \"balance\": \"" << (o.balanceParticles ? "particles" : "work") << "\""
     << ", \"pair_evaluations_max_over_mean\": " << (pairsSum > 0 ? pairsMax * sim.ranks() / pairsSum : 0.0)
     << ", \"step_cpu_seconds_max_rank\": " << evalMax << ", \"step_cpu_seconds_all_ranks\": " << evalSum
     << ", \"health_samples\": " << health.samples() << ", \"health_wall_seconds\": " << health.sampleSeconds()
     << ", \"parallel_output\": " << (parallelOutput ? "true" : "false")
     << ", \"output_wall_seconds_max_rank\": " << outputWallMax << ", \"peak_rss_kb_by_rank\": [";
  for (std::size_t q = 0; q < peakRss.size(); ++q) js << (q ? ", " : "") << peakRss[q];
  js << "]"
     << ", \"bytes_sent\": " << bytes << ", \"bytes_per_step\": " << (steps ? double(bytes) / double(steps) : 0.0)
     << "}";
  if (!o.stats.empty()) std::ofstream(o.stats) << js.str() << "\n";
  if (stoppedUnhealthy) {
    std::cout << server::unhealthyMessage(r.step, health.unhealthy()) << "\n";
    return rc;
  }
  if (r.status == RunStatus::Stopped) {
    std::cout << "stopped at step " << r.step << ", t = " << r.time << "; checkpoint " << checkpoint.string() << "\n";
    return rc;
  }
  if (r.status != RunStatus::Completed) {
    std::cerr << "gsph-mpi-worker: failed: step " << r.step << ", t = " << r.time << ": " << r.message
              << (r.particle >= 0 ? " (particle " + std::to_string(r.particle) + ")" : "") << "\n";
    return 4;
  }
  std::cout << "completed " << steps << " steps to t = " << r.time << " on " << sim.ranks() << " ranks; results in "
            << o.out << "\n" << js.str() << "\n";
  return 0;
}

int work(const WorkerOptions& o, int rank) {
  std::ifstream in(o.spec);
  if (!in) {
    if (rank == 0) std::cerr << "gsph-mpi-worker: cannot read " << o.spec << "\n";
    return 2;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  omp_set_num_threads(o.threads);
  RunSpec spec;
  AnySetup setup;
  std::int64_t firstIndex = 0;
  try {
    spec = server::toRunSpec(server::specFromJson(ss.str()));
    if (o.checkpoint.empty()) {
      setup = buildSetup(spec);
    } else {  // a checkpoint of any rank count (or of gsphd): the run continues from it
      setup = io::loadCheckpoint(o.checkpoint, spec);
      firstIndex = io::readHeader(o.checkpoint).snapshotIndex;
    }
  } catch (const std::exception& e) {
    if (rank == 0) std::cerr << "gsph-mpi-worker: invalid spec: " << e.what() << "\n";
    return 3;
  }
  if (rank == 0) fs::create_directories(o.out);
  return std::visit([&](auto& s) { return runOn(std::move(s), spec, o, firstIndex); }, setup);
}

}  // namespace

int main(int argc, char** argv) {
  gsph::useTransparentHugePages(argv);
  gsph::keepFreedMemoryForReuse();
  // SIGTERM is taken as a stop request (termRequested): blocked before MPI starts its threads.
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, nullptr);
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int rc = 0;
  try {
    rc = work(parse(argc, argv), rank);
  } catch (const std::exception& e) {
    std::cerr << ("gsph-mpi-worker (rank " + std::to_string(rank) + "): " + e.what() + "\n") << std::flush;
    MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks would wait for this one forever
  }
  MPI_Finalize();
  return rc;
}
