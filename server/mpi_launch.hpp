// Multi-rank jobs: a spec run by gsph-mpi-worker under mpirun (docs/service.md, "Multi-rank
// jobs"), driven like runSpec: progress from the worker's event lines (mpi_progress.hpp), stop by
// SIGTERM to mpirun's process group (mpirun forwards it to the ranks, which checkpoint and stop),
// a dead rank reported from mpirun's standard error. gRPC-free; used by the job manager and
// `gsphd run`.
#pragma once
#include <filesystem>
#include <functional>
#include <stop_token>
#include <string>
#include <vector>

#include "job_runner.hpp"

namespace gsph::server {

// Limits of JobSpec.ranks (checked by toRunSpec).
inline constexpr int kMaxRanks = 256;

struct MpiLaunch {
  bool builtWithMpi = false;         // this gsphd was built with GSPH_MPI (it has gsph-mpi-worker)
  std::string mpirun = "mpirun";     // a path, or a name looked up in PATH
  std::string hostfile;              // passed as --hostfile; empty: none
  std::vector<std::string> args;     // passed to mpirun before the program
  std::filesystem::path worker;      // gsph-mpi-worker
  bool asRoot = false;               // give mpirun Open MPI's run-as-root permission (its environment only)
};

// The launch of this process's options: mpirun from PATH, the worker next to `self` (the gsphd
// binary), asRoot when running as root.
MpiLaunch defaultMpiLaunch(const std::filesystem::path& self, bool builtWithMpi);

// "" when a job of `ranks` ranks can start; otherwise why not (for FailedPrecondition "ranks: ...").
std::string whyNoRanks(const MpiLaunch& launch, int ranks);

// A program name resolved through PATH (a name with a '/' is taken as is); "" if not found.
std::string findProgram(const std::string& name);

// The spec JSON the worker reads: the stored one with the input file as the server resolved it.
std::string workerSpecJson(const std::string& specJson, const RunSpec& spec);

// Runs the spec on spec.ranks ranks into dir, as runSpec: with resume and a checkpoint in dir it
// goes on from it, otherwise starts fresh (removing old results). hooks: onProgress (the worker's
// progress events), onFields (a frame of each new snapshot while wantFields asks), onCheckpoint,
// checkpointInterval, maxWallTime, progressPeriod, threads (per rank). The health is the worker's
// (gsph-health lines, sampled as runSpec samples it): on progress events, in RunResult::health
// (hooks.health continued), and stop_on_instability ends the run Unhealthy. log: the lines worth
// an operator's eye.
RunResult runSpecOnRanks(const RunSpec& spec, const std::string& specJson, const std::filesystem::path& dir,
                         bool resume, std::stop_token stop, const RunHooks& hooks, const MpiLaunch& launch,
                         const std::function<void(const std::string&)>& log = {});

// Why mpirun ended a run that did not complete: the rank and signal of Open MPI's "process rank K
// with PID P on node N exited on signal S (NAME)" when stderr has it, else the worker's own error
// line, else the exit status (a waitpid status). pids: the ranks' process ids, by rank, if known.
std::string mpirunFailure(const std::vector<std::string>& stderrLines, int waitStatus,
                          const std::vector<long long>& pids = {});

}  // namespace gsph::server
