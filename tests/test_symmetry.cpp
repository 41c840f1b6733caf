// Symmetry-reduced runs (docs/definitions.md, "Symmetry-reduced runs"): the group, orbits and
// stabilisers, the symmetry check, and the wedge against the full box.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include <optional>

#include "cg/fft_stress.hpp"
#include "cg/symmetric_fill.hpp"
#include "dem/relaxation.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/field_file.hpp"
#include "dem/symmetry.hpp"
#include "dem/unfold.hpp"
#include "dem/contact_law.hpp"
#include "helpers.hpp"
#include "perturb/swelling.hpp"
#include "packing/fcc_wedge.hpp"
#include "perturb/protocol.hpp"
#include "perturb/sliding_record.hpp"

using namespace greenpack;

namespace {

struct SymSetup {
  Packing packing;
  Vec3 c0;
};

// FCC with the cluster within `radius` of the centre particle swollen by s.
SymSetup swollen(int cells, double s, double radius = 1.0) {
  SymSetup out;
  out.packing = make_fcc(cells, 0.742);
  const std::size_t c0 = centre_particle(out.packing.particles, out.packing.box);
  out.c0 = out.packing.particles.position[c0];
  if (s != 0) {
    const auto cl = cluster_within(out.packing.particles, out.packing.box, c0, radius);
    swell(out.packing.particles, cl, s, unit_density);
  }
  return out;
}

}  // namespace

TEST(Symmetry, GroupsAreClosedWithInversesAndDeterminants) {
  for (auto kind : {SymmetryKind::full, SymmetryKind::octant, SymmetryKind::cubic}) {
    const SymmetryGroup g = SymmetryGroup::make(kind);
    const std::size_t n = g.order();
    EXPECT_EQ(n, kind == SymmetryKind::cubic ? 48u : kind == SymmetryKind::octant ? 8u : 1u);
    EXPECT_EQ(g.ops[0].str(), "(x, y, z)");
    int proper = 0;
    for (std::size_t a = 0; a < n; ++a) {
      EXPECT_EQ(g.compose(int(a), g.inv[a]), 0);
      proper += g.ops[a].det > 0;
      const Vec3 v{0.3, -1.7, 2.9};
      for (std::size_t b = 0; b < n; ++b) {
        const Vec3 lhs = g.ops[std::size_t(g.compose(int(a), int(b)))].apply(v);
        const Vec3 rhs = g.ops[a].apply(g.ops[b].apply(v));
        EXPECT_EQ(lhs, rhs);
      }
    }
    EXPECT_EQ(std::size_t(proper), n == 1 ? 1 : n / 2);  // half the elements are rotations
  }
}

TEST(Symmetry, OrbitsOfTheFccLatticeCoverEverySiteOnce) {
  for (int cells : {4, 5, 6}) {
    for (auto kind : {SymmetryKind::octant, SymmetryKind::cubic}) {
      const SymSetup s = swollen(cells, 0);
      const Particles& p = s.packing.particles;
      WedgeGeometry geo(kind, s.packing.box, s.c0);
      const OrbitTable t = decompose_orbits(p, geo);
      const std::size_t G = geo.group.order();
      std::size_t sum = 0;
      for (std::size_t k = 0; k < t.rep.size(); ++k) {
        sum += std::size_t(t.orbit_size[k]);
        EXPECT_EQ(std::size_t(t.orbit_size[k] * t.stabiliser_order[k]), G);
        // the distinct members of an orbit number its size
        std::set<std::int64_t> m(t.member->begin() + std::ptrdiff_t(k * G), t.member->begin() + std::ptrdiff_t((k + 1) * G));
        EXPECT_EQ(m.size(), std::size_t(t.orbit_size[k]));
        // the representative lies in the closed wedge
        EXPECT_LE(geo.outside(geo.offset(p.position[t.rep[k]])), 1e-9);
      }
      EXPECT_EQ(sum, p.size()) << "cells " << cells << " " << symmetry_name(kind);
      // every site is the image of exactly one representative
      std::vector<int> hits(p.size(), 0);
      for (std::size_t k = 0; k < t.rep.size(); ++k) {
        std::set<std::int64_t> m(t.member->begin() + std::ptrdiff_t(k * G), t.member->begin() + std::ptrdiff_t((k + 1) * G));
        for (std::int64_t id : m) ++hits[std::size_t(id)];
      }
      for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(hits[i], 1) << "particle " << i;
      // stabilisers: c0 has the whole group, a site in the open wedge only the identity
      const std::size_t rc0 = std::size_t(t.rep_of[centre_particle(p, s.packing.box)]);
      EXPECT_EQ(std::size_t(t.stabiliser_order[rc0]), G);
      EXPECT_EQ(*std::min_element(t.stabiliser_order.begin(), t.stabiliser_order.end()), 1);
      if (kind == SymmetryKind::cubic)
        std::printf("[ ORBITS   ] cells %d: N = %zu, %zu representatives (cubic)\n", cells, p.size(), t.rep.size());
    }
  }
  // a nearest neighbour of c0, (a/2, a/2, 0): stabiliser {e, swap x y, -z, both} in O_h
  const SymSetup s = swollen(4, 0);
  WedgeGeometry geo(SymmetryKind::cubic, s.packing.box, s.c0);
  const double a = fcc_lattice_constant(0.742);
  EXPECT_EQ(geo.stabiliser({0.5 * a, 0.5 * a, 0}).size(), 4u);
  EXPECT_EQ(geo.stabiliser({a, 0, 0}).size(), 8u);
  EXPECT_EQ(geo.stabiliser({a, 0.5 * a, 0.5 * a}).size(), 2u);  // {e, swap y z}
}

TEST(Symmetry, BrokenSymmetryIsRefusedNamingTheCause) {
  auto expect_refused = [](const Particles& p, const Box& box, Vec3 c0, const std::string& cause) {
    try {
      make_wedge_setup(p, box, c0, SymmetryKind::cubic);
      ADD_FAILURE() << "not refused: " << cause;
    } catch (const SymmetryError& e) {
      EXPECT_NE(std::string(e.what()).find(cause), std::string::npos) << e.what();
    }
  };
  const SymSetup s = swollen(4, 0.01);
  {  // jitter
    Particles p = s.packing.particles;
    p.position[17].x += 1e-4;
    expect_refused(p, s.packing.box, s.c0, "jitter");
  }
  {  // a vacancy
    Particles p;
    for (std::size_t i = 0; i < s.packing.particles.size(); ++i)
      if (i != 40) p.push_back(s.packing.particles.position[i], s.packing.particles.radius[i], s.packing.particles.mass[i], std::int64_t(p.size()));
    expect_refused(p, s.packing.box, s.c0, "vacancy");
  }
  {  // polydispersity
    Particles p = s.packing.particles;
    p.radius[3] *= 1.01;
    expect_refused(p, s.packing.box, s.c0, "polydispersity");
  }
  {  // a cluster that cuts a shell: swell one neighbour of c0 only
    SymSetup t = swollen(4, 0);
    const std::size_t c0 = centre_particle(t.packing.particles, t.packing.box);
    auto cl = cluster_within(t.packing.particles, t.packing.box, c0, 1.0);
    cl.resize(3);
    swell(t.packing.particles, cl, 0.01, unit_density);
    expect_refused(t.packing.particles, t.packing.box, t.c0, "cuts a distance shell");
  }
  {  // velocities
    Particles p = s.packing.particles;
    p.velocity[5] = {1e-3, 0, 0};
    expect_refused(p, s.packing.box, s.c0, "initial velocities");
  }
  EXPECT_NO_THROW(make_wedge_setup(s.packing.particles, s.packing.box, s.c0, SymmetryKind::cubic));
}

