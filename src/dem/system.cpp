// System: construction, list builds, the step, restore; the wedge's images and the
// stabiliser projection. The force pass is in system_forces.cpp, the diagnostics in
// system_diagnostics.cpp.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace greenpack {

System::System(Particles particles, Box box, EngineParams params)
    : p_(std::move(particles)), box_(box), params_(params) {
  const std::size_t n = p_.size();
  if (n == 0) throw Error("system: no particles");
  if (n >= std::size_t(1) << 30) throw Error("system: at most 2^30 particles are supported");
  std::vector<char> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.id[i] < 0 || std::size_t(p_.id[i]) >= n || seen[p_.id[i]])
      throw Error("system: particle ids must be a permutation of 0..N-1");
    seen[p_.id[i]] = 1;
    if (!(p_.radius[i] > 0) || !(p_.mass[i] > 0)) throw Error("system: radius and mass must be positive");
  }
  if (!(params_.skin >= 0)) throw Error("integration.skin must be >= 0");
  if (!(params_.contact.dt > 0)) throw Error("integration.dt must be > 0");
  if (list_cutoff() >= 0.5 * box_.length)
    throw Error("system: box length " + std::to_string(box_.length) +
                " must exceed twice the list cutoff " + std::to_string(list_cutoff()) +
                " (use more cells or a smaller skin)");
  owned_ = n;
}

System::System(Particles owned, Box box, EngineParams params, WedgeSpec wedge) : System(std::move(owned), box, params) {
  const std::size_t n = p_.size();
  if (wedge.stab_offset.size() != n + 1 || wedge.coset_offset.size() != n + 1 || wedge.orbit_size.size() != n)
    throw Error("system: the wedge spec does not match the owned particles");
  if (wedge.geometry.box.length != box_.length) throw Error("system: the wedge spec is for another box");
  if (list_cutoff() >= 0.25 * box_.length)
    throw Error("system: a symmetry-reduced run needs a box length above four times the list cutoff " +
                std::to_string(list_cutoff()) + " (use more cells or packing.symmetry = full)");
  params_.sort_every = 0;  // owned particles keep their order: it is the spec's
  wedge_ = std::make_shared<const WedgeSpec>(std::move(wedge));
}

// Never more threads than force blocks: a small system gains nothing from a
// team, and on a loaded machine every barrier of an idle team can cost a
// scheduler time slice per step. Results do not depend on the count.
int System::nthreads() const {
  const int wanted = params_.threads > 0 ? params_.threads : omp_get_max_threads();
  const std::size_t n = p_.size();
  const std::size_t blocks = (n + ContactList::block_size(n) - 1) / ContactList::block_size(n);
  return int(std::clamp<std::size_t>(blocks, 1, std::size_t(wanted)));
}

double System::list_cutoff() const {
  const double rmax = *std::max_element(p_.radius.begin(), p_.radius.begin() + std::ptrdiff_t(owned_ ? owned_ : p_.size()));
  return 2.0 * rmax + params_.skin;
}

void System::sort_particles() {
  // Stable counting sort by cell: neighbours end up close in memory.
  CellList cells;
  cells.build(p_.position, box_, list_cutoff());
  const std::size_t n = p_.size();
  Particles q;
  q.resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    const std::size_t i = std::size_t(cells.members[m]);
    q.position[m] = p_.position[i]; q.velocity[m] = p_.velocity[i]; q.omega[m] = p_.omega[i];
    q.force[m] = p_.force[i]; q.torque[m] = p_.torque[i];
    q.radius[m] = p_.radius[i]; q.mass[m] = p_.mass[i]; q.id[m] = p_.id[i];
  }
  p_ = std::move(q);
}

