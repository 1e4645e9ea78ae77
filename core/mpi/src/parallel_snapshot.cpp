// Parallel snapshot writer (see mpi/parallel_snapshot.hpp). The root attributes, datasets and
// /run group are created by every rank with the same arguments (HDF5's metadata calls are
// collective); the rows are written with collective MPI-IO transfers, each rank its own block.
#include "gsph/mpi/parallel_snapshot.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <string>

#include "gsph/io/snapshot_content.hpp"

namespace gsph::mpi {

#ifdef H5_HAVE_PARALLEL
bool parallelSnapshotsAvailable() { return true; }

namespace {
// Closes an HDF5 id at scope exit.
struct Closer {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Closer() {
    if (id >= 0) close(id);
  }
};
void check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("parallel HDF5: " + what + " failed");
}
}  // namespace

template <int D>
void writeParallelSnapshot(const std::filesystem::path& path, const DistributedSimulation<D>& sim,
                           const RunSpec& spec, io::SnapshotKind kind, std::int64_t snapshotIndex) {
  const ParticleSet<D> block = sim.gatherBlock();
  const io::SnapshotRows rows{sim.blockStart(sim.rank()), sim.blockStart(sim.ranks())};
  const io::SnapshotState<D> state{block, sim.setup(), sim.time(), sim.step(), sim.maxDivV(), &sim.shape()};
  const std::filesystem::path tmp = std::filesystem::path(path).concat(".tmp");
  io::SnapshotContent content;
  {
    Closer fcpl{io::snapshotCreationList(), H5Pclose};
    Closer fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
    check(fapl.id >= 0 && H5Pset_fapl_mpio(fapl.id, sim.communicator(), MPI_INFO_NULL) >= 0, "file access list");
    Closer dxpl{H5Pcreate(H5P_DATASET_XFER), H5Pclose};
    check(dxpl.id >= 0 && H5Pset_dxpl_mpio(dxpl.id, H5FD_MPIO_COLLECTIVE) >= 0, "transfer list");
    const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.id, fapl.id);
    check(file >= 0, "create " + tmp.string());
    Closer closeFile{file, H5Fclose};
    content = io::writeSnapshotContent<D>(file, dxpl.id, state, spec, kind, snapshotIndex, rows);
    closeFile.id = -1;
    check(H5Fclose(file) >= 0, "close " + tmp.string());  // collective: every rank's rows are written
  }
  if (sim.rank() != 0) return;
  std::filesystem::rename(tmp, path);
  if (kind == io::SnapshotKind::Snapshot) io::writeSnapshotXdmf(path, D, rows.total, sim.time(), content);
}
#else
bool parallelSnapshotsAvailable() { return false; }

template <int D>
void writeParallelSnapshot(const std::filesystem::path&, const DistributedSimulation<D>&, const RunSpec&,
                           io::SnapshotKind, std::int64_t) {
  throw std::logic_error("parallel snapshots: this build's HDF5 is not parallel (libhdf5-openmpi-dev)");
}
#endif

#define GSPH_INSTANTIATE(D)                                                                                  \
  template void writeParallelSnapshot<D>(const std::filesystem::path&, const DistributedSimulation<D>&,     \
                                         const RunSpec&, io::SnapshotKind, std::int64_t);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph::mpi
