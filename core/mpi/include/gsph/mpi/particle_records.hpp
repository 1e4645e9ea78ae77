// Particles as byte records for the exchanges between ranks: every field of a ParticleSet that
// the run uses (those a scene leaves empty are empty on every rank, so a record has a fixed size).
// All: every primary and derived field (migration, the halo at a rebuild, the gather for output);
// Motion: what changes in a step and the passes read, x, v, S, rhoEvolved (halo refresh after
// the drift); Evolved: S and rhoEvolved (halo refresh after they are advanced, §8);
// DensityPass: rho, P, grad V, grad grad V (the per-pass halo's refresh between the density pass
// and the pair passes, docs/scaling.md); SolidRates: S, rhoEvolved and the velocity gradient (the
// per-pass halo's refresh of a solid after S and rhoEvolved are advanced).
#pragma once
#include <cstring>
#include <type_traits>
#include <vector>

#include "gsph/particles.hpp"

namespace gsph::mpi {

enum class Fields { All, Motion, Evolved, DensityPass, SolidRates };

// f(vector) for every field of the set, in a fixed order.
template <int D, class P, class F>
void forEachField(P& p, Fields which, F&& f) {
  if (which == Fields::DensityPass) {
    f(p.rho), f(p.P), f(p.gradV), f(p.hessV);
    return;
  }
  if (which == Fields::SolidRates) {
    f(p.S), f(p.rhoEvolved), f(p.gradVel);
    return;
  }
  if (which == Fields::Motion) f(p.x), f(p.v);
  if (which != Fields::All) {
    f(p.S), f(p.rhoEvolved);
    return;
  }
  f(p.x), f(p.v), f(p.m), f(p.id), f(p.fixed), f(p.S), f(p.rhoEvolved);
  f(p.a), f(p.rho), f(p.P), f(p.gradV), f(p.hessV), f(p.divV), f(p.dSdt), f(p.gradVel), f(p.drhodt);
}

namespace detail {
template <class T>
constexpr std::size_t bytesOf() {
  if constexpr (std::is_arithmetic_v<T>) return sizeof(T);
  else return sizeof(typename T::Scalar) * T::SizeAtCompileTime;
}
template <class T>
const void* addressOf(const T& v) {
  if constexpr (std::is_arithmetic_v<T>) return &v;
  else return v.data();
}
template <class T>
void* addressOf(T& v) {
  if constexpr (std::is_arithmetic_v<T>) return &v;
  else return v.data();
}
}  // namespace detail

// Bytes of one record of p's fields.
template <int D>
std::size_t recordBytes(const ParticleSet<D>& p, Fields which) {
  std::size_t n = 0;
  forEachField<D>(p, which, [&](const auto& v) {
    if (!v.empty()) n += detail::bytesOf<typename std::decay_t<decltype(v)>::value_type>();
  });
  return n;
}

template <int D>
void appendRecord(const ParticleSet<D>& p, std::size_t i, Fields which, std::vector<char>& out) {
  forEachField<D>(p, which, [&](const auto& v) {
    if (v.empty()) return;
    using T = typename std::decay_t<decltype(v)>::value_type;
    const std::size_t at = out.size();
    out.resize(at + detail::bytesOf<T>());
    std::memcpy(out.data() + at, detail::addressOf(v[i]), detail::bytesOf<T>());
  });
}

// Reads one record into particle i of p (sized); returns the position after it.
template <int D>
const char* readRecord(ParticleSet<D>& p, std::size_t i, Fields which, const char* in) {
  forEachField<D>(p, which, [&](auto& v) {
    if (v.empty()) return;
    using T = typename std::decay_t<decltype(v)>::value_type;
    std::memcpy(detail::addressOf(v[i]), in, detail::bytesOf<T>());
    in += detail::bytesOf<T>();
  });
  return in;
}

// Every field of p sized n where it is present in shape, empty where shape's is.
template <int D>
void resizeLike(ParticleSet<D>& p, const ParticleSet<D>& shape, std::size_t n) {
  std::vector<std::size_t> sizes;  // forEachField visits both sets in the same order
  forEachField<D>(shape, Fields::All, [&](const auto& v) { sizes.push_back(v.size()); });
  std::size_t k = 0;
  forEachField<D>(p, Fields::All, [&](auto& v) { v.resize(sizes[k++] ? n : 0); });
}

}  // namespace gsph::mpi
