// Snapshots and checkpoints of a distributed run written by all its ranks into one file through
// parallel HDF5 (MPI-IO, libhdf5-openmpi-dev): the file and schema of io::writeSnapshot, each rank
// writing its block of rows (DistributedSimulation::gatherBlock), so no rank holds every particle.
#pragma once
#include <filesystem>

#include "gsph/io/snapshot.hpp"
#include "gsph/mpi/distributed_simulation.hpp"

namespace gsph::mpi {

// Whether this build's HDF5 is parallel (otherwise writeParallelSnapshot throws).
bool parallelSnapshotsAvailable();

// Collective. Writes path (through path.tmp, renamed by rank 0) and, for snapshots, its XDMF
// sidecar, with the content io::writeSnapshot gives the gathered particles.
template <int D>
void writeParallelSnapshot(const std::filesystem::path& path, const DistributedSimulation<D>& sim,
                           const RunSpec& spec, io::SnapshotKind kind, std::int64_t snapshotIndex);

}  // namespace gsph::mpi
