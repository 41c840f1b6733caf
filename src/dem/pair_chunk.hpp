#pragma once
// A chunk of the pair loop's inputs, gathered from the particle arrays into unit-stride,
// component-major arrays, so that the contact law's loop runs with no gather in it.
// gather_chunk is the one entry: an AVX-512 transposing gather where the build has AVX-512
// (dem/pair_chunk_avx512.cpp), else the plain loop gather_chunk_plain. Both give the same bits
// as gather_pair (dem/pair_gather.hpp): the same loads, the same subtractions and products in
// the same order (tested against each other).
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
  PairInput input(int c, double meff, double s1, double s2, double s3) const {
    return {delx[c], dely[c], delz[c], rsq[c], radsum[c], vr1[c], vr2[c], vr3[c], rw1[c], rw2[c], rw3[c], meff, s1, s2, s3};
  }
};

// Pairs k0 .. k0 + m - 1 (m <= pair_chunk) of the lists owner/partner into g.
void gather_chunk(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                  const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m, GatheredPairs& g);
// The plain loop, for pairs k0 + c with c in [from, m) only (gather_chunk's tail).
void gather_chunk_plain(const Box& box, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
                        const std::int32_t* owner, const std::int32_t* partner, std::size_t k0, int m,
                        GatheredPairs& g, int from = 0);
// which gather_chunk is: "avx512" or "plain"
const char* gather_chunk_kind();

}  // namespace greenpack
