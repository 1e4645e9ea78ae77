// Writing HDF5 snapshots / checkpoints and their XDMF sidecars (see io/snapshot.hpp,
// docs/hdf5_schema.md; reading: io/snapshot_read.cpp). The particle fields are one table,
// particleFields<D>() (io/snapshot_hdf5.hpp): adding an optional field is one row (a field a
// ParticleSet does not have, or leaves empty, is simply not written).
#include "gsph/io/snapshot.hpp"
#include "gsph/io/snapshot_content.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <functional>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "gsph/setup/setup.hpp"
#include "snapshot_hdf5.hpp"

namespace gsph::io {

using namespace hdf5;

namespace {

// Writes column c as rows [first, first + n) of dataset name, total rows (one process: all of them).
void writeColumn(hid_t file, hid_t dxpl, const SnapshotRows& rows, const std::string& name, const Column& c,
                 const std::string& unit, const std::string& doc) {
  std::vector<hsize_t> fileShape = c.shape;
  fileShape[0] = rows.total;
  Hid space(H5Screate_simple(int(fileShape.size()), fileShape.data(), nullptr), H5Sclose, "space " + name);
  Hid dcpl = noTimes(H5P_DATASET_CREATE);
  Hid ds(H5Dcreate2(file, name.c_str(), c.type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, "create " + name);
  const hsize_t n = c.shape[0];
  if (rows.first == 0 && n == rows.total) {  // the whole dataset
    if (n > 0) check(H5Dwrite(ds, c.type, H5S_ALL, H5S_ALL, dxpl, c.bytes.data()), "write " + name);
  } else {  // a parallel file: every process takes part in the (collective) write, with or without rows
    std::vector<hsize_t> start(fileShape.size(), 0), memShape = c.shape;
    start[0] = rows.first;
    memShape[0] = std::max<hsize_t>(n, 1);
    Hid mem(H5Screate_simple(int(memShape.size()), memShape.data(), nullptr), H5Sclose, "memory space " + name);
    if (n > 0) {
      check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, c.shape.data(), nullptr), "rows of " + name);
    } else {
      check(H5Sselect_none(space), "no rows of " + name);
      check(H5Sselect_none(mem), "no rows of " + name);
    }
    static const unsigned char none = 0;
    check(H5Dwrite(ds, c.type, mem, space, dxpl, n > 0 ? static_cast<const void*>(c.bytes.data()) : &none),
          "write " + name);
  }
  writeStringAttr(ds, "unit", unit);
  writeStringAttr(ds, "doc", doc);
}

// Every run parameter as an attribute of group /run ("<name>.unit" beside those with units).
template <int D>
void writeRunAttributes(hid_t file, const SnapshotState<D>& sim, const RunSpec& spec, const ParticleSet<D>& shape) {
  Hid gcpl = noTimes(H5P_GROUP_CREATE);
  Hid run(H5Gcreate2(file, "run", H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, "group run");
  writeStringAttr(run, "scene", spec.scene);
  if (!spec.inputFile.empty()) writeStringAttr(run, "input_file", spec.inputFile);
  for (const ResolvedParameter& p : resolvedSceneParameters(spec)) {
    const std::string key = "scene_parameters." + p.name;
    writeAttr(run, key, p.value);
    if (!p.unit.empty()) writeStringAttr(run, key + ".unit", p.unit);
  }
  writeStringAttr(run, "method", std::string(toString(spec.method)));
  writeStringAttr(run, "interpolation", std::string(toString(spec.interpolation)));
  const InterpolationRule& rule = sim.setup.scheme.interpolation;  // what the pairs use (auto resolved)
  writeStringAttr(run, "interpolation_positive", std::string(toString(rule.positive)));
  writeStringAttr(run, "interpolation_non_positive", std::string(toString(rule.nonPositive)));
  writeAttr<std::int64_t>(run, "interpolation_safeguard", rule.safeguard ? 1 : 0);
  writeStringAttr(run, "interface_pressure", std::string(toString(spec.interfacePressure)));
  // Written where second-order states are on; absent means first (the files of first-order runs
  // stay those of the earlier schema).
  if (sim.setup.scheme.reconstruction != Reconstruction::First)  // as run (the default resolved)
    writeStringAttr(run, "reconstruction", std::string(toString(sim.setup.scheme.reconstruction)));
  writeAttr<std::int64_t>(run, "artificial_viscosity", spec.artificialViscosity ? 1 : 0);
  writeAttr<std::int64_t>(run, "allow_unstable", spec.allowUnstable ? 1 : 0);
  writeAttr(run, "kappa", sim.setup.kernel.kappa);  // effective (spec 0 = scene default)
  writeAttr(run, "cfl", sim.setup.cfl);  // effective (spec 0 = scene default)
  writeAttr(run, "t_end", spec.tEnd);
  writeStringAttr(run, "t_end.unit", "time");
  writeAttr(run, "output_interval", spec.outputInterval);
  writeStringAttr(run, "output_interval.unit", "time");
  const auto& s = sim.setup;
  writeAttr(run, "h", s.kernel.h);
  writeStringAttr(run, "h.unit", "length");
  writeAttr(run, "cs", s.eos.Cs);
  writeStringAttr(run, "cs.unit", "length/time");
  writeAttr(run, "rho0_eos", s.eos.rho0);
  writeStringAttr(run, "rho0_eos.unit", "mass/length^D");
  writeAttr(run, "dx", s.dx);
  writeStringAttr(run, "dx.unit", "length");
  if (s.material) {
    writeAttr(run, "youngs_modulus", s.material->E);
    writeAttr(run, "poisson_ratio", s.material->nu);
    writeAttr(run, "material_rho0", s.material->rho0);
  }
  writeAttr<std::int64_t>(run, "continuity_density", shape.evolvesDensity() ? 1 : 0);
  writeAttr<std::int64_t>(run, "gradient_correction", static_cast<std::int64_t>(sim.setup.velocityGradientCorrection));
  writeAttr(run, "shear_damping", sim.setup.scheme.shearDamping);
  writeAttr(run, "box_lower", s.box.lower.data(), D);
  writeAttr(run, "box_length", s.box.length.data(), D);
  std::int64_t periodic[D];
  for (int k = 0; k < D; ++k) periodic[k] = s.box.periodic[k] ? 1 : 0;
  writeAttr(run, "box_periodic", periodic, D);
}

void writeXdmf(const std::filesystem::path& h5, int D, std::size_t n, double time, bool hasStress, bool hasEvolved) {
  const std::string file = h5.filename().string();
  const std::string geometry = D == 3 ? "position" : "position_xyz";
  std::ofstream x(std::filesystem::path(h5).replace_extension(".xmf"));
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Uniform\">\n"
    << "   <Time Value=\"" << std::setprecision(17) << time << "\"/>\n"
    << "   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
    << "   <Geometry GeometryType=\"XYZ\">\n    <DataItem Dimensions=\"" << n
    << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/" << geometry
    << "</DataItem>\n   </Geometry>\n";
  auto attr = [&](const std::string& name, const std::string& type, const std::string& dims, const std::string& num,
                  int prec) {
    x << "   <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n    <DataItem Dimensions=\""
      << dims << "\" NumberType=\"" << num << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << file << ":/" << name
      << "</DataItem>\n   </Attribute>\n";
  };
  const std::string nd = std::to_string(n) + " " + std::to_string(D);
  attr("velocity", D == 1 ? "Scalar" : "Vector", D == 1 ? std::to_string(n) + " 1" : nd, "Float", 8);
  for (const char* s : {"density", "pressure", "mass", "h"}) attr(s, "Scalar", std::to_string(n), "Float", 8);
  attr("ids", "Scalar", std::to_string(n), "Int", 8);
  attr("fixed", "Scalar", std::to_string(n), "UChar", 1);
  if (hasStress) attr("stress_deviatoric", D == 3 ? "Tensor" : "Matrix", nd + " " + std::to_string(D), "Float", 8);
  if (hasEvolved) attr("density_evolved", "Scalar", std::to_string(n), "Float", 8);
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
}

}  // namespace

static_assert(std::is_same_v<hid_t, HdfId>, "io::HdfId must be HDF5's hid_t");

bool hdf5IsThreadSafe() {
  hbool_t threadSafe = false;
  return H5is_library_threadsafe(&threadSafe) >= 0 && threadSafe;
}

HdfId snapshotCreationList() {  // the caller closes it
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  if (fcpl < 0 || H5Pset_obj_track_times(fcpl, 0) < 0) {
    if (fcpl >= 0) H5Pclose(fcpl);
    throw std::runtime_error("HDF5: file creation list failed");
  }
  return fcpl;
}

void writeSnapshotXdmf(const std::filesystem::path& h5, int dimension, std::uint64_t n, double time,
                       const SnapshotContent& content) {
  writeXdmf(h5, dimension, n, time, content.hasStress, content.hasEvolved);
}

template <int D>
SnapshotContent writeSnapshotContent(HdfId file, HdfId dxpl, const SnapshotState<D>& sim, const RunSpec& spec,
                                     SnapshotKind kind, std::int64_t snapshotIndex, SnapshotRows rows) {
  const ParticleSet<D>& p = sim.particles;
  const std::size_t n = p.size();
  SnapshotContent content;
  writeStringAttr(file, "format", "gsph-snapshot");
  writeAttr<std::int64_t>(file, "format_version", 1);
  writeStringAttr(file, "kind", kind == SnapshotKind::Checkpoint ? "checkpoint" : "snapshot");
  writeAttr<std::int64_t>(file, "dimension", D);
  writeAttr<std::int64_t>(file, "particle_count", std::int64_t(rows.total));
  writeAttr(file, "time", sim.time);
  writeStringAttr(file, "time.unit", "time");
  writeAttr<std::int64_t>(file, "step", sim.step);
  writeAttr<std::int64_t>(file, "snapshot_index", snapshotIndex);
  writeStringAttr(file, "units",
                  "a run's own length, time and mass units; scenes use box length 1, lattice density 1, Cs as given");
  auto column = [&](const std::string& name, const Column& c, const std::string& unit, const std::string& doc) {
    writeColumn(file, dxpl, rows, name, c, unit, doc);
  };
  // A field is written where the run has it; a process of a parallel file without particles
  // learns that from the run's shape (shape: one particle of the run, or the particles).
  const ParticleSet<D>& shape = sim.shape ? *sim.shape : p;
  for (const auto& f : particleFields<D>()) {
    if (!f.present(shape)) continue;
    column(f.name, f.get(p), f.unit, f.doc);
    if (f.name == "stress_deviatoric") content.hasStress = true;
    if (f.name == "density_evolved") content.hasEvolved = true;
  }
  column("h", filled(n, sim.setup.kernel.h), "length", "smoothing length h");
  std::vector<std::uint8_t> fixed(n, 0);
  for (std::size_t i = 0; i < n; ++i) fixed[i] = p.isFixed(i) ? 1 : 0;
  column("fixed", toColumn<D>(fixed), "", "1: clamped particle");
  if constexpr (D < 3) {
    Column xyz;
    xyz.shape = {n, 3};
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) append(xyz, k < D ? p.x[i][k] : 0.0);
    column("position_xyz", xyz, "length", "positions padded with zeros to 3-D (for ParaView)");
  }
  if (kind == SnapshotKind::Checkpoint) {
    column("acceleration", toColumn<D>(p.a), "length/time^2", "last accelerations (leapfrog state)");
    if (shape.isSolid()) column("stress_rate", toColumn<D>(p.dSdt), "stress/time", "last dS/dt (leapfrog state)");
    if (shape.evolvesDensity())
      column("density_rate", toColumn<D>(p.drhodt), "mass/(length^D time)", "last drho/dt (leapfrog state)");
    writeAttr(file, "max_div_v", sim.maxDivV);
  }
  writeRunAttributes(file, sim, spec, shape);
  return content;
}

