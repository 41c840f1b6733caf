#pragma once
// Disorder on top of a lattice (beyond the paper): position jitter,
// polydispersity and vacancies. Deterministic for a given seed on any platform.
#include <cstdint>

#include "packing/fcc.hpp"

namespace greenpack {

// SplitMix64: a small, portable generator (the standard distributions are
// implementation-defined, so they would not give the same packing everywhere).
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

struct Disorder {
  double jitter = 0;          // each coordinate shifted uniformly in [-jitter, jitter] d
  double polydispersity = 0;  // diameters uniform in d [1 - p, 1 + p]
  double vacancies = 0;       // fraction of sites removed
  std::uint64_t seed = 1;
  double density = unit_density;
};

// Applies the disorder in place; ids are renumbered 0..N-1 after vacancies.
void apply_disorder(Packing& packing, const Disorder& d);

}  // namespace greenpack
