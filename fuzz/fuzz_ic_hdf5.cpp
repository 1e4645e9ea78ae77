// libFuzzer: the HDF5 loader of the initial_conditions scene (core/src/scenes/initial_conditions.cpp)
// through buildSetup and the start of the run (Engine: neighbour list, first force evaluation). Structure-aware: the input is decoded into a well-formed HDF5 file whose
// datasets and attributes (names from the loader's schema, any rank, shape, type, location and
// value, NaN/Inf included) are chosen by the bytes, so the fuzzer exercises the loader's checks
// rather than libhdf5's own parser. Encoding (fuzz/make_ic_seeds.py writes seeds):
//   byte 0: spec.dimension % 4; byte 1: bit 0 allow_unstable, bits 1-2 interpolation (auto, linear,
//   cubic, quintic), bits 3-4 method (godunov, standard, standard_as, godunov)
//   then ops: [where][name][rank][dims...][type][values...]
//     where % 4: 0 root dataset, 1 root attribute, 2 attribute of group /run, 3 dataset in /run
//     (name "run" as a root dataset is skipped: the group /run always exists)
//     rank % 7 (0: scalar), each dim % 9, type % 5: f64, f32, i32, i64, fixed string
//     value byte m < 224: (m - 32) / 16; else the next 8 bytes as a raw double
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "gsph/engine.hpp"
#include "gsph/errors.hpp"
#include "gsph/scenes/scene.hpp"

namespace {

constexpr std::array<const char*, 20> kNames = {
    "position", "mass", "velocity", "ids", "fixed", "stress_deviatoric", "density",
    "dimension", "h", "cs", "rho0_eos", "dx", "box_lower", "box_length", "box_periodic",
    "continuity_density", "youngs_modulus", "poisson_ratio", "rho0", "run"};

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  double value() {
    const std::uint8_t m = u8();
    if (m < 224) return (double(m) - 32.0) / 16.0;
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8) | u8();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
};

hid_t fileType(int t) {
  switch (t) {
    case 0: return H5T_IEEE_F64LE;
    case 1: return H5T_IEEE_F32LE;
    case 2: return H5T_STD_I32LE;
    case 3: return H5T_STD_I64LE;
  }
  return -1;
}

// Writes one dataset or attribute; failures (duplicates, bad combinations) just skip it.
void writeItem(hid_t file, hid_t run, Reader& r) {
  const int where = r.u8() % 4;
  const char* name = kNames[r.u8() % kNames.size()];
  const int rank = r.u8() % 7;
  std::vector<hsize_t> dims(rank);
  std::size_t points = 1;
  for (auto& d : dims) points *= (d = r.u8() % 9);
  const int type = r.u8() % 5;
  if (points > 256) return;
  std::vector<double> v(points);
  for (auto& x : v) x = r.value();
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr);
  hid_t ftype = type == 4 ? H5Tcopy(H5T_C_S1) : H5Tcopy(fileType(type));
  if (type == 4) H5Tset_size(ftype, 8);
  const hid_t owner = (where >= 2) ? run : file;
  std::vector<char> text(points * 8, 'x');
  auto write = [&](hid_t obj, bool attr) {
    if (obj < 0) return;
    if (type == 4) {
      attr ? H5Awrite(obj, ftype, text.data()) : H5Dwrite(obj, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data());
    } else {
      // Out-of-range conversions (NaN into an integer type) are clipped by HDF5's handler.
      attr ? H5Awrite(obj, H5T_NATIVE_DOUBLE, v.data())
           : H5Dwrite(obj, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    }
  };
  if (owner >= 0) {
    if (where == 1 || where == 2) {
      const hid_t a = H5Acreate2(owner, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
      write(a, true);
      if (a >= 0) H5Aclose(a);
    } else if (std::strcmp(name, "run") != 0 || where == 3) {
      const hid_t d = H5Dcreate2(owner, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      write(d, false);
      if (d >= 0) H5Dclose(d);
    }
  }
  H5Tclose(ftype);
  H5Sclose(space);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16 * 1024) return -1;
  static const std::string path = std::string(access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp") + "/gsph_fuzz_ic_" +
                                  std::to_string(getpid()) + ".h5";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Reader r{data, size};
  gsph::RunSpec spec;
  spec.scene = "initial_conditions";
  spec.dimension = r.u8() % 4;
  const std::uint8_t flags = r.u8();
  spec.allowUnstable = (flags & 1) != 0;
  // auto runs the stability analysis for each new h/dx (slow); the seeds mostly use linear.
  constexpr gsph::InterpolationChoice kInterp[] = {gsph::InterpolationChoice::Auto, gsph::InterpolationChoice::Linear,
                                             gsph::InterpolationChoice::Cubic, gsph::InterpolationChoice::Quintic};
  constexpr gsph::Method kMethod[] = {gsph::Method::GodunovSPH, gsph::Method::StandardSPH,
                                      gsph::Method::ArtificialStressSPH, gsph::Method::GodunovSPH};
  spec.interpolation = kInterp[(flags >> 1) & 3];
  spec.method = kMethod[(flags >> 3) & 3];
  spec.tEnd = 0.1;
  spec.inputFile = path;
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0) return 0;
    // The group /run exists unless the first op asks for a dataset named "run" (where == 3).
    const hid_t run = H5Gcreate2(file, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int ops = 0; !r.empty() && ops < 64; ++ops) writeItem(file, run, r);
    if (run >= 0) H5Gclose(run);
    H5Fclose(file);
  }
  try {
    // A file that passes the loader starts a run: the first neighbour search and force
    // evaluation (Simulation's constructor) must cope with whatever geometry it holds.
    const gsph::Engine engine(gsph::buildSetup(spec));
  } catch (const gsph::InvalidArgument&) {
  } catch (const gsph::ResourceExhausted&) {
  }
  return 0;
}
