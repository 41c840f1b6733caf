// System's diagnostics: finiteness and overlap checks, residuals, energies, momentum and the
// contact counts.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "dem/contact_law.hpp"

namespace greenpack {

void System::note_divergence_background() {
  double overlap = 0, reff = 0, radsum = 0;
  std::size_t n = 0;
  const ContactList& L = list_;
  for (std::size_t k = 0; k < L.pair_count(); ++k) {
    const std::int32_t i = L.owner_[k], j = L.partner_[k];
    const double ri = p_.radius[i], rj = p_.radius[j], rs = ri + rj;
    const double delta = rs - norm(box_.min_image(p_.position[i], p_.position[j]));
    if (!(delta > 0)) continue;
    overlap += delta, reff += ri * rj / rs, radsum += rs, ++n;
  }
  background_ = DivergenceBackground{};
  if (n == 0) return;
  background_.overlap = overlap / double(n), background_.reff = reff / double(n), background_.radsum = radsum / double(n);
  background_.normal_force = with_contact_law(params_.contact, [&](const auto law) {
    using S = typename decltype(law)::scaling;
    return law.p.kn * S::scale_at(background_.overlap, background_.reff) * background_.overlap;
  });
}

std::string System::divergence_causes(double initial_overlap) const {
  const ContactParams& c = params_.contact;
  double m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p_.size(); ++i) m_min = std::min(m_min, p_.mass[i]);
  const double m_eff = 0.5 * m_min;  // two of the lightest particles in contact
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  // the law's tangent stiffnesses and its force factor at the background overlap (Hooke: kn, kt and 1
  // at any overlap; Hertz: (3/2) kn g, kt g and g, g = sqrt(R_eff delta))
  const bool hooke = c.law == ContactLaw::hooke;
  const bool known = std::isfinite(background_.overlap);
  double k_n = c.kn, k_t = c.kt, g = 1;
  if (!hooke && known)
    with_contact_law(c, [&](const auto law) {
      using S = typename decltype(law)::scaling;
      k_n = S::normal_stiffness(c, background_.overlap, background_.reff);
      k_t = S::tangential_stiffness(c, background_.overlap, background_.reff);
      g = S::scale_at(background_.overlap, background_.reff);
    });
  const bool tangential = k_t > k_n;
  const double stiffness = tangential ? k_t : k_n;
  const double spring = c.dt * std::sqrt(stiffness / m_eff), damping = c.dt * g * c.gamman / m_eff;
  // each cause with how far its own number is past where it starts to break the integration
  struct Cause {
    double severity;
    std::string text;
  };
  std::string spring_text, damping_text;
  const std::string at_background = known ? "at the packing's mean overlap " + num(background_.overlap) + " (R_eff " + num(background_.reff) + ")" : "";
  if (hooke) {
    spring_text = "the time step against the stiffness: integration.dt * sqrt(" + std::string(tangential ? "kt" : "kn") + " / m_eff) = " + num(spring) +
                  " (stable well below 1; integration.dt = " + num(c.dt) + ", contact.kn = " + num(c.kn) +
                  (tangential ? ", kt = contact.kt_over_kn * kn = " + num(c.kt) : std::string()) +
                  ", the lightest particle's mass " + num(m_min) + " from contact.density and its radius)";
    damping_text = "the time step against the damping: integration.dt * gamma_n / m_eff = " + num(damping) + " (stable below 2; gamma_n = " +
                   num(c.gamman) + " from contact.restitution, against the lightest mass " + num(m_min) + ")";
  } else if (known) {
    const std::string law = contact_law_name(c.law);
    spring_text = "the time step against the stiffness: integration.dt * sqrt(k / m_eff) = " + num(spring) + " with k = " + num(stiffness) +
                  ", contact.law = " + law + "'s " + (tangential ? "tangential" : "normal") + " tangent stiffness " +
                  (tangential ? "kt sqrt(R_eff delta)" : "(3/2) kn sqrt(R_eff delta)") + " " + at_background +
                  " (stable well below 1; integration.dt = " + num(c.dt) + ", contact.kn = " + num(c.kn) + ", the lightest particle's mass " +
                  num(m_min) + " from contact.density and its radius)";
    damping_text = "the time step against the damping: integration.dt * gamma_n sqrt(R_eff delta) / m_eff = " + num(damping) + " " + at_background +
                   " (stable below 2; gamma_n = " + num(c.gamman) + " from contact.restitution, against the lightest mass " + num(m_min) + ")";
  } else {  // no background taken: the law's stiffness is not known here
    spring_text = "the time step against the stiffness: contact.law = " + std::string(contact_law_name(c.law)) +
                  "'s stiffness grows with the overlap, (3/2) kn sqrt(R_eff delta) (integration.dt = " + num(c.dt) + ", contact.kn = " + num(c.kn) +
                  ", the lightest particle's mass " + num(m_min) + ")";
    damping_text = "the time step against the damping: gamma_n sqrt(R_eff delta), gamma_n = " + num(c.gamman) + " from contact.restitution";
  }
  std::vector<Cause> causes = {
      {hooke || known ? spring : 0.0, spring_text},
      {hooke || known ? 0.5 * damping : 0.0, damping_text},
      {std::isnan(initial_overlap) ? -1.0 : initial_overlap / 0.2, "the starting overlaps: the largest was " + num(initial_overlap) +
                                  " of the sum of the radii when the run began (a large perturbation.swelling or packing.phi "
                                  "pushes particles apart faster than the damping takes the energy out)"},
  };
  if (std::isnan(initial_overlap)) causes.pop_back();  // not known here
  // a point force (perturbation.kind = point_force): against what the packing's contacts carry
  if (external_ && external_->one_id >= 0 && norm(external_->on_one) > 0) {
    const double F = norm(external_->on_one);
    std::string text = "the point force: perturbation.force = " + num(F);
    double severity = 0;
    if (known && background_.normal_force > 0) {
      // the overlap one contact of the law would need to carry F alone, against the sum of the radii
      const double reff = background_.reff;
      const double delta_F = hooke ? F / c.kn : std::cbrt(F * F / (c.kn * c.kn * reff));
      severity = delta_F / background_.radsum / 0.2;
      text += " is " + num(F / background_.normal_force) + " times the packing's mean contact force " + num(background_.normal_force) +
              "; one contact would carry it at an overlap of " + num(delta_F / background_.radsum) +
              " of the sum of the radii (the run stops at 0.5): lower perturbation.force";
    } else {
      text += " (lower it if it is large against the contact forces, contact.kn times the overlaps)";
    }
    causes.push_back({severity, text});
  }
  std::stable_sort(causes.begin(), causes.end(), [](const Cause& a, const Cause& b) { return a.severity > b.severity; });
  std::string out = "likely causes, most likely first: ";
  for (std::size_t k = 0; k < causes.size(); ++k) out += (k ? "; " : "") + std::to_string(k + 1) + ") " + causes[k].text;
  return out;
}

