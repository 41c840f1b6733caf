#pragma once
// The direct method: sigma at arbitrary points by summing the closed-form
// kernel over the contacts near each point. The reference for the FFT method
// and the tool for sparse points. Contacts farther than `cutoff` (in units of
// w) from a point's segment are dropped: each dropped term is below
// exp(-cutoff^2) of the kernel's peak (cutoff 5: 1.4e-11).
#include <array>
#include <vector>

#include "core/box.hpp"
#include "dem/cell_list.hpp"
#include "cg/field.hpp"
#include "dem/contact_forces.hpp"

namespace greenpack {

using StressTensor = std::array<double, 9>;  // row-major: xx xy xz yx yy yz zx zy zz (a = force, b = branch)

struct DirectParams {
  double width = 1.0;   // w, in d
  double cutoff = 5.0;  // in units of w
};

class DirectStress {
 public:
  DirectStress(std::vector<ContactRecord> contacts, const Box& box, const DirectParams& params = {});
  StressTensor at(Vec3 r) const;
  std::vector<StressTensor> at(const std::vector<Vec3>& points, int threads = 0) const;

 private:
  std::vector<ContactRecord> contacts_;
  Box box_;
  DirectParams params_;
  double reach_;                           // cutoff distance + half the longest branch
  CellList cells_;                         // contacts binned by branch midpoint
  int images_ = 0;                         // extra periodic images per side (boxes smaller than the reach)
};

// The direct method on every node of the grid of at most `spacing`, for
// signed states like fft_stress (the reference; cost grows as the grid times
// the contacts within the cutoff).
StressField direct_field(const std::vector<std::pair<const std::vector<ContactRecord>*, double>>& states,
                         const Box& box, const std::vector<StressComponent>& components, const DirectParams& params,
                         double spacing, int threads = 0);

}  // namespace greenpack