namespace {

struct Agreement {
  double x = 0;          // max position difference (d)
  double f = 0;          // max contact-force difference / largest contact force
  double fmax = 0;
  std::size_t full_contacts = 0, unfolded_contacts = 0, missing = 0;
  std::size_t sliding_full = 0;
};

Agreement compare(const System& full, const System& wedge, const WedgeSetup& ws) {
  Agreement a;
  const Particles u = unfold_particles(wedge, ws);
  const Particles& p = full.particles();
  EXPECT_EQ(u.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d = full.box().min_image(p.position[i], u.position[std::size_t(p.id[i])]);
    a.x = std::max({a.x, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  }
  const auto cf = contact_forces(full);
  const auto cu = unfold_contacts(wedge, ws);
  a.full_contacts = cf.size();
  a.unfolded_contacts = cu.size();
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> ref;
  for (const auto& c : cf) {
    const bool flip = c.id_i > c.id_j;
    ref[{std::min(c.id_i, c.id_j), std::max(c.id_i, c.id_j)}] = flip ? -c.force : c.force;
    a.fmax = std::max(a.fmax, norm(c.force));
    a.sliding_full += c.slid;
  }
  double df = 0;
  for (const auto& c : cu) {
    auto it = ref.find({c.id_i, c.id_j});
    if (it == ref.end()) { ++a.missing; continue; }
    const Vec3 d = c.force - it->second;
    df = std::max({df, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  }
  a.f = df / a.fmax;
  return a;
}

}  // namespace

TEST(Symmetry, UnperturbedLatticeUnfoldsToSixNContacts) {
  for (auto kind : {SymmetryKind::octant, SymmetryKind::cubic}) {
    const SymSetup s = swollen(5, 0);
    WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, kind);
    System w(ws.owned, s.packing.box, test::default_engine(0.05), ws.spec);
    w.setup();
    EXPECT_EQ(unfold_contacts(w, ws).size(), 6 * s.packing.particles.size());
    EXPECT_EQ(unfold_particles(w, ws).size(), s.packing.particles.size());
  }
}

// The oracle: the full box. Sliding contacts (s = 0.02) and the linear regime (s = 1e-4).
TEST(Symmetry, WedgeEqualsFullBox) {
  struct Case { int cells; double mu, s; SymmetryKind kind; ContactLaw law = ContactLaw::hooke; };
  const std::vector<Case> cases = {
      {4, 0.05, 0.02, SymmetryKind::cubic}, {4, 0.0, 0.02, SymmetryKind::cubic}, {4, 1.0, 0.02, SymmetryKind::cubic},
      {5, 0.05, 0.02, SymmetryKind::cubic}, {6, 0.05, 0.02, SymmetryKind::cubic}, {5, 0.05, 1e-4, SymmetryKind::cubic},
      {5, 1.0, 1e-4, SymmetryKind::cubic},  {5, 0.05, 0.02, SymmetryKind::octant}, {6, 0.0, 0.02, SymmetryKind::octant},
      {5, 0.05, 0.02, SymmetryKind::cubic, ContactLaw::hertz}, {5, 0.05, 0.02, SymmetryKind::octant, ContactLaw::hertz}};
  for (const Case& c : cases) {
    const SymSetup s = swollen(c.cells, c.s);
    EngineParams e = test::default_engine(c.mu);
    e.contact.law = c.law;
    System full(s.packing.particles, s.packing.box, e);
    WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, c.kind);
    System wedge(ws.owned, s.packing.box, e, ws.spec);
    std::size_t slide_full = 0;
    for (int step = 0; step < 300; ++step) {
      full.step();
      wedge.step();
      slide_full += full.sliding();
    }
    const Agreement a = compare(full, wedge, ws);
    std::printf("[ WEDGE    ] %s cells %d %s mu %.2f s %.0e: %zu owned + %zu images of N = %zu; 300 steps: "
                "|dx| %.2e d, |df| %.2e of max %.3e, contacts %zu full / %zu unfolded, %zu sliding contact-steps\n",
                contact_law_name(c.law), c.cells, symmetry_name(c.kind), c.mu, c.s, wedge.owned_count(), wedge.particles().size() - wedge.owned_count(),
                full.particles().size(), a.x, a.f, a.fmax, a.full_contacts, a.unfolded_contacts, slide_full);
    EXPECT_LT(a.x, 1e-10);
    EXPECT_LT(a.f, 1e-8);
    EXPECT_EQ(a.full_contacts, a.unfolded_contacts);
    EXPECT_EQ(a.missing, 0u);
    // what the thermo log reports: the wedge's orbit-weighted counts are the full box's
    const System::ContactCounts nf = full.contact_counts(), nw = wedge.contact_counts();
    EXPECT_EQ(nf.contacts, a.full_contacts);
    EXPECT_EQ(nf.slid, a.sliding_full);
    EXPECT_EQ(nw.contacts, nf.contacts);
    EXPECT_EQ(nw.slid, nf.slid);
    EXPECT_NEAR(wedge.kinetic_energy(), full.kinetic_energy(), 1e-6 * full.kinetic_energy() + 1e-12 * full.elastic_energy());
    if (c.s > 1e-3 && c.mu > 0 && c.mu < 1) {
      EXPECT_GT(nf.slid, 0u);
      EXPECT_GT(slide_full, 0u) << "the case is meant to slide";
    }
  }
}

TEST(Symmetry, WedgeRelaxesLikeTheFullBox) {
  for (double mu : {0.0, 0.05, 1.0}) {
    const SymSetup s = swollen(5, 0.02);
    const EngineParams e = test::default_engine(mu);
    System full(s.packing.particles, s.packing.box, e);
    WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, SymmetryKind::cubic);
    System wedge(ws.owned, s.packing.box, e, ws.spec);
    RelaxParams rp;
    rp.tolerance = 1e-5;
    rp.max_steps = 40000;
    const RelaxRecord rf = relax(full, rp), rw = relax(wedge, rp);
    const Agreement a = compare(full, wedge, ws);
    std::printf("[ WEDGE    ] relax mu %.2f: steps %lld full / %lld wedge, F0 %.3e / %.3e, |dx| %.2e d, |df| %.2e, "
                "contacts %zu / %zu, slid %zu\n",
                mu, (long long)rf.steps, (long long)rw.steps, rf.initial_residual, rw.initial_residual, a.x, a.f,
                a.full_contacts, a.unfolded_contacts, a.sliding_full);
    EXPECT_TRUE(rf.converged);
    EXPECT_TRUE(rw.converged);
    EXPECT_EQ(rf.steps, rw.steps);
    EXPECT_NEAR(rw.initial_residual, rf.initial_residual, 1e-12 * rf.initial_residual);
    EXPECT_LT(a.x, 1e-10);
    EXPECT_LT(a.f, 1e-8);
    EXPECT_EQ(a.full_contacts, a.unfolded_contacts);
    EXPECT_EQ(a.missing, 0u);
  }
}

TEST(Symmetry, WedgeIsDeterministicForAnyThreadCount) {
  const SymSetup s = swollen(6, 0.02);
  WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, SymmetryKind::cubic);
  std::vector<Particles> out;
  for (int threads : {1, 2, 3}) {
    EngineParams e = test::default_engine(0.05);
    e.threads = threads;
    System w(ws.owned, s.packing.box, e, ws.spec);
    w.run(200);
    out.push_back(w.particles());
  }
  for (std::size_t k = 1; k < out.size(); ++k) {
    ASSERT_EQ(out[k].size(), out[0].size());
    for (std::size_t i = 0; i < out[0].size(); ++i) {
      ASSERT_EQ(out[k].position[i], out[0].position[i]);
      ASSERT_EQ(out[k].force[i], out[0].force[i]);
    }
  }
}

