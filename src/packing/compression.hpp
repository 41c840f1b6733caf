#pragma once
// Isotropic compression: affine box compression in small stages from a dilute
// start to the target packing fraction, each stage relaxed by damped dynamics.
// Serves any packing; on the perfect FCC lattice it ends in the directly
// placed lattice (the lattice is in equilibrium at every stage).
#include <cstdint>
#include <vector>

#include "dem/relaxation.hpp"
#include "dem/system.hpp"
#include "packing/fcc.hpp"

namespace greenpack {

struct CompressionParams {
  int stages = 10;
  RelaxParams relax{1e-10, false, 20000, 50};  // absolute threshold, k d
};

struct CompressionRecord {
  std::vector<double> phi;            // after each stage
  std::vector<RelaxRecord> relax;     // one per stage
  bool converged = true;
};

// Compresses `start` to phi_target. Velocities are zeroed at each stage.
Packing compress(Packing start, double phi_target, const EngineParams& engine,
                 const CompressionParams& params, CompressionRecord* record = nullptr);

}  // namespace greenpack
