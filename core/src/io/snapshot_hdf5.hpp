// HDF5 helpers of the snapshot writer and reader (io/snapshot.cpp, io/snapshot_read.cpp): thin
// RAII over the C API, attributes, the row-major columns of particle fields and the field table
// (docs/hdf5_schema.md). Internal to core; includes hdf5.h.
#pragma once
#include <hdf5.h>

#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "gsph/particles.hpp"

namespace gsph::io::hdf5 {

// ---- thin RAII over the HDF5 C API ----
class Hid {
 public:
  Hid(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: " + what + " failed");
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  ~Hid() {
    if (id_ >= 0) close_(id_);
  }
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: " + what + " failed");
}

// Creation property list without modification times, so equal states give equal files.
inline Hid noTimes(hid_t cls) {
  Hid p(H5Pcreate(cls), H5Pclose, "property list");
  check(H5Pset_obj_track_times(p, 0), "set_obj_track_times");
  return p;
}

template <class T>
hid_t nativeType() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else static_assert(sizeof(T) == 0, "unsupported element type");
}

inline void writeStringAttr(hid_t obj, const std::string& name, const std::string& value) {
  Hid type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type, std::max<std::size_t>(1, value.size())), "set_size");
  check(H5Tset_strpad(type, H5T_STR_NULLTERM), "set_strpad");
  Hid space(H5Screate(H5S_SCALAR), H5Sclose, "scalar space");
  Hid attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  check(H5Awrite(attr, type, padded.data()), "write attribute " + name);
}

template <class T>
void writeAttr(hid_t obj, const std::string& name, const T* values, std::size_t n) {
  const hsize_t dims[1] = {n};
  Hid space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr), H5Sclose, "space");
  Hid attr(H5Acreate2(obj, name.c_str(), nativeType<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "attribute " + name);
  check(H5Awrite(attr, nativeType<T>(), values), "write attribute " + name);
}
template <class T>
void writeAttr(hid_t obj, const std::string& name, T value) {
  writeAttr(obj, name, &value, 1);
}

template <class T>
T readAttr(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) throw std::runtime_error("snapshot: missing attribute " + name);
  Hid attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  T v{};
  check(H5Aread(attr, nativeType<T>(), &v), "read attribute " + name);
  return v;
}

inline std::string readStringAttr(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) throw std::runtime_error("snapshot: missing attribute " + name);
  Hid attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Hid type(H5Aget_type(attr), H5Tclose, "attribute type");
  std::string s(H5Tget_size(type), '\0');
  check(H5Aread(attr, type, s.data()), "read attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

// Row-major element storage of one particle field, shape N x (extra dims).
struct Column {
  hid_t type = H5T_NATIVE_DOUBLE;
  std::vector<hsize_t> shape;
  std::vector<unsigned char> bytes;
};

template <class T>
void append(Column& c, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  c.bytes.insert(c.bytes.end(), p, p + sizeof(T));
}

// Flattens one per-particle vector: scalars, Vec<D> (N x D) or Mat<D> (N x D x D, [i][row][col]).
template <int D, class E>
Column toColumn(const std::vector<E>& field) {
  Column c;
  const hsize_t n = field.size();
  if constexpr (std::is_arithmetic_v<E>) {
    c.type = nativeType<E>();
    c.shape = {n};
    for (const E& e : field) append(c, e);
  } else if constexpr (E::ColsAtCompileTime == 1) {
    c.shape = {n, hsize_t(D)};
    for (const E& e : field)
      for (int k = 0; k < D; ++k) append(c, double(e[k]));
  } else {
    c.shape = {n, hsize_t(D), hsize_t(D)};
    for (const E& e : field)
      for (int r = 0; r < D; ++r)
        for (int k = 0; k < D; ++k) append(c, double(e(r, k)));
  }
  return c;
}

// Reads the dataset name of file into field (sized n), converting to E's element type.
template <int D, class E>
void fromDataset(hid_t file, const std::string& name, std::size_t n, std::vector<E>& field) {
  using Scalar = std::conditional_t<std::is_arithmetic_v<E>, E, double>;
  constexpr std::size_t per = std::is_arithmetic_v<E> ? 1 : sizeof(E) / sizeof(double);
  std::vector<Scalar> flat(n * per);
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0) throw std::runtime_error("snapshot: missing dataset " + name);
  Hid ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + name);
  Hid space(H5Dget_space(ds), H5Sclose, "dataset space");
  if (static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) != flat.size())
    throw std::runtime_error("snapshot: dataset " + name + " has the wrong size");
  check(H5Dread(ds, nativeType<Scalar>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()), "read " + name);
  field.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (std::is_arithmetic_v<E>) {
      field[i] = flat[i];
    } else if constexpr (E::ColsAtCompileTime == 1) {
      for (int k = 0; k < D; ++k) field[i][k] = flat[i * D + k];
    } else {
      for (int r = 0; r < D; ++r)
        for (int k = 0; k < D; ++k) field[i](r, k) = flat[i * D * D + r * D + k];
    }
  }
}

// One row of the field table.
template <int D>
struct ParticleField {
  std::string name, unit, doc;
  bool state;  // time-integrated: read back by loadCheckpoint
  std::function<bool(const ParticleSet<D>&)> present;
  std::function<Column(const ParticleSet<D>&)> get;
  std::function<void(hid_t, ParticleSet<D>&)> read;  // only for state fields
};

template <int D, class E>
ParticleField<D> field(std::string name, std::vector<E> ParticleSet<D>::*member, std::string unit, std::string doc,
                       bool state) {
  ParticleField<D> f{name, std::move(unit), std::move(doc), state, nullptr, nullptr, nullptr};
  f.present = [member](const ParticleSet<D>& p) { return (p.*member).size() == p.size(); };
  f.get = [member](const ParticleSet<D>& p) { return toColumn<D>(p.*member); };
  f.read = [member, name](hid_t file, ParticleSet<D>& p) { fromDataset<D>(file, name, p.size(), p.*member); };
  return f;
}

// The particle fields of a snapshot. Units: a run's own length, time and mass units (the scenes
// use box length 1 and lattice density 1).
template <int D>
std::vector<ParticleField<D>> particleFields() {
  using P = ParticleSet<D>;
  std::vector<ParticleField<D>> t = {
      field<D>("position", &P::x, "length", "particle positions x_i", true),
      field<D>("velocity", &P::v, "length/time", "particle velocities v_i", true),
      field<D>("density", &P::rho, "mass/length^D", "SPH density rho_i (docs/equations.md §1)", false),
      field<D>("pressure", &P::P, "mass/(length^(D-2) time^2)", "P_i = Cs^2 (rho_i - rho0)", false),
      field<D>("mass", &P::m, "mass", "particle masses m_i", false),
      field<D>("ids", &P::id, "", "particle ids", false),
  };
  // Optional fields: written when the particle set carries them (sized like x).
  t.push_back(field<D>("stress_deviatoric", &P::S, "mass/(length^(D-2) time^2)",
                       "deviatoric stress S_i [N, D, D] (elastic solids, docs/equations.md §5)", true));
  t.push_back(field<D>("density_evolved", &P::rhoEvolved, "mass/length^D",
                       "continuity density (docs/equations.md §5), when the run evolves it", true));
  return t;
}

inline Column filled(std::size_t n, double value) {
  Column c;
  c.shape = {n};
  for (std::size_t i = 0; i < n; ++i) append(c, value);
  return c;
}

}  // namespace gsph::io::hdf5
