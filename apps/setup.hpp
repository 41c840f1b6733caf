#pragma once
// From a configuration to the objects the engine takes.
#include "dem/system.hpp"
#include "io/config.hpp"
#include "packing/fcc.hpp"

namespace greenpack {

EngineParams engine_params(const Config& c);
// Lattice (placed or compressed) with the configured disorder.
Packing make_packing(const Config& c);

// The same, kept in CACHE_DIR when its making is worth keeping (the
// "compress" protocol): points of a sweep that share packing.*, contact.*
// and integration.* reuse it. `source` says "lattice", "computed" or "cache".
Packing make_packing_cached(const Config& c, const std::string& cache_dir, std::string* source);

}  // namespace greenpack
