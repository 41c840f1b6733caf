// gather_chunk with AVX-512: eight pairs at a time by simd::gather8 (dem/simd_avx512.hpp), whose
// arithmetic is gather_pair's lane by lane, so the bits are those of gather_chunk_plain.
#include "dem/pair_chunk.hpp"

#ifdef __AVX512F__
#include "dem/simd_avx512.hpp"

namespace greenpack {

void gather_chunk(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                  const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m, GatheredPairs& g) {
  using simd::store;
  const int m8 = m & ~7;
  for (int c = 0; c < m8; c += 8) {
    const simd::Gathered8 p = simd::gather8(box, x, v, w, rad, owner + k0 + std::size_t(c), partner + k0 + std::size_t(c));
    store(g.delx + c, p.delx); store(g.dely + c, p.dely); store(g.delz + c, p.delz); store(g.rsq + c, p.rsq);
    store(g.radsum + c, p.radsum);
    store(g.vr1 + c, p.vr1); store(g.vr2 + c, p.vr2); store(g.vr3 + c, p.vr3);
    store(g.rw1 + c, p.rw1); store(g.rw2 + c, p.rw2); store(g.rw3 + c, p.rw3);
  }
  gather_chunk_plain(box, x, v, w, rad, owner, partner, k0, m, g, m8);  // the last pairs of a block
}

const char* gather_chunk_kind() { return "avx512"; }

}  // namespace greenpack
#endif
