#pragma once
// Packs of kLanes doubles for the bond and contact loops (the GCC/Clang vector extension: the compiler maps a pack
// to the widest registers the target has, AVX-512, AVX2 or SSE2). Pack arithmetic is lane-wise IEEE arithmetic, and
// the project compiles in ISO mode (no contraction into FMA), so code written once for T = double and for
// T = Pack gives bitwise the same number in every lane as the scalar code gives for that lane's input.
#include <cmath>
#include <cstdint>
#include <utility>
#if defined(__AVX__)
#include <immintrin.h>
#endif

// For the lambdas of the pack loops: GCC leaves some out of line in a function this large, and a call per pack
// operand cost 2.5-7 % of a step (perf of 10k and 100k-particle runs).
#define AEROBPM_INLINE __attribute__((always_inline))

namespace aerobpm::simd {

inline constexpr int kLanes = 8;
using Pack = double __attribute__((vector_size(kLanes * sizeof(double))));
using Mask = std::int64_t __attribute__((vector_size(kLanes * sizeof(double))));  // lane-wise comparisons

[[gnu::always_inline]] inline double sqrt(double a) { return std::sqrt(a); }
[[gnu::always_inline]] inline Pack sqrt(Pack a) {
#if defined(__AVX__)
  // Two 256-bit halves (GCC 12's 512-bit intrinsic trips -Wuninitialized; Zen 4 splits 512-bit ops anyway).
  using Half = double __attribute__((vector_size(4 * sizeof(double))));
  Half lo = __builtin_shufflevector(a, a, 0, 1, 2, 3), hi = __builtin_shufflevector(a, a, 4, 5, 6, 7);
  lo = reinterpret_cast<Half>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(lo)));
  hi = reinterpret_cast<Half>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(hi)));
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  for (int l = 0; l < kLanes; ++l) a[l] = std::sqrt(a[l]);
  return a;
#endif
}

// cond ? a : b, lane by lane for packs.
[[gnu::always_inline]] inline double select(bool cond, double a, double b) { return cond ? a : b; }
[[gnu::always_inline]] inline Pack select(Mask cond, Pack a, Pack b) { return cond ? a : b; }

// A pack built from kLanes scalars get(0), get(1), ...: an initialiser list, which the compiler assembles in
// registers (writing lanes one by one through memory would stall on store forwarding).
template <class Get, std::size_t... L>
[[gnu::always_inline]] inline Pack gather(Get&& get, std::index_sequence<L...>) {
  return Pack{get(L)...};
}
template <class Get>
[[gnu::always_inline]] inline Pack gather(Get&& get) {
  return gather(get, std::make_index_sequence<kLanes>{});
}

// kLanes consecutive doubles (unaligned).
[[gnu::always_inline]] inline Pack load(const double* a) {
  Pack r;
  __builtin_memcpy(&r, a, sizeof r);
  return r;
}
[[gnu::always_inline]] inline void store(const Pack& v, double* a) { __builtin_memcpy(a, &v, sizeof v); }

