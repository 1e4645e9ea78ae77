// What the row passes' lanes share (simd/density_lanes.hpp, fluid_gather_lanes.hpp,
// pair_selection_lanes.hpp): the neighbour indices of a row as vectors, and x_ij =
// minimumImage(x_i - x_j) with r2 = |x_ij|^2 by the operations of Box::component and
// squaredLength. Included by the SIMD sources once per target, after hwy/highway.h (Highway's
// -inl.h convention).
#if defined(GSPH_SIMD_ROW_GEOMETRY_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef GSPH_SIMD_ROW_GEOMETRY_LANES_INL_H_
#undef GSPH_SIMD_ROW_GEOMETRY_LANES_INL_H_
#else
#define GSPH_SIMD_ROW_GEOMETRY_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {

// Lanes [at, at + N) of idx as 64-bit integers, loaded as a vector (built lane by lane through
// memory, the vector load would wait for the stores to leave the store buffer); the last vector
// of m < N lanes from a padded copy with `pad`, never past the array's end.
template <class Tag>
HWY_INLINE hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::Rebind<std::int64_t, Tag>> loadRowIndices(
    Tag d, const std::uint32_t* idx, std::size_t at, std::size_t m, std::size_t pad) {
  namespace hn = hwy::HWY_NAMESPACE;
  const hn::Rebind<std::int64_t, Tag> di;
  const hn::Rebind<std::int32_t, Tag> d32;
  const std::size_t N = hn::Lanes(d);
  if (m == N) return hn::PromoteTo(di, hn::LoadU(d32, reinterpret_cast<const std::int32_t*>(idx + at)));
  alignas(64) std::int32_t tail[HWY_MAX_BYTES / sizeof(double)];
  for (std::size_t q = 0; q < N; ++q) tail[q] = static_cast<std::int32_t>(q < m ? idx[at + q] : pad);
  return hn::PromoteTo(di, hn::Load(d32, tail));
}

// Particle i's position and the box as vectors; displacement() gives the lanes' x_ij and r2.
template <int D, class Tag>
struct RowGeometry {
  using V = hwy::HWY_NAMESPACE::Vec<Tag>;
  using VI = hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::Rebind<std::int64_t, Tag>>;
  V xi[D], length[D], half[D], minusHalf[D];
  bool periodic[D];
  const double* x;  // D doubles per particle

  RowGeometry(Tag d, const double* positions, std::size_t i, const double* boxLength, const bool* boxPeriodic)
      : x(positions) {
    namespace hn = hwy::HWY_NAMESPACE;
    for (int c = 0; c < D; ++c) {
      xi[c] = hn::Set(d, x[D * i + c]);
      length[c] = hn::Set(d, boxLength[c]);
      const double h = 0.5 * boxLength[c];  // Box::component's half length
      half[c] = hn::Set(d, h), minusHalf[c] = hn::Set(d, -h);
      periodic[c] = boxPeriodic[c];
    }
  }

  // D j: the offsets of the lanes' particles j in x.
  static VI offsets(VI j) {
    namespace hn = hwy::HWY_NAMESPACE;
    return D == 1 ? j : (D == 2 ? hn::Add(j, j) : hn::Add(hn::Add(j, j), j));
  }

  // x_ij = minimumImage(x_i - x_j) for the lanes' offsets D j, and r2 = |x_ij|^2 summed left to right.
  V displacement(Tag d, VI offsetsOfJ, V (&xij)[D]) const {
    namespace hn = hwy::HWY_NAMESPACE;
    V xj[D];
    for (int c = 0; c < D; ++c) xj[c] = hn::GatherIndex(d, x + c, offsetsOfJ);
    return displacementTo(d, xj, xij);
  }

  // The same for x_j given axis by axis, lanes [at, at + N) of xs[c].
  V displacementOf(Tag d, const double* const* xs, std::size_t at, V (&xij)[D]) const {
    namespace hn = hwy::HWY_NAMESPACE;
    V xj[D];
    for (int c = 0; c < D; ++c) xj[c] = hn::LoadU(d, xs[c] + at);
    return displacementTo(d, xj, xij);
  }

  V displacementTo(Tag d, const V (&xj)[D], V (&xij)[D]) const {
    namespace hn = hwy::HWY_NAMESPACE;
    (void)d;
    for (int c = 0; c < D; ++c) {
      const V dx = hn::Sub(xi[c], xj[c]);
      // Box::component: c > L/2 ? c - L : (c < -L/2 ? c + L : c) on periodic axes.
      xij[c] = periodic[c] ? hn::IfThenElse(hn::Gt(dx, half[c]), hn::Sub(dx, length[c]),
                                            hn::IfThenElse(hn::Lt(dx, minusHalf[c]), hn::Add(dx, length[c]), dx))
                           : dx;
    }
    V r2 = hn::Mul(xij[0], xij[0]);
    for (int c = 1; c < D; ++c) r2 = hn::Add(r2, hn::Mul(xij[c], xij[c]));
    return r2;
  }
};

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#endif  // GSPH_SIMD_ROW_GEOMETRY_LANES_INL_H_
