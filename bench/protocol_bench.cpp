// Time to a converged point: FCC n^3 cells at phi = 0.742, the paper's cluster
// (complete shells, <= 0.3 % of N) swollen by s, relaxed by the paper's damped
// protocol (residual <= 1e-5 F0, checked every 100 steps) and by FIRE.
// Writes the swollen state as a LAMMPS data file for the same relaxation there.
// Usage: protocol_bench cells mu s threads [lammps.data]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "dem/fire.hpp"
#include "dem/relaxation.hpp"
#include "io/lammps.hpp"
#include "packing/fcc.hpp"
#include "dem/contact_forces.hpp"
#include "perturb/apparent_force.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: protocol_bench cells mu s threads [lammps.data]\n");
    return 2;
  }
  const int cells = std::atoi(argv[1]);
  const double mu = std::atof(argv[2]), s = std::atof(argv[3]);
  const int threads = std::atoi(argv[4]);
  Packing pk = make_fcc(cells, 0.742);
  const std::size_t c0 = centre_particle(pk.particles, pk.box);
  const auto cluster = cluster_by_fraction(pk.particles, pk.box, c0, 0.003);
  EngineParams e;
  e.contact.friction = mu;
  e.threads = threads;
  std::vector<ContactRecord> initial;
  {
    System unperturbed(pk.particles, pk.box, e);
    unperturbed.setup();
    initial = contact_forces(unperturbed);
  }
  const double rc = cluster_radius(pk.particles, pk.box, c0, cluster);
  const Vec3 centre = pk.particles.position[c0];
  swell(pk.particles, cluster, s, unit_density);
  if (argc > 5) write_lammps_data(argv[5], pk.particles, pk.box, unit_density);
  const RelaxParams rp{1e-5, true, 400000, 100};
  for (const char* method : {"damped", "fire"}) {
    System sys(pk.particles, pk.box, e);
    const auto t0 = std::chrono::steady_clock::now();
    const RelaxRecord r = std::string(method) == "fire" ? relax_fire(sys, rp) : relax(sys, rp);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double fapp = measure_apparent_force(initial, contact_forces(sys), centre, pk.box, rc).apparent_force;
    std::printf("greenpack method=%s N=%zu cluster=%zu mu=%g s=%g threads=%d converged=%d steps=%lld seconds=%.2f F0=%.6e "
                "apparent_force=%.6g\n",
                method, pk.particles.size(), cluster.size(), mu, s, threads, int(r.converged), (long long)r.steps, secs,
                r.initial_residual, fapp);
  }
  return 0;
}
