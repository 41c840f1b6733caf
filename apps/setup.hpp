#pragma once
// From a configuration to the objects the engine takes.
#include "dem/system.hpp"
#include "io/config.hpp"
#include "packing/fcc.hpp"

namespace greenpack {

EngineParams engine_params(const Config& c);
// Lattice (placed or compressed) with the configured disorder.
Packing make_packing(const Config& c);

}  // namespace greenpack