void System::check_finite(double initial_overlap) const {
  const std::size_t n = p_.size();
  std::size_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad) num_threads(nthreads())
  for (std::size_t i = 0; i < n; ++i) {
    const double s = p_.position[i].x + p_.position[i].y + p_.position[i].z + p_.velocity[i].x + p_.velocity[i].y +
                     p_.velocity[i].z + p_.omega[i].x + p_.omega[i].y + p_.omega[i].z + p_.force[i].x + p_.force[i].y +
                     p_.force[i].z + p_.torque[i].x + p_.torque[i].y + p_.torque[i].z;
    if (!std::isfinite(s)) bad = std::min(bad, i);
  }
  if (bad < n)
    throw DivergenceError("the simulation diverged at step " + std::to_string(step_) + ": particle " +
                          std::to_string(p_.id[bad]) + " has a non-finite position, velocity or force; " +
                          divergence_causes(initial_overlap));
}

double System::max_overlap_ratio() const {
  double m = 0;
  const ContactList& L = list_;
  for (std::size_t k = 0; k < L.pair_count(); ++k) {
    const std::int32_t i = L.owner_[k], j = L.partner_[k];
    const Vec3 d = box_.min_image(p_.position[i], p_.position[j]);
    const double radsum = p_.radius[i] + p_.radius[j];
    m = std::max(m, (radsum - norm(d)) / radsum);
  }
  return m;
}

