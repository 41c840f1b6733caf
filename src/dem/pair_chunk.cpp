// The gather of a chunk of pairs into unit-stride arrays.
#include "dem/pair_chunk.hpp"

#include "dem/pair_gather.hpp"

namespace greenpack {

void gather_chunk(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                  const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m, GatheredPairs& g,
                  int from) {
  for (int c = from; c < m; ++c) {
    const std::size_t k = k0 + std::size_t(c);
    const PairInput in = gather_pair(box, x, v, w, rad, owner[k], partner[k], 0.0, 0.0, 0.0, 0.0);
    g.delx[c] = in.delx; g.dely[c] = in.dely; g.delz[c] = in.delz; g.rsq[c] = in.rsq;
    g.radsum[c] = in.radsum;
    g.vr1[c] = in.vr1; g.vr2[c] = in.vr2; g.vr3[c] = in.vr3;
    g.rw1[c] = in.rw1; g.rw2[c] = in.rw2; g.rw3[c] = in.rw3;
    g.radi[c] = in.radi; g.radj[c] = in.radj;
  }
}

}  // namespace greenpack
