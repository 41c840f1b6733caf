#pragma once
// A deposit grid filled from its irreducible wedge (docs/definitions.md, "Symmetry-reduced runs").
// When the contacts are symmetric under a point group G about c0 (a
// symmetry-reduced run), so is the deposited field:
//   sigma(g x) = R_g sigma(x) R_g^T,  i.e.  sigma'_ab = s_a s_b sigma_{p(a) p(b)}
// for g u = (s_a u_{p(a)}). If G maps grid nodes onto nodes, the nodes of the
// closed wedge hold every value: only the contacts within reach of the wedge
// need depositing, and every other node is copied from its representative.
// This costs one pass over the grid instead of a deposit of all contacts
// (at N = 256 000: 7 s for the full deposit).
#include <cstddef>
#include <optional>
#include <vector>

#include "cg/components.hpp"
#include "cg/field_view.hpp"
#include "core/aligned.hpp"
#include "cg/grid.hpp"
#include "dem/symmetry.hpp"

namespace greenpack {

// The group's action on the node indices: node i_a sits at u_a = (i_a - T_a / 2) h.
struct GridWedge {
  bool permute = false;  // cubic: the axes are permuted as well as mirrored
  int n = 0;
  int twice_centre[3] = {0, 0, 0};  // T_a = 2 c0_a / h, an integer
};

// The action on this grid, or nothing when the group does not map its nodes
// onto nodes (c0 off the half-node lattice, or, for cubic, c0's offsets from
// the nodes differ between axes).
std::optional<GridWedge> grid_wedge(const CgGrid& grid, const WedgeGeometry& wedge);

// Whether the components are mapped onto themselves by the group (cubic:
// xx, yy, zz all or none, and xy, yz, xz all or none; octant: always).
bool components_closed(const std::vector<StressComponent>& comps, SymmetryKind kind);
// COMPS and every component the group mixes them with (COMPS first, in their order): under the
// cubic group a diagonal component brings the other two, an off-diagonal one the other two.
std::vector<StressComponent> component_closure(const std::vector<StressComponent>& comps, SymmetryKind kind);

// Copies every node outside the wedge from its representative, in all the
// grids (one per component, comps[k] in grids[k]); node (x, y, z) at
// z * plane + y * row + x. The representatives' values are left as they are.
void fill_from_wedge(const GridWedge& w, const std::vector<StressComponent>& comps, const std::vector<double*>& grids,
                     std::size_t row, std::size_t plane, int threads);

// The octant layout of this grid's fields (cg/field_view.hpp) when c0 is a node (every T_a
// even; a half-node c0 has no octant of whole nodes), else nothing.
std::optional<FieldLayout> octant_layout(const GridWedge& w);

// The cubic group's fill on an octant of side M (x fastest): every node outside the closed
// wedge v_x >= v_y >= v_z takes its representative's values, the components permuted.
void fill_octant_from_wedge(const std::vector<StressComponent>& comps, std::vector<AlignedVector<double>>& grids, int m,
                            int threads);

}  // namespace greenpack
