#pragma once
// A chunk of the pair loop's inputs, gathered from the particle arrays into unit-stride,
// component-major arrays, so that the contact law's loop (the plain path of the force pass, and
// the last pairs of a block on the AVX-512 path, which gathers in registers: simd::gather8) runs
// with no gather in it. Each pair's input is gather_pair's (dem/pair_gather.hpp).
#include <cstddef>
#include <cstdint>

#include "core/box.hpp"
#include "core/vec3.hpp"
#include "dem/hooke_history.hpp"

namespace greenpack {

constexpr int pair_chunk = 256;  // pairs gathered, evaluated and summed together: the inputs stay in L1

struct GatheredPairs {
  alignas(64) double delx[pair_chunk], dely[pair_chunk], delz[pair_chunk], rsq[pair_chunk], radsum[pair_chunk];
  alignas(64) double vr1[pair_chunk], vr2[pair_chunk], vr3[pair_chunk], rw1[pair_chunk], rw2[pair_chunk], rw3[pair_chunk];
  alignas(64) double radi[pair_chunk], radj[pair_chunk];  // a scaled law's (Hertz) only
  PairInput input(int c, double meff, double s1, double s2, double s3) const {
    return {delx[c], dely[c], delz[c], rsq[c], radsum[c], vr1[c], vr2[c], vr3[c], rw1[c], rw2[c], rw3[c], meff, s1, s2, s3, radi[c], radj[c]};
  }
};

// Pairs k0 + c, c in [from, m) (m <= pair_chunk), of the lists owner/partner into g[c].
void gather_chunk(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                  const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m, GatheredPairs& g,
                  int from = 0);

// the force pass's kernel in this build: "avx512" (dem/simd_avx512.hpp) or "plain"
#ifdef __AVX512F__
inline constexpr const char* pair_kernel_kind = "avx512";
#else
inline constexpr const char* pair_kernel_kind = "plain";
#endif

}  // namespace greenpack
