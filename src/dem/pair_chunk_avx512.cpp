// gather_chunk with AVX-512: eight pairs at a time, each particle's three components read as
// one masked 256-bit load and transposed in registers into eight lanes per component (an
// element-wise gather costs about 5 cycles per component and eight lanes; a hardware
// vgatherpd about 18). The arithmetic is gather_pair's, lane by lane: the minimum-image shift
// selected as Box::image_shift selects it, then the same subtractions, products and sums in the
// same order, so the bits are those of gather_chunk_plain.
#include "dem/pair_chunk.hpp"

#ifdef __AVX512F__
// gcc 12's own intrinsic headers trip -Wmaybe-uninitialized (their _mm512_undefined_pd operands)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

namespace greenpack {

namespace {

struct Lanes3 {
  __m512d x, y, z;
};

// component c of the Vec3s a[idx[0..7]], as eight lanes each
inline Lanes3 transpose_gather(const Vec3* a, const std::int32_t* idx) {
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
inline OwnerSpan owner_span(__m256i io, std::int32_t first, std::int32_t span) {
  OwnerSpan o;
  o.d = _mm512_cvtepi32_epi64(_mm256_sub_epi32(io, _mm256_set1_epi32(first)));
  o.d3 = _mm512_add_epi64(o.d, _mm512_add_epi64(o.d, o.d));
  const int doubles = 3 * (span + 1);
  o.lo = __mmask8(doubles >= 8 ? 0xff : (1u << doubles) - 1);
  o.hi = __mmask8(doubles > 8 ? (1u << (doubles - 8)) - 1 : 0);
  o.one = __mmask8((1u << (span + 1)) - 1);
  return o;
}
inline Lanes3 owner_gather(const Vec3* a, std::int32_t first, const OwnerSpan& o) {
  const double* base = &a[first].x;
  const __m512d lo = _mm512_maskz_loadu_pd(o.lo, base), hi = _mm512_maskz_loadu_pd(o.hi, base + 8);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i d3y = _mm512_add_epi64(o.d3, one), d3z = _mm512_add_epi64(d3y, one);
  return {_mm512_permutex2var_pd(lo, o.d3, hi), _mm512_permutex2var_pd(lo, d3y, hi), _mm512_permutex2var_pd(lo, d3z, hi)};
}

}  // namespace

void gather_chunk(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                  const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m, GatheredPairs& g) {
  const __m512d L = _mm512_set1_pd(box.length);
  const __m512d minus_L = _mm512_set1_pd(-box.length);
  const __m512d half = _mm512_set1_pd(0.5 * box.length);
  const __m512d minus_half = _mm512_set1_pd(-(0.5 * box.length));
  const __m512d zero = _mm512_setzero_pd();
  // xi - (xj + shift), shift = L if d > L/2, -L if d < -L/2, else 0 (d = xi - xj), as image_shift
  auto separation = [&](__m512d xi, __m512d xj) {
    const __m512d d = _mm512_sub_pd(xi, xj);
    __m512d shift = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(d, minus_half, _CMP_LT_OQ), zero, minus_L);
    shift = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(d, half, _CMP_GT_OQ), shift, L);
    return _mm512_sub_pd(xi, _mm512_add_pd(xj, shift));
  };
  const int m8 = m & ~7;
  for (int c = 0; c < m8; c += 8) {
    const std::int32_t* oi = owner + k0 + std::size_t(c);
    const std::int32_t* pj = partner + k0 + std::size_t(c);
    const __m256i io = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(oi));
    const __m256i ip = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pj));
    // owners ascend in a contact list; the test admits any order whose lanes lie in [first, first + span]
    const std::int32_t first = oi[0], span = oi[7] - oi[0];
    const bool near = span >= 0 && span <= 4 &&
                      _mm256_cmple_epu32_mask(_mm256_sub_epi32(io, _mm256_set1_epi32(first)), _mm256_set1_epi32(span)) == 0xff;
    const OwnerSpan os = owner_span(io, first, near ? span : 0);
    const Lanes3 xi = near ? owner_gather(x, first, os) : transpose_gather(x, oi), xj = transpose_gather(x, pj);
    const __m512d dx = separation(xi.x, xj.x), dy = separation(xi.y, xj.y), dz = separation(xi.z, xj.z);
    _mm512_store_pd(g.delx + c, dx);
    _mm512_store_pd(g.dely + c, dy);
    _mm512_store_pd(g.delz + c, dz);
    _mm512_store_pd(g.rsq + c, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                             _mm512_mul_pd(dz, dz)));
    const __m512d ri = near ? _mm512_permutexvar_pd(os.d, _mm512_maskz_loadu_pd(os.one, rad + first))
                            : _mm512_i32gather_pd(io, rad, 8);
    const __m512d rj = _mm512_i32gather_pd(ip, rad, 8);
    _mm512_store_pd(g.radsum + c, _mm512_add_pd(ri, rj));
    const Lanes3 vi = near ? owner_gather(v, first, os) : transpose_gather(v, oi), vj = transpose_gather(v, pj);
    _mm512_store_pd(g.vr1 + c, _mm512_sub_pd(vi.x, vj.x));
    _mm512_store_pd(g.vr2 + c, _mm512_sub_pd(vi.y, vj.y));
    _mm512_store_pd(g.vr3 + c, _mm512_sub_pd(vi.z, vj.z));
    const Lanes3 wi = near ? owner_gather(w, first, os) : transpose_gather(w, oi), wj = transpose_gather(w, pj);
    _mm512_store_pd(g.rw1 + c, _mm512_add_pd(_mm512_mul_pd(ri, wi.x), _mm512_mul_pd(rj, wj.x)));
    _mm512_store_pd(g.rw2 + c, _mm512_add_pd(_mm512_mul_pd(ri, wi.y), _mm512_mul_pd(rj, wj.y)));
    _mm512_store_pd(g.rw3 + c, _mm512_add_pd(_mm512_mul_pd(ri, wi.z), _mm512_mul_pd(rj, wj.z)));
  }
  gather_chunk_plain(box, x, v, w, rad, owner, partner, k0, m, g, m8);  // the last pairs of a block
}

const char* gather_chunk_kind() { return "avx512"; }

}  // namespace greenpack
#endif
