// The sliding record (docs/definitions.md, "Slid" and "Opened and closed contacts"): the
// engine's per-contact `slid` flag (set at the Coulomb limit, carried through
// list rebuilds, cleared when the contact opens), bit-identical for any thread
// count and across checkpoint/restart; the record of a run (slid, opened and
// closed contacts, R_s, the slid fraction per shell) and its files.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/contact_forces.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "io/contacts_file.hpp"
#include "io/csv.hpp"
#include "perturb/apparent_force.hpp"
#include "perturb/protocol.hpp"
#include "perturb/sliding_record.hpp"
#include "perturb/swelling.hpp"
#include "pipeline/analysis_step.hpp"

using namespace greenpack;

namespace {

// Two undamped spheres pressed together along x (overlap 1e-3, normal force
// 1e-3) and so heavy (m = 1e12) that their contact forces do not move them:
// the tangential slip is prescribed by their velocities.
System pressed_pair(double mu, double skin = 0.2) {
  Particles p;
  p.push_back({10.0, 10.0, 10.0}, 0.5, 1e12, 0);
  p.push_back({10.999, 10.0, 10.0}, 0.5, 1e12, 1);
  EngineParams e = test::default_engine(mu);
  e.contact.gamman = e.contact.gammat = 0.0;
  e.skin = skin;
  return System(p, Box{20.0}, e);
}

// Moves particle 1 at velocity v relative to particle 0 for `steps` steps;
// returns the number of steps whose force evaluation took the Coulomb branch.
std::size_t drive(System& s, Vec3 v, int steps) {
  s.particles_mut().velocity[0] = {};
  s.particles_mut().velocity[1] = v;
  std::size_t at_limit = 0;
  for (int k = 0; k < steps; ++k) {
    s.step();
    at_limit += s.sliding();
  }
  return at_limit;
}

// The one contact of a pressed pair: touching and its slid flag.
struct PairState {
  bool touching, slid;
};
PairState pair_state(const System& s) {
  const auto cs = contact_forces(s);
  return {cs.size() == 1, cs.size() == 1 && cs[0].slid};
}

}  // namespace

TEST(Sliding, PairThatSlidesOnceAndSticksAgainIsSlid) {
  // mu F_n = 5e-4 is reached after 10 steps of slip 5e-5 per step; a small
  // skin makes the list rebuild while the contact slides
  System s = pressed_pair(0.5, 0.002);
  const std::int64_t builds = s.list_builds();
  EXPECT_EQ(drive(s, {0, 1e-3, 0}, 8), 0u);
  EXPECT_FALSE(pair_state(s).slid) << "below the limit";
  EXPECT_GT(drive(s, {0, 1e-3, 0}, 22), 10u);
  EXPECT_TRUE(pair_state(s).slid);
  // reverse: the spring unloads from the limit, the contact sticks again
  EXPECT_EQ(drive(s, {0, -1e-3, 0}, 5), 0u);
  const auto cs = contact_forces(s);
  ASSERT_EQ(cs.size(), 1u);
  const Vec3 ft = cs[0].force - cs[0].normal_force;
  EXPECT_LT(norm(ft), 0.9 * 0.5 * norm(cs[0].normal_force)) << "sticking, well inside the cone";
  EXPECT_TRUE(cs[0].slid) << "the record keeps the slide";
  EXPECT_EQ(s.slid_count(), 1u);
  EXPECT_GT(s.list_builds(), builds + 1) << "the flag was carried through list rebuilds";
  // the id-keyed history carries it too (what checkpoints and rebuilds use)
  const ContactHistory h = s.history();
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h.slid[0], 1);
  // clearing starts a new record; sliding again sets it again
  s.clear_slid();
  EXPECT_FALSE(pair_state(s).slid);
  EXPECT_EQ(drive(s, {0, -1e-3, 0}, 5), 0u);
  EXPECT_FALSE(pair_state(s).slid);
  EXPECT_GT(drive(s, {0, -1e-3, 0}, 20), 0u);
  EXPECT_TRUE(pair_state(s).slid);
}

TEST(Sliding, PairBelowTheLimitIsNotSlid) {
  System s = pressed_pair(10.0, 0.002);  // mu F_n = 1e-2: never reached
  EXPECT_EQ(drive(s, {0, 1e-3, 0}, 30), 0u);
  EXPECT_EQ(drive(s, {0, -1e-3, 0}, 5), 0u);
  const PairState st = pair_state(s);
  EXPECT_TRUE(st.touching);
  EXPECT_FALSE(st.slid);
  EXPECT_EQ(s.slid_count(), 0u);
}