#include "perturb/protocol.hpp"
#include "perturb/sliding_record.hpp"
#include "packing/disorder.hpp"

// A wedge checkpoint continues exactly as the unbroken wedge run (another thread count too):
// every owned particle's state, the history and the slid record to the bit, and so the full box.
TEST(Symmetry, WedgeCheckpointRestartEqualsUnbrokenRun) {
  for (auto kind : {SymmetryKind::cubic, SymmetryKind::octant}) {
    const SymSetup s = swollen(6, 0.02);
    EngineParams e = test::default_engine(0.05);
    e.threads = 2;
    e.skin = 0.005;  // list builds on both sides of the checkpoint
    const WedgeSetup ws = make_wedge_setup(s.packing.particles, s.packing.box, s.c0, kind);
    System unbroken(ws.owned, s.packing.box, e, ws.spec);
    unbroken.run(400);
    System first(ws.owned, s.packing.box, e, ws.spec);
    first.run(25);
    const std::int64_t builds_before = first.list_builds();
    const std::string path = test::temp_dir("wedge_ckpt") + "/state.ckpt";
    write_checkpoint(path, Checkpoint::capture(first));
    const Checkpoint c = read_checkpoint(path);
    ASSERT_TRUE(c.wedge.has_value());
    EXPECT_EQ(c.particles.size(), first.owned_count());
    System second = c.resume(1);
    EXPECT_EQ(second.touching(), first.touching());
    EXPECT_EQ(second.particles().size(), first.particles().size());  // the same images
    second.run(375);
    EXPECT_EQ(second.step_count(), 400);
    EXPECT_GT(builds_before, 1);
    EXPECT_GT(second.list_builds(), 1) << "the continuation should rebuild its list";
    const Particles &a = unbroken.particles(), &b = second.particles();
    ASSERT_EQ(a.size(), b.size());
    auto same = [](const std::vector<Vec3>& x, const std::vector<Vec3>& y) {
      return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(Vec3)) == 0;
    };
    EXPECT_TRUE(same(a.position, b.position)) << symmetry_name(kind);
    EXPECT_TRUE(same(a.velocity, b.velocity)) << symmetry_name(kind);
    EXPECT_TRUE(same(a.omega, b.omega)) << symmetry_name(kind);
    EXPECT_TRUE(same(a.force, b.force)) << symmetry_name(kind);
    EXPECT_TRUE(same(a.torque, b.torque)) << symmetry_name(kind);
    const ContactHistory ha = unbroken.history(), hb = second.history();
    EXPECT_EQ(ha.partner_id, hb.partner_id);
    EXPECT_EQ(ha.slid, hb.slid);
    EXPECT_EQ(0, std::memcmp(ha.shear.data(), hb.shear.data(), ha.shear.size() * sizeof(double)));
    EXPECT_GT(unbroken.slid_count(), 0u);
    EXPECT_EQ(second.slid_count(), unbroken.slid_count());
    // and the unfolded state is the full box's
    System full(s.packing.particles, s.packing.box, e);
    full.run(400);
    const Agreement ag = compare(full, second, ws);
    EXPECT_LT(ag.x, 1e-10);
    EXPECT_EQ(ag.full_contacts, ag.unfolded_contacts);
  }
}

