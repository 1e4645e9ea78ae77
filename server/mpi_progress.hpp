// The lines gsph-mpi-worker's rank 0 writes on its standard output for gsphd (one event per
// line, key=value pairs, numbers with 17 significant digits so they round-trip):
//   gsph-ranks pids=P0,P1,...                         once, after start-up (the ranks' process ids)
//   gsph-progress step=N t=T dt=DT t_end=TE wall=W mass=... (the Diagnostics fields)
//   gsph-snapshot index=I step=N t=T                  after snapshot_I.h5 was written
//   gsph-checkpoint index=I step=N t=T                after checkpoint.h5 was written
//   gsph-health step=N t=T noise=... (the HealthSample fields)  after each health sample, before
//                                                     the progress line that carries it
// Other lines (mpirun's, the worker's summary) are not events.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "job_runner.hpp"

namespace gsph::server {

struct WorkerEvent {
  enum class Kind { Ranks, Progress, Snapshot, Checkpoint, Health };
  Kind kind = Kind::Progress;
  ProgressInfo progress;         // Progress: step, t, dt, tEnd, wallTime, diagnostics; others: step, t
  std::int64_t index = 0;        // Snapshot, Checkpoint: the snapshot index
  std::vector<long long> pids;   // Ranks
  HealthSample health;           // Health (progress: step, t)
};

std::string progressLine(const ProgressInfo& p);
std::string snapshotLine(std::int64_t index, std::int64_t step, double t);
std::string checkpointLine(std::int64_t index, std::int64_t step, double t);
std::string ranksLine(const std::vector<long long>& pids);
std::string healthLine(const HealthSample& h);

// The event of one line; nullopt for a line that is not one (or is malformed).
std::optional<WorkerEvent> parseWorkerLine(const std::string& line);

}  // namespace gsph::server
