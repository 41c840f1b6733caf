// `greenpack sweep`: the mu x F_app grid, one run directory per point, run
// as child processes (`greenpack run`), --jobs at a time with the cores
// shared out. Resumable: a point is finished when its run.json exists (run
// writes it last and atomically), so a sweep killed at any moment -- kill -9
// included; the children die with it -- restarts with only the missing
// points. Ends with the sweep summary (summary.csv, summary.json, power laws).
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "analysis_step.hpp"
#include "cg_step.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "report/report.hpp"
#include "sweep/grid.hpp"
#include "sweep/ranks.hpp"
#include "sweep/scheduler.hpp"
#include "sweep/summary.hpp"

namespace greenpack {

namespace fs = std::filesystem;

int sweep_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out_dir, int jobs) {
  const Config cfg = Config::load(config, overrides);
  cg_settings(cfg);  // every setting is checked before the first point starts
  analysis_settings(cfg);
  const auto mus = parse_number_list(cfg.sweep.friction, "sweep.friction", false);
  const auto forces = parse_number_list(cfg.sweep.force, "sweep.force", true);
  if (jobs < 1) throw Error("--jobs must be >= 1 (got " + std::to_string(jobs) + ")");  // before any work
  const fs::path root(out_dir);
  fs::create_directories(root / "points");
  const std::vector<SweepPoint> all = sweep_grid(mus, forces);
  std::vector<SweepPoint> todo;
  const Ranks ranks = mpi_ranks();
  nlohmann::json plan = {{"config", cfg.to_json()}, {"points", nlohmann::json::array()}};
  for (const auto& p : all) plan["points"].push_back({{"friction", p.friction}, {"force", p.force}, {"dir", "points/" + p.name}});
  if (ranks.rank == 0) write_json_file((root / "sweep.json").string(), plan);
  std::size_t finished_before = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool f = point_finished((root / "points" / all[i].name).string());
    finished_before += f;
    if (!f && int(i % std::size_t(ranks.size)) == ranks.rank) todo.push_back(all[i]);
  }

  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  const int threads = int(std::max(1L, cores / (long(jobs) * ranks.local_size)));
  std::string self = fs::read_symlink("/proc/self/exe").string();
  std::fprintf(stderr, "greenpack sweep%s: %zu points, %zu finished, %zu to run, %d at a time x %d threads\n",
               ranks.size > 1 ? (" rank " + std::to_string(ranks.rank) + "/" + std::to_string(ranks.size)).c_str() : "",
               all.size(), finished_before, todo.size(), jobs, threads);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::vector<ChildTask> tasks;
  for (const SweepPoint& p : todo) {
    const fs::path dir = root / "points" / p.name;
    fs::create_directories(dir);
    std::vector<std::string> args{self, "run"};
    if (!config.empty()) args.push_back(config);
    for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
    char mu[64], force[64];
    std::snprintf(mu, sizeof mu, "contact.friction=%.17g", p.friction);
    std::snprintf(force, sizeof force, "perturbation.force=%.17g", p.force);
    args.insert(args.end(), {"--set", mu, "--set", force, "--set", "integration.threads=" + std::to_string(threads), "-o",
                             dir.string(), "--quiet", "--packing-cache", (root / "packings").string()});
    tasks.push_back({args, (dir / "run.log").string()});
  }
  std::size_t done = 0, failed = 0;
  run_children(tasks, jobs, [&](std::size_t i, int rc, std::size_t still_running) {
    const SweepPoint& p = todo[i];
    ++done;
    if (!((rc == 0 || rc == 4) && point_finished((root / "points" / p.name).string()))) {
      ++failed;
      std::fprintf(stderr, "greenpack sweep: point %s failed (exit %d); see %s\n", p.name.c_str(), rc,
                   (root / "points" / p.name / "run.log").string().c_str());
    }
    const double secs = std::chrono::duration<double>(clock::now() - t0).count();
    const double eta = secs / double(done) * double(todo.size() - done);
    std::fprintf(stderr, "greenpack sweep: %zu/%zu done (%zu failed), %zu running, %.0f s elapsed, ETA ~%.0f s\n",
                 finished_before + done, all.size(), failed, still_running, secs, eta);
  });
  if (ranks.size > 1) {
    // each rank marks its share done; rank 0 waits for all, then summarises
    fs::create_directories(root / "ranks");
    write_json_file((root / "ranks" / (ranks.job + "." + std::to_string(ranks.rank) + ".json")).string(),
                    {{"rank", ranks.rank}, {"points", todo.size()}, {"failed", failed}});
    if (ranks.rank != 0) {
      std::printf("greenpack sweep rank %d: %zu points run, %zu failed\n", ranks.rank, todo.size(), failed);
      return failed ? 5 : 0;
    }
    for (int r = 1; r < ranks.size; ++r) {
      const fs::path mark = root / "ranks" / (ranks.job + "." + std::to_string(r) + ".json");
      while (!fs::exists(mark)) usleep(200000);
      std::ifstream in(mark);
      nlohmann::json m;
      in >> m;
      failed += m["failed"].get<std::size_t>();
    }
  }
  const nlohmann::json s = summarize_sweep(out_dir);
  std::printf("greenpack sweep: %zu of %zu points of this grid finished%s; %zu points in the summary\n  summary: %s\n",
              all.size() - failed, all.size(), failed ? " (some failed: rerun to retry them)" : "", s["points"].size(),
              fs::absolute(root / "summary.csv").string().c_str());
  const ReportResult r = write_report(out_dir);
  std::printf("  report: %s (%d figures, %d not drawn for want of points)\n", r.index.c_str(), r.figures, r.missing);
  return failed ? 5 : 0;
}

int report_command(const std::string& sweep_dir) {
  summarize_sweep(sweep_dir);  // the summary of whatever is finished now
  const ReportResult r = write_report(sweep_dir);
  std::printf("greenpack report: %d figures, %d not drawn for want of points\n  report: %s\n", r.figures, r.missing, r.index.c_str());
  return 0;
}

}  // namespace greenpack