template <int D>
void writeSnapshot(const std::filesystem::path& path, const SnapshotState<D>& sim, const RunSpec& spec,
                   SnapshotKind kind, std::int64_t snapshotIndex) {
  const std::size_t n = sim.particles.size();
  const std::filesystem::path tmp = std::filesystem::path(path).concat(".tmp");
  SnapshotContent content;
  std::vector<char> image;
  {
    Hid fcpl = noTimes(H5P_FILE_CREATE);
    // Built in memory (core driver, no backing store) and written below by us: a full or
    // failing disk then fails our write, never an HDF5 flush or close (HDF5 1.10 keeps a file
    // whose close failed and crashes at exit closing it again).
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_fapl_core(fapl, 1 << 20, 0), "set_fapl_core");
    Hid file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose, "create " + tmp.string());
    content = writeSnapshotContent(file, H5P_DEFAULT, sim, spec, kind, snapshotIndex, {0, n});
    check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5: file image of " + tmp.string() + " failed");
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file, image.data(), image.size()) != size)
      throw std::runtime_error("HDF5: file image of " + tmp.string() + " failed");
  }
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(image.data(), static_cast<std::streamsize>(image.size()));
    out.close();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string() + " (" + std::to_string(image.size()) + " bytes): " + why);
    }
  }
  std::filesystem::rename(tmp, path);
  if (kind == SnapshotKind::Snapshot) writeSnapshotXdmf(path, D, n, sim.time, content);
}

