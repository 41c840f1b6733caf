#include "dem/contact_forces.hpp"

#include "dem/contact_law.hpp"
#include "dem/pair_gather.hpp"
#include "dem/system.hpp"

namespace greenpack {

std::vector<ContactRecord> contact_forces(const System& s) {
  // Re-evaluates each pair of the current state without touching the history,
  // exactly as the last force evaluation saw it.
  const Particles& p = s.particles();
  const ContactList& L = s.contacts();
  const Box& box = s.box();
  std::vector<ContactRecord> out;
  with_contact_law(s.params().contact, [&](const auto law) {
    for (std::size_t k = 0; k < L.pair_count(); ++k) {
      const std::int32_t i = L.owner()[k], j = L.partner()[k];
      Vec3 xj;
      const PairInput in = gather_pair(box, p.position.data(), p.velocity.data(), p.omega.data(), p.radius.data(), i, j,
                                       L.meff()[k], L.shear(k, 0), L.shear(k, 1), L.shear(k, 2), &xj);
      if (!(in.rsq < in.radsum * in.radsum)) continue;
      // history already advanced for this state: evaluate without updating it
      const PairResult r = law.template evaluate<false>(in);
      const Vec3 xi = p.position[i];
      const double delx = in.delx, dely = in.dely, delz = in.delz, rsq = in.rsq;
      const Vec3 f{r.fx, r.fy, r.fz};
      const Vec3 del{delx, dely, delz};
      const Vec3 fn = del * (dot(f, del) / rsq);
      out.push_back({p.id[i], p.id[j], xi, xj, f, fn, L.slid(k)});
    }
  });
  return out;
}

}  // namespace greenpack
