#include "perturb/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>

#include "core/error.hpp"
#include "dem/symmetry.hpp"
#include "dem/unfold.hpp"
#include "perturb/swelling.hpp"

namespace greenpack {

const char* relax_method_name(RelaxMethod m) { return m == RelaxMethod::fire ? "fire" : "damped"; }

RelaxMethod parse_relax_method(const std::string& name) {
  if (name == "damped") return RelaxMethod::damped;
  if (name == "fire") return RelaxMethod::fire;
  throw Error("relaxation.method: \"" + name + "\" is not allowed; allowed: \"damped\" \"fire\"");
}

double virial_zz(const std::vector<ContactRecord>& contacts) {
  double v = 0;
  for (const auto& c : contacts) v += c.force.z * (c.xi.z - c.xj.z);
  return v;
}

namespace {

StateSnapshot snapshot(const System& s) {
  StateSnapshot out;
  out.particles = s.particles();
  out.contacts = contact_forces(s);
  out.virial_zz = virial_zz(out.contacts);
  return out;
}

RelaxRecord relax_with(System& s, const ProtocolParams& p, const RelaxParams& rp, const std::string& stage,
                       int relaxation, const ProtocolObserver& observer) {
  RelaxStatus st;
  st.stage = stage;
  st.relaxation = relaxation;
  std::function<void(std::int64_t, double)> cb;
  if (observer.on_check)
    cb = [&](std::int64_t steps, double res) {
      if (steps == 0) st.initial_residual = res;
      st.steps = steps;
      st.residual = res;
      st.threshold = rp.relative ? rp.tolerance * st.initial_residual : rp.tolerance;
      st.kinetic_energy = s.kinetic_energy();
      const System::ContactCounts n = s.contact_counts();
      st.contacts = n.contacts;
      st.slid = n.slid;
      observer.on_check(st);
    };
  return p.method == RelaxMethod::fire ? relax_fire(s, rp, p.fire, cb) : relax(s, rp, cb);
}

// The symmetry group the relaxations run under (DESIGN.md section 13) and the wedge's orbits
// (found once: swelling keeps them). `auto` falls back to the full box where the setup is not
// symmetric; an explicit group that does not hold throws SymmetryError naming the cause.
struct SymmetryChoice {
  SymmetryKind kind = SymmetryKind::full;
  std::optional<WedgeSetup> wedge;
};

SymmetryChoice choose_symmetry(const Particles& p0, const std::vector<std::size_t>& cluster, const Box& box, Vec3 centre,
                               const ProtocolParams& params) {
  SymmetryChoice out;
  const bool automatic = params.symmetry == "auto";
  const SymmetryKind asked = automatic ? SymmetryKind::cubic : parse_symmetry(params.symmetry);
  if (asked == SymmetryKind::full) return out;
  const std::string name = "packing.symmetry = " + std::string(symmetry_name(asked));
  try {
    Particles q = p0;
    swell(q, cluster, params.swelling != 0 ? params.swelling : 0.01, params.density);
    double rmax = 0;
    for (double r : q.radius) rmax = std::max(rmax, r);
    if (2 * rmax + params.engine.skin >= 0.25 * box.length)
      throw SymmetryError(name + ": the box is too small for the wedge (L must exceed four times the list cutoff)");
    out.wedge = make_wedge_setup(q, box, centre, asked);  // throws naming what breaks the symmetry
    out.kind = asked;
  } catch (const SymmetryError&) {
    if (!automatic) throw;
  }
  return out;
}

using Relaxed = std::tuple<RelaxRecord, StateSnapshot, ApparentForce>;

// One swollen relaxation on the wedge, unfolded to the full box. The cluster is made of whole
// shells, so any swelling keeps the orbits: only the representatives' radii and masses change.
Relaxed relax_on_wedge(const Particles& p0, const std::vector<std::size_t>& cluster, double s, const WedgeSetup& wedge,
                       const ProtocolParams& params, const Box& box, int relaxation, const ProtocolObserver& observer,
                       const ProtocolResult& out, Vec3 centre) {
  Particles q = p0;
  swell(q, cluster, s, params.density);
  WedgeSetup ws = wedge;
  for (std::size_t k = 0; k < ws.owned.size(); ++k) {
    ws.owned.radius[k] = q.radius[ws.orbits.rep[k]];
    ws.owned.mass[k] = q.mass[ws.orbits.rep[k]];
  }
  System sys(ws.owned, box, params.engine, ws.spec);
  RelaxRecord rec = relax_with(sys, params, params.relax, "relax s=" + std::to_string(s), relaxation, observer);
  StateSnapshot fin;
  const Particles u = unfold_particles(sys, ws);  // indexed by id: put back in p0's order
  fin.particles.resize(u.size());
  for (std::size_t i = 0; i < p0.size(); ++i) {
    const std::size_t k = std::size_t(p0.id[i]);
    fin.particles.position[i] = u.position[k]; fin.particles.velocity[i] = u.velocity[k];
    fin.particles.omega[i] = u.omega[k]; fin.particles.force[i] = u.force[k]; fin.particles.torque[i] = u.torque[k];
    fin.particles.radius[i] = u.radius[k]; fin.particles.mass[i] = u.mass[k]; fin.particles.id[i] = u.id[k];
  }
  fin.contacts = unfold_contacts(sys, ws);
  fin.virial_zz = virial_zz(fin.contacts);
  ApparentForce af = measure_apparent_force(out.initial.contacts, fin.contacts, centre, box, out.cluster_radius, params.apparent);
  return {std::move(rec), std::move(fin), std::move(af)};
}

}  // namespace

ProtocolResult run_protocol(const Packing& packing, const ProtocolParams& params, const ProtocolObserver& observer) {
  ProtocolResult out;
  out.box = packing.box;
  System base(packing.particles, packing.box, params.engine);
  // the unperturbed state: relaxed (the lattice already is), at rest
  ProtocolParams damped = params;
  damped.method = RelaxMethod::damped;
  out.initial_relax = relax_with(base, damped, params.initial_relax, "initial", 0, observer);
  for (auto& v : base.particles_mut().velocity) v = {};
  for (auto& w : base.particles_mut().omega) w = {};
  out.initial = snapshot(base);

  const Particles& p0 = base.particles();
  out.c0 = centre_particle(p0, packing.box);
  out.c0_id = p0.id[out.c0];
  const auto cluster = swelling_cluster(p0, packing.box, out.c0, params.cluster_radius, params.cluster_fraction);
  out.cluster_radius = cluster_radius(p0, packing.box, out.c0, cluster);
  for (std::size_t i : cluster) out.cluster_ids.push_back(p0.id[i]);
  const Vec3 centre = p0.position[out.c0];
  const SymmetryChoice sym = choose_symmetry(p0, cluster, packing.box, centre, params);
  out.symmetry = symmetry_name(sym.kind);
  out.symmetry_order = int(SymmetryGroup::make(sym.kind).order());
  out.owned_particles = sym.wedge ? sym.wedge->owned.size() : p0.size();

  int relaxation = 0;  // the swollen relaxations so far
  auto one = [&](double s) -> Relaxed {
    ++relaxation;
    if (params.external) {
      ExternalRelaxation x = params.external(base, cluster, s);
      out.initial = std::move(x.initial);  // the other engine's unperturbed state: the response is all its own
      ApparentForce af = measure_apparent_force(out.initial.contacts, x.final_state.contacts, centre, packing.box,
                                                out.cluster_radius, params.apparent);
      return {std::move(x.relax), std::move(x.final_state), std::move(af)};
    }
    if (sym.wedge) return relax_on_wedge(p0, cluster, s, *sym.wedge, params, packing.box, relaxation, observer, out, centre);
    System sys = base;
    sys.clear_slid();  // the slid record covers this relaxation only
    swell(sys.particles_mut(), cluster, s, params.density);
    sys.invalidate();
    RelaxRecord rec = relax_with(sys, params, params.relax, "relax s=" + std::to_string(s), relaxation, observer);
    StateSnapshot fin = snapshot(sys);
    ApparentForce af = measure_apparent_force(out.initial.contacts, fin.contacts, centre, packing.box, out.cluster_radius, params.apparent);
    return {std::move(rec), std::move(fin), std::move(af)};
  };
  auto keep = [&](double s, Relaxed&& r) {
    out.swelling = s;
    out.relax = std::move(std::get<0>(r));
    out.final_state = std::move(std::get<1>(r));
    out.apparent = std::move(std::get<2>(r));
    out.calibration.push_back({s, out.apparent.apparent_force, out.relax.steps, out.relax.converged});
    if (observer.on_relaxed)
      observer.on_relaxed({relaxation, params.force_target > 0 ? params.max_calibration + 1 : 1, s, out.apparent.apparent_force,
                           params.force_target, params.force_tolerance, out.relax.steps, out.relax.converged});
  };

  keep(params.swelling, one(params.swelling));
  if (params.force_target > 0) {
    const double T = params.force_target;
    out.calibrated = false;
    double s_prev = 0, f_prev = 0;  // F_app(0) = 0: the first secant step is the linear estimate
    for (int it = 0; it < params.max_calibration; ++it) {
      const double s = out.swelling, f = out.apparent.apparent_force;
      if (std::fabs(f - T) <= params.force_tolerance * T) { out.calibrated = true; break; }
      if (f == f_prev) break;  // no information: stop, recorded as not calibrated
      double s_next = s - (f - T) * (s - s_prev) / (f - f_prev);
      if (!(s_next > 0)) s_next = 0.5 * s;
      s_prev = s;
      f_prev = f;
      keep(s_next, one(s_next));
    }
    const double f = out.apparent.apparent_force;
    if (std::fabs(f - T) <= params.force_tolerance * T) out.calibrated = true;
  }
  return out;
}

}  // namespace greenpack
