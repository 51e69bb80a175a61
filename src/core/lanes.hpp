// SIMD lanes for the pair loop's cell-range mode (core/pair_loop.hpp): one particle i against
// kLanes consecutive particles j of a cell range, in double precision. The physics is written
// once, on a scalar type S that is double or Lanes; these helpers are what differs between them.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <experimental/simd>
#include <type_traits>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "core/vec.hpp"

namespace sedsph {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
using LaneMask = Lanes::mask_type;
inline constexpr int kLanes = static_cast<int>(Lanes::size());

// min, max, |x|, select and the lane-sum of S = double or Lanes
[[gnu::always_inline]] inline double vmin(double a, double b) { return std::min(a, b); }
[[gnu::always_inline]] inline double vmax(double a, double b) { return std::max(a, b); }
[[gnu::always_inline]] inline double vabs(double a) { return std::fabs(a); }
[[gnu::always_inline]] inline double vsqrt(double a) { return std::sqrt(a); }
[[gnu::always_inline]] inline double vselect(bool c, double a, double b) { return c ? a : b; }
[[gnu::always_inline]] inline Lanes vmin(const Lanes& a, const Lanes& b) { return stdx::min(a, b); }
[[gnu::always_inline]] inline Lanes vmax(const Lanes& a, const Lanes& b) { return stdx::max(a, b); }
[[gnu::always_inline]] inline Lanes vabs(const Lanes& a) { return stdx::abs(a); }
// (GCC 12's _mm512_sqrt_pd, behind stdx::sqrt, merges into _mm512_undefined_pd(), which warns
// -Wmaybe-uninitialized at every inlined use: GCC bug 105593. The zero-masked form with every
// lane set is the same instruction without the warning.)
[[gnu::always_inline]] inline Lanes vsqrt(const Lanes& a) {
#if defined(__AVX512F__)
  if constexpr (kLanes == 8) return Lanes(_mm512_maskz_sqrt_pd(0xFF, static_cast<__m512d>(a)));
#endif
  return stdx::sqrt(a);
}
[[gnu::always_inline]] inline Lanes vselect(const LaneMask& c, const Lanes& a, Lanes b) {
  stdx::where(c, b) = a;
  return b;
}
// lanes' maximum and sum (for i's sums at the end of its sweep)
[[gnu::always_inline]] inline double hmax(const Lanes& a) { return stdx::hmax(a); }
[[gnu::always_inline]] inline double hsum(const Lanes& a) { return stdx::reduce(a); }

// A vector of S from a vector of doubles (the same one for S = double).
template <class S>
[[gnu::always_inline]] inline VecT<kDim, S> splat(const Vec& v) {
  if constexpr (std::is_same_v<S, double>)
    return v;
  else
    return {{S(v[0]), S(v[1])}};
}

// kLanes values of an array from index k; lanes at or beyond `count` read as fill (not loaded).
[[gnu::always_inline]] inline Lanes load_lanes(const double* p, std::size_t k, int count,
                                               double fill = 0.0) {
  if (count >= kLanes) return Lanes(p + k, stdx::element_aligned);
  Lanes v = fill;
  const Lanes lane([](int l) { return static_cast<double>(l); });
  stdx::where(lane < static_cast<double>(count), v).copy_from(p + k, stdx::element_aligned);
  return v;
}
// Add v to p[k ..] in the lanes of mask only (the others are not written: they may belong to a
// particle another thread updates).
[[gnu::always_inline]] inline void add_lanes(double* p, std::size_t k, const LaneMask& mask,
                                             const Lanes& v) {
  Lanes old = 0;
  stdx::where(mask, old).copy_from(p + k, stdx::element_aligned);
  stdx::where(mask, old + v).copy_to(p + k, stdx::element_aligned);
}

// The components of kLanes consecutive Vecs from index k (an array of {x, z} pairs), lanes at or
// beyond count as 0.
[[gnu::always_inline]] inline VecT<2, Lanes> load_vec_lanes(const VecT<2>* v, std::size_t k,
                                                            int count) {
#if defined(__AVX512F__)
  if (kLanes == 8 && count >= kLanes) {  // two loads and two permutes
    const double* p = v[k].c.data();
    const __m512d a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8);
    const __m512i ix = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0),
                  iz = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
    return {{Lanes(_mm512_permutex2var_pd(a, ix, b)), Lanes(_mm512_permutex2var_pd(a, iz, b))}};
  }
#endif
  const int m = std::min(count, kLanes);
  return {{Lanes([&](int l) { return l < m ? v[k + l][0] : 0.0; }),
           Lanes([&](int l) { return l < m ? v[k + l][1] : 0.0; })}};
}
// Lanes whose byte in p[k ..] equals value (lanes beyond count: false).
[[gnu::always_inline]] inline LaneMask lanes_equal(const std::uint8_t* p, std::size_t k, int count,
                                                   std::uint8_t value) {
  const int m = std::min(count, kLanes);
#if defined(__AVX512BW__) && defined(__AVX512VL__)
  if constexpr (kLanes == 8) {
    const __mmask16 valid = static_cast<__mmask16>((1u << m) - 1u);
    const __m128i bytes = _mm_maskz_loadu_epi8(valid, p + k);  // (masked: no read beyond count)
    const __mmask16 eq =
        _mm_mask_cmpeq_epi8_mask(valid, bytes, _mm_set1_epi8(static_cast<char>(value)));
    return Lanes(_mm512_maskz_mov_pd(static_cast<__mmask8>(eq), _mm512_set1_pd(1.0))) > 0.0;
  }
#endif
  return Lanes([&](int l) {
           return l < m && p[k + static_cast<std::size_t>(l)] == value ? 1.0 : 0.0;
         }) > 0.0;
}

}  // namespace sedsph
