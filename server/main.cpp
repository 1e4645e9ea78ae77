// gsphd: the gsph job server, and `gsphd run SPEC.json -o DIR`, the same run without a server.
#include <CLI/CLI.hpp>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

#include "convert.hpp"
#include "gsph/analysis/run_verdict.hpp"
#include "gsph/errors.hpp"
#include "gsph/io/snapshot.hpp"
#include "gsph/memory_policy.hpp"
#include "gsph/setup/setup.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "server_app.hpp"

namespace {

// Whether this build has gsph-mpi-worker (GSPH_MPI); set by server/CMakeLists.txt.
#ifndef GSPH_WITH_MPI_WORKER
#define GSPH_WITH_MPI_WORKER 0
#endif

// Splits --mpi-args on whitespace.
std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

int runOffline(const std::string& specFile, const std::string& outDir, int threads,
               const gsph::server::MpiLaunch& launch) {
  using namespace gsph::server;
  std::ifstream in(specFile);
  if (!in) {
    std::cerr << "gsphd run: cannot read " << specFile << "\n";
    return 2;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  gsph::RunSpec spec;
  std::optional<gsph::AnySetup> setup;
  omp_set_num_threads(threads);  // before the set-up's parallel loops (stability probe)
  try {
    spec = toRunSpec(specFromJson(ss.str()));
    setup = gsph::buildSetup(spec);  // validate before touching the output directory
    std::cout << "stability: "
              << gsph::runVerdict(*setup, spec.interpolation, gsph::initialPressureSigns(*setup)).summary() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "gsphd run: invalid spec: " << e.what() << "\n";
    return 3;
  }
  RunHooks hooks;
  hooks.threads = threads;
  RunResult r;
  if (spec.ranks > 1) {  // gsph-mpi-worker under mpirun, the same files (mpi_launch.hpp)
    if (const std::string why = whyNoRanks(launch, spec.ranks); !why.empty()) {
      std::cerr << "gsphd run: ranks: " << why << "\n";
      return 3;
    }
    r = runSpecOnRanks(spec, ss.str(), outDir, false, {}, hooks, launch,
                       [](const std::string& line) { std::cerr << line << "\n"; });
  } else {
    r = runSpec(spec, outDir, false, {}, hooks, std::move(setup));
  }
  if (r.end != RunEnd::Completed) {
    // stop_on_instability: the snapshots so far and one of the moment it stopped stay in outDir.
    std::cerr << "gsphd run: failed: " << r.message << "\n";
    return 4;
  }
  std::cout << "completed " << r.step << " steps to t = " << r.time << "; results in " << outDir << "\n";
  for (const std::string& w : r.health.warnings(spec.healthThresholds)) std::cout << "warning: " << w << "\n";
  for (const std::string& n : r.health.fallbackNotes()) std::cout << "note: " << n << "\n";
  for (const auto& f : resultFiles(outDir)) std::cout << "  " << f << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  gsph::useTransparentHugePages(argv);
  gsph::keepFreedMemoryForReuse();
  using namespace gsph::server;
  CLI::App app{"gsphd: Godunov SPH job server (gRPC, package gsph.v1)"};
  ServerOptions o;
  std::string dataDir = "gsph-data";
  std::string logLevel = "info";
  app.add_option("--address", o.address, "listen address host:port (port 0: any free port)")->capture_default_str();
  app.add_option("--data-dir", dataDir, "directory of the job database, results and checkpoints")->capture_default_str();
  app.add_option("--workers", o.manager.workers, "jobs run at the same time")->capture_default_str()->check(CLI::Range(1, 256));
  app.add_option("--threads-per-job", o.manager.threadsPerJob, "OpenMP threads of each job")
      ->capture_default_str()->check(CLI::Range(1, 1024));
  app.add_option("--queue-limit", o.manager.queueLimit, "queued jobs accepted before RESOURCE_EXHAUSTED")->capture_default_str();
  app.add_option("--max-particles", o.manager.maxParticles, "particle limit per job")->capture_default_str();
  app.add_option("--max-wall-time", o.manager.maxWallTime, "wall seconds per job, 0: unlimited")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--checkpoint-interval", o.manager.checkpointInterval, "wall seconds between checkpoints, 0: only at shutdown")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--progress-period", o.manager.progressPeriod, "wall seconds between progress events")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--token", o.token, "require 'authorization: Bearer TOKEN' (default: $GSPH_TOKEN)")->envname("GSPH_TOKEN");
  std::string tokensFile;
  app.add_option("--tokens-file", tokensFile,
                 "more tokens, one per line: NAME SECRET [QUOTA_BYTES] (each name sees only its own inputs)")
      ->check(CLI::ExistingFile);
  app.add_option("--input-quota-bytes", o.inputQuotaBytes, "stored input bytes per token name, 0: no limit")
      ->capture_default_str();
  app.add_option("--tls-cert", o.tlsCert, "PEM certificate chain (TLS with --tls-key)")->check(CLI::ExistingFile);
  app.add_option("--tls-key", o.tlsKey, "PEM private key")->check(CLI::ExistingFile);
  app.add_flag("--insecure", o.insecure, "allow a non-loopback --address without a token (anyone who reaches the port may submit)");
  app.add_option("--max-message-bytes", o.maxMessageBytes, "largest request message accepted")
      ->capture_default_str()->check(CLI::Range(1024, 64 << 20));
  app.add_option("--max-streams-per-client", o.maxStreamsPerClient, "open watch / fetch / upload streams per client host")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--max-threads", o.maxThreads, "RPC threads; calls beyond get RESOURCE_EXHAUSTED")
      ->capture_default_str()->check(CLI::Range(4, 100000));
  app.add_option("--max-dry-runs", o.manager.maxDryRuns, "dry runs at once (SubmitJob dry_run); beyond: RESOURCE_EXHAUSTED")
      ->capture_default_str()->check(CLI::Range(1, 1024));
  app.add_option("--max-input-bytes", o.maxInputBytes, "largest input file accepted by UploadInput")
      ->capture_default_str()->check(CLI::PositiveNumber);
  MpiLaunch& mpi = o.manager.mpi;
  mpi = defaultMpiLaunch("/proc/self/exe", GSPH_WITH_MPI_WORKER != 0);
  std::string mpiArgs;
  app.add_option("--mpirun", mpi.mpirun, "mpirun of jobs with ranks > 1 (a path, or a name looked up in PATH)")
      ->capture_default_str();
  app.add_option("--hostfile", mpi.hostfile, "passed to mpirun as --hostfile for jobs with ranks > 1")
      ->check(CLI::ExistingFile);
  app.add_option("--mpi-args", mpiArgs, "more mpirun arguments, split on whitespace, before the program");
  app.add_option("--mpi-worker", mpi.worker, "gsph-mpi-worker of jobs with ranks > 1 (default: next to gsphd)")
      ->capture_default_str();
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error")->capture_default_str();
  std::string simd = "auto";
  app.add_option("--simd", simd,
                 "pair kernels' instruction set: auto (the best this CPU has) or baseline (the portable path of "
                 "any x86-64); results are the same bit for bit")
      ->capture_default_str()->check(CLI::IsMember({"auto", "baseline"}));

  auto* run = app.add_subcommand("run", "run one spec offline (no server) into a directory, same files as a job");
  std::string specFile, outDir = "gsph-out";
  int offlineThreads = 1;
  run->add_option("spec", specFile, "job spec, JSON (protobuf mapping of gsph.v1.JobSpec)")->required();
  run->add_option("-o,--output", outDir, "output directory")->capture_default_str();
  run->add_option("--threads", offlineThreads, "OpenMP threads (use the server's --threads-per-job for identical files)")
      ->capture_default_str()->check(CLI::Range(1, 1024));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_level(spdlog::level::from_str(logLevel));
  gsph::restrictSimdToBaseline(simd == "baseline");
  mpi.args = words(mpiArgs);
  if (*run) {
    try {
      return runOffline(specFile, outDir, offlineThreads, mpi);
    } catch (const std::exception& e) {
      std::cerr << "gsphd run: " << e.what() << "\n";
      return 1;
    }
  }

  // SIGINT / SIGTERM are taken by sigwait below: block them before any thread starts.
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  o.manager.dataDir = dataDir;
  try {
    if (!tokensFile.empty()) o.tokens = readTokensFile(tokensFile);
  } catch (const std::exception& e) {
    std::cerr << "gsphd: " << e.what() << "\n";
    return 2;
  }
  spdlog::info("pair kernels: {} instructions", gsph::simdTargetName());
  if (!gsph::io::hdf5IsThreadSafe()) {  // jobs write their files from their own threads
    std::cerr << "gsphd: this build's HDF5 library is not thread-safe (the parallel HDF5 is not); "
                 "build gsphd with the serial libhdf5-dev\n";
    return 1;
  }
  if (const std::string why = whyNoRanks(mpi, 2); !why.empty()) spdlog::info("jobs with ranks > 1 are refused: {}", why);
  else spdlog::info("jobs with ranks > 1 run {} under {}", mpi.worker.string(), findProgram(mpi.mpirun));
  if (mpi.asRoot)
    spdlog::info("running as root: mpirun of jobs with ranks > 1 gets OMPI_ALLOW_RUN_AS_ROOT=1 and "
                 "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 in its own environment (Open MPI refuses root otherwise)");
  try {
    ServerApp server(o);
    std::cout << "gsphd listening on port " << server.port() << std::endl;
    int sig = 0;
    sigwait(&sigs, &sig);
    spdlog::info("received signal {}", sig);
    server.shutdown();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
