#pragma once
// Small builders shared by the tests.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include "dem/system.hpp"
#include "packing/disorder.hpp"
#include "packing/fcc.hpp"

namespace greenpack::test {

// A jittered, polydisperse FCC packing with random velocities and spins: many
// contacts opening, closing and sliding.
inline Packing random_packing(int cells, double phi, double jitter, double poly, std::uint64_t seed,
                              double vscale = 0.05, double wscale = 0.1) {
  Packing p = make_fcc(cells, phi);
  Disorder d;
  d.jitter = jitter;
  d.polydispersity = poly;
  d.seed = seed;
  apply_disorder(p, d);
  Rng rng(seed * 7 + 3);
  for (std::size_t i = 0; i < p.particles.size(); ++i) {
    p.particles.velocity[i] = {rng.uniform(-vscale, vscale), rng.uniform(-vscale, vscale), rng.uniform(-vscale, vscale)};
    p.particles.omega[i] = {rng.uniform(-wscale, wscale), rng.uniform(-wscale, wscale), rng.uniform(-wscale, wscale)};
  }
  return p;
}

inline EngineParams default_engine(double mu, double dt = 0.05) {
  EngineParams e;
  e.contact.friction = mu;
  e.contact.dt = dt;
  return e;
}

// The temporary directories this test process made: removed when it ends with every test passed,
// kept (for a look) when one failed.
inline std::vector<std::string>& temp_dirs_made() {
  static std::vector<std::string> dirs;
  return dirs;
}
struct RemoveTempDirsWhenPassed : ::testing::Environment {
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed()) return;
    std::error_code ec;
    for (const auto& d : temp_dirs_made()) std::filesystem::remove_all(d, ec);
  }
};
inline ::testing::Environment* const remove_temp_dirs = ::testing::AddGlobalTestEnvironment(new RemoveTempDirsWhenPassed);

inline std::string temp_dir(const std::string& name) {
  std::string d = std::string(::testing::TempDir()) + "greenpack_" + name + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  auto& made = temp_dirs_made();
  if (std::find(made.begin(), made.end(), d) == made.end()) made.push_back(d);
  return d;
}

struct Cli {
  int rc;
  std::string out;  // stdout and stderr
};

// Runs a shell command; its stdout (and stderr, if the command redirects it) and exit status.
inline Cli run_shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

// The greenpack binary the end-to-end tests run: this build's, or GREENPACK_TEST_CLI's (to show
// that a test fails against an older binary).
inline std::string cli_path() {
  const char* other = std::getenv("GREENPACK_TEST_CLI");
  return other && *other ? other : GREENPACK_CLI;
}

// Runs the greenpack binary with these arguments.
inline Cli run_cli(const std::string& args) { return run_shell(cli_path() + " " + args + " 2>&1"); }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace greenpack::test
