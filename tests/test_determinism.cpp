// Bit-identical results for any thread count and across checkpoint/restart.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"

using namespace greenpack;

namespace {

void expect_identical(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  EXPECT_TRUE(same(a.position, b.position));
  EXPECT_TRUE(same(a.velocity, b.velocity));
  EXPECT_TRUE(same(a.omega, b.omega));
  EXPECT_TRUE(same(a.force, b.force));
  EXPECT_TRUE(same(a.torque, b.torque));
  EXPECT_TRUE(same(a.id, b.id));
}

EngineParams sliding_engine(int threads, ContactLaw law = ContactLaw::hooke) {
  EngineParams e = test::default_engine(0.3);
  e.skin = 0.05;  // several rebuilds during the run
  e.threads = threads;
  e.contact.law = law;
  return e;
}

// 240 steps unbroken against 120, a checkpoint, and 120 more on another thread count
void expect_restart_equals_unbroken_run(ContactLaw law) {
  Packing pk = test::random_packing(5, 0.70, 0.08, 0.15, 22, 0.05, 0.2);
  System unbroken(pk.particles, pk.box, sliding_engine(2, law));
  unbroken.run(240);

  System first(pk.particles, pk.box, sliding_engine(2, law));
  first.run(120);
  const std::string path = test::temp_dir("ckpt") + "/state.ckpt";
  write_checkpoint(path, Checkpoint::capture(first));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Checkpoint c = read_checkpoint(path);
  EXPECT_EQ(c.step, 120);
  EXPECT_EQ(c.engine.contact.law, law);
  System second = c.resume(1);  // another thread count too
  second.run(120);
  EXPECT_EQ(second.step_count(), 240);
  expect_identical(unbroken.particles(), second.particles());
  // and the history
  const ContactHistory a = unbroken.history(), b = second.history();
  EXPECT_EQ(a.partner_id, b.partner_id);
  EXPECT_EQ(0, std::memcmp(a.shear.data(), b.shear.data(), a.shear.size() * sizeof(double)));
}

}  // namespace

TEST(Determinism, BitIdenticalForAnyThreadCount) {
  // 13 500 particles: four force blocks, so 2, 3 and 4 threads really split
  // the work (and 7 is capped at the block count).
  Packing pk = test::random_packing(15, 0.70, 0.08, 0.15, 21, 0.05, 0.2);
  ASSERT_GE(pk.particles.size(), 3 * ContactList::block_size(pk.particles.size()));
  System ref(pk.particles, pk.box, sliding_engine(1));
  ref.run(150);
  EXPECT_GT(ref.list_builds(), 3);
  for (int t : {2, 3, 4, 7}) {
    System s(pk.particles, pk.box, sliding_engine(t));
    s.run(150);
    SCOPED_TRACE("threads = " + std::to_string(t));
    expect_identical(ref.particles(), s.particles());
  }
}

TEST(Determinism, CheckpointRestartEqualsUnbrokenRun) { expect_restart_equals_unbroken_run(ContactLaw::hooke); }

// a Hertz checkpoint carries its law (version 4) and resumes it
TEST(Determinism, HertzCheckpointRestartEqualsUnbrokenRun) { expect_restart_equals_unbroken_run(ContactLaw::hertz); }

TEST(Determinism, HertzBitIdenticalForAnyThreadCountAndEitherKernel) {
  Packing pk = test::random_packing(15, 0.70, 0.08, 0.15, 21, 0.05, 0.2);
  System ref(pk.particles, pk.box, sliding_engine(1, ContactLaw::hertz));
  ref.run(150);
  EXPECT_GT(ref.sliding(), 0u);
  for (int t : {1, 2, 3}) {
    EngineParams e = sliding_engine(t, ContactLaw::hertz);
    e.simd = t != 1;  // 1 thread: the plain loops against the reference's AVX-512 kernel (where the build has one)
    System s(pk.particles, pk.box, e);
    s.run(150);
    SCOPED_TRACE("threads = " + std::to_string(t));
    expect_identical(ref.particles(), s.particles());
  }
}

// a restart that has not stepped yet reports the saved state's contacts (simulate.json of a
// 0-step restart), counted as the force pass counts them
TEST(Determinism, RestartedStateCountsItsContactsBeforeAnyStep) {
  Packing pk = test::random_packing(5, 0.70, 0.08, 0.15, 24, 0.05, 0.2);
  System first(pk.particles, pk.box, sliding_engine(2));
  first.run(60);
  ASSERT_GT(first.touching(), 0u);
  const std::string path = test::temp_dir("ckpt_count") + "/state.ckpt";
  write_checkpoint(path, Checkpoint::capture(first));
  const System second = read_checkpoint(path).resume(1);
  EXPECT_EQ(second.touching(), first.touching());
  EXPECT_EQ(second.contact_counts().contacts, first.touching());
}

TEST(Determinism, TruncatedOrCorruptCheckpointIsAClearError) {
  Packing pk = test::random_packing(3, 0.70, 0.08, 0.15, 23);
  System s(pk.particles, pk.box, sliding_engine(1));
  s.run(20);
  const std::string dir = test::temp_dir("ckpt_bad");
  const std::string path = dir + "/good.ckpt";
  write_checkpoint(path, Checkpoint::capture(s));
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto expect_error = [&](const std::string& content, const std::string& what) {
    const std::string p = dir + "/bad.ckpt";
    std::ofstream(p, std::ios::binary) << content;
    try {
      read_checkpoint(p);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  expect_error(bytes.substr(0, bytes.size() / 2), "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() - 100] ^= 0x10;
  expect_error(flipped, "checksum");
  expect_error("not a checkpoint at all, just some text", "bad magic");
  std::string future = bytes;
  future[8] = 99;
  expect_error(future, "version");
}