void System::rebuild(bool wrap) {
  check_finite();  // a diverged state would never leave the cell binning
  list_.history(p_, scratch_history_);
  if (wrap) {
    const std::size_t n = owned_;
#pragma omp parallel for schedule(static) num_threads(nthreads())
    for (std::size_t i = 0; i < n; ++i) {
      Vec3& x = p_.position[i];
      x = {box_.wrap(x.x), box_.wrap(x.y), box_.wrap(x.z)};
    }
  }
  if (wedge_) make_images();
  else if (params_.sort_every > 0 && list_.builds_ % params_.sort_every == 0) sort_particles();
  list_.build(p_, p_.position, box_, list_cutoff(), scratch_history_, nthreads(), owned_);
  needs_build_ = false;
}

void System::setup() {
  rebuild(true);
  compute_forces(false);
  add_halos_and_kick(false);
}

void System::restore(std::vector<Vec3> reference, const ContactHistory& history, std::int64_t step) {
  if (reference.size() != owned_) throw Error("restore: reference positions do not match the particles");
  if (wedge_) {
    // the images of the last build were chosen from the owned positions then (the list's
    // reference): choose them again from those, keep all positions of that moment as the
    // list's reference, then put the owners where they are now and their images with them
    std::vector<Vec3> now(p_.position.begin(), p_.position.begin() + std::ptrdiff_t(owned_));
    std::copy(reference.begin(), reference.end(), p_.position.begin());
    make_images();
    reference = p_.position;
    std::copy(now.begin(), now.end(), p_.position.begin());
    refresh_images();
  }
  list_.build(p_, reference, box_, list_cutoff(), history, nthreads(), owned_);
  step_ = step;
  needs_build_ = false;
  // the saved state's forces are already in the particles; its contacts are counted from the
  // positions (a 0-step restart reports them, not 0); the Coulomb state is known after a step
  touching_ = contact_counts().listed;
  sliding_ = 0;
}

void System::step() { advance(std::nullopt, false); }

// Inside run(), the final half kick of one step, the first half kick of the next and its drift
// go in one pass over the particles (add_halos_and_kick(true, true)): the same operations on each
// particle in the same order as two passes, with its force, velocity and factors read once.
// Between the calls of step() nothing is pending: callers (FIRE) read and change the velocities.
void System::run(std::int64_t steps) {
  std::optional<double> drifted;
  for (std::int64_t s = 0; s < steps; ++s) drifted = advance(drifted, s + 1 < steps);
}

std::optional<double> System::advance(std::optional<double> drifted, bool drift_next) {
  if (needs_build_) setup();
  const std::size_t n = owned_;
  const double trigger = 0.25 * params_.skin * params_.skin;
  const NveSphere nve = this->nve();
  double t = clock_s();
  double maxd = drifted.value_or(0.0);
  if (!drifted) {
    constexpr std::size_t fc = NveSphere::factor_chunk;
#pragma omp parallel for schedule(static) reduction(max : maxd) num_threads(nthreads())
    for (std::size_t i0 = 0; i0 < n; i0 += fc)
      nve.for_each_kick(p_.mass.data(), p_.radius.data(), i0, std::min(n, i0 + fc), [&](std::size_t i, double a, double b) {
        maxd = std::max(maxd, kick_and_drift(nve, i, a, b));
      });
  }
  auto lap = [&](double& phase) {
    const double now = clock_s();
    phase += now - t;
    t = now;
  };
  lap(times_.integrate);
  if (maxd > trigger) {
    rebuild(true);
    lap(times_.rebuild);
  } else if (wedge_) {
    refresh_images();
    lap(times_.images);
  }
  compute_forces(true);  // times its law and sums itself
  t = clock_s();
  const double next_maxd = add_halos_and_kick(true, drift_next);
  lap(times_.halos_kick);
  if (wedge_ && !drift_next) {
    refresh_images();  // images carry the owners' full-step velocities, as the full box does
    lap(times_.images);
  }
  ++step_;
  return drift_next ? std::optional<double>(next_maxd) : std::nullopt;
}