TEST(Sliding, OpeningClearsTheFlag) {
  System s = pressed_pair(0.5);
  EXPECT_GT(drive(s, {0, 1e-3, 0}, 30), 0u);
  ASSERT_TRUE(pair_state(s).slid);
  drive(s, {1e-3, 0, 0}, 30);  // apart: the overlap of 1e-3 is gone after 20 steps
  EXPECT_FALSE(pair_state(s).touching);
  EXPECT_EQ(s.slid_count(), 0u);
  EXPECT_EQ(s.history().size(), 0u);
  drive(s, {-1e-3, 0, 0}, 30);  // back into contact: a new contact, no history, not slid
  const PairState st = pair_state(s);
  EXPECT_TRUE(st.touching);
  EXPECT_FALSE(st.slid);
}

namespace {

// FCC of 13^3 cells (8 788 particles: three force blocks, so two threads
// really split the pairs) with a swollen centre: many contacts slide.
Packing swollen_fcc() {
  Packing pk = make_fcc(13, 0.742);
  const std::size_t c0 = centre_particle(pk.particles, pk.box);
  swell(pk.particles, cluster_within(pk.particles, pk.box, c0, 1.8), 0.02, unit_density);
  return pk;
}

EngineParams swollen_engine(int threads) {
  EngineParams e = test::default_engine(0.05);
  e.skin = 0.02;  // list rebuilds during the run
  e.threads = threads;
  return e;
}

void expect_same_record(const System& a, const System& b) {
  const ContactHistory ha = a.history(), hb = b.history();
  EXPECT_EQ(ha.offset, hb.offset);
  EXPECT_EQ(ha.partner_id, hb.partner_id);
  EXPECT_EQ(ha.slid, hb.slid);
  ASSERT_EQ(ha.shear.size(), hb.shear.size());
  EXPECT_EQ(0, std::memcmp(ha.shear.data(), hb.shear.data(), ha.shear.size() * sizeof(double)));
  EXPECT_EQ(a.slid_count(), b.slid_count());
}

}  // namespace

TEST(Sliding, FlagsBitIdenticalForAnyThreadCountAndAcrossCheckpoint) {
  const Packing pk = swollen_fcc();
  ASSERT_GE(pk.particles.size(), 2 * ContactList::block_size(pk.particles.size()));
  System one(pk.particles, pk.box, swollen_engine(1));
  one.run(300);
  EXPECT_GT(one.list_builds(), 1);
  EXPECT_GT(one.slid_count(), 100u);
  EXPECT_GT(one.slid_count(), one.sliding()) << "the record keeps contacts that left the limit";
  std::printf("[ sliding  ] 300 steps: %zu of %zu contacts slid, %zu at the limit now\n", one.slid_count(), one.touching(),
              one.sliding());

  System two(pk.particles, pk.box, swollen_engine(2));
  two.run(300);
  expect_same_record(one, two);

  System first(pk.particles, pk.box, swollen_engine(2));
  first.run(170);
  ASSERT_GT(first.slid_count(), 0u);
  const std::string path = test::temp_dir("sliding_ckpt") + "/state.ckpt";
  write_checkpoint(path, Checkpoint::capture(first));
  System second = read_checkpoint(path).resume(1);
  second.run(130);
  expect_same_record(one, second);
}

namespace {

std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) { h ^= p[i]; h *= 1099511628211ULL; }
  return h;
}

}  // namespace