std::size_t System::slid_count() const {
  std::size_t c = 0;
  for (std::uint8_t f : list_.slid_) c += f;
  return c;
}

System::ContactCounts System::contact_counts() const {
  const ContactList& L = list_;
  std::size_t twice_contacts = 0, twice_slid = 0, listed = 0;
  for (std::size_t i = 0; i < owned_; ++i) {
    const std::size_t wi = wedge_ ? std::size_t(wedge_->orbit_size[i]) : 1;
    for (std::int32_t k = L.offset_[i]; k < L.offset_[i + 1]; ++k) {
      const std::size_t j = std::size_t(L.partner_[k]);
      const double radsum = p_.radius[i] + p_.radius[j];
      const Vec3 d = box_.min_image(p_.position[i], p_.position[j]);
      if (!(dot(d, d) < radsum * radsum)) continue;
      const std::size_t w = wi + (j < owned_ ? (wedge_ ? std::size_t(wedge_->orbit_size[j]) : 1) : 0);
      ++listed;
      twice_contacts += w;
      twice_slid += L.slid_[std::size_t(k)] ? w : 0;
    }
  }
  return {twice_contacts / 2, twice_slid / 2, listed};
}

double System::max_force() const {
  double m = 0;
  for (std::size_t i = 0; i < owned_; ++i) m = std::max(m, dot(p_.force[i], p_.force[i]));
  return std::sqrt(m);
}

double System::max_torque_over_radius() const {
  double m = 0;
  for (std::size_t i = 0; i < owned_; ++i) m = std::max(m, dot(p_.torque[i], p_.torque[i]) / (p_.radius[i] * p_.radius[i]));
  return std::sqrt(m);
}

double System::kinetic_energy() const {
  // a wedge run: each owned particle stands for its orbit
  double e = 0;
  for (std::size_t i = 0; i < owned_; ++i) {
    const double I = 0.4 * p_.mass[i] * p_.radius[i] * p_.radius[i];
    const double w = wedge_ ? double(wedge_->orbit_size[i]) : 1.0;
    e += w * (0.5 * p_.mass[i] * dot(p_.velocity[i], p_.velocity[i]) + 0.5 * I * dot(p_.omega[i], p_.omega[i]));
  }
  return e;
}

double System::elastic_energy() const {
  return with_contact_law(params_.contact, [&](const auto law) {
    using Scaling = typename decltype(law)::scaling;
    double e = 0;
    const auto& L = list_;
    for (std::size_t i = 0; i + 1 < L.offset_.size(); ++i)
      for (std::int32_t k = L.offset_[i]; k < L.offset_[i + 1]; ++k) {
        const std::int32_t j = L.partner_[k];
        const Vec3 d = box_.min_image(p_.position[i], p_.position[j]);
        const double ri = p_.radius[i], rj = p_.radius[j], delta = ri + rj - norm(d);
        if (delta <= 0) continue;
        const double s1 = L.shear(k, 0), s2 = L.shear(k, 1), s3 = L.shear(k, 2);
        e += Scaling::elastic_energy(law.p, delta, ri * rj / (ri + rj), s1 * s1 + s2 * s2 + s3 * s3);
      }
    return e;
  });
}

Vec3 System::momentum() const {
  Vec3 m;
  if (wedge_) {  // the full box's: each owned particle's velocity under its coset representatives
    const WedgeSpec& W = *wedge_;
    for (std::size_t i = 0; i < owned_; ++i) {
      m += p_.mass[i] * p_.velocity[i];
      for (std::int32_t c = W.coset_offset[i]; c < W.coset_offset[i + 1]; ++c)
        m += p_.mass[i] * W.geometry.group.ops[std::size_t(W.coset_ops[std::size_t(c)])].apply(p_.velocity[i]);
    }
    return m;
  }
  for (std::size_t i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.velocity[i];
  return m;
}

}  // namespace greenpack
