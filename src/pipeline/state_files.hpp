#pragma once
// The state files of a run directory: the contact lists, the two states as .vtu (with
// states.pvd) and displacement_slab.csv, as output.* keeps them.
#include <filesystem>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "perturb/protocol.hpp"

namespace greenpack {

// c0's position in the final state, wrapped into the box: the analysis origin.
Vec3 centre_position(const ProtocolResult& r);

// Writes the files output.* keeps into DIR (the field files: cg.save_field is the field stage's); returns their names.
std::vector<std::string> write_state_files(const Config& cfg, const ProtocolResult& r, const std::filesystem::path& dir);

}  // namespace greenpack