// A checkpoint written before the slid record (format version 1: history
// records without the flag byte) still restarts, with every flag cleared.
TEST(Sliding, VersionOneCheckpointIsStillRead) {
  System s = pressed_pair(0.5);
  drive(s, {0, 1e-3, 0}, 30);
  ASSERT_EQ(s.slid_count(), 1u);
  const std::string dir = test::temp_dir("sliding_v1");
  write_checkpoint(dir + "/v2.ckpt", Checkpoint::capture(s));
  const std::string v2 = test::slurp(dir + "/v2.ckpt");
  // header: magic 8, version 4, endian 4, size 8, checksum 8; payload: 88 bytes of
  // scalars, 168 bytes per particle, u64 H, then H records of 41 bytes (40 in version 1)
  const std::size_t n = 2, head = 32, fixed = 88 + 168 * n;
  std::uint64_t h = 0;
  std::memcpy(&h, v2.data() + head + fixed, 8);
  ASSERT_EQ(h, 1u);
  ASSERT_EQ(v2.size(), head + fixed + 8 + 41 * h);
  std::string payload = v2.substr(head, fixed + 8 + 40);  // the one record without its flag byte
  std::string v1 = v2.substr(0, head);
  const std::uint32_t version = 1;
  const std::uint64_t size = payload.size(),
                      sum = fnv1a(reinterpret_cast<const unsigned char*>(payload.data()), payload.size());
  std::memcpy(&v1[8], &version, 4);
  std::memcpy(&v1[16], &size, 8);
  std::memcpy(&v1[24], &sum, 8);
  std::ofstream(dir + "/v1.ckpt", std::ios::binary) << v1 + payload;
  const Checkpoint c1 = read_checkpoint(dir + "/v1.ckpt"), c2 = read_checkpoint(dir + "/v2.ckpt");
  EXPECT_EQ(c1.history.shear, c2.history.shear);
  EXPECT_EQ(c2.history.slid, std::vector<std::uint8_t>{1});
  EXPECT_EQ(c1.history.slid, std::vector<std::uint8_t>{0});
  System r1 = c1.resume(1), r2 = c2.resume(1);
  EXPECT_EQ(r1.slid_count(), 0u);
  EXPECT_EQ(r2.slid_count(), 1u);
  r1.run(3);
  r2.run(3);
  EXPECT_EQ(r1.particles().force, r2.particles().force) << "the flag does not change the dynamics";
}

// Contact files carry the flag (format 2) and version 1 files still read, as not slid.
TEST(Sliding, ContactFileRoundTripsTheFlag) {
  System s = pressed_pair(0.5);
  drive(s, {0, 1e-3, 0}, 30);
  std::vector<ContactRecord> cs = contact_forces(s);
  ASSERT_EQ(cs.size(), 1u);
  ASSERT_TRUE(cs[0].slid);
  ContactRecord other = cs[0];
  other.id_i = 5;
  other.id_j = 7;
  other.slid = false;
  cs.push_back(other);
  const std::string dir = test::temp_dir("sliding_contacts");
  write_contacts(dir + "/c.contacts", cs, s.box());
  bool flags = false;
  Box box;
  const auto back = read_contacts(dir + "/c.contacts", &box, &flags);
  EXPECT_TRUE(flags);
  EXPECT_EQ(box.length, s.box().length);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back[k].slid, cs[k].slid);
    EXPECT_EQ(back[k].id_i, cs[k].id_i);
    EXPECT_EQ(back[k].xi, cs[k].xi);
    EXPECT_EQ(back[k].xj, cs[k].xj);
    EXPECT_EQ(back[k].force, cs[k].force);
  }
  // the same contacts in format 1: 32-byte header, 88-byte records without the flags byte
  const std::string v2 = test::slurp(dir + "/c.contacts");
  ASSERT_EQ(v2.size(), 32u + 2 * 89);
  std::string v1 = v2.substr(0, 32) + v2.substr(32, 88) + v2.substr(32 + 89, 88);
  v1[8] = 1;
  std::ofstream(dir + "/v1.contacts", std::ios::binary) << v1;
  const auto old = read_contacts(dir + "/v1.contacts", nullptr, &flags);
  EXPECT_FALSE(flags);
  ASSERT_EQ(old.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_FALSE(old[k].slid);
    EXPECT_EQ(old[k].force, cs[k].force);
    EXPECT_EQ(old[k].normal_force, back[k].normal_force);
  }
  // a flags byte this build does not know is an error, not silently dropped
  std::string bad = v2;
  bad[32 + 88] = 4;
  std::ofstream(dir + "/bad.contacts", std::ios::binary) << bad;
  EXPECT_THROW(read_contacts(dir + "/bad.contacts"), Error);
}

