// Reading snapshots and checkpoints back (see io/snapshot.hpp, docs/hdf5_schema.md).
#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "gsph/io/snapshot.hpp"
#include "gsph/setup/setup.hpp"
#include "snapshot_hdf5.hpp"

namespace gsph::io {

using namespace hdf5;

namespace {
Hid openRead(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("snapshot: no file " + path.string());
  return Hid(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path.string());
}

// Replaces the time-integrated fields, clock and leapfrog state of a fresh setup s by the checkpoint's.
template <int D>
void restoreState(hid_t file, SimulationSetup<D>& s) {
  const std::size_t n = s.particles.size();
  if (readAttr<std::int64_t>(file, "dimension") != D || readAttr<std::int64_t>(file, "particle_count") != std::int64_t(n))
    throw std::runtime_error("checkpoint: dimension or particle count differs from the spec");
  std::vector<std::int64_t> ids;
  fromDataset<D>(file, "ids", n, ids);
  if (!s.particles.id.empty() && ids != s.particles.id) throw std::runtime_error("checkpoint: particle ids differ from the spec");
  // The spec decides which optional fields exist; each one it has must be in the checkpoint.
  for (const auto& f : particleFields<D>())
    if (f.state && f.present(s.particles)) f.read(file, s.particles);
  fromDataset<D>(file, "acceleration", n, s.restartAcceleration);
  if (s.particles.isSolid()) fromDataset<D>(file, "stress_rate", n, s.restartStressRate);
  if (s.particles.evolvesDensity()) fromDataset<D>(file, "density_rate", n, s.restartDensityRate);
  s.restartMaxDivV = readAttr<double>(file, "max_div_v");
  s.time = readAttr<double>(file, "time");
  s.step = readAttr<std::int64_t>(file, "step");
}
}  // namespace

SnapshotHeader readHeader(const std::filesystem::path& path) {
  Hid file = openRead(path);
  if (readStringAttr(file, "format") != "gsph-snapshot") throw std::runtime_error("snapshot: not a gsph snapshot");
  SnapshotHeader h;
  h.kind = readStringAttr(file, "kind") == "checkpoint" ? SnapshotKind::Checkpoint : SnapshotKind::Snapshot;
  h.dimension = int(readAttr<std::int64_t>(file, "dimension"));
  h.particleCount = readAttr<std::int64_t>(file, "particle_count");
  h.time = readAttr<double>(file, "time");
  h.step = readAttr<std::int64_t>(file, "step");
  h.snapshotIndex = readAttr<std::int64_t>(file, "snapshot_index");
  return h;
}

AnySetup loadCheckpoint(const std::filesystem::path& path, const RunSpec& spec) {
  return loadCheckpoint(path, buildSetup(spec));
}

AnySetup loadCheckpoint(const std::filesystem::path& path, AnySetup setup) {
  Hid file = openRead(path);
  if (readStringAttr(file, "kind") != "checkpoint") throw std::runtime_error("snapshot: " + path.string() + " is not a checkpoint");
  std::visit([&](auto& s) { restoreState(file, s); }, setup);
  return setup;
}

Dataset readDataset(const std::filesystem::path& path, const std::string& name) {
  Hid file = openRead(path);
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) throw std::runtime_error("snapshot: missing dataset " + name);
  Hid ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
  Hid space(H5Dget_space(ds), H5Sclose, "dataset space");
  Dataset d;
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  d.shape.assign(dims.begin(), dims.end());
  d.values.resize(H5Sget_simple_extent_npoints(space));
  if (!d.values.empty())
    check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.values.data()), "read " + name);
  return d;
}

std::vector<std::string> datasetNames(const std::filesystem::path& path) {
  Hid file = openRead(path);
  std::vector<std::string> names;
  H5Literate(
      file, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t g, const char* name, const H5L_info_t*, void* out) -> herr_t {
        H5O_info_t info;
        if (H5Oget_info_by_name(g, name, &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

}  // namespace gsph::io
