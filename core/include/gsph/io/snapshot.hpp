// HDF5 snapshots and checkpoints of a run, with an XDMF sidecar for ParaView (docs/hdf5_schema.md).
// A snapshot holds the particle fields of one output time and every run parameter as attributes;
// a checkpoint is a snapshot plus the leapfrog state (last accelerations, max|div v|) that lets
// a run continue bit-identically (SimulationSetup::restartAcceleration / restartMaxDivV).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gsph/engine.hpp"
#include "gsph/run_spec.hpp"
#include "gsph/simulation.hpp"

namespace gsph::io {

enum class SnapshotKind { Snapshot, Checkpoint };

// Root attributes of a snapshot file.
struct SnapshotHeader {
  SnapshotKind kind = SnapshotKind::Snapshot;
  int dimension = 0;
  std::int64_t particleCount = 0;
  double time = 0;
  std::int64_t step = 0;
  std::int64_t snapshotIndex = 0;  // index of this output (snapshots) / of the next output (checkpoints)
};

// What a snapshot records of a run: its particles, its setup (the run attributes), clock and
// leapfrog state; of a Simulation<D>, or of the particles a distributed run gathered.
template <int D>
struct SnapshotState {
  const ParticleSet<D>& particles;
  const SimulationSetup<D>& setup;
  double time = 0;
  std::int64_t step = 0;
  double maxDivV = 0;
  // Which fields the run has, where particles may be empty (a rank's rows of a parallel file):
  // one particle of the run; null: the particles themselves.
  const ParticleSet<D>* shape = nullptr;
};

// Writes the state of sim to path (overwriting) and, for snapshots, path with extension .xmf.
// The file is written to a temporary name and renamed, so a reader never sees half a file.
template <int D>
void writeSnapshot(const std::filesystem::path& path, const Simulation<D>& sim, const RunSpec& spec,
                   SnapshotKind kind, std::int64_t snapshotIndex);
template <int D>
void writeSnapshot(const std::filesystem::path& path, const SnapshotState<D>& state, const RunSpec& spec,
                   SnapshotKind kind, std::int64_t snapshotIndex);
void writeSnapshot(const std::filesystem::path& path, const Engine& engine, const RunSpec& spec, SnapshotKind kind,
                   std::int64_t snapshotIndex);

SnapshotHeader readHeader(const std::filesystem::path& path);

// Whether the HDF5 library this program runs with serialises calls from several threads (Debian's
// serial HDF5 does, the parallel one does not).
bool hdf5IsThreadSafe();

// Rebuilds the run of spec from a checkpoint: the setup of buildSetup(spec) with positions,
// velocities (and every other time-integrated field), time, step and leapfrog state replaced.
// Throws std::runtime_error if the file does not belong to this spec (dimension, ids).
AnySetup loadCheckpoint(const std::filesystem::path& path, const RunSpec& spec);
// The same into a setup already built from the spec (the service builds each job's setup once).
AnySetup loadCheckpoint(const std::filesystem::path& path, AnySetup setup);

// One dataset read back as doubles (integers converted), row-major, with its shape.
struct Dataset {
  std::vector<std::uint64_t> shape;
  std::vector<double> values;
};
Dataset readDataset(const std::filesystem::path& path, const std::string& name);
// Names of the datasets in the root group, sorted.
std::vector<std::string> datasetNames(const std::filesystem::path& path);

}  // namespace gsph::io