// The record on hand-made contact lists with a known answer.
TEST(Sliding, RecordOfKnownContacts) {
  const Box box{20.0};
  const Vec3 c0{2.0, 10.0, 10.0};
  // a contact of ids (a, b) whose branch, of length 0.99 along x, has its midpoint at m
  auto contact = [](std::int64_t a, std::int64_t b, Vec3 m, bool slid) {
    ContactRecord c{a, b, m + Vec3{0.495, 0, 0}, m - Vec3{0.495, 0, 0}, {}, {}, slid};
    return c;
  };
  const std::vector<ContactRecord> initial = {contact(0, 1, c0, false), contact(1, 2, c0, true), contact(2, 3, c0, false)};
  const std::vector<ContactRecord> final_state = {
      contact(1, 0, c0 + Vec3{1.3, 0, 0}, false),   // the pair (0, 1) again, other orientation
      contact(2, 3, c0 + Vec3{0, 1.2, 0}, true),
      contact(3, 4, c0 + Vec3{0, 0, 3.7}, true),    // newly closed, slid
      contact(4, 5, {20.1, 10.0, 10.0}, false),     // newly closed across the boundary: 1.9 from c0
  };
  const SlidingRecord r = sliding_record(initial, final_state, c0, box);
  EXPECT_EQ(r.contacts_initial, 3u);
  EXPECT_EQ(r.contacts_final, 4u);
  EXPECT_EQ(r.slid, 2u);
  EXPECT_EQ(r.opened, 1u) << "(1, 2) opened; that it had slid does not make it slid";
  EXPECT_EQ(r.closed, 2u);
  ASSERT_EQ(r.radius.size(), 4u);
  EXPECT_NEAR(r.radius[3], 1.9, 1e-12) << "minimum image";
  // 90 % of two slid contacts: both (the 2nd smallest); 50 %: the smallest
  EXPECT_NEAR(r.R_s, 3.7, 1e-12);
  EXPECT_NEAR(r.R_s50, 1.2, 1e-12);
  // shells of width 0.5 centred at (i + 1/2) 0.5
  const std::vector<double> f = slid_fraction(r, {1.25, 1.75, 3.75, 5.25}, 0.5);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_DOUBLE_EQ(f[0], 0.5);  // 1.2 (slid) and 1.3
  EXPECT_DOUBLE_EQ(f[1], 0.0);  // 1.9
  EXPECT_DOUBLE_EQ(f[2], 1.0);  // 3.7
  EXPECT_TRUE(std::isnan(f[3])) << "no contact in the shell";
  RunRecord rj;
  record_sliding(rj, r);
  const nlohmann::json j = rj.to_json();
  EXPECT_EQ(j["slid_contacts"], 2);
  EXPECT_EQ(j["opened_contacts"], 1);
  EXPECT_EQ(j["closed_contacts"], 2);
  EXPECT_NEAR(j["R_s"].get<double>(), 3.7, 1e-12);
  // nothing slid: null radii
  std::vector<ContactRecord> stuck = final_state;
  for (auto& c : stuck) c.slid = false;
  const SlidingRecord none = sliding_record(stuck, stuck, c0, box);
  EXPECT_EQ(none.slid, 0u);
  EXPECT_EQ(none.opened + none.closed, 0u);
  RunRecord rk;
  record_sliding(rk, none);
  const nlohmann::json k = rk.to_json();
  EXPECT_TRUE(k["R_s"].is_null());
  EXPECT_TRUE(k["R_s50"].is_null());
  // ten slid contacts at radii 1..10: R_s = 9 (9 of 10 within), R_s50 = 5
  std::vector<ContactRecord> ten;
  for (int q = 1; q <= 10; ++q) ten.push_back(contact(q, q + 100, c0 + Vec3{0, 0, double(q)}, true));
  const SlidingRecord t = sliding_record(ten, ten, c0, box);
  EXPECT_NEAR(t.R_s, 9.0, 1e-12);
  EXPECT_NEAR(t.R_s50, 5.0, 1e-12);
}