TEST(Symmetry, ProtocolOnTheWedgeEqualsTheFullBox) {
  for (double mu : {0.0, 0.05, 1.0}) {
    const Packing pk = make_fcc(6, 0.742);
    ProtocolParams pp;
    pp.engine = test::default_engine(mu);
    pp.cluster_radius = 1.0;
    pp.swelling = 0.02;
    pp.symmetry = "full";
    const ProtocolResult f = run_protocol(pk, pp);
    pp.symmetry = "cubic";
    const ProtocolResult w = run_protocol(pk, pp);
    pp.symmetry = "auto";
    const ProtocolResult a = run_protocol(pk, pp);
    EXPECT_EQ(f.symmetry, "full");
    EXPECT_EQ(w.symmetry, "cubic");
    EXPECT_EQ(w.symmetry_order, 48);
    EXPECT_EQ(a.symmetry, "cubic");
    EXPECT_EQ(w.final_state.contact_count(), f.final_state.contact_count());
    EXPECT_EQ(w.relax.steps, f.relax.steps);
    const double fa = f.apparent.apparent_force, wa = w.apparent.apparent_force;
    const double fb = f.background_stress_zz(), wb = w.background_stress_zz();
    std::printf("[ WEDGE    ] protocol mu %.2f: steps %lld / %lld, F_app %.12e / %.12e, background %.12e / %.12e, "
                "%zu simulated of %zu\n",
                mu, (long long)f.relax.steps, (long long)w.relax.steps, fa, wa, fb, wb, w.owned_particles,
                f.owned_particles);
    EXPECT_NEAR(wa, fa, 1e-8 * std::fabs(fa));
    EXPECT_NEAR(wb, fb, 1e-8 * std::fabs(fb));
    double dx = 0;
    Particles unfolded;  // the wedge keeps its particles as the wedge's
    const Particles& wp = w.final_state.particle_list(unfolded);
    EXPECT_TRUE(w.final_state.particles.size() == 0 && w.final_state.wedge_particles);
    for (std::size_t i = 0; i < f.final_state.particles.size(); ++i) {
      ASSERT_EQ(wp.id[i], f.final_state.particles.id[i]);
      const Vec3 d = pk.box.min_image(wp.position[i], f.final_state.particles.position[i]);
      dx = std::max({dx, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    }
    EXPECT_LT(dx, 1e-10);
  }
}

TEST(Symmetry, FireOnTheWedgeEqualsTheFullBox) {
  for (double mu : {0.0, 0.05, 1.0}) {
    const Packing pk = make_fcc(6, 0.742);
    ProtocolParams pp;
    pp.engine = test::default_engine(mu);
    pp.cluster_radius = 1.0;
    pp.swelling = 0.02;
    pp.method = RelaxMethod::fire;
    pp.symmetry = "full";
    const ProtocolResult f = run_protocol(pk, pp);
    pp.symmetry = "auto";
    const ProtocolResult w = run_protocol(pk, pp);
    EXPECT_EQ(w.symmetry, "cubic");
    double dx = 0;
    Particles unfolded;
    const Particles& wp = w.final_state.particle_list(unfolded);
    for (std::size_t i = 0; i < f.final_state.particles.size(); ++i) {
      const Vec3 d = pk.box.min_image(wp.position[i], f.final_state.particles.position[i]);
      dx = std::max({dx, std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    }
    std::printf("[ WEDGE    ] FIRE mu %.2f: steps %lld / %lld, F_app %.12e / %.12e, |dx| %.2e d\n", mu,
                (long long)f.relax.steps, (long long)w.relax.steps, f.apparent.apparent_force, w.apparent.apparent_force, dx);
    EXPECT_TRUE(w.relax.converged);
    EXPECT_EQ(w.relax.steps, f.relax.steps);
    EXPECT_LT(dx, 1e-10);
    EXPECT_NEAR(w.apparent.apparent_force, f.apparent.apparent_force, 1e-8 * f.apparent.apparent_force);
    EXPECT_EQ(w.final_state.contact_count(), f.final_state.contact_count());
  }
}

TEST(Symmetry, CalibrationOnTheWedgeEqualsTheFullBox) {
  const Packing pk = make_fcc(6, 0.742);
  ProtocolParams pp;
  pp.engine = test::default_engine(0.05);
  pp.cluster_radius = 1.0;
  pp.swelling = 0.01;
  pp.force_target = 0.2;
  pp.symmetry = "full";
  const ProtocolResult f = run_protocol(pk, pp);
  pp.symmetry = "cubic";
  const ProtocolResult w = run_protocol(pk, pp);
  ASSERT_EQ(w.calibration.size(), f.calibration.size());
  for (std::size_t k = 0; k < f.calibration.size(); ++k) {
    EXPECT_NEAR(w.calibration[k].swelling, f.calibration[k].swelling, 1e-9 * f.calibration[k].swelling);
    EXPECT_EQ(w.calibration[k].steps, f.calibration[k].steps);
  }
  EXPECT_TRUE(w.calibrated);
  EXPECT_NEAR(w.apparent.apparent_force, f.apparent.apparent_force, 1e-8 * f.apparent.apparent_force);
  std::printf("[ WEDGE    ] calibration: %zu relaxations, s %.12e / %.12e, F_app %.12e / %.12e\n", f.calibration.size(),
              f.swelling, w.swelling, f.apparent.apparent_force, w.apparent.apparent_force);
}

TEST(Symmetry, ProtocolRefusesOrFallsBackOnABrokenSymmetry) {
  Packing pk = make_fcc(6, 0.742);
  Disorder d;
  d.jitter = 0.01;
  d.seed = 3;
  apply_disorder(pk, d);
  ProtocolParams pp;
  pp.engine = test::default_engine(0.05);
  pp.cluster_radius = 1.0;
  pp.swelling = 0.01;
  pp.relax.max_steps = 200;
  pp.symmetry = "auto";
  EXPECT_EQ(run_protocol(pk, pp).symmetry, "full");
  pp.symmetry = "cubic";
  try {
    run_protocol(pk, pp);
    ADD_FAILURE() << "a jittered packing was run on the wedge";
  } catch (const SymmetryError& e) {
    EXPECT_NE(std::string(e.what()).find("jitter"), std::string::npos) << e.what();
  }
}

#include <nlohmann/json.hpp>

TEST(Symmetry, RunRecordsTheSymmetryAndRefusesABrokenOne) {
  const std::string dir = test::temp_dir("symmetry_cli");
  const std::string common = " --set packing.cells=6 --set perturbation.cluster_radius=1 --set perturbation.swelling=0.01"
                             " --set cg.spacing=0.25 --set cg.save_field=none";  // fine enough for the scan to read a layer
  auto cubic = test::run_cli("run" + common + " --set packing.symmetry=cubic -o " + dir + "/cubic");
  ASSERT_EQ(cubic.rc, 0) << cubic.out;
  auto j = nlohmann::json::parse(test::slurp(dir + "/cubic/run.json"));
  EXPECT_EQ(j["symmetry"], "cubic");
  EXPECT_EQ(j["symmetry_order"], 48);
  EXPECT_EQ(j["simulated_particles"], 44);
  auto full = test::run_cli("run" + common + " --set packing.symmetry=full -o " + dir + "/full");
  ASSERT_EQ(full.rc, 0) << full.out;
  auto f = nlohmann::json::parse(test::slurp(dir + "/full/run.json"));
  EXPECT_EQ(f["symmetry"], "full");
  EXPECT_EQ(f["symmetry_order"], 1);
  EXPECT_EQ(f["point_hash"], j["point_hash"]);  // the same point
  EXPECT_NEAR(j["apparent_force"].get<double>(), f["apparent_force"].get<double>(), 1e-8 * f["apparent_force"].get<double>());
  EXPECT_EQ(j["steps"], f["steps"]);
  auto refused = test::run_cli("run" + common + " --set packing.symmetry=cubic --set packing.jitter=0.01 -o " + dir + "/bad");
  EXPECT_NE(refused.rc, 0);
  EXPECT_NE(refused.out.find("packing.jitter = 0.01 breaks the symmetry"), std::string::npos) << refused.out;
  auto fallback = test::run_cli("run" + common + " --set packing.jitter=0.01 --set relaxation.max_steps=300 -o " + dir + "/auto");
  auto a = nlohmann::json::parse(test::slurp(dir + "/auto/run.json"));
  EXPECT_EQ(a["symmetry"], "full");
}

// The field of a wedge run deposited from the wedge and filled by the group
// (cg/symmetric_fill) against the deposit of every contact: the same field to
// round-off, and a fall-back to the full deposit where the fill cannot apply.
TEST(Symmetry, FieldFilledFromTheWedgeEqualsTheFullDeposit) {
  const Packing pk = make_fcc(8, 0.742);
  ProtocolParams pp;
  pp.engine = test::default_engine(0.05);
  pp.cluster_radius = 1.0;
  pp.swelling = 0.02;
  pp.symmetry = "cubic";
  const ProtocolResult r = run_protocol(pk, pp);
  ASSERT_EQ(r.symmetry, "cubic");
  const Vec3 c0 = r.initial.particle(r.c0_id).position;
  std::vector<ContactRecord> fin_list, ini_list;
  const std::vector<ContactRecord>& fin = r.final_state.contact_list(fin_list);
  const std::vector<ContactRecord>& ini = r.initial.contact_list(ini_list);
  const std::vector<SignedContacts> states = {{&fin, +1.0}, {&ini, -1.0}};
  FftParams fp;
  fp.spacing = 0.25;
  const auto all = all_components();
  FftTimings t_full, t_fill;
  const StressField full = fft_stress(states, r.box, all, fp, &t_full);
  EXPECT_FALSE(t_full.symmetric_fill);
  // at every node of the whole grid, whatever each field's layout
  auto max_diff = [](const StressField& a, const StressField& b, std::size_t ka, std::size_t kb) {
    const FieldView va = a.view(a.components[ka]), vb = b.view(b.components[kb]);
    const int n = a.grid.n;
    double d = 0, m = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          d = std::max(d, std::fabs(va.at(x, y, z) - vb.at(x, y, z)));
          m = std::max(m, std::fabs(vb.at(x, y, z)));
        }
    return d / m;
  };
  for (auto kind : {SymmetryKind::cubic, SymmetryKind::octant}) {
    const WedgeGeometry geo(kind, r.box, c0);
    fp.symmetry = &geo;
    const StressField filled = fft_stress(states, r.box, all, fp, &t_fill);
    EXPECT_TRUE(t_fill.symmetric_fill) << symmetry_name(kind);
    // c0 is a node: the field is held as its octant, (n/2 + 1)^3 values a component
    EXPECT_TRUE(filled.layout.octant) << symmetry_name(kind);
    EXPECT_EQ(filled.data[0].size(), std::size_t(std::pow(full.grid.n / 2 + 1, 3)));
    {  // the whole grid filled from the wedge (keep_whole_grid), the same field
      FftParams fw = fp;
      fw.keep_whole_grid = true;
      const StressField whole = fft_stress(states, r.box, all, fw);
      EXPECT_FALSE(whole.layout.octant);
      double worst = 0;
      for (std::size_t k = 0; k < all.size(); ++k) worst = std::max(worst, max_diff(whole, full, k, k));
      EXPECT_LT(worst, 1e-12) << symmetry_name(kind);
    }
    EXPECT_LT(t_fill.deposited, t_full.deposited * (kind == SymmetryKind::cubic ? 0.4 : 0.7)) << symmetry_name(kind);
    double worst = 0;
    for (std::size_t k = 0; k < all.size(); ++k) worst = std::max(worst, max_diff(filled, full, k, k));
    std::printf("[ WEDGE    ] field %s: %zu of %zu branches deposited, %d^3 nodes, worst |diff| %.2e of the maximum\n",
                symmetry_name(kind), t_fill.deposited, t_full.deposited, full.grid.n, worst);
    EXPECT_LT(worst, 1e-12) << symmetry_name(kind);
    // only the branches that reach the wedge, given with the longest branch of all: bit for bit
    // the same field (how a run passes the contacts it keeps as the wedge's)
    double longest = 0;
    for (const auto* list : {&fin, &ini})
      for (const auto& c : *list) longest = std::max(longest, norm(c.xi - c.xj));
    ASSERT_TRUE(deposits_wedge_only(fp, r.box, all, longest));
    std::vector<ContactRecord> fin_near, ini_near;
    const WedgeReach reaches = wedge_reach(fp, r.box);
    for (const auto& c : fin)
      if (reaches(c)) fin_near.push_back(c);
    for (const auto& c : ini)
      if (reaches(c)) ini_near.push_back(c);
    EXPECT_LT(fin_near.size(), fin.size());
    FftParams fq = fp;
    fq.longest_branch = longest;
    const StressField near = fft_stress({{&fin_near, +1.0}, {&ini_near, -1.0}}, r.box, all, fq);
    for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(max_diff(near, filled, k, k), 0.0) << symmetry_name(kind);
    // the same branches as DepositBranch records (the sign on the force), made in another order
    // (reversed) with ranks in the lists' order: bit for bit the same field again
    std::vector<DepositBranch> branches;
    std::uint64_t rank = 0;
    for (const auto& c : fin_near) branches.push_back({c.xi, c.xj, c.force, rank++});
    for (const auto& c : ini_near) branches.push_back({c.xi, c.xj, -c.force, rank++});
    std::reverse(branches.begin(), branches.end());
    FftTimings t_branches;
    const StressField made = fft_stress(std::move(branches), r.box, all, fq, &t_branches);
    EXPECT_EQ(t_branches.deposited, fin_near.size() + ini_near.size());
    for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(max_diff(made, filled, k, k), 0.0) << symmetry_name(kind);
  }
  // components the group mixes with others not asked for: the full deposit
  const WedgeGeometry cubic(SymmetryKind::cubic, r.box, c0);
  fp.symmetry = &cubic;
  const StressField zz = fft_stress(states, r.box, {StressComponent::zz}, fp, &t_fill);
  EXPECT_FALSE(t_fill.symmetric_fill);
  EXPECT_EQ(t_fill.deposited, t_full.deposited);
  EXPECT_LT(max_diff(zz, full, 0, 2), 1e-14);
  // a centre off the half-node lattice: no map of the grid onto itself
  const WedgeGeometry off(SymmetryKind::cubic, r.box, c0 + Vec3{0.3 * full.grid.spacing(), 0, 0});
  EXPECT_FALSE(grid_wedge(full.grid, off).has_value());
  EXPECT_TRUE(grid_wedge(full.grid, cubic).has_value());
  EXPECT_TRUE(components_closed({StressComponent::xy, StressComponent::yz, StressComponent::xz}, SymmetryKind::cubic));
  EXPECT_FALSE(components_closed({StressComponent::xx, StressComponent::xy}, SymmetryKind::cubic));
  EXPECT_TRUE(components_closed({StressComponent::xx}, SymmetryKind::octant));
  // one particle of a wedge state by its full-box id: the record the state's particles give for it
  ASSERT_TRUE(r.initial.wedge_particles);
  for (const std::int64_t id : {std::int64_t(0), r.c0_id, std::int64_t(r.initial.particle_count()) - 1}) {
    std::optional<ParticleRecord> seen;
    r.final_state.for_each_particle([&](const ParticleRecord& p) {
      if (p.id == id) seen = p;
    });
    ASSERT_TRUE(seen) << id;
    const ParticleRecord got = r.final_state.particle(id);
    EXPECT_EQ(got.id, id);
    auto same = [](Vec3 u, Vec3 v) { return u.x == v.x && u.y == v.y && u.z == v.z; };
    EXPECT_TRUE(same(got.position, seen->position)) << id;
    EXPECT_TRUE(same(got.velocity, seen->velocity)) << id;
    EXPECT_TRUE(same(got.omega, seen->omega)) << id;
    EXPECT_EQ(got.radius, seen->radius);
  }
  EXPECT_THROW(r.final_state.particle(-5), Error);
  // a state's contacts released (a run's, once its field has read them): the count stays, a read is an error
  ProtocolResult q = r;
  const std::size_t count = q.final_state.contact_count();
  q.final_state.release_contacts();
  EXPECT_EQ(q.final_state.contact_count(), count);
  EXPECT_FALSE(q.final_state.wedge);
  EXPECT_THROW(q.final_state.contact_source(), Error);
  EXPECT_THROW(q.final_state.weighted_contact_source(), Error);
}

// The whole `greenpack run` on the wedge against the full box, as a user runs
// it: calibrated to F_app = 0.25 (sliding, opening contacts) and at s = 1e-4
// (linear), mu = 0, 0.05, 1 at N = 6 912, and the paper's default point at
// N = 32 000. The full box is the oracle for the field at every node, F_app,
// the background, the steps and the analysis.
TEST(Symmetry, RunOnTheWedgeEqualsTheFullBoxEndToEnd) {
  const std::string dir = test::temp_dir("symmetry_e2e");
  struct Case { int cells; double mu; std::string drive; };
  const std::vector<Case> cases = {{12, 0.0, "perturbation.force=0.25"},    {12, 0.05, "perturbation.force=0.25"},
                                   {12, 1.0, "perturbation.force=0.25"},    {12, 0.0, "perturbation.swelling=1e-4"},
                                   {12, 0.05, "perturbation.swelling=1e-4"}, {12, 1.0, "perturbation.swelling=1e-4"},
                                   {20, 0.05, "perturbation.force=0.25"}};
  int k = 0;
  for (const Case& c : cases) {
    const std::string common = " --set packing.cells=" + std::to_string(c.cells) + " --set contact.friction=" +
                               std::to_string(c.mu) + " --set " + c.drive +
                               " --set cg.save_field=npy --set cg.precision=float64 --set output.vtu=false"
                               " --set output.contacts=false";
    nlohmann::json j[2];
    std::vector<double> field[2];
    for (int w = 0; w < 2; ++w) {
      const std::string out = dir + "/" + std::to_string(k) + (w ? "_cubic" : "_full");
      auto r = test::run_cli("run" + common + " --set packing.symmetry=" + (w ? "cubic" : "full") + " -o " + out);
      ASSERT_EQ(r.rc, 0) << r.out;
      j[w] = nlohmann::json::parse(test::slurp(out + "/run.json"));
      field[w] = read_field_npy(out + "/response.npy");
      std::filesystem::remove_all(out);  // up to 0.3 GB of float64 fields a run
    }
    ++k;
    const auto& f = j[0];
    const auto& w = j[1];
    EXPECT_EQ(w["symmetry"], "cubic");
    EXPECT_TRUE(w["cg"]["filled_from_wedge"].get<bool>());
    ASSERT_EQ(field[0].size(), field[1].size());
    double d = 0, m = 0;
    for (std::size_t i = 0; i < field[0].size(); ++i) {
      d = std::max(d, std::fabs(field[1][i] - field[0][i]));
      m = std::max(m, std::fabs(field[0][i]));
    }
    const auto num = [](const nlohmann::json& x, const char* key) { return x[key].get<double>(); };
    std::printf("[ WEDGE    ] run N %d mu %.2f %s: steps %d / %d, F_app %.12e / %.12e, field |diff| %.2e of max, "
                "%s / %s, xi_mu %s / %s\n",
                4 * c.cells * c.cells * c.cells, c.mu, c.drive.c_str(), f["steps"].get<int>(), w["steps"].get<int>(),
                num(f, "apparent_force"), num(w, "apparent_force"), d / m, f["response"].dump().c_str(),
                w["response"].dump().c_str(), f["xi_mu"].dump().c_str(), w["xi_mu"].dump().c_str());
    EXPECT_LT(d, 1e-7 * m);
    EXPECT_NEAR(num(w, "apparent_force"), num(f, "apparent_force"), 1e-8 * num(f, "apparent_force"));
    EXPECT_NEAR(num(w, "background_stress"), num(f, "background_stress"), 1e-8 * std::fabs(num(f, "background_stress")));
    EXPECT_LE(std::abs(w["steps"].get<int>() - f["steps"].get<int>()), 100);  // one check interval
    EXPECT_EQ(w["relaxations"], f["relaxations"]);
    EXPECT_EQ(w["response"], f["response"]);
    for (const char* key : {"xi_mu", "theta_mu", "xi_half", "xi_cross", "theta_first"}) {
      ASSERT_EQ(w[key].is_number(), f[key].is_number()) << key;
      if (f[key].is_number()) {
        EXPECT_NEAR(num(w, key), num(f, key), 1e-9 * (1 + std::fabs(num(f, key)))) << key;
      }
    }
    EXPECT_EQ(w["box_limited"], f["box_limited"]);
  }
}

// The lattice described (FccLattice) lists the same sites as make_fcc, and finds each by position.
TEST(Symmetry, LatticeDescribedEqualsTheListedOne) {
  for (int cells : {5, 6, 7}) {
    const FccLattice l = fcc_lattice(cells, 0.742);
    const Packing pk = make_fcc(cells, 0.742);
    ASSERT_EQ(l.size(), pk.particles.size());
    EXPECT_EQ(l.box().length, pk.box.length);
    for (std::size_t i = 0; i < pk.particles.size(); ++i) {
      const Vec3 x = l.position(std::int64_t(i));
      ASSERT_TRUE(x.x == pk.particles.position[i].x && x.y == pk.particles.position[i].y && x.z == pk.particles.position[i].z);
      ASSERT_EQ(l.id_at(x, 1e-9), std::int64_t(i));
      ASSERT_EQ(l.id_at(x + Vec3{pk.box.length, -pk.box.length, 2 * pk.box.length}, 1e-9), std::int64_t(i));  // any image
    }
    EXPECT_EQ(l.id_at(Vec3{0.5 * l.a, 0, 0}, 1e-9), -1);  // an octahedral hole
    EXPECT_EQ(l.id_at(Vec3{0.1 * l.a, 0, 0}, 1e-9), -1);
  }
}

// The source and the wedge generated from the lattice alone are what the full box's functions
// find on its listed particles, to the bit: c0, the cluster (by radius and by fraction, for even
// and odd cells), the representatives, their stabilisers, cosets and orbit members.
TEST(Symmetry, WedgeFromTheLatticeEqualsTheOneFoundOnTheFullBox) {
  for (int cells : {6, 7, 10}) {
    const FccLattice l = fcc_lattice(cells, 0.742);
    const Packing pk = make_fcc(l);
    const Particles& p = pk.particles;
    const std::size_t c0 = centre_particle(p, pk.box);
    // radii of exactly one and two lattice constants: shells on the edge of the block searched
    // about c0's cell (taken from its id, not from its rounded position)
    for (const auto& [radius, fraction] :
         std::vector<std::pair<double, double>>{{1.0, 0}, {1.6, 0}, {l.a, 0}, {2 * l.a, 0}, {0, 0.003}, {0, 0.02}, {0, 4e-4}}) {
      const auto cl = swelling_cluster(p, pk.box, c0, radius, fraction, true);
      if (cl.empty()) continue;
      const std::optional<LatticeSource> src = lattice_source(l, radius, fraction);
      ASSERT_TRUE(src) << "cells " << cells;
      EXPECT_EQ(src->c0, p.id[c0]);
      EXPECT_TRUE(src->centre.x == p.position[c0].x && src->centre.y == p.position[c0].y && src->centre.z == p.position[c0].z);
      std::vector<std::int64_t> ids;
      for (std::size_t i : cl) ids.push_back(p.id[i]);
      EXPECT_EQ(src->cluster, ids) << "cells " << cells << " radius " << radius << " fraction " << fraction;
      EXPECT_EQ(src->radius, cluster_radius(p, pk.box, c0, cl));
    }
    for (auto kind : {SymmetryKind::octant, SymmetryKind::cubic}) {
      const WedgeSetup a = make_wedge_setup(p, pk.box, p.position[c0], kind);
      const WedgeSetup b = fcc_wedge_setup(l, p.id[c0], kind);
      ASSERT_EQ(a.owned.size(), b.owned.size()) << "cells " << cells << " " << symmetry_name(kind);
      for (std::size_t k = 0; k < a.owned.size(); ++k) {
        ASSERT_TRUE(a.owned.position[k].x == b.owned.position[k].x && a.owned.position[k].y == b.owned.position[k].y &&
                    a.owned.position[k].z == b.owned.position[k].z);
        ASSERT_EQ(a.owned.radius[k], b.owned.radius[k]);
        ASSERT_EQ(a.owned.mass[k], b.owned.mass[k]);
      }
      EXPECT_EQ(a.full_id, b.full_id);
      EXPECT_EQ(a.spec.stab_offset, b.spec.stab_offset);
      EXPECT_EQ(a.spec.stab_ops, b.spec.stab_ops);
      EXPECT_EQ(a.spec.coset_offset, b.spec.coset_offset);
      EXPECT_EQ(a.spec.coset_ops, b.spec.coset_ops);
      EXPECT_EQ(a.spec.orbit_size, b.spec.orbit_size);
      EXPECT_EQ(*a.orbits.member, *b.orbits.member);
      EXPECT_EQ(a.orbits.particles, b.orbits.particles);
      EXPECT_TRUE(b.orbits.rep_of.empty());  // never the full box's table
    }
  }
}

// A run from the lattice described equals the run from its listed packing bit for bit (the
// same engine input), on the wedge and where it falls back to the full box.
TEST(Symmetry, ProtocolFromTheLatticeEqualsTheListedPacking) {
  struct Case {
    int cells;
    std::string symmetry;
    double radius, fraction, swelling, target;
  };
  for (const Case& c : {Case{6, "cubic", 1.0, 0, 0.02, 0}, Case{7, "octant", 0, 0.003, 0.01, 0},
                        Case{6, "auto", 0, 0.02, 0.01, 0.2}, Case{6, "full", 1.0, 0, 0.02, 0}}) {
    const FccLattice l = fcc_lattice(c.cells, 0.742);
    ProtocolParams pp;
    pp.engine = test::default_engine(0.05);
    pp.cluster_radius = c.radius;
    pp.cluster_fraction = c.fraction;
    pp.swelling = c.swelling;
    pp.force_target = c.target;
    pp.symmetry = c.symmetry;
    const ProtocolResult a = run_protocol(make_fcc(l), pp);
    const ProtocolResult b = run_protocol(l, pp);
    EXPECT_EQ(a.symmetry, b.symmetry);
    EXPECT_EQ(a.c0_id, b.c0_id);
    EXPECT_EQ(a.cluster_ids, b.cluster_ids);
    EXPECT_EQ(a.cluster_radius, b.cluster_radius);
    EXPECT_EQ(a.relax.steps, b.relax.steps);
    EXPECT_EQ(a.swelling, b.swelling);
    EXPECT_EQ(a.apparent.apparent_force, b.apparent.apparent_force) << c.cells << " " << c.symmetry;
    EXPECT_EQ(a.background_stress_zz(), b.background_stress_zz());
    EXPECT_EQ(a.owned_particles, b.owned_particles);
    Particles sa, sb;
    const Particles& pa = a.final_state.particle_list(sa);
    const Particles& pb = b.final_state.particle_list(sb);
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t i = 0; i < pa.size(); ++i)
      ASSERT_TRUE(pa.position[i].x == pb.position[i].x && pa.position[i].y == pb.position[i].y &&
                  pa.position[i].z == pb.position[i].z && pa.id[i] == pb.id[i]);
    std::printf("[ LATTICE  ] cells %d %s: %s, %zu simulated, F_app %.15e / %.15e\n", c.cells, c.symmetry.c_str(),
                b.symmetry.c_str(), b.owned_particles, a.apparent.apparent_force, b.apparent.apparent_force);
  }
}

// The 8-cell lattice's 1.6 d source swollen 2 % at mu = 0.05 on the wedge SYMMETRY: it slides
ProtocolResult swollen_on_wedge(const FccLattice& l, const char* symmetry) {
  ProtocolParams pp;
  pp.engine = test::default_engine(0.05);
  pp.cluster_radius = 1.6;
  pp.swelling = 0.02;
  pp.symmetry = symmetry;
  return run_protocol(l, pp);
}

// The sliding record from a wedge state's weighted rows equals the one from its unfolded lists:
// every count exactly, R_s, the slid fraction and the tangential changes per shell to round-off.
TEST(Symmetry, SlidingRecordFromTheWedgeRowsEqualsTheUnfoldedLists) {
  for (const char* symmetry : {"cubic", "octant"}) {
    const FccLattice l = fcc_lattice(8, 0.742);
    const ProtocolResult r = swollen_on_wedge(l, symmetry);
    ASSERT_EQ(r.symmetry, symmetry);
    const Vec3 c0 = l.position(r.c0_id);
    std::vector<ContactRecord> si, sf;
    const SlidingRecord full = sliding_record(r.initial.contact_list(si), r.final_state.contact_list(sf), c0, r.box, true);
    const SlidingRecord rows =
        sliding_record(r.initial.weighted_contact_source(), r.final_state.weighted_contact_source(), c0, r.box, true);
    EXPECT_LT(rows.radius.size(), full.radius.size() / 4);  // the wedge's rows, not the full box's contacts
    EXPECT_EQ(rows.contacts_initial, full.contacts_initial);
    EXPECT_EQ(rows.contacts_final, full.contacts_final);
    EXPECT_EQ(rows.slid, full.slid);
    EXPECT_GT(full.slid, 0u);
    EXPECT_EQ(rows.opened, full.opened);
    EXPECT_EQ(rows.closed, full.closed);
    EXPECT_NEAR(rows.R_s, full.R_s, 1e-12);
    EXPECT_NEAR(rows.R_s50, full.R_s50, 1e-12);
    std::vector<double> centres;
    for (int k = 0; k < 10; ++k) centres.push_back((k + 0.5) * 0.5);
    const auto fa = slid_fraction(full, centres, 0.5), fb = slid_fraction(rows, centres, 0.5);
    std::vector<double> ta, qa, ma, tb, qb, mb;
    tangential_change_per_shell(full, centres, 0.5, &ta, &qa, &ma);
    tangential_change_per_shell(rows, centres, 0.5, &tb, &qb, &mb);
    for (std::size_t k = 0; k < centres.size(); ++k) {
      if (std::isnan(fa[k])) {
        EXPECT_TRUE(std::isnan(fb[k]));
        continue;
      }
      EXPECT_NEAR(fb[k], fa[k], 1e-12) << "shell " << k;
      EXPECT_NEAR(tb[k], ta[k], 1e-6 * std::fabs(ta[k]) + 1e-30) << "shell " << k;  // float per contact
      EXPECT_NEAR(qb[k], qa[k], 1e-6 * std::fabs(qa[k]) + 1e-30) << "shell " << k;
      EXPECT_NEAR(mb[k], ma[k], 1e-6 * std::fabs(ma[k]) + 1e-30) << "shell " << k;
    }
    // F_rad(R) from the rows, each weighted by its images: the radial force is the same on every image
    ASSERT_EQ(rows.radial_force.size(), full.radial_force.size());
    double scale = 0;
    for (double f : full.radial_force) scale = std::max(scale, std::fabs(f));
    ASSERT_GT(scale, 0);
    for (std::size_t k = 0; k < full.radial_force.size(); ++k)
      EXPECT_NEAR(rows.radial_force[k], full.radial_force[k], 1e-11 * scale) << symmetry << ", R = " << k * SlidingRecord::radial_force_step;
    std::printf("[ SLIDING  ] %s: %zu rows for %zu contacts, %zu slid, %zu opened, %zu closed, R_s %.12f / %.12f\n", symmetry,
                rows.radius.size(), full.radius.size(), rows.slid, rows.opened, rows.closed, rows.R_s, full.R_s);
  }
}

// The (rho, z) bins of rho_z_map.csv's final_contacts and slid_contacts from the wedge's rows,
// each unfolded over its images under the group (rows of one orbit differ in (rho, z): the group
// permutes and flips the axes about c0), equal the unfolded lists' exactly, in either half and
// folded; without the group the rows alone would not.
TEST(Symmetry, ContactsPerRhoZBinFromTheWedgeRowsEqualTheUnfoldedLists) {
  for (const char* symmetry : {"cubic", "octant"}) {
    const FccLattice l = fcc_lattice(8, 0.742);
    const ProtocolResult r = swollen_on_wedge(l, symmetry);
    const Vec3 c0 = l.position(r.c0_id);
    std::vector<ContactRecord> si, sf;
    const SlidingRecord full = sliding_record(r.initial.contact_list(si), r.final_state.contact_list(sf), c0, r.box);
    const SymmetryGroup group = SymmetryGroup::make(parse_symmetry(symmetry));
    const SlidingRecord rows =
        sliding_record(r.initial.weighted_contact_source(), r.final_state.weighted_contact_source(), c0, r.box, false, &group);
    ASSERT_EQ(rows.images.size(), group.order());
    ASSERT_GT(full.slid, 0u);
    // bins of an odd width (no lattice midpoint on an edge) reaching the box's corners
    const double w = 0.37;
    const int n = int(std::ceil(r.box.length / w));
    for (int half : {-1, 0, 1}) {
      const RhoZBins bins{w, n, n, half, r.box.length};
      std::vector<double> fc, fs, rc, rs;
      contacts_per_rho_z_bin(full, bins, &fc, &fs);
      contacts_per_rho_z_bin(rows, bins, &rc, &rs);
      ASSERT_EQ(rc.size(), fc.size());
      double contacts = 0, slid = 0;
      for (std::size_t k = 0; k < fc.size(); ++k) {
        EXPECT_EQ(rc[k], fc[k]) << symmetry << ", half " << half << ", bin " << k;
        EXPECT_EQ(rs[k], fs[k]) << symmetry << ", half " << half << ", bin " << k;
        contacts += fc[k], slid += fs[k];
      }
      if (half < 0) {  // every contact in one bin
        EXPECT_EQ(contacts, double(full.contacts_final)) << symmetry;
        EXPECT_EQ(slid, double(full.slid)) << symmetry;
      }
    }
    // (in one half: the octant's mirrors keep (rho, |z|), they move a contact between the halves)
    SlidingRecord alone = rows;
    alone.images.clear();
    std::vector<double> fc, fs, ac, as;
    contacts_per_rho_z_bin(full, {w, n, n, 0, r.box.length}, &fc, &fs);
    contacts_per_rho_z_bin(alone, {w, n, n, 0, r.box.length}, &ac, &as);
    EXPECT_NE(ac, fc) << symmetry << ": the rows' own midpoints are not the full box's";
  }
}

// rho_z_map.csv's slid_contacts of a run on the wedge equal the full box's run, bin by bin, and
// sum to run.json's slid_contacts (the slid contacts lie within the map's rho < L/2 here), after
// the columns the table had before them.
TEST(Symmetry, RhoZMapSlidContactsOnTheWedgeEqualTheFullBoxAndSumToTheRunsCount) {
  const std::string dir = test::temp_dir("symmetry_slid_map");
  const std::string common = " --set packing.cells=8 --set contact.friction=0.3 --set perturbation.force=0.05 --set output.vtu=false";
  CsvTable t[2];
  nlohmann::json j[2];
  for (int w = 0; w < 2; ++w) {
    const std::string out = dir + (w ? "/cubic" : "/full");
    const auto r = test::run_cli("run" + common + " --set packing.symmetry=" + (w ? "cubic" : "full") + " -o " + out);
    ASSERT_EQ(r.rc, 0) << r.out;
    t[w] = read_csv(out + "/analysis/rho_z_map.csv");
    j[w] = nlohmann::json::parse(test::slurp(out + "/run.json"));
    ASSERT_EQ(t[w].names, (std::vector<std::string>{"rho", "z", "sigma_zz", "count", "dilatation_reference", "final_contacts", "slid_contacts"}));
  }
  EXPECT_EQ(j[1]["symmetry"], "cubic");
  ASSERT_EQ(t[0].rows(), t[1].rows());
  for (int w = 0; w < 2; ++w) {
    double slid = 0, contacts = 0;
    for (std::size_t i = 0; i < t[w].rows(); ++i) slid += t[w]["slid_contacts"][i], contacts += t[w]["final_contacts"][i];
    EXPECT_GT(slid, 0);
    EXPECT_EQ(slid, j[w]["slid_contacts"].get<double>()) << w;
    EXPECT_LE(contacts, j[w]["sliding"]["contacts_final"].get<double>()) << w;  // (the corners, rho >= L/2, are in no bin)
    EXPECT_GT(contacts, 0.5 * j[w]["sliding"]["contacts_final"].get<double>()) << w;
  }
  for (std::size_t i = 0; i < t[0].rows(); ++i) {
    EXPECT_EQ(t[1]["final_contacts"][i], t[0]["final_contacts"][i]) << "bin " << i;
    EXPECT_EQ(t[1]["slid_contacts"][i], t[0]["slid_contacts"][i]) << "bin " << i;
  }
}