template <int D>
void writeSnapshot(const std::filesystem::path& path, const Simulation<D>& sim, const RunSpec& spec,
                   SnapshotKind kind, std::int64_t snapshotIndex) {
  writeSnapshot(path, SnapshotState<D>{sim.particles(), sim.setup(), sim.time(), sim.step(), sim.maxDivV()}, spec,
                kind, snapshotIndex);
}

#define GSPH_INSTANTIATE(D)                                                                                   \
  template SnapshotContent writeSnapshotContent<D>(HdfId, HdfId, const SnapshotState<D>&, const RunSpec&,    \
                                                   SnapshotKind, std::int64_t, SnapshotRows);                \
  template void writeSnapshot<D>(const std::filesystem::path&, const SnapshotState<D>&, const RunSpec&,      \
                                 SnapshotKind, std::int64_t);                                                 \
  template void writeSnapshot<D>(const std::filesystem::path&, const Simulation<D>&, const RunSpec&, SnapshotKind, \
                                 std::int64_t);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

void writeSnapshot(const std::filesystem::path& path, const Engine& engine, const RunSpec& spec, SnapshotKind kind,
                   std::int64_t snapshotIndex) {
  engine.visit([&](const auto& sim) { writeSnapshot(path, sim, spec, kind, snapshotIndex); });
}

}  // namespace gsph::io