// The tangential-force changes: per final contact against the same pair before (either
// orientation: the force on the lower id), NaN for a pair the perturbation closed; per shell the
// mean change, and the mean and largest change over the background normal force.
TEST(Sliding, TangentialChangeAgainstTheBackgroundNormalForce) {
  const Box box{20.0};
  const Vec3 c0{10.0, 10.0, 10.0};
  // a contact along x at midpoint m with normal force fn (x) and tangential force ft (y, z), on i from j
  auto contact = [](std::int64_t a, std::int64_t b, Vec3 m, double fn, Vec3 ft) {
    return ContactRecord{a, b, m + Vec3{0.495, 0, 0}, m - Vec3{0.495, 0, 0}, Vec3{fn, 0, 0} + ft, Vec3{fn, 0, 0}, false};
  };
  const std::vector<ContactRecord> initial = {contact(0, 1, c0 + Vec3{1.2, 0, 0}, 0.01, {0, 1e-4, 0}),
                                              contact(2, 3, c0 + Vec3{0, 1.3, 0}, 0.02, {}),
                                              contact(4, 5, c0 + Vec3{0, 0, 3.7}, 0.01, {})};
  const std::vector<ContactRecord> final_state = {
      contact(1, 0, c0 + Vec3{1.2, 0, 0}, -0.011, {0, -4e-4, 0}),  // (0, 1) reversed: on 0 the tangential force is +4e-4 y
      contact(2, 3, c0 + Vec3{0, 1.3, 0}, 0.02, {0, 3e-4, 4e-4}),  // |dF_t| = 5e-4, over 0.02
      contact(4, 5, c0 + Vec3{0, 0, 3.7}, 0.01, {0, 0, 2e-4}),
      contact(6, 7, c0 + Vec3{0, 0, 3.8}, 0.01, {0, 0, 9e-4}),     // closed by the perturbation: no change counted
  };
  const SlidingRecord r = sliding_record(initial, final_state, c0, box, true);
  ASSERT_EQ(r.tangential_change.size(), 4u);
  EXPECT_NEAR(r.tangential_change[0], 3e-4, 1e-9) << "the same pair in the other orientation (held as float)";
  EXPECT_NEAR(r.normal_initial[0], 0.01, 1e-9);
  EXPECT_NEAR(r.tangential_change[1], 5e-4, 1e-9);
  EXPECT_TRUE(std::isnan(r.tangential_change[3]));
  std::vector<double> dt, q, qmax;
  tangential_change_per_shell(r, {1.25, 3.75, 8.25}, 0.5, &dt, &q, &qmax);
  EXPECT_NEAR(dt[0], 4e-4, 1e-9);                   // 3e-4 and 5e-4
  EXPECT_NEAR(q[0], 0.5 * (0.03 + 0.025), 1e-7);    // 3e-4 / 0.01 and 5e-4 / 0.02
  EXPECT_NEAR(qmax[0], 0.03, 1e-7);
  EXPECT_NEAR(dt[1], 2e-4, 1e-9);                   // the closed pair at 3.8 is left out
  EXPECT_TRUE(std::isnan(dt[2])) << "no contact in the shell";
  // without forces asked for, nothing is held and the columns are NaN
  const SlidingRecord plain = sliding_record(initial, final_state, c0, box);
  EXPECT_TRUE(plain.tangential_change.empty());
  tangential_change_per_shell(plain, {1.25}, 0.5, &dt, &q, &qmax);
  EXPECT_TRUE(std::isnan(dt[0]) && std::isnan(q[0]) && std::isnan(qmax[0]));
}

namespace {

ProtocolParams point(double mu, double s, int threads) {
  ProtocolParams p;
  p.engine = test::default_engine(mu);
  p.engine.threads = threads;
  p.swelling = s;
  p.cluster_radius = 1.2;  // c0 and its 12 neighbours
  return p;
}

SlidingRecord record_of(const ProtocolResult& r) {
  return sliding_record(r.initial.contacts, r.final_state.contacts, r.final_state.particles.position[r.c0], r.box);
}

}  // namespace

TEST(Sliding, StiffContactsAtTinySwellingSlideNothing) {
  const ProtocolResult r = run_protocol(make_fcc(8, 0.742), point(10.0, 1e-5, 1));
  ASSERT_TRUE(r.converged());
  const SlidingRecord rec = record_of(r);
  EXPECT_EQ(rec.contacts_final, 6 * r.initial.particles.size());
  EXPECT_EQ(rec.slid, 0u);
  EXPECT_EQ(rec.opened, 0u);
  EXPECT_EQ(rec.closed, 0u);
  EXPECT_TRUE(std::isnan(rec.R_s));
  for (const auto& c : r.initial.contacts) EXPECT_FALSE(c.slid) << "nothing slides on the unperturbed lattice";
}

