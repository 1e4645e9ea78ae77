// The content of a snapshot file (docs/hdf5_schema.md) written into an HDF5 file that the caller
// opened: the serial writer's in-memory file (io/snapshot.hpp), or a file that every rank of a
// distributed run opened with MPI-IO (core/mpi, parallel_snapshot.hpp). No MPI here.
#pragma once
#include <cstdint>
#include <filesystem>

#include "gsph/io/snapshot.hpp"

namespace gsph::io {

using HdfId = std::int64_t;  // hid_t of HDF5 1.10 (checked in snapshot.cpp)

// The rows of the file's particle datasets that this process holds: particles are rows
// [first, first + n) of total (one process: first 0, total n).
struct SnapshotRows {
  std::uint64_t first = 0;
  std::uint64_t total = 0;
};

struct SnapshotContent {
  bool hasStress = false, hasEvolved = false;  // optional fields written (for the XDMF sidecar)
};

// Root attributes, the particle datasets (this process's rows of them) and the group /run.
// Every process sharing a parallel file calls it with the same state but its own particles:
// the metadata calls are collective and their arguments identical, the data writes use dxpl.
template <int D>
SnapshotContent writeSnapshotContent(HdfId file, HdfId dxpl, const SnapshotState<D>& state, const RunSpec& spec,
                                     SnapshotKind kind, std::int64_t snapshotIndex, SnapshotRows rows);

// A file creation list that records no modification times, so equal states give equal files.
HdfId snapshotCreationList();

// The XDMF sidecar of snapshot h5 (n particles), beside it with extension .xmf.
void writeSnapshotXdmf(const std::filesystem::path& h5, int dimension, std::uint64_t n, double time,
                       const SnapshotContent& content);

}  // namespace gsph::io
