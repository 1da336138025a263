#pragma once
// Plain 3-vectors of T = double or T = simd::Pack (one item, or one item per lane), for the force loops that run
// on packs (bonds, particle contacts). Written once for both, so a pack lane computes bit for bit what the scalar
// code computes for that lane's item. The operations keep Eigen's evaluation order (dot products summed left to
// right), so the scalar instances give Eigen's results bit for bit.
#include "kernel/simd.hpp"
#include "kernel/vec3.hpp"

namespace aerobpm::detail {

// Not Eigen's Vector3d: its cross() returns an evaluated vector that GCC keeps in stack memory, stores lane by
// lane and reads back with one wide load, which cannot be forwarded from the narrow stores (a stall of ~20
// cycles, several per bond); the members of this struct stay in registers.
template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
[[gnu::always_inline]] inline V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S, class T>
[[gnu::always_inline]] inline V3<T> operator*(const S& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T, class S>
[[gnu::always_inline]] inline V3<T> operator/(const V3<T>& a, const S& s) {  // component by component, as Eigen
  return {a.x / s, a.y / s, a.z / s};
}
template <class T>
[[gnu::always_inline]] inline T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[gnu::always_inline]] inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// cond ? a : b, lane by lane for packs.
template <class M, class T>
[[gnu::always_inline]] inline V3<T> select(const M& cond, const V3<T>& a, const V3<T>& b) {
  return {simd::select(cond, a.x, b.x), simd::select(cond, a.y, b.y), simd::select(cond, a.z, b.z)};
}

[[gnu::always_inline]] inline V3<double> load(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
[[gnu::always_inline]] inline void store(const V3<double>& a, Vec3& v) { v.x() = a.x, v.y() = a.y, v.z() = a.z; }

}  // namespace aerobpm::detail