TEST(Sliding, LowFrictionSlidContactsLieWithinRsAndAreReproducible) {
  const Packing pk = make_fcc(8, 0.742);
  const ProtocolResult a = run_protocol(pk, point(0.05, 1e-3, 1));
  ASSERT_TRUE(a.converged());
  const SlidingRecord ra = record_of(a);
  std::printf("[ sliding  ] N = %zu, mu = 0.05, s = 1e-3: %zu of %zu contacts slid, R_s50 = %.4f, R_s = %.4f, max %.4f d\n",
              a.initial.particles.size(), ra.slid, ra.contacts_final, ra.R_s50, ra.R_s, ra.slid_radius.back());
  ASSERT_GT(ra.slid, 50u);
  EXPECT_LT(ra.slid, ra.contacts_final / 2) << "a local zone, not the whole box";
  std::size_t within = 0, within50 = 0;
  for (std::size_t k = 0; k < ra.radius.size(); ++k)
    if (ra.slid_flag[k]) within += ra.radius[k] <= ra.R_s, within50 += ra.radius[k] <= ra.R_s50;
  EXPECT_GE(10 * within, 9 * ra.slid);
  EXPECT_GE(2 * within50, ra.slid);
  EXPECT_LE(ra.R_s50, ra.R_s);
  EXPECT_LT(ra.R_s, 0.5 * pk.box.length);
  for (const auto& c : a.initial.contacts) EXPECT_FALSE(c.slid);
  // the same point again, with two threads (N = 2048 is one force block: the
  // engine test above splits the pairs): every contact's flag bit for bit
  const ProtocolResult b = run_protocol(pk, point(0.05, 1e-3, 2));
  ASSERT_EQ(a.final_state.contacts.size(), b.final_state.contacts.size());
  for (std::size_t k = 0; k < a.final_state.contacts.size(); ++k) {
    ASSERT_EQ(a.final_state.contacts[k].id_i, b.final_state.contacts[k].id_i);
    ASSERT_EQ(a.final_state.contacts[k].id_j, b.final_state.contacts[k].id_j);
    ASSERT_EQ(a.final_state.contacts[k].slid, b.final_state.contacts[k].slid);
  }
  const SlidingRecord rb = record_of(b);
  EXPECT_EQ(ra.slid, rb.slid);
  EXPECT_EQ(ra.R_s, rb.R_s);
  EXPECT_EQ(ra.R_s50, rb.R_s50);
}

// greenpack run writes the record (run.json, final.contacts, shells.csv) and
// greenpack analyze and cg keep working on it.
TEST(Sliding, RunDirectoryHoldsTheRecord) {
  const std::string d = test::temp_dir("sliding_run") + "/point";
  const test::Cli r = test::run_cli("run -o " + d +
                                    " --quiet --set packing.cells=8 --set perturbation.cluster_radius=1.2"
                                    " --set perturbation.swelling=1e-3 --set contact.friction=0.05");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto j = nlohmann::json::parse(test::slurp(d + "/run.json"));
  for (const char* key : {"slid_contacts", "opened_contacts", "closed_contacts", "R_s", "R_s50"})
    ASSERT_TRUE(j.contains(key)) << key;
  const std::size_t slid = j["slid_contacts"].get<std::size_t>();
  EXPECT_GT(slid, 0u);
  EXPECT_GT(j["R_s"].get<double>(), j["cluster_radius"].get<double>());
  Box box;
  bool flags = false;
  const auto fin = read_contacts(d + "/final.contacts", &box, &flags);
  const auto ini = read_contacts(d + "/initial.contacts");
  EXPECT_TRUE(flags);
  std::size_t marked = 0;
  for (const auto& c : fin) marked += c.slid;
  EXPECT_EQ(marked, slid);
  const auto c0v = j["centre_position"].get<std::vector<double>>();
  const SlidingRecord rec = sliding_record(ini, fin, {c0v[0], c0v[1], c0v[2]}, box);
  EXPECT_EQ(j["R_s"].get<double>(), rec.R_s);
  // shells.csv: the slid fraction of each layer, as the record gives it
  auto check_shells = [&] {
    const CsvTable t = read_csv(d + "/analysis/shells.csv");
    const auto& f = t["slid_fraction"];
    ASSERT_GE(t.rows(), 3u);
    const double w = j["config"]["analysis"]["shell_width"].get<double>();
    const std::vector<double> want = slid_fraction(rec, t["r"], w);
    double sum = 0;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      if (std::isnan(want[k])) {
        EXPECT_TRUE(std::isnan(f[k]));
        continue;
      }
      EXPECT_NEAR(f[k], want[k], 1e-15);
      sum += f[k];
    }
    EXPECT_GT(sum, 0.0) << "slid contacts beyond r_min";
  };
  check_shells();
  std::filesystem::remove(d + "/analysis/shells.csv");
  const test::Cli an = test::run_cli("analyze " + d);
  ASSERT_EQ(an.rc, 0) << an.out;
  check_shells();
  const test::Cli cg = test::run_cli("cg " + d + " -o " + d + "/cg --state final");
  EXPECT_EQ(cg.rc, 0) << cg.out;
}

