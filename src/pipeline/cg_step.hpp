#pragma once
// The coarse-graining step shared by `greenpack run` and `greenpack cg`: the
// cg.* settings, checked before any work starts, and one field computed and
// written as the chosen files with a JSON record of what was done.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cg/direct.hpp"
#include "cg/fft_stress.hpp"
#include "config/config.hpp"
#include "io/field_file.hpp"

namespace greenpack {

struct CgSettings {
  std::string method;  // fft, direct, none
  FftParams fft;
  DirectParams direct;
  std::vector<StressComponent> components;
  std::vector<StressComponent> saved;  // what the field files keep (output.field_components): a subset of components
  bool vti = false, npy = false;
  FieldPrecision precision = FieldPrecision::float32;
};

// Errors name the cg.* key at fault.
CgSettings cg_settings(const Config& cfg);
// Refuses a kernel wider than a quarter of the box (it overlaps its periodic images).
void check_cg_width(const CgSettings& s, double box_length);

// The components the field deposits: the asked ones, and on a wedge with the FFT method those
// the group mixes them with (its fill needs them; they are dropped after the transform).
std::vector<StressComponent> deposited_components(const CgSettings& s, const WedgeGeometry* symmetry);

// Computes the field of the signed states and writes DIR/STEM.vti, .npy (as
// chosen); returns the record for run.json / STEM.json. `field` receives the
// field if not null. `symmetry`: the point group the contacts are known to
// have (a symmetry-reduced run), which lets the FFT method deposit the wedge only.
nlohmann::json coarse_grain_step(const std::vector<SignedContacts>& states, const Box& box, const CgSettings& s,
                                 const std::string& dir, const std::string& stem, StressField* field = nullptr,
                                 const WedgeGeometry* symmetry = nullptr);
// The same from the branches of the states (the FFT method; cg/fft_stress.hpp): what a wedge's
// run passes, made from its rows instead of held as lists.
nlohmann::json coarse_grain_step(std::vector<DepositBranch> branches, const Box& box, const CgSettings& s, const std::string& dir,
                                 const std::string& stem, StressField* field = nullptr, const WedgeGeometry* symmetry = nullptr);

}  // namespace greenpack
