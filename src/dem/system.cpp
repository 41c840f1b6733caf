#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace greenpack {

System::System(Particles particles, Box box, EngineParams params)
    : p_(std::move(particles)), box_(box), params_(params), law_{params.contact}, nve_{params.contact.dt} {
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
}

int System::nthreads() const { return params_.threads > 0 ? params_.threads : omp_get_max_threads(); }

double System::list_cutoff() const {
  const double rmax = *std::max_element(p_.radius.begin(), p_.radius.end());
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
  list_.history(p_, scratch_history_);
  if (wrap) {
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) num_threads(nthreads())
    for (std::size_t i = 0; i < n; ++i) {
      Vec3& x = p_.position[i];
      x = {box_.wrap(x.x), box_.wrap(x.y), box_.wrap(x.z)};
    }
  }
  if (params_.sort_every > 0 && list_.builds_ % params_.sort_every == 0) sort_particles();
  omp_set_num_threads(nthreads());
  list_.build(p_, p_.position, box_, list_cutoff(), scratch_history_);
  needs_build_ = false;
}

namespace {

// The pair loop: one flat, branch-free loop over all pairs, vectorised.
template <bool ShearUpdate>
void pair_loop(const HookeHistory law, const Box box, std::size_t np, const std::int32_t* owner,
               const std::int32_t* partner, const Vec3* x, const Vec3* v, const Vec3* w, const double* rad,
               const double* meff, double* shear, double* pf, int threads, std::size_t& touching,
               std::size_t& sliding) {
  double* s1 = shear;
  double* s2 = shear + np;
  double* s3 = shear + 2 * np;
  std::size_t touch = 0, slide = 0;
#pragma omp parallel for simd schedule(static) reduction(+ : touch, slide) num_threads(threads)
  for (std::size_t k = 0; k < np; ++k) {
    const std::int32_t i = owner[k], j = partner[k];
    const double delx = x[i].x - (x[j].x + box.image_shift(x[i].x, x[j].x));
    const double dely = x[i].y - (x[j].y + box.image_shift(x[i].y, x[j].y));
    const double delz = x[i].z - (x[j].z + box.image_shift(x[i].z, x[j].z));
    const double rsq = delx * delx + dely * dely + delz * delz;
    const double radsum = rad[i] + rad[j];
    const bool in_contact = rsq < radsum * radsum;
    // lanes out of contact are evaluated at a harmless separation, then discarded
    const double rsq_eval = in_contact ? rsq : radsum * radsum;
    const PairResult r = law.evaluate<ShearUpdate>(
        delx, dely, delz, rsq_eval, rad[i], rad[j], v[i].x - v[j].x, v[i].y - v[j].y, v[i].z - v[j].z,
        w[i].x, w[i].y, w[i].z, w[j].x, w[j].y, w[j].z, meff[k], s1[k], s2[k], s3[k]);
    s1[k] = in_contact ? r.s1 : 0.0;
    s2[k] = in_contact ? r.s2 : 0.0;
    s3[k] = in_contact ? r.s3 : 0.0;
    pf[k] = in_contact ? r.fx : 0.0;
    pf[np + k] = in_contact ? r.fy : 0.0;
    pf[2 * np + k] = in_contact ? r.fz : 0.0;
    pf[3 * np + k] = in_contact ? r.tx : 0.0;
    pf[4 * np + k] = in_contact ? r.ty : 0.0;
    pf[5 * np + k] = in_contact ? r.tz : 0.0;
    touch += in_contact ? 1 : 0;
    slide += (in_contact && r.sliding) ? 1 : 0;
  }
  touching = touch;
  sliding = slide;
}

}  // namespace

void System::compute_forces(bool shear_update) {
  const std::size_t np = list_.pair_count();
  auto* loop = shear_update ? &pair_loop<true> : &pair_loop<false>;
  loop(law_, box_, np, list_.owner_.data(), list_.partner_.data(), p_.position.data(), p_.velocity.data(),
       p_.omega.data(), p_.radius.data(), list_.meff_.data(), list_.shear_.data(), list_.pair_force_.data(),
       nthreads(), touching_, sliding_);
}

