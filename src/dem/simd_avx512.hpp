#pragma once
// AVX-512 for the pair loop, in one place: D8, eight doubles that the contact law's template
// (dem/hooke_history.hpp) evaluates as it evaluates a double, lane by lane with the same IEEE
// operations (no FMA, no reassociation: the same bits); and gather8, the inputs of eight pairs
// read from the particle arrays. Only built where the compiler targets AVX-512 (__AVX512F__).
#ifdef __AVX512F__
// gcc 12's own intrinsic headers trip -W(maybe-)uninitialized (their _mm512_undefined_pd operands)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "core/box.hpp"
#include "core/vec3.hpp"
#include "dem/hooke_history.hpp"

namespace greenpack::simd {

struct Mask8 {
  __mmask8 m;
};
inline Mask8 operator&(Mask8 a, Mask8 b) { return {__mmask8(a.m & b.m)}; }
inline Mask8 operator!(Mask8 a) { return {__mmask8(~a.m)}; }
inline int count(Mask8 a) { return __builtin_popcount(a.m); }

struct D8 {
  __m512d v;
  D8() : v(_mm512_setzero_pd()) {}
  D8(__m512d x) : v(x) {}
  D8(double x) : v(_mm512_set1_pd(x)) {}  // a constant of the law, in every lane
};
inline D8 operator+(D8 a, D8 b) { return _mm512_add_pd(a.v, b.v); }
inline D8 operator-(D8 a, D8 b) { return _mm512_sub_pd(a.v, b.v); }
inline D8 operator*(D8 a, D8 b) { return _mm512_mul_pd(a.v, b.v); }
inline D8 operator/(D8 a, D8 b) { return _mm512_div_pd(a.v, b.v); }
inline D8 operator-(D8 a) { return _mm512_xor_pd(a.v, _mm512_set1_pd(-0.0)); }  // -x flips the sign bit
inline D8 sqrt(D8 a) { return _mm512_sqrt_pd(a.v); }
inline D8 fabs(D8 a) { return _mm512_abs_pd(a.v); }
// ordered, quiet comparisons, as C++'s on doubles (NaN compares false, != true)
inline Mask8 operator<(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask8 operator>(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask8 operator!=(D8 a, D8 b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ)}; }
inline D8 select(Mask8 m, D8 a, D8 b) { return _mm512_mask_blend_pd(m.m, b.v, a.v); }
inline D8 load(const double* p) { return _mm512_loadu_pd(p); }
inline void store(double* p, D8 a) { _mm512_storeu_pd(p, a.v); }
// eight 64-bit integers: a where `ma`, b where `mb` (over a), else 0
inline void store_select(std::int64_t* p, Mask8 ma, std::int64_t a, Mask8 mb, std::int64_t b) {
  __m512i s = _mm512_maskz_mov_epi64(ma.m, _mm512_set1_epi64(a));
  s = _mm512_mask_mov_epi64(s, mb.m, _mm512_set1_epi64(b));
  _mm512_storeu_si512(p, s);
}

struct Lanes3 {
  D8 x, y, z;
};

// the components of the Vec3s a[idx[0..7]], eight lanes each: each record read as one masked
// 256-bit load and the eight transposed in registers (an element-wise gather costs about 5
// cycles per component and eight lanes, a hardware vgatherpd about 18)
[[gnu::always_inline]] inline Lanes3 transpose_gather(const Vec3* a, const std::int32_t* idx) {
  const __mmask8 three = 0x7;
  auto load = [&](int l) { return _mm256_maskz_loadu_pd(three, &a[idx[l]].x); };
  const __m512d z0 = _mm512_insertf64x4(_mm512_castpd256_pd512(load(0)), load(4), 1);  // [p0 | p4]
  const __m512d z1 = _mm512_insertf64x4(_mm512_castpd256_pd512(load(1)), load(5), 1);
  const __m512d z2 = _mm512_insertf64x4(_mm512_castpd256_pd512(load(2)), load(6), 1);
  const __m512d z3 = _mm512_insertf64x4(_mm512_castpd256_pd512(load(3)), load(7), 1);
  const __m512d t0 = _mm512_unpacklo_pd(z0, z1);  // x0 x1 z0 z1 | x4 x5 z4 z5
  const __m512d t1 = _mm512_unpackhi_pd(z0, z1);  // y0 y1 .  .  | y4 y5 .  .
  const __m512d t2 = _mm512_unpacklo_pd(z2, z3);  // x2 x3 z2 z3 | x6 x7 z6 z7
  const __m512d t3 = _mm512_unpackhi_pd(z2, z3);
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {_mm512_permutex2var_pd(t0, first, t2), _mm512_permutex2var_pd(t1, first, t3),
          _mm512_permutex2var_pd(t0, second, t2)};
}

// The owners of eight consecutive pairs are a few consecutive particles (rows are contiguous and
// hold about six pairs): their records are one contiguous span, read in two masked loads and
// spread over the lanes by permutes instead of eight loads and a transpose. span = the last
// owner minus the first, at most 4 (15 doubles: two registers); d = each lane's owner minus the first.
struct OwnerSpan {
  __m512i d, d3;  // as 64-bit lane indices: d and 3 d
  __mmask8 lo, hi, one;
};
[[gnu::always_inline]] inline OwnerSpan owner_span(__m256i io, std::int32_t first, std::int32_t span) {
  OwnerSpan o;
  o.d = _mm512_cvtepi32_epi64(_mm256_sub_epi32(io, _mm256_set1_epi32(first)));
  o.d3 = _mm512_add_epi64(o.d, _mm512_add_epi64(o.d, o.d));
  const int doubles = 3 * (span + 1);
  o.lo = __mmask8(doubles >= 8 ? 0xff : (1u << doubles) - 1);
  o.hi = __mmask8(doubles > 8 ? (1u << (doubles - 8)) - 1 : 0);
  o.one = __mmask8((1u << (span + 1)) - 1);
  return o;
}
[[gnu::always_inline]] inline Lanes3 owner_gather(const Vec3* a, std::int32_t first, const OwnerSpan& o) {
  const double* base = &a[first].x;
  const __m512d lo = _mm512_maskz_loadu_pd(o.lo, base), hi = _mm512_maskz_loadu_pd(o.hi, base + 8);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i d3y = _mm512_add_epi64(o.d3, one), d3z = _mm512_add_epi64(d3y, one);
  return {_mm512_permutex2var_pd(lo, o.d3, hi), _mm512_permutex2var_pd(lo, d3y, hi), _mm512_permutex2var_pd(lo, d3z, hi)};
}

// The law's inputs of pairs k .. k + 7 (all but meff and the history), as gather_pair makes them
// lane by lane: the minimum-image shift selected as Box::image_shift selects it, then the same
// subtractions, products and sums in the same order.
struct Gathered8 {
  D8 delx, dely, delz, rsq, radsum, vr1, vr2, vr3, rw1, rw2, rw3;
  D8 radi, radj;  // a scaled law's (Hertz) only; a linear law leaves them unread
  PairInputT<D8> input(D8 meff, D8 s1, D8 s2, D8 s3) const {
    return {delx, dely, delz, rsq, radsum, vr1, vr2, vr3, rw1, rw2, rw3, meff, s1, s2, s3, radi, radj};
  }
};
[[gnu::always_inline]] inline Gathered8 gather8(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                         const std::int32_t* oi, const std::int32_t* pj) {
  const __m512d L = _mm512_set1_pd(box.length), minus_L = _mm512_set1_pd(-box.length);
  const __m512d half = _mm512_set1_pd(0.5 * box.length), minus_half = _mm512_set1_pd(-(0.5 * box.length));
  // xi - (xj + shift), shift = L if d > L/2, -L if d < -L/2, else 0 (d = xi - xj)
  auto separation = [&](D8 xi, D8 xj) {
    const __m512d d = _mm512_sub_pd(xi.v, xj.v);
    __m512d shift = _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(d, minus_half, _CMP_LT_OQ), minus_L);
    shift = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(d, half, _CMP_GT_OQ), shift, L);
    return xi - D8(_mm512_add_pd(xj.v, shift));
  };
  const __m256i io = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(oi));
  const __m256i ip = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pj));
  // owners ascend in a contact list; the test admits any order whose lanes lie in [first, first + span]
  const std::int32_t first = oi[0], span = oi[7] - oi[0];
  const bool near = span >= 0 && span <= 4 &&
                    _mm256_cmple_epu32_mask(_mm256_sub_epi32(io, _mm256_set1_epi32(first)), _mm256_set1_epi32(span)) == 0xff;
  const OwnerSpan os = owner_span(io, first, near ? span : 0);
  auto owner3 = [&](const Vec3* a) { return near ? owner_gather(a, first, os) : transpose_gather(a, oi); };
  Gathered8 g;
  const Lanes3 xi = owner3(x), xj = transpose_gather(x, pj);
  g.delx = separation(xi.x, xj.x);
  g.dely = separation(xi.y, xj.y);
  g.delz = separation(xi.z, xj.z);
  g.rsq = g.delx * g.delx + g.dely * g.dely + g.delz * g.delz;
  const D8 ri = near ? _mm512_permutexvar_pd(os.d, _mm512_maskz_loadu_pd(os.one, rad + first)) : _mm512_i32gather_pd(io, rad, 8);
  const D8 rj = _mm512_i32gather_pd(ip, rad, 8);
  g.radsum = ri + rj;
  g.radi = ri;
  g.radj = rj;
  const Lanes3 vi = owner3(v), vj = transpose_gather(v, pj);
  g.vr1 = vi.x - vj.x;
  g.vr2 = vi.y - vj.y;
  g.vr3 = vi.z - vj.z;
  const Lanes3 wi = owner3(w), wj = transpose_gather(w, pj);
  g.rw1 = ri * wi.x + rj * wj.x;
  g.rw2 = ri * wi.y + rj * wj.y;
  g.rw3 = ri * wi.z + rj * wj.z;
  return g;
}

}  // namespace greenpack::simd

#pragma GCC diagnostic pop
#endif