void System::make_images() {
  const WedgeSpec& W = *wedge_;
  const WedgeGeometry& geo = W.geometry;
  const double L = box_.length;
  double out = 0;  // how far an owned particle has drifted out of the wedge
  for (std::size_t j = 0; j < owned_; ++j) out = std::max(out, geo.outside(geo.offset(p_.position[j])));
  // every particle within the list cutoff of an owned one lies within this of the wedge
  const double margin = list_cutoff() + out + geo.tol;
  image_owner_.clear();
  image_op_.clear();
  image_shift_.clear();
  for (std::size_t j = 0; j < owned_; ++j) {
    const Vec3 um = geo.offset(p_.position[j]);
    const Vec3 raw = p_.position[j] - geo.c0;
    for (std::int32_t c = W.coset_offset[j]; c < W.coset_offset[j + 1]; ++c) {
      const SymOp& op = geo.group.ops[std::size_t(W.coset_ops[std::size_t(c)])];
      const Vec3 w = op.apply(um);
      bool near = false;
      for (int tz = -1; tz <= 1 && !near; ++tz)
        for (int ty = -1; ty <= 1 && !near; ++ty)
          for (int tx = -1; tx <= 1 && !near; ++tx)
            near = geo.contains({w.x + tx * L, w.y + ty * L, w.z + tz * L}, margin);
      if (!near) continue;
      const Vec3 base = geo.c0 + op.apply(raw);
      const Vec3 in_box{box_.wrap(base.x), box_.wrap(base.y), box_.wrap(base.z)};
      image_owner_.push_back(std::int32_t(j));
      image_op_.push_back(std::uint8_t(W.coset_ops[std::size_t(c)]));
      image_shift_.push_back({L * std::round((in_box.x - base.x) / L), L * std::round((in_box.y - base.y) / L),
                              L * std::round((in_box.z - base.z) / L)});
    }
  }
  const std::size_t ni = image_owner_.size();
  const std::int64_t G = std::int64_t(geo.group.order());
  p_.resize(owned_ + ni);
  for (std::size_t k = 0; k < ni; ++k) {
    const std::size_t q = owned_ + k, j = std::size_t(image_owner_[k]);
    p_.radius[q] = p_.radius[j];
    p_.mass[q] = p_.mass[j];
    // stable across list builds: the history of an owned-image pair is keyed by it
    p_.id[q] = std::int64_t(owned_) + p_.id[j] * G + std::int64_t(image_op_[k]);
    p_.force[q] = {};
    p_.torque[q] = {};
  }
  refresh_images();
}

void System::refresh_images() {
  const WedgeGeometry& geo = wedge_->geometry;
  const std::size_t ni = image_owner_.size();
  const Vec3 c0 = geo.c0;
#pragma omp parallel for schedule(static) num_threads(nthreads())
  for (std::size_t k = 0; k < ni; ++k) {
    const std::size_t q = owned_ + k, j = std::size_t(image_owner_[k]);
    const SymOp& op = geo.group.ops[image_op_[k]];
    p_.position[q] = c0 + op.apply(p_.position[j] - c0) + image_shift_[k];
    p_.velocity[q] = op.apply(p_.velocity[j]);
    p_.omega[q] = op.apply_axial(p_.omega[j]);
  }
}

// Projects the force and torque of an owned particle onto what its stabiliser
// allows: F <- (1/|S|) sum_{g in S} g F, the torque with det(g).
void System::symmetrise(std::size_t q) {
  const WedgeSpec& W = *wedge_;
  const std::int32_t a = W.stab_offset[q], b = W.stab_offset[q + 1];
  if (b - a <= 1) return;
  const Vec3 f = p_.force[q], t = p_.torque[q];
  Vec3 sf, st;
  for (std::int32_t e = a; e < b; ++e) {
    const SymOp& op = W.geometry.group.ops[std::size_t(W.stab_ops[std::size_t(e)])];
    sf += op.apply(f);
    st += op.apply_axial(t);
  }
  const double n = double(b - a);
  p_.force[q] = {sf.x / n, sf.y / n, sf.z / n};
  p_.torque[q] = {st.x / n, st.y / n, st.z / n};
}

}  // namespace greenpack