void System::gather_and(bool final_kick) {
  const std::size_t n = p_.size();
  const std::size_t np = list_.pair_count();
  const std::int32_t* goff = list_.gather_offset_.data();
  const std::int32_t* g = list_.gather_.data();
  const double* pf = list_.pair_force_.data();
  const NveSphere nve = nve_;
#pragma omp parallel for schedule(static) num_threads(nthreads())
  for (std::size_t q = 0; q < n; ++q) {
    const double rq = p_.radius[q];
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (std::int32_t e = goff[q]; e < goff[q + 1]; ++e) {
      const std::size_t k = std::size_t(g[e] >> 1);
      // f += (+-1) F is bit-identical to f +- F, and has no unpredictable branch
      const double sign = (g[e] & 1) ? -1.0 : 1.0;
      fx += sign * pf[k]; fy += sign * pf[np + k]; fz += sign * pf[2 * np + k];
      tx -= rq * pf[3 * np + k]; ty -= rq * pf[4 * np + k]; tz -= rq * pf[5 * np + k];
    }
    p_.force[q] = {fx, fy, fz};
    p_.torque[q] = {tx, ty, tz};
    if (final_kick) nve.kick(p_.velocity[q], p_.omega[q], p_.force[q], p_.torque[q], p_.mass[q], rq);
  }
}

void System::setup() {
  rebuild(true);
  compute_forces(false);
  gather_and(false);
}

void System::restore(std::vector<Vec3> reference, const ContactHistory& history, std::int64_t step) {
  if (reference.size() != p_.size()) throw Error("restore: reference positions do not match the particles");
  omp_set_num_threads(nthreads());
  list_.build(p_, reference, box_, list_cutoff(), history);
  step_ = step;
  needs_build_ = false;
  // forces of the saved state are already in the particles; count contacts for diagnostics
  touching_ = 0;
}

void System::step() {
  if (needs_build_) setup();
  const std::size_t n = p_.size();
  const double trigger = 0.25 * params_.skin * params_.skin;
  const NveSphere nve = nve_;
  double maxd = 0.0;
  const Vec3* ref = list_.reference_.data();
#pragma omp parallel for schedule(static) reduction(max : maxd) num_threads(nthreads())
  for (std::size_t i = 0; i < n; ++i) {
    nve.kick(p_.velocity[i], p_.omega[i], p_.force[i], p_.torque[i], p_.mass[i], p_.radius[i]);
    nve.drift(p_.position[i], p_.velocity[i]);
    const double dx = p_.position[i].x - ref[i].x, dy = p_.position[i].y - ref[i].y,
                 dz = p_.position[i].z - ref[i].z;
    maxd = std::max(maxd, dx * dx + dy * dy + dz * dz);
  }
  if (maxd > trigger) rebuild(true);
  compute_forces(true);
  gather_and(true);
  ++step_;
}

void System::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

double System::max_force() const {
  double m = 0;
  for (const Vec3& f : p_.force) m = std::max(m, dot(f, f));
  return std::sqrt(m);
}

double System::max_torque_over_radius() const {
  double m = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) m = std::max(m, dot(p_.torque[i], p_.torque[i]) / (p_.radius[i] * p_.radius[i]));
  return std::sqrt(m);
}

double System::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double I = 0.4 * p_.mass[i] * p_.radius[i] * p_.radius[i];
    e += 0.5 * p_.mass[i] * dot(p_.velocity[i], p_.velocity[i]) + 0.5 * I * dot(p_.omega[i], p_.omega[i]);
  }
  return e;
}

double System::elastic_energy() const {
  double e = 0;
  const auto& L = list_;
  for (std::size_t i = 0; i + 1 < L.offset_.size(); ++i)
    for (std::int32_t k = L.offset_[i]; k < L.offset_[i + 1]; ++k) {
      const std::int32_t j = L.partner_[k];
      const Vec3 d = box_.min_image(p_.position[i], p_.position[j]);
      const double delta = p_.radius[i] + p_.radius[j] - norm(d);
      if (delta <= 0) continue;
      const double s1 = L.shear(k, 0), s2 = L.shear(k, 1), s3 = L.shear(k, 2);
      e += 0.5 * law_.p.kn * delta * delta + 0.5 * law_.p.kt * (s1 * s1 + s2 * s2 + s3 * s3);
    }
  return e;
}

Vec3 System::momentum() const {
  Vec3 m;
  for (std::size_t i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.velocity[i];
  return m;
}

}  // namespace greenpack