// greenpack simulate reports the engine's record, and a restart carries it on.
TEST(Sliding, SimulateReportsTheRecordAcrossARestart) {
  const std::string d = test::temp_dir("sliding_simulate");
  const std::string common = " --quiet --set packing.cells=6 --set perturbation.cluster_radius=1.2"
                             " --set perturbation.swelling=0.01 --set contact.friction=0.05";
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/a" + common + " --set simulate.steps=120").rc, 0);
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/b" + common + " --set simulate.steps=60").rc, 0);
  ASSERT_EQ(test::run_cli("simulate -o " + d + "/c" + common + " --set simulate.steps=60 --set simulate.restart=" + d +
                          "/b/final.ckpt").rc, 0);
  const auto a = nlohmann::json::parse(test::slurp(d + "/a/simulate.json"));
  const auto c = nlohmann::json::parse(test::slurp(d + "/c/simulate.json"));
  EXPECT_GT(a["slid_contacts"].get<std::size_t>(), 0u);
  EXPECT_LE(a["contacts_at_limit"].get<std::size_t>(), a["slid_contacts"].get<std::size_t>());
  EXPECT_EQ(a["slid_contacts"], c["slid_contacts"]);
  EXPECT_EQ(test::slurp(d + "/a/final.ckpt"), test::slurp(d + "/c/final.ckpt"));
}

// F_rad(R) of the sliding record (analysis/radial_force.csv) is the full-shell radial force of
// measure_apparent_force at every sample radius, from R_c to beyond the F_app window: the same
// definition, computed once per contact for all radii instead of once per radius. For a
// no-slip, near-elastic swelling it falls as a centre of dilatation's, F_rad R about constant.
TEST(Sliding, RadialForceProfileIsTheFullShellRadialForceAtEveryRadius) {
  const ProtocolResult r = run_protocol(make_fcc(8, 0.742), point(10.0, 1e-4, 1));
  ASSERT_TRUE(r.converged());
  const Vec3 c0 = r.final_state.particles.position[r.c0];
  const SlidingRecord rec = record_of(r);
  ASSERT_GT(rec.radial_force.size(), 40u);
  double scale = 0;
  for (double f : rec.radial_force) scale = std::max(scale, std::fabs(f));
  ASSERT_GT(scale, 0);
  for (std::size_t k = 10; k <= 50; k += 3) {
    ApparentForceParams one;
    one.inner = one.outer = double(k) * SlidingRecord::radial_force_step;  // one sphere, of radius 0 + inner
    const ApparentForce a = measure_apparent_force(r.initial.contacts, r.final_state.contacts, c0, r.box, 0.0, one);
    ASSERT_EQ(a.full_shell_radial_force.size(), 1u);
    EXPECT_NEAR(rec.radial_force[k], a.full_shell_radial_force[0], 1e-9 * scale) << "R = " << one.inner;
  }
  // a centre of dilatation's F_rad falls as 1/R: F_rad R within 15 % of its mean over R = 2 .. 4.5 d (the box is 11.3 d;
  // measured -12 % / +8 %: the lattice's discrete shells of contacts)
  double mean = 0;
  int n = 0;
  for (int k = 20; k <= 45; ++k) mean += rec.radial_force[k] * k * 0.1, ++n;
  mean /= n;
  EXPECT_GT(mean, 0);  // a swelling pushes outward
  double lo = 1e300, hi = -1e300;
  for (int k = 20; k <= 45; ++k) {
    EXPECT_NEAR(rec.radial_force[k] * k * 0.1, mean, 0.15 * mean) << "R = " << k * 0.1;
    lo = std::min(lo, rec.radial_force[k] * k * 0.1), hi = std::max(hi, rec.radial_force[k] * k * 0.1);
  }
  std::printf("  F_rad R over R = 2 .. 4.5 d: %.4g to %.4g (mean %.4g)\n", lo, hi, mean);
  // the samples end at the farthest contact: within a box's half diagonal (plus a diameter) of c0
  EXPECT_LE(double(rec.radial_force.size() - 1) * SlidingRecord::radial_force_step, std::sqrt(3.0) * r.box.length / 2 + 1);
}
