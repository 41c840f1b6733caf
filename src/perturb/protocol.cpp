#include "perturb/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "core/decimal.hpp"
#include "core/error.hpp"
#include "dem/symmetry.hpp"
#include "dem/unfold.hpp"
#include "packing/fcc_wedge.hpp"
#include "perturb/point_force.hpp"
#include "perturb/swelling.hpp"

namespace greenpack {

const char* relax_method_name(RelaxMethod m) { return m == RelaxMethod::fire ? "fire" : "damped"; }
const char* perturbation_name(Perturbation p) { return p == Perturbation::point_force ? "point_force" : "swelling"; }

RelaxMethod parse_relax_method(const std::string& name) {
  if (name == "damped") return RelaxMethod::damped;
  if (name == "fire") return RelaxMethod::fire;
  throw Error("relaxation.method: \"" + name + "\" is not allowed; allowed: \"damped\" \"fire\"");
}

double virial_zz(const std::vector<ContactRecord>& contacts) { return virial_zz(source_of(contacts)); }

double virial_zz(const ContactSource& contacts) {
  double v = 0;
  contacts([&](const ContactRecord& c) { v += c.force.z * (c.xi.z - c.xj.z); });
  return v;
}

namespace {
void check_held(const StateSnapshot& st) {
  if (st.released) throw Error("a state's contacts were read after they were released (internal error)");
}
}  // namespace

void StateSnapshot::release_contacts() {
  released = contact_count();
  wedge.reset();
  contacts = {};
}

ContactSource StateSnapshot::contact_source() const {
  check_held(*this);
  if (wedge) return [w = wedge](const ContactVisitor& f) { w->for_each(f); };
  return source_of(contacts);
}

WeightedContactSource StateSnapshot::weighted_contact_source() const {
  check_held(*this);
  if (wedge) return [w = wedge](const WeightedContactVisitor& f) { w->for_each_weighted(f); };
  return weighted(source_of(contacts));
}

const std::vector<ContactRecord>& StateSnapshot::contact_list(std::vector<ContactRecord>& storage) const {
  check_held(*this);
  if (!wedge) return contacts;
  storage = wedge->unfolded();
  return storage;
}

std::vector<ContactRecord> StateSnapshot::contacts_where(const std::function<bool(const ContactRecord&)>& pred) const {
  std::vector<ContactRecord> out;
  contact_source()([&](const ContactRecord& c) {
    if (pred(c)) out.push_back(c);
  });
  if (wedge)  // the order of the unfolded list
    std::sort(out.begin(), out.end(), in_pair_order);
  return out;
}

namespace {

ParticleRecord record_of(const Particles& p, std::size_t i) {
  return {p.id[i], p.position[i], p.velocity[i], p.omega[i], p.force[i], p.torque[i], p.radius[i], p.mass[i]};
}

}  // namespace

void StateSnapshot::for_each_particle(const ParticleVisitor& f) const {
  if (wedge_particles) return wedge_particles->for_each(f);
  for (std::size_t i = 0; i < particles.size(); ++i) f(record_of(particles, i));
}

const Particles& StateSnapshot::particle_list(Particles& storage) const {
  if (!wedge_particles) return particles;
  storage = wedge_particles->unfolded();
  return storage;
}

ParticleRecord StateSnapshot::particle(std::int64_t id) const {
  std::optional<ParticleRecord> found;
  if (wedge_particles) {
    found = wedge_particles->find(id);
  } else {
    for (std::size_t i = 0; i < particles.size() && !found; ++i)
      if (particles.id[i] == id) found = record_of(particles, i);
  }
  if (!found) throw Error("state has no particle with id " + std::to_string(id));
  return *found;
}

void for_each_particle_pair(const StateSnapshot& a, const StateSnapshot& b,
                            const std::function<void(const ParticleRecord&, const ParticleRecord&)>& f) {
  if (a.wedge_particles && b.wedge_particles) return WedgeParticles::for_each_pair(*a.wedge_particles, *b.wedge_particles, f);
  Particles sa, sb;
  const Particles& pa = a.particle_list(sa);
  const Particles& pb = b.particle_list(sb);
  if (pa.size() != pb.size()) throw Error("two states of different particle counts (internal error)");
  std::vector<std::size_t> index_of(pb.size());
  for (std::size_t i = 0; i < pb.size(); ++i) index_of[std::size_t(pb.id[i])] = i;
  for (std::size_t i = 0; i < pa.size(); ++i) f(record_of(pa, i), record_of(pb, index_of[std::size_t(pa.id[i])]));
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

// The wedge's engine needs a box longer than four list cutoffs (the largest particle's diameter
// plus the skin): a swelling that grows the source past it cannot run on the wedge.
struct WedgeTooSmall : SymmetryError {
  using SymmetryError::SymmetryError;
};
void check_wedge_holds(const Particles& q, const Box& box, double skin, const std::string& name, double s) {
  double rmax = 0;
  for (double r : q.radius) rmax = std::max(rmax, r);
  if (2 * rmax + skin >= 0.25 * box.length)
    throw WedgeTooSmall(name + ": the box is too small for the wedge at swelling s = " + shortest_decimal(s) +
                        " (L must exceed four times the list cutoff, the largest diameter plus the skin)");
}

// The state the relaxations start from and its source: a listed packing (`full`; the source's
// indices into it), or its wedge's representatives alone (`wedge`; the source's owned
// particles). The wedge's orbits are found once: the source is made of whole orbits, so any
// swelling keeps them and changes only the radii and masses of the source's representatives.
struct Start {
  const Particles* full = nullptr;
  std::optional<WedgeSetup> wedge;
  std::size_t c0 = 0;                 // index of the centre particle in the packing (its id on the lattice)
  std::int64_t c0_id = 0;
  Vec3 centre;
  std::vector<std::size_t> cluster;   // the source: indices into `full`, or owned particles of `wedge`
  std::vector<std::int64_t> cluster_ids;
  double cluster_radius = 0;
};

// The source's owned particles on the wedge: the representatives of the orbits it holds, which
// must be whole (a cluster that cuts a distance shell breaks the symmetry).
std::vector<std::size_t> source_on_wedge(const WedgeSetup& ws, const std::vector<std::int64_t>& cluster_ids,
                                         const std::string& name) {
  std::vector<std::int64_t> sorted = cluster_ids;
  std::sort(sorted.begin(), sorted.end());
  auto in_cluster = [&](std::int64_t id) { return std::binary_search(sorted.begin(), sorted.end(), id); };
  std::vector<std::size_t> owned;
  std::size_t held = 0;
  for (std::size_t k = 0; k < ws.owned.size(); ++k) {
    bool any = false, all = true;
    for (std::size_t g = 0; g < ws.orbits.order; ++g) {
      const bool in = in_cluster(ws.orbits.id(k, g));
      any = any || in;
      all = all && in;
    }
    if (any != all)
      throw SymmetryError(name + ": the swollen cluster holds particle " + std::to_string(ws.full_id[k]) +
                          " but not all its images (the swollen cluster cuts a distance shell, which breaks the symmetry)");
    if (any) owned.push_back(k), held += std::size_t(ws.orbits.orbit_size[k]);
  }
  if (held != sorted.size()) throw SymmetryError(name + ": the swollen cluster is not a union of orbits (internal error)");
  return owned;
}

// The first swelling (or 0.01) must fit the wedge, else `auto` runs the full box from the start.
void check_first_swelling(const Start& st, const ProtocolParams& params, const Box& box, const std::string& name) {
  Particles q = st.wedge->owned;
  const double s = params.swelling != 0 ? params.swelling : 0.01;
  swell(q, st.cluster, s, params.density);
  check_wedge_holds(q, box, params.engine.skin, name, s);
}

// The source on the listed particles P: c0, the cluster (indices into P), their ids and radius.
void find_source(Start& st, const Particles& p, const Box& box, const ProtocolParams& params) {
  st.c0 = centre_particle(p, box);
  st.c0_id = p.id[st.c0];
  st.centre = p.position[st.c0];
  st.cluster = swelling_cluster(p, box, st.c0, params.cluster_radius, params.cluster_fraction);
  st.cluster_ids.clear();
  for (std::size_t i : st.cluster) st.cluster_ids.push_back(p.id[i]);
  st.cluster_radius = cluster_radius(p, box, st.c0, st.cluster);
}

// The listed packing's start: its source, and the wedge when params ask for one and it holds
// (`auto` falls back to the full box where the setup is not symmetric; an explicit group that
// does not hold throws SymmetryError naming the cause).
Start listed_start(const Packing& packing, const ProtocolParams& params) {
  Start st;
  st.full = &packing.particles;
  const Particles& p = packing.particles;
  find_source(st, p, packing.box, params);
  const bool automatic = params.symmetry == "auto";
  const SymmetryKind asked = automatic ? SymmetryKind::cubic : parse_symmetry(params.symmetry);
  if (asked == SymmetryKind::full || params.external) return st;
  const std::string name = "packing.symmetry = " + std::string(symmetry_name(asked));
  try {
    Start w = st;
    w.wedge = make_wedge_setup(p, packing.box, st.centre, asked);  // throws naming what breaks the symmetry
    w.cluster = source_on_wedge(*w.wedge, st.cluster_ids, name);
    check_first_swelling(w, params, packing.box, name);
    return w;
  } catch (const SymmetryError&) {
    if (!automatic) throw;
  }
  return st;
}

// The perfect lattice's start on the wedge, its full box never listed; none where the lattice's
// source cannot be found locally (a source of half the box) or, under `auto`, the wedge does not hold.
std::optional<Start> lattice_start(const FccLattice& l, const ProtocolParams& params) {
  const bool automatic = params.symmetry == "auto";
  const SymmetryKind asked = automatic ? SymmetryKind::cubic : parse_symmetry(params.symmetry);
  if (asked == SymmetryKind::full || params.external) return std::nullopt;
  const std::optional<LatticeSource> source = lattice_source(l, params.cluster_radius, params.cluster_fraction);
  if (!source) return std::nullopt;
  Start st;
  st.c0 = std::size_t(source->c0);
  st.c0_id = source->c0;
  st.centre = source->centre;
  st.cluster_ids = source->cluster;
  st.cluster_radius = source->radius;
  const std::string name = "packing.symmetry = " + std::string(symmetry_name(asked));
  try {
    st.wedge = fcc_wedge_setup(l, st.c0_id, asked);
    st.cluster = source_on_wedge(*st.wedge, st.cluster_ids, name);
    check_first_swelling(st, params, l.box(), name);
  } catch (const SymmetryError&) {
    if (!automatic) throw;
    return std::nullopt;
  }
  return st;
}

using Relaxed = std::pair<RelaxRecord, StateSnapshot>;

// The unperturbed state's relaxation (damped dynamics whatever relaxation.method says; the lattice
// already is relaxed), left at rest. The same on the full box and on the wedge.
RelaxRecord relax_at_rest(System& sys, const ProtocolParams& params, const ProtocolObserver& observer) {
  ProtocolParams damped = params;
  damped.method = RelaxMethod::damped;
  RelaxRecord record = relax_with(sys, damped, params.initial_relax, "initial", 0, observer);
  for (auto& v : sys.particles_mut().velocity) v = {};
  for (auto& w : sys.particles_mut().omega) w = {};
  return record;
}

// A wedge engine's state as the full box's: the particles and contacts kept as the wedge's
// (generated on demand).
StateSnapshot unfolded_snapshot(const System& sys, const WedgeSetup& ws) {
  StateSnapshot st;
  st.wedge_particles = std::make_shared<const WedgeParticles>(sys, ws);
  st.wedge = std::make_shared<const WedgeContacts>(sys, ws);
  st.virial_zz = virial_zz(st.contact_source());
  return st;
}

// The unperturbed state on the wedge: relaxed there (the lattice already is), at rest; the
// wedge's representatives take its relaxed positions, from which every swelling starts.
StateSnapshot initial_on_wedge(WedgeSetup& ws, const ProtocolParams& params, const Box& box, const ProtocolObserver& observer,
                               RelaxRecord* record) {
  System sys(ws.owned, box, params.engine, ws.spec);
  *record = relax_at_rest(sys, params, observer);
  const Particles& q = sys.particles();
  for (std::size_t k = 0; k < sys.owned_count(); ++k) {  // owned ids are the representatives' order
    const std::size_t id = std::size_t(q.id[k]);
    ws.owned.position[id] = q.position[k];
    ws.owned.velocity[id] = {};
    ws.owned.omega[id] = {};
  }
  return unfolded_snapshot(sys, ws);
}

// One swollen relaxation on the wedge, SOURCE its owned particles to swell by s; RELAXED is called
// once it has relaxed, before its state is taken (the caller drops the state it kept till then:
// a run holds two states beside the engine, not three).
Relaxed relax_on_wedge(const WedgeSetup& wedge, const std::vector<std::size_t>& source, double s, const ProtocolParams& params,
                       const Box& box, int relaxation, const ProtocolObserver& observer, const std::function<void()>& relaxed) {
  // the swollen copy of the representatives goes into the engine (no copy of the setup beside it)
  System sys = [&] {
    Particles owned = wedge.owned;
    swell(owned, source, s, params.density);
    check_wedge_holds(owned, box, params.engine.skin, "packing.symmetry = " + params.symmetry, s);
    return System(std::move(owned), box, params.engine, wedge.spec);
  }();
  RelaxRecord rec = relax_with(sys, params, params.relax, "relax s=" + std::to_string(s), relaxation, observer);
  relaxed();
  return {std::move(rec), unfolded_snapshot(sys, wedge)};
}

// The largest swelling the calibration tries: perturbation.swelling's own maximum.
constexpr double largest_swelling = 10;

// The calibration of the swelling to the target F_app: secant steps on F_app(s) from the first
// relaxation, F_app(0) = 0 as the point before it; RELAX relaxes at s and keeps the result in OUT.
// A target out of reach ends the calibration, not the run: when the next iterate would pass the
// largest swelling, or a swelling the calibration chose fails to relax (it diverges, or the
// source outgrows the box), OUT keeps the last relaxation, is not calibrated, and says why.
void calibrate(ProtocolResult& out, const ProtocolParams& params, const std::function<void(double)>& relax) {
  const double T = params.force_target;
  out.calibrated = false;
  auto reached = [&] {
    double best = 0;
    for (const auto& c : out.calibration) best = std::max(best, c.apparent_force);
    return "the largest F_app reached is " + shortest_decimal(best) + " k d";
  };
  double s_prev = 0, f_prev = 0;  // F_app(0) = 0: the first secant step is the linear estimate
  for (int it = 0; it < params.max_calibration; ++it) {
    const double s = out.swelling, f = out.apparent.apparent_force;
    if (std::fabs(f - T) <= params.force_tolerance * T) { out.calibrated = true; break; }
    if (f == f_prev) {  // no information: stop, recorded as not calibrated
      out.calibration_note = "F_app did not change between s = " + shortest_decimal(s_prev) + " and s = " + shortest_decimal(s) +
                             "; " + reached();
      break;
    }
    double s_next = s - (f - T) * (s - s_prev) / (f - f_prev);
    if (!(s_next > 0)) s_next = 0.5 * s;
    if (s_next > largest_swelling) {
      if (s >= largest_swelling) {
        out.calibration_note = "the target F_app = " + shortest_decimal(T) + " k d needs a swelling beyond the largest, s = " +
                               shortest_decimal(largest_swelling) + "; " + reached();
        break;
      }
      s_next = largest_swelling;
    }
    s_prev = s;
    f_prev = f;
    try {
      relax(s_next);  // OUT keeps its state when the relaxation fails (a failure after it, taking its state, ends the run)
    } catch (const WedgeTooSmall&) {
      throw;  // `auto` runs the point again on the full box
    } catch (const Error& e) {
      if (out.final_state.particle_count() == 0) throw;  // it relaxed, and the kept state was dropped: not a failed swelling
      out.calibration_note = "the target F_app = " + shortest_decimal(T) + " k d is out of reach: the swelling s = " +
                             shortest_decimal(s_next) + " it called for failed (" + e.what() + "); " + reached() +
                             " (at s = " + shortest_decimal(out.swelling) + ", the state kept)";
      break;
    }
  }
  const double f = out.apparent.apparent_force;
  if (std::fabs(f - T) <= params.force_tolerance * T) out.calibrated = true, out.calibration_note.clear();
  else if (out.calibration_note.empty())
    out.calibration_note = "no iterate within " + std::to_string(params.max_calibration) + " relaxations came within " +
                           shortest_decimal(100 * params.force_tolerance) + " % of the target; " + reached();
}

}  // namespace

// The protocol from START (BOX its box). The full box relaxes from START.full.
static ProtocolResult run_protocol_from(Start& start, const Box& box, const ProtocolParams& params, const ProtocolObserver& observer) {
  const bool point = params.perturbation == Perturbation::point_force;
  if (point && (start.wedge || params.external))
    throw Error("perturbation.kind = point_force runs in greenpack's own engine on the full box (packing.symmetry = full or auto, "
                "engine.name = native)");
  if (point && !(params.force_target > 0))
    throw Error("perturbation.kind = point_force needs the force: perturbation.force > 0 (in k d)");
  ProtocolResult out;
  out.box = box;
  out.symmetry = start.wedge ? symmetry_name(start.wedge->spec.geometry.group.kind) : "full";
  out.symmetry_order = start.wedge ? int(start.wedge->orbits.order) : 1;
  std::optional<System> base;  // the full box's unperturbed engine (none on the wedge)
  if (start.wedge) {
    out.initial = initial_on_wedge(*start.wedge, params, box, observer, &out.initial_relax);
  } else {
    base.emplace(*start.full, box, params.engine);
    out.initial_relax = relax_at_rest(*base, params, observer);
    out.initial = snapshot(*base);
    find_source(start, base->particles(), box, params);  // the source again on the relaxed state
  }
  if (out.initial.contact_count() == 0)
    throw Error("the unperturbed packing has no contacts: nothing carries a force, so a perturbation has no response "
                "(raise packing.phi, or use a packing whose particles touch)");
  out.c0 = start.c0;
  out.c0_id = start.c0_id;
  out.cluster_radius = start.cluster_radius;
  out.cluster_ids = start.cluster_ids;
  out.owned_particles = start.wedge ? start.wedge->owned.size() : start.full->size();
  const Vec3 centre = start.centre;
  const std::vector<std::size_t>& cluster = start.cluster;
  const auto near = [&](const ContactRecord& c) {
    return reaches_apparent_force_window(c, centre, box, out.cluster_radius, params.apparent);
  };
  std::vector<ContactRecord> near_initial = out.initial.contacts_where(near);

  int relaxation = 0;  // the swollen relaxations so far
  auto one = [&](double s) -> Relaxed {
    ++relaxation;
    if (params.external) {
      ExternalRelaxation x = params.external(*base, cluster, s);
      out.initial = std::move(x.initial);  // the other engine's unperturbed state: the response is all its own
      near_initial = out.initial.contacts_where(near);
      return {std::move(x.relax), std::move(x.final_state)};
    }
    // once relaxed, the state kept so far goes before the new one is taken
    const auto drop_kept = [&] { out.final_state = StateSnapshot{}; };
    if (start.wedge) return relax_on_wedge(*start.wedge, cluster, s, params, box, relaxation, observer, drop_kept);
    System sys = *base;
    sys.clear_slid();  // the slid record covers this relaxation only
    if (point) sys.set_external_force(point_force_load(s, out.c0_id, sys.particles().size()));
    else swell(sys.particles_mut(), cluster, s, params.density);
    sys.invalidate();
    RelaxRecord rec = relax_with(sys, params, params.relax, (point ? "relax F=" : "relax s=") + std::to_string(s), relaxation, observer);
    drop_kept();
    return {std::move(rec), snapshot(sys)};
  };
  // a relaxation's result kept, with its F_app (from the contacts that reach the window)
  auto keep = [&](double s, Relaxed&& r) {
    out.swelling = point ? 0.0 : s;
    out.point_force = point ? s : 0.0;
    out.relax = std::move(r.first);
    out.final_state = std::move(r.second);
    out.apparent = measure_apparent_force(near_initial, out.final_state.contacts_where(near), centre, box,
                                          out.cluster_radius, params.apparent);
    out.calibration.push_back({out.swelling, out.apparent.apparent_force, out.relax.steps, out.relax.converged});
    if (observer.on_relaxed)
      observer.on_relaxed({relaxation, params.force_target > 0 && !point ? params.max_calibration + 1 : 1, out.swelling,
                           out.apparent.apparent_force, point ? 0.0 : params.force_target, params.force_tolerance, out.relax.steps,
                           out.relax.converged});
  };

  if (point) {  // the force is the input: one relaxation, nothing to calibrate
    keep(params.force_target, one(params.force_target));
    return out;
  }
  keep(params.swelling, one(params.swelling));
  if (params.force_target > 0) calibrate(out, params, [&](double s) { keep(s, one(s)); });
  return out;
}

// The protocol on the start MAKE gives, run again on the full box under `auto` when a later
// swelling outgrows the wedge (the group is chosen on the first swelling; the same result, to
// round-off). LISTED gives the full box's packing, made only when it is needed.
static ProtocolResult run_protocol_guarded(const std::function<Start(const ProtocolParams&)>& make, const Box& box,
                                           const std::function<const Packing&()>& listed, const ProtocolParams& params,
                                           const ProtocolObserver& observer) {
  try {
    Start st = make(params);
    return run_protocol_from(st, box, params, observer);
  } catch (const WedgeTooSmall& e) {
    if (params.symmetry != "auto") throw;
    ProtocolParams full = params;
    full.symmetry = "full";
    Start st = listed_start(listed(), full);
    ProtocolResult out = run_protocol_from(st, box, full, observer);
    out.symmetry_note = std::string(e.what()) + "; packing.symmetry = auto ran the point on the full box";
    return out;
  }
}

ProtocolResult run_protocol(const Packing& packing, const ProtocolParams& params, const ProtocolObserver& observer) {
  return run_protocol_guarded([&](const ProtocolParams& p) { return listed_start(packing, p); }, packing.box,
                              [&]() -> const Packing& { return packing; }, params, observer);
}

ProtocolResult run_protocol(const FccLattice& lattice, const ProtocolParams& params, const ProtocolObserver& observer) {
  std::optional<Packing> packing;  // the full box, listed only where the wedge does not hold
  auto listed = [&]() -> const Packing& {
    if (!packing) packing = make_fcc(lattice);
    return *packing;
  };
  auto make = [&](const ProtocolParams& p) {
    std::optional<Start> st = lattice_start(lattice, p);
    return st ? std::move(*st) : listed_start(listed(), p);
  };
  return run_protocol_guarded(make, lattice.box(), listed, params, observer);
}

}  // namespace greenpack
