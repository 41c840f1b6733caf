#pragma once
// The FFT method (docs/definitions.md, "Coarse-grained stress"). The field is the Gaussian phi
// convolved with line sources of density F (x) r_ij along every branch, so:
//  1. sample each branch at Gauss-Legendre points (cg.line_points) and deposit
//     those point sources on the grid with a centred B-spline of order p
//     (cg.spline_order);
//  2. transform (FFTW), multiply by phi^(k) = exp(-k^2 w^2 / 4) and divide by
//     the window's transform sinc^p per axis, transform back.
// Several states can be deposited at once with signs: the response
// sigma_f - sigma_i is one pass with signs +1 and -1.
//
// Bit-identical for any thread count: contacts are dealt into z slabs that
// are deposited in a fixed order (even slabs, then odd), and the 3D transform
// is done as independent 2D plane and 1D column transforms whose arithmetic
// does not depend on which thread runs them (FFTW_ESTIMATE plans, no
// timing-dependent planning).
#include <mutex>
#include <vector>

#include "cg/deposit_order.hpp"
#include "cg/field.hpp"
#include "dem/contact_forces.hpp"
#include "dem/symmetry.hpp"

namespace greenpack {

struct FftParams {
  double width = 1.0;     // w, in d
  double spacing = 0.2;   // largest grid spacing, in d
  int spline_order = 6;   // even, 2 .. 10
  int line_points = 0;    // Gauss-Legendre points per branch; 0: max(5, ceil(3 + 1.5 L_max / w))
  int threads = 0;        // 0: OpenMP default
  // The contacts' point group (a symmetry-reduced run), or nullptr. When it
  // maps the grid onto itself and the components onto themselves, only the
  // branches within reach of the wedge are deposited and the rest of the
  // grid is filled from the wedge (cg/symmetric_fill.hpp): the same field to
  // round-off, if the contacts really are symmetric -- the caller's promise.
  const WedgeGeometry* symmetry = nullptr;
  // The longest branch of all the states' contacts, when the caller passes only some of them
  // (those that pass wedge_reach); 0: from the contacts given.
  double longest_branch = 0;
  // With the fill and c0 on a node the field is stored as its octant (cg/field_view.hpp:
  // 1/8 of the memory and of the transform's time); true keeps the whole grid instead.
  bool keep_whole_grid = false;
};

struct SignedContacts {
  const std::vector<ContactRecord>* contacts;
  double sign;  // +1 or -1
};

// Whether fft_stress deposits only the branches within reach of the wedge (and fills the rest of
// the grid by the group) for these parameters, components and longest branch -- and then the
// test it applies to each branch. A caller holding the contacts as a stream passes fft_stress
// those that pass it (with params.longest_branch): the same field, bit for bit, as from all.
bool deposits_wedge_only(const FftParams& params, const Box& box, const std::vector<StressComponent>& components, double longest);
// The per-branch test, made once for a grid (its reach costs a grid size), then applied to each branch.
struct WedgeReach {
  const WedgeGeometry* wedge;
  double reach;  // how far from the closed wedge a branch's spline footprint reaches
  bool operator()(Vec3 xi, Vec3 xj) const;  // the branch from xi to xj
  bool operator()(const ContactRecord& c) const { return (*this)(c.xi, c.xj); }
};
WedgeReach wedge_reach(const FftParams& params, const Box& box);  // params.symmetry must be set

// The automatic line_points: 5 for branches up to 1.33 w, 6 for 2 w
// (measured error against the direct method: 1.4e-7 and 2.4e-7 of the
// field's maximum).
int auto_line_points(double longest_branch, double width);

// Wall time of the stages, for the benchmark.
struct FftTimings {
  double deposit = 0, transform = 0;
  int line_points = 0, slabs = 0;
  bool symmetric_fill = false;  // the grid was filled from its wedge
  std::size_t deposited = 0;    // branches deposited (all of them without the fill)
};

// Held while planning or destroying FFTW plans (the planner is not thread-safe);
// every FFTW user in greenpack takes it.
std::mutex& fftw_planner_mutex();

StressField fft_stress(const std::vector<SignedContacts>& states, const Box& box,
                       const std::vector<StressComponent>& components, const FftParams& params = {},
                       FftTimings* timings = nullptr);
// The same from the branches themselves (cg/deposit_order.hpp: each with its state's sign on
// its force and a distinct rank), what a caller that generates its contacts passes instead of
// holding them as lists (80 B a branch instead of a 120 B record and a pointer; those that do not reach the
// wedge may be left out, with params.longest_branch, as above). With the ranks in the order
// of the lists, bit for bit the field of the lists.
StressField fft_stress(std::vector<DepositBranch> branches, const Box& box, const std::vector<StressComponent>& components,
                       const FftParams& params = {}, FftTimings* timings = nullptr);

}  // namespace greenpack
