#pragma once
// The perfect lattice's wedge about a site, generated without listing the full box: the
// orbit representatives are the sites in the closed wedge (docs/definitions.md, "Symmetry-reduced runs"), and every
// image's id follows from its position. What make_wedge_setup finds on make_fcc's particles,
// to the bit, in the memory of the wedge.
#include <cstdint>

#include "dem/symmetry.hpp"
#include "packing/fcc.hpp"

namespace greenpack {

// The wedge setup of L about its site C0_ID under KIND (octant or cubic); the particles at rest
// and unswollen.
WedgeSetup fcc_wedge_setup(const FccLattice& l, std::int64_t c0_id, SymmetryKind kind, double tol = 1e-9);

}  // namespace greenpack
