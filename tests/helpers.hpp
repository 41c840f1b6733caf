#pragma once
// Small builders shared by the tests.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dem/system.hpp"
#include "packing/disorder.hpp"
#include "packing/fcc.hpp"

namespace greenpack::test {

// A jittered, polydisperse FCC packing with random velocities and spins: many
// contacts opening, closing and sliding.
inline Packing random_packing(int cells, double phi, double jitter, double poly, std::uint64_t seed,
                              double vscale = 0.05, double wscale = 0.1) {
  Packing p = make_fcc(cells, phi);
  Disorder d;
  d.jitter = jitter;
  d.polydispersity = poly;
  d.seed = seed;
  apply_disorder(p, d);
  Rng rng(seed * 7 + 3);
  for (std::size_t i = 0; i < p.particles.size(); ++i) {
    p.particles.velocity[i] = {rng.uniform(-vscale, vscale), rng.uniform(-vscale, vscale), rng.uniform(-vscale, vscale)};
    p.particles.omega[i] = {rng.uniform(-wscale, wscale), rng.uniform(-wscale, wscale), rng.uniform(-wscale, wscale)};
  }
  return p;
}

inline EngineParams default_engine(double mu, double dt = 0.05) {
  EngineParams e;
  e.contact.friction = mu;
  e.contact.dt = dt;
  return e;
}

inline std::string temp_dir(const std::string& name) {
  std::string d = std::string(::testing::TempDir()) + "greenpack_" + name + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace greenpack::test