// kLanes consecutive 3-vectors (x0 y0 z0 x1 ...) split into a pack per component, and back: three wide loads
// or stores and two two-source shuffles per pack, instead of 3 kLanes scalar moves.
static_assert(kLanes == 8, "the shuffles below are written for 8 lanes");
struct Packs3 {
  Pack x, y, z;
};
[[gnu::always_inline]] inline Packs3 load3(const double* a) {
  const Pack p0 = load(a), p1 = load(a + 8), p2 = load(a + 16);
  const Pack x = __builtin_shufflevector(p0, p1, 0, 3, 6, 9, 12, 15, 0, 0);
  const Pack y = __builtin_shufflevector(p0, p1, 1, 4, 7, 10, 13, 0, 0, 0);
  const Pack z = __builtin_shufflevector(p0, p1, 2, 5, 8, 11, 14, 0, 0, 0);
  return {__builtin_shufflevector(x, p2, 0, 1, 2, 3, 4, 5, 10, 13),
          __builtin_shufflevector(y, p2, 0, 1, 2, 3, 4, 8, 11, 14),
          __builtin_shufflevector(z, p2, 0, 1, 2, 3, 4, 9, 12, 15)};
}
[[gnu::always_inline]] inline void store3(const Pack& x, const Pack& y, const Pack& z, double* a) {
  // a[0..7] = x0 y0 z0 x1 y1 z1 x2 y2, a[8..15] = z2 x3 y3 z3 x4 y4 z4 x5, a[16..23] = y5 z5 x6 y6 z6 x7 y7 z7
  store(__builtin_shufflevector(__builtin_shufflevector(x, y, 0, 8, 0, 1, 9, 0, 2, 10), z, 0, 1, 8, 3, 4, 9, 6, 7), a);
  store(__builtin_shufflevector(__builtin_shufflevector(x, y, 0, 3, 11, 0, 4, 12, 0, 5), z, 10, 1, 2, 11, 4, 5, 12,
                                7),
        a + 8);
  store(__builtin_shufflevector(__builtin_shufflevector(x, y, 13, 0, 6, 14, 0, 7, 15, 0), z, 0, 13, 2, 3, 14, 5, 6,
                                15),
        a + 16);
}

// Whether any lane of a comparison holds.
[[gnu::always_inline]] inline bool any(bool m) { return m; }
[[gnu::always_inline]] inline bool any(Mask m) {
  bool r = false;
  for (int l = 0; l < kLanes; ++l) r = r || m[l] != 0;
  return r;
}

// a[idx[l]] for kLanes indices: a hardware gather where the target has one.
[[gnu::always_inline]] inline Pack gather1(const double* a, const std::uint32_t* idx) {
#if defined(__AVX512F__)
  const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
  return reinterpret_cast<Pack>(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, i, a, 8));
#else
  return gather([&](std::size_t l) { return a[idx[l]]; });
#endif
}

// Asks the memory system for the 3-vectors a[3 idx[l] ...] of kLanes indices, a few blocks before they are read.
// At full scale the far ends of bonds and pairs miss every cache (a random load over 16-256 MB takes 160-360 ns on
// this project's machine, a block of eight bonds ~140 ns of arithmetic), and the out-of-order window of the core
// reaches only the next block's loads (docs/performance.md, "Prefetching the far ends").
inline constexpr std::size_t kPrefetchBlocks = 8;  // how many blocks of kLanes ahead
// The indices of the block kPrefetchBlocks ahead of the one starting at `at` among n, if that block is a full one.
[[gnu::always_inline]] inline const std::uint32_t* block_ahead(const std::uint32_t* idx, std::size_t at,
                                                              std::size_t n) {
  const std::size_t ahead = at + kPrefetchBlocks * kLanes;
  return ahead + kLanes <= n ? idx + ahead : nullptr;
}
[[gnu::always_inline]] inline void prefetch3(const double* a, const std::uint32_t* idx) {
  for (int l = 0; l < kLanes; ++l) __builtin_prefetch(a + 3 * std::size_t{idx[l]});
}
[[gnu::always_inline]] inline void prefetch1(const double* a, const std::uint32_t* idx) {
  for (int l = 0; l < kLanes; ++l) __builtin_prefetch(a + idx[l]);
}

// Component c of the 3-vectors a[3 idx[l] ...] for kLanes indices: a hardware gather where the target has one.
[[gnu::always_inline]] inline Pack gather3(const double* a, const std::uint32_t* idx, int c) {
#if defined(__AVX512F__)
  const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
  const __m256i i3 = _mm256_add_epi32(_mm256_add_epi32(i, i), i);
  // (The masked form: GCC 12's plain one trips -Wmaybe-uninitialized on an internal undefined register.)
  return reinterpret_cast<Pack>(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, i3, a + c, 8));
#else
  return gather([&](std::size_t l) { return a[3 * std::size_t{idx[l]} + c]; });
#endif
}

}  // namespace aerobpm::simd
