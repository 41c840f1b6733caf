// Engine benchmark on the input of docs/validation.md, "Engine benchmark" (bench/lammps/fcc_swollen.in):
// FCC n x n x n cells at phi = 0.742, particles within 3 d of the box centre
// swollen to diameter 1.02, `steps` steps of gran/hooke/history + nve/sphere.
// Prints one line: threads, N, steps, seconds, atom-steps/s, bytes moved per atom-step (modelled);
// with phases = 1 the steps run with the phase clocks on (a clock read per chunk of pairs) and a
// second line gives the split of the step in ns per atom-step, in thread-seconds (on 2 threads the
// phases sum to twice the wall time; "other": zeroing F and T, the team's barriers).
// Usage: engine_bench [cells=40] [steps=200] [threads=1] [mu=0.05] [phases=0]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "dem/pair_chunk.hpp"
#include "dem/system.hpp"
#include "packing/fcc.hpp"
#include "perturb/swelling.hpp"

using namespace greenpack;

int main(int argc, char** argv) {
  const int cells = argc > 1 ? std::atoi(argv[1]) : 40;
  const long steps = argc > 2 ? std::atol(argv[2]) : 200;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const double mu = argc > 4 ? std::atof(argv[4]) : 0.05;
  const bool phases = argc > 5 && std::atoi(argv[5]) != 0;

  Packing pk = make_fcc(cells, 0.742);
  // The LAMMPS input swells every atom within 3 d of the geometric box centre.
  std::vector<std::size_t> blob;
  const Vec3 c = pk.box.centre();
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    const Vec3 d = pk.box.min_image(pk.particles.position[i], c);
    if (dot(d, d) <= 9.0) blob.push_back(i);
  }
  swell(pk.particles, blob, 0.02, unit_density);
  EngineParams e;
  e.contact.friction = mu;
  e.threads = threads;
  e.profile = phases;
  System sys(std::move(pk.particles), pk.box, e);
  sys.setup();  // list build and first forces, outside the timed loop as LAMMPS's "Loop time"
  const auto t0 = std::chrono::steady_clock::now();
  sys.run(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = double(sys.particles().size());
  // Compulsory memory traffic of one step, from the data layout (bytes; this VM has no
  // hardware counters to measure it): per pair owner + partner 8, meff 8, history read + write
  // 48, slid flag read + write 2; per particle the gather's reads of x, v, w, R 80 (partners hit
  // cache: spatial order), zeroing F and T 48 and their sums read + written 96, the half kicks
  // and the drift with the skin check, one pass inside System::run (x, v, w, F, T, m, R,
  // reference read, x, v, w written) 232; per halo slot a block writes: zeroed, written, read and
  // added 144.
  const auto& L = sys.contacts();
  const double pairs = double(L.pair_count());
  const double bytes = pairs * (8 + 8 + 48 + 2) + n * (80 + 48 + 96 + 232) + double(L.halo_slots_written()) * 144;
  std::printf("greenpack threads=%d N=%.0f swollen=%zu steps=%ld seconds=%.3f atom_steps_per_s=%.4g "
              "bytes_per_atom_step=%.0f max_force=%.6e kernel=%s\n",
              threads, n, blob.size(), steps, s, n * double(steps) / s, bytes / n, sys.max_force(), pair_kernel_kind);
  if (phases) {
    const PhaseTimes& t = sys.phase_times();
    const double per = 1e9 / (n * double(steps));
    std::printf("phases_ns_per_atom_step law=%.1f accumulate=%.1f halos_kick=%.1f integrate=%.1f rebuild=%.1f "
                "images=%.1f other=%.1f list_builds=%lld pairs_per_particle=%.2f halo_slots_written_per_particle=%.3f\n",
                t.law * per, t.accumulate * per, t.halos_kick * per, t.integrate * per, t.rebuild * per,
                t.images * per, (s * double(threads) - t.total()) * per, (long long)sys.list_builds(), pairs / n,
                double(L.halo_slots_written()) / n);
  }
  return 0;
}
