// `greenpack sweep`: the mu x F_app grid, one run directory per point, run
// as child processes (`greenpack run`), --jobs at a time with the cores
// shared out. Resumable: a point is finished when its run.json exists (run
// writes it last and atomically), so a sweep killed at any moment -- kill -9
// included; the children die with it -- restarts with only the missing
// points. Ends with the sweep summary (summary.csv, summary.json, power laws).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "pipeline/commands.hpp"
#include "pipeline/analysis_step.hpp"
#include "pipeline/cg_step.hpp"
#include "core/decimal.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/progress.hpp"
#include "core/build_commit.hpp"
#include "greenpack_version.hpp"
#include "io/json_file.hpp"
#include "io/staged_directory.hpp"
#include "io/work_lock.hpp"
#include "report/report.hpp"
#include "pipeline/setup.hpp"
#include "sweep/grid.hpp"
#include "sweep/guess.hpp"
#include "sweep/ranks.hpp"
#include "sweep/scheduler.hpp"
#include "sweep/summary.hpp"

namespace greenpack {

namespace fs = std::filesystem;

namespace {

// the lock a sweep holds inside its directory while it runs (and the report while it writes)
const char* sweep_lock_name = ".greenpack-sweep.lock";

// a sweep goes into a new or empty directory or an earlier sweep's, never into a run directory
// or a directory of other files (a later run --overwrite or --fresh could then delete them)
void check_sweep_directory(const std::string& out_dir) {
  const fs::path d(out_dir);
  if (const std::string run = enclosing_run_directory(out_dir); !run.empty())
    throw Error("sweep directory " + out_dir + " lies inside the run directory " + run +
                " (its run.json): a sweep goes into a directory of its own");
  if (!fs::exists(d)) return;
  if (!fs::is_directory(d)) throw Error("sweep directory " + out_dir + " exists and is not a directory");
  if (fs::exists(d / "run.json"))
    throw Error(out_dir + " is a run directory (run.json, from greenpack run): a sweep needs a new or empty directory, or an earlier sweep's");
  if (fs::exists(d / "sweep.json") || fs::is_directory(d / "points") || fs::is_empty(d)) return;
  std::string some;
  int k = 0;
  for (const auto& e : fs::directory_iterator(d))
    if (k++ < 5) some += (some.empty() ? "" : ", ") + e.path().filename().string();
  throw Error(out_dir + " exists and is not a sweep directory (no sweep.json or points/; it holds " + some + (k > 5 ? ", ..." : "") +
              "): give a new or empty directory, or an earlier sweep's");
}

// "packing.cells 6 -> 8, contact.restitution 0 -> 0.5": the result keys (Config::result_keys_of)
// in which two configuration echoes differ.
std::string config_difference(const nlohmann::json& old_echo, const nlohmann::json& new_echo) {
  const nlohmann::json old_cfg = old_echo.is_object() ? Config::result_keys_of(old_echo) : nlohmann::json::object();
  const nlohmann::json new_cfg = Config::result_keys_of(new_echo);
  std::string out;
  for (const auto& [section, keys] : new_cfg.items()) {
    if (!keys.is_object()) continue;
    for (const auto& [k, v] : keys.items()) {
      const bool has = old_cfg.contains(section) && old_cfg[section].is_object() && old_cfg[section].contains(k);
      if (has && old_cfg[section][k] == v) continue;
      out += (out.empty() ? "" : ", ") + section + "." + k + " " + (has ? old_cfg[section][k].dump() : "(not recorded)") +
             " -> " + v.dump();
    }
  }
  return out.empty() ? "no recorded point_hash" : out;
}

// "  fits: /abs/fits.txt" and its fit lines (the comment line left out), indented
void print_fits(const fs::path& root) {
  const fs::path file = root / "fits.txt";
  std::ifstream in(file);
  if (!in) return;
  std::printf("  fits: %s\n", fs::absolute(file).string().c_str());
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') std::printf("    %s\n", line.c_str());
}

// The sweep's points with their configurations' hashes and the state of their directories.
struct SweepPlan {
  std::vector<SweepPoint> all;
  std::vector<PointState> state;
  std::vector<std::string> stale;  // finished points of another configuration: refused, or set aside with --fresh
  std::map<std::string, std::string> unreadable;  // point name -> why its run.json cannot be read: set aside and run again
  std::size_t finished_before = 0;
};

SweepPlan plan_sweep(const Config& cfg, const std::vector<double>& mus, const std::vector<double>& forces, const fs::path& root) {
  SweepPlan plan;
  plan.all = sweep_grid(mus, forces);
  plan.state.resize(plan.all.size());
  for (std::size_t i = 0; i < plan.all.size(); ++i) {
    SweepPoint& p = plan.all[i];
    Config pc = cfg;
    pc.set("contact.friction=" + shortest_decimal(p.friction));
    pc.set("perturbation.force=" + shortest_decimal(p.force));
    p.hash = pc.result_hash();
    RunRecord old;
    std::string why;
    plan.state[i] = point_state((root / "points" / p.name).string(), p.hash, &old, &why);
    if (plan.state[i] == PointState::stale)
      plan.stale.push_back(p.name + " (" + (old.point_hash.empty() ? why : config_difference(old.config, pc.to_json())) + ")");
    if (plan.state[i] == PointState::unreadable) {
      // the record reader's messages name the file already
      const std::string file = (root / "points" / p.name / "run.json").string();
      plan.unreadable[p.name] = why.rfind(file, 0) == 0 ? why : file + ": cannot be read: " + why;
    }
  }
  plan.finished_before = std::size_t(std::count(plan.state.begin(), plan.state.end(), PointState::finished));
  return plan;
}

void print_dry_run(const Config& cfg, const SweepPlan& plan, std::size_t frictions, std::size_t forces, int jobs, bool fresh,
                   const std::string& out_dir) {
  const std::size_t to_run = plan.all.size() - plan.finished_before;
  std::printf("greenpack sweep (dry run): nothing is computed or written\n  %zu points (%zu frictions x %zu forces): %zu finished, "
              "%zu made with another configuration (%s), %zu to run, %d at a time\n%s"
              "  disk for the points to run: about %.3g GB\n  sweep directory: %s\n",
              plan.all.size(), frictions, forces, plan.finished_before, plan.stale.size(),
              plan.stale.empty() ? "none" : fresh ? "set aside and rerun with --fresh" : "refused without --fresh", to_run, jobs,
              point_plan(cfg, true).c_str(), double(to_run) * double(estimated_disk(cfg)) / 1e9, out_dir.c_str());
  if (!plan.unreadable.empty()) {
    std::printf("  %zu point(s) whose run.json cannot be read, to be set aside in %s and run again:\n", plan.unreadable.size(),
                (fs::path(out_dir) / "stale").string().c_str());
    for (const auto& [name, why] : plan.unreadable) std::printf("    %s\n", why.c_str());
  }
  if (jobs > 1) std::printf("  peak memory of %d points side by side: about %.3g GB\n", jobs, double(jobs) * double(estimated_peak_memory(cfg, true)) / 1e9);
}

// The keys the sweep sets in each point's command (perturbation.swelling_guess too, when it has a guess)
const std::vector<std::string> point_keys = {"contact.friction", "perturbation.force", "integration.threads"};

bool is_point_key(const std::string& kv) {
  return std::find(point_keys.begin(), point_keys.end(), override_key(kv)) != point_keys.end();
}

// The child command of each point: `greenpack run` with the sweep's configuration and the point's keys
// (each key once: the user's --set of a key the sweep sets per point is left out, as the point's own value replaces it).
std::vector<ChildTask> child_tasks(const std::vector<SweepPoint>& todo, const std::string& config, const std::vector<std::string>& overrides,
                                   int threads, const fs::path& root) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::vector<ChildTask> tasks;
  for (const SweepPoint& p : todo) {
    const fs::path dir = root / "points" / p.name;
    std::vector<std::string> args{self, "run"};
    if (!config.empty()) args.push_back(config);
    for (const auto& o : overrides)
      if (!is_point_key(o)) args.insert(args.end(), {"--set", o});
    // --overwrite: what is there is a failed record (finished points are never rerun)
    args.insert(args.end(), {"--set", "contact.friction=" + shortest_decimal(p.friction), "--set",
                             "perturbation.force=" + shortest_decimal(p.force), "--set",
                             "integration.threads=" + std::to_string(threads), "-o", dir.string(), "--overwrite", "--quiet",
                             "--packing-cache", (root / "packings").string()});
    tasks.push_back({args, (root / "logs" / (p.name + ".log")).string()});
  }
  return tasks;
}

// The rank that runs point i: all the points of one friction on one rank when there are at least
// as many frictions as ranks (so each point's first guess comes from the points before it, whatever
// the timing), else point i on rank i mod size.
int point_owner(const Ranks& ranks, const std::vector<double>& mus, const std::vector<SweepPoint>& all, std::size_t i) {
  if (ranks.size == 1) return 0;
  if (mus.size() >= std::size_t(ranks.size)) {
    const std::size_t j = std::size_t(std::find(mus.begin(), mus.end(), all[i].friction) - mus.begin());
    return int(j % std::size_t(ranks.size));
  }
  return int(i % std::size_t(ranks.size));
}

// A point's directory moved to SWEEP_DIR/stale/ (by the rank that will run it), never deleted: with
// --fresh a point of another configuration, always one whose run.json cannot be read; returns where
fs::path set_aside(const SweepPoint& p, const fs::path& root) {
  fs::path aside = root / "stale" / (p.name + "." + hash_hex(std::to_string(::time(nullptr)) + p.name));
  for (int k = 1; fs::exists(aside); ++k)  // set aside twice in one second: the earlier one is kept too
    aside = root / "stale" / (p.name + "." + hash_hex(std::to_string(::time(nullptr)) + p.name) + "." + std::to_string(k));
  fs::create_directories(aside.parent_path());
  fs::rename(root / "points" / p.name, aside);
  return aside;
}

// sweep.json: the configuration and the grid, each point with its hash (what the summary reads back)
void write_sweep_grid(const Config& cfg, const std::vector<SweepPoint>& all, const fs::path& root) {
  nlohmann::json grid = {{"config", cfg.to_json()}, {"points", nlohmann::json::array()}};
  for (const auto& p : all)
    grid["points"].push_back({{"friction", p.friction}, {"force", p.force}, {"dir", "points/" + p.name}, {"point_hash", p.hash}});
  write_json_file((root / "sweep.json").string(), grid);
}

// engine.name = lammps: each running point's relaxation is engine.ranks LAMMPS processes
// (greenpack's own threads serve the field and analysis after it)
void warn_if_lammps_oversubscribes(const Config& cfg, int jobs, int local_ranks, long cores) {
  if (cfg.engine.name == "lammps" && long(jobs) * cfg.engine.ranks * local_ranks > cores)
    std::fprintf(stderr, "greenpack sweep: warning: --jobs %d x engine.ranks %lld%s = %lld LAMMPS processes at once on %ld cores; "
                 "the points will share the cores (use fewer --jobs or engine.ranks, or a launcher that places them elsewhere)\n",
                 jobs, (long long)cfg.engine.ranks, local_ranks > 1 ? (" x " + std::to_string(local_ranks) + " local ranks").c_str() : "",
                 (long long)(long(jobs) * cfg.engine.ranks * local_ranks), cores);
}

// A point's first swelling iterate (docs/definitions.md, "Calibration"): from the finished, calibrated points
// of its friction below it in F_app that USABLE allows; 0 when there are none.
double first_swelling_guess(const SweepPoint& point, const std::vector<SweepPoint>& all, const std::vector<bool>& usable,
                            const fs::path& root) {
  std::vector<CalibratedPoint> known;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const SweepPoint& q = all[k];
    if (q.friction != point.friction || !(q.force < point.force) || !usable[k]) continue;
    RunRecord j;
    if (point_state((root / "points" / q.name).string(), q.hash, &j) != PointState::finished) continue;
    if (!j.calibrated || !j.converged) continue;
    known.push_back({j.apparent_force, j.swelling});
  }
  return swelling_guess(known, point.force);
}

// Runs TODO (this rank's points, in order of F_app within a friction), JOBS at a time, with
// progress lines on stderr; returns how many failed.
std::size_t run_points(const std::vector<SweepPoint>& todo, const std::vector<ChildTask>& tasks, int jobs, const SweepPlan& plan,
                       const std::vector<bool>& usable_for_guess, const fs::path& root) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const std::vector<SweepPoint>& all = plan.all;
  // a point's first swelling iterate, when it starts: from the finished points of its friction
  // below it in F_app (calibrated ones of this configuration: the point hash), docs/definitions.md, "Calibration".
  // A point starts only once every point below it of its friction that this rank runs has ended,
  // so its guess -- and its result -- never depends on timing, --jobs or an interruption; under
  // mpirun only points finished before the sweep started or run by this rank count.
  std::vector<bool> ended(todo.size(), false);
  auto ready = [&](std::size_t i) {
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (!ended[k] && todo[k].friction == todo[i].friction && todo[k].force < todo[i].force) return false;
    return true;
  };
  auto prepare = [&](std::size_t i, ChildTask& task) {
    const double g = first_swelling_guess(todo[i], all, usable_for_guess, root);
    if (g <= 0) return;
    // the guess replaces a perturbation.swelling_guess given to the sweep (one --set per key)
    for (std::size_t k = 0; k + 1 < task.argv.size(); ++k)
      if (task.argv[k] == "--set" && override_key(task.argv[k + 1]) == "perturbation.swelling_guess") {
        task.argv.erase(task.argv.begin() + std::ptrdiff_t(k), task.argv.begin() + std::ptrdiff_t(k) + 2);
        break;
      }
    task.argv.insert(task.argv.end(), {"--set", "perturbation.swelling_guess=" + shortest_decimal(g)});
  };
  std::size_t done = 0, failed = 0;
  Progress progress("greenpack sweep", 0);
  run_children(tasks, jobs, [&](std::size_t i, int rc, std::size_t still_running) {
    const SweepPoint& p = todo[i];
    ++done;
    ended[i] = true;
    const fs::path dir = root / "points" / p.name, log = root / "logs" / (p.name + ".log");
    std::error_code ec;  // the point's output beside its results (the log stays in logs/ too)
    if (fs::is_directory(dir)) fs::copy_file(log, dir / "run.log", fs::copy_options::overwrite_existing, ec);
    if (!((rc == 0 || rc == 4) && point_state(dir.string(), p.hash) == PointState::finished)) {
      ++failed;
      std::fprintf(stderr, "greenpack sweep: point %s failed (exit %d); see %s\n", p.name.c_str(), rc, log.string().c_str());
    }
    const double secs = std::chrono::duration<double>(clock::now() - t0).count();
    const double eta = secs / double(done) * double(todo.size() - done);
    char line[160];  // a progress line: under --quiet / --progress like every other
    std::snprintf(line, sizeof line, "%zu/%zu done (%zu failed), %zu running, %.0f s elapsed, ETA ~%.0f s", plan.finished_before + done, all.size(),
                  failed, still_running, secs, eta);
    progress.message(line);
  }, prepare, ready);
  return failed;
}

// the end of a sweep: the summary, the fits and the report
void finish_sweep(const std::string& out_dir, std::size_t points, std::size_t failed) {
  const fs::path root(out_dir);
  const SweepSummary s = summarize_sweep(out_dir);
  std::printf("greenpack sweep: %zu of %zu points of this grid finished%s; %zu points in the summary\n  summary: %s\n",
              points - failed, points, failed ? " (some failed: rerun to retry them)" : "", s.points.size(),
              fs::absolute(root / "summary.csv").string().c_str());
  print_fits(root);
  const ReportResult r = write_report(out_dir);
  std::printf("  report: %s (%d figures, %d not drawn for want of points)\n", r.index.c_str(), r.figures, r.missing);
}

// Under mpirun: each rank marks its share done; rank 0 waits for all and adds their failures.
// Returns false on the other ranks (they stop there).
bool gather_ranks(const Ranks& ranks, const fs::path& root, std::size_t points, std::size_t& failed) {
  fs::create_directories(root / "ranks");
  write_json_file((root / "ranks" / (ranks.job + "." + std::to_string(ranks.rank) + ".json")).string(),
                  {{"rank", ranks.rank}, {"points", points}, {"failed", failed}});
  if (ranks.rank != 0) {
    std::printf("greenpack sweep rank %d: %zu points run, %zu failed\n", ranks.rank, points, failed);
    return false;
  }
  for (int r = 1; r < ranks.size; ++r) {
    const fs::path mark = root / "ranks" / (ranks.job + "." + std::to_string(r) + ".json");
    while (!fs::exists(mark)) usleep(200000);
    std::ifstream in(mark);
    nlohmann::json m;
    in >> m;
    failed += m["failed"].get<std::size_t>();
  }
  return true;
}

}  // namespace

int sweep_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out_dir, int jobs,
                  bool fresh, bool dry_run) {
  const Config cfg = Config::load(config, overrides);
  const auto mus = sweep_frictions(cfg);
  const auto forces = sweep_forces(cfg);
  {
    // every setting is checked before the first point starts, as each point's run checks it
    Config first = cfg;
    first.set("contact.friction=" + shortest_decimal(mus.front()));
    first.set("perturbation.force=" + shortest_decimal(forces.front()));
    run_settings(first);
  }
  if (jobs < 1) throw Error("--jobs must be >= 1 (got " + std::to_string(jobs) + ")");  // before any work
  const Ranks ranks = mpi_ranks();
  const fs::path root(out_dir);
  SweepPlan plan = plan_sweep(cfg, mus, forces, root);  // each point's configuration, identity and state, read once
  std::vector<SweepPoint>& all = plan.all;
  std::vector<PointState>& state = plan.state;
  {
    // never more points side by side than there are to run (the memory check counts those)
    const std::size_t to_run = std::max<std::size_t>(1, all.size() - plan.finished_before);
    if (std::size_t(jobs) > to_run) {
      std::fprintf(stderr, "greenpack sweep: --jobs %d is more than the %zu point(s) to run: %zu at a time\n", jobs, to_run, to_run);
      jobs = int(to_run);
    }
  }
  if (!dry_run) check_memory(cfg, true, jobs * ranks.local_size);
  if (dry_run) {
    print_dry_run(cfg, plan, mus.size(), forces.size(), jobs, fresh, out_dir);
    return 0;
  }
  check_sweep_directory(out_dir);
  fs::create_directories(root);
  // one sweep at a time in a directory (under mpirun the ranks share it: rank 0 holds the lock)
  std::optional<WorkLock> lock;
  if (ranks.rank == 0) lock.emplace((root / sweep_lock_name).string(), "the sweep directory " + out_dir);
  if (ranks.size == 1) plan = plan_sweep(cfg, mus, forces, root);  // again, under the lock
  fs::create_directories(root / "points");
  fs::create_directories(root / "logs");
  if (ranks.size == 1) StagedDirectory::remove_leftovers((root / "points").string());  // of a killed sweep
  if (!plan.stale.empty() && !fresh) {
    std::string list;
    for (const auto& x : plan.stale) list += "\n  points/" + x;
    throw Error("sweep directory " + out_dir + " holds " + std::to_string(plan.stale.size()) +
                " finished point(s) made with another configuration or an older greenpack:" + list +
                "\nrerun with --fresh to set them aside in " + (root / "stale").string() +
                " and run them again, or give another -o directory");
  }
  auto owner = [&](std::size_t i) { return point_owner(ranks, mus, all, i); };
  for (std::size_t i = 0; i < all.size(); ++i)  // each rank sets aside the points it will run
    if (owner(i) == ranks.rank && state[i] == PointState::stale) {
      const fs::path aside = set_aside(all[i], root);
      std::fprintf(stderr, "greenpack sweep: set aside %s (another configuration) in %s\n", all[i].name.c_str(), aside.string().c_str());
      state[i] = PointState::missing;
    } else if (owner(i) == ranks.rank && state[i] == PointState::unreadable) {
      // not a result (run.json is written whole, last): kept for a look, out of the way of the rerun
      // (run --overwrite cannot tell a damaged run's own files from others)
      const fs::path aside = set_aside(all[i], root);
      std::fprintf(stderr, "greenpack sweep: warning: %s; set aside the point's directory in %s and running the point again\n",
                   plan.unreadable[all[i].name].c_str(), aside.string().c_str());
      state[i] = PointState::missing;
    }
  if (ranks.rank == 0) write_sweep_grid(cfg, all, root);
  std::vector<SweepPoint> todo;
  std::vector<bool> usable_for_guess(all.size(), false);  // finished before this sweep, or run by this rank
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool f = state[i] == PointState::finished;
    usable_for_guess[i] = f || owner(i) == ranks.rank;
    if (!f && owner(i) == ranks.rank) todo.push_back(all[i]);
  }

  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  const int threads = int(std::max(1L, cores / (long(jobs) * ranks.local_size)));
  // the plan: one line, always (what the sweep will do); the per-point lines below are progress
  std::fprintf(stderr, "greenpack sweep%s: %zu points, %zu finished, %zu to run, %d at a time x %d threads; about %.3g GB of disk for them\n",
               ranks.size > 1 ? (" rank " + std::to_string(ranks.rank) + "/" + std::to_string(ranks.size)).c_str() : "",
               all.size(), plan.finished_before, todo.size(), jobs, threads, double(todo.size()) * double(estimated_disk(cfg)) / 1e9);
  warn_if_lammps_oversubscribes(cfg, jobs, ranks.local_size, cores);
  for (const auto& o : overrides)
    if (ranks.rank == 0 && is_point_key(o))
      std::fprintf(stderr, "greenpack sweep: warning: --set %s is not passed to the points: the sweep sets each point's %s "
                   "(contact.friction from sweep.friction, perturbation.force from sweep.force, integration.threads from the cores per point)\n",
                   o.c_str(), override_key(o).c_str());
  // within one friction, points in order of F_app, so each can start from those below it
  std::stable_sort(todo.begin(), todo.end(), [](const SweepPoint& a, const SweepPoint& b) {
    return a.force != b.force ? a.force < b.force : a.friction < b.friction;
  });
  std::size_t failed = run_points(todo, child_tasks(todo, config, overrides, threads, root), jobs, plan, usable_for_guess, root);
  if (ranks.size > 1 && !gather_ranks(ranks, root, todo.size(), failed)) return failed ? 5 : 0;
  finish_sweep(out_dir, all.size(), failed);
  return failed ? 5 : 0;
}

int report_command(const std::string& dir) {
  // a sweep (sweep.json or points/) gets its summary remade and every figure; one run (run.json) the
  // figures a single point allows; anything else is refused before anything is written into it
  const fs::path root(dir);
  ReportResult r;
  if (fs::exists(root / "sweep.json") || fs::is_directory(root / "points")) {
    const WorkLock lock((root / sweep_lock_name).string(), "the sweep directory " + dir);  // not while a sweep writes it
    summarize_sweep(dir);  // the summary of whatever is finished now
    r = write_report(dir);
  } else if (fs::exists(root / "combined.json")) {
    // greenpack combine's output: its summary as combine wrote it (there are no points here to remake
    // it from); the points' run directories are looked for in the inputs combined.json names
    r = write_report(dir);
  } else if (fs::exists(root / "run.json")) {
    const WorkLock lock(StagedDirectory::lock_path(dir), "the run directory " + dir);  // not while cg or analyze swap it
    const RunRecord run = read_run_record(dir);
    if (run.error) throw Error((root / "run.json").string() + " records a failed run (" + run.error->kind + "): nothing to report");
    if (!run.analysis) throw Error((root / "run.json").string() + " has no analysis: run `greenpack analyze " + dir + "` first");
    SweepSummary one;
    one.points.push_back(summary_point(run, "."));
    r = write_run_report(dir, one);
  } else {
    throw Error("report: " + dir + " is neither a sweep directory (sweep.json or points/, from greenpack sweep), a combined summary (combined.json, from greenpack combine) nor a run directory (run.json, from greenpack run)");
  }
  std::printf("greenpack report: %d figures, %d not drawn for want of points\n  report: %s\n", r.figures, r.missing, r.index.c_str());
  if (fs::exists(root / "fits.txt")) print_fits(root);
  return 0;
}

namespace {

// The keys whose values make two sweeps' points different physics, not the same points in
// another box or at other settings of the method: combine refuses inputs that differ in them.
// A key a configuration leaves out has its default (the two whose default is text).
const std::vector<std::pair<std::string, std::string>> physics_keys = {
    {"perturbation.kind", "swelling"}, {"contact.law", "hooke"}, {"contact.kn", ""}, {"contact.kt_over_kn", ""},
    {"contact.restitution", ""}, {"contact.gammat_over_gamman", ""}, {"packing.phi", ""}, {"packing.protocol", ""}};

// Those keys of a sweep directory (sweep.json's config) or of a kept summary (sweep.toml beside
// it); empty when it has neither, or a key is absent with no default
std::map<std::string, std::string> physics_of(const fs::path& dir) {
  // a key's value as text (numbers in their shortest decimal), none when the source lacks it
  std::function<std::optional<std::string>(const std::string&)> value_of;
  nlohmann::json config;
  toml::table t;
  if (fs::exists(dir / "sweep.json")) {
    const nlohmann::json j = read_json_file((dir / "sweep.json").string(), "sweep.json");
    if (!j.contains("config") || !j["config"].is_object()) return {};
    config = j["config"];
    value_of = [&config](const std::string& key) -> std::optional<std::string> {
      const auto dot = key.find('.');
      const std::string s = key.substr(0, dot), k = key.substr(dot + 1);
      if (!config.contains(s) || !config[s].is_object() || !config[s].contains(k)) return std::nullopt;
      const nlohmann::json& v = config[s][k];
      return v.is_string() ? v.get<std::string>() : v.is_number() ? shortest_decimal(v.get<double>()) : v.dump();
    };
  } else if (fs::exists(dir / "sweep.toml")) {
    try {
      t = toml::parse_file((dir / "sweep.toml").string());
    } catch (const toml::parse_error& e) {
      throw Error("combine: " + (dir / "sweep.toml").string() + ": " + std::string(e.description()));
    }
    value_of = [&t](const std::string& key) -> std::optional<std::string> {
      const toml::node_view<toml::node> v = t.at_path(key);
      if (auto s = v.value<std::string>(); s && v.is_string()) return *s;
      if (auto d = v.value<double>()) return shortest_decimal(*d);
      return std::nullopt;
    };
  } else {
    return {};
  }
  std::map<std::string, std::string> out;
  for (const auto& [key, def] : physics_keys) {
    if (auto v = value_of(key)) out[key] = *v;
    else if (!def.empty()) out[key] = def;
  }
  return out;
}

}  // namespace

int combine_command(const std::vector<std::string>& inputs, const std::string& out_dir) {
  // OUT gets only files that combine writes: new, empty, or an earlier combine's (combined.json);
  // never a sweep or run directory, and never one of the inputs
  const fs::path out(out_dir);
  if (inputs.empty()) throw Error("combine: name at least one sweep directory (or a directory holding a summary.json)");
  for (const std::string& in : inputs) {
    if (!fs::is_directory(in)) throw Error("combine: " + in + " is not a directory (a sweep directory or one holding a summary.json)");
    if (fs::exists(out) && fs::equivalent(in, out))
      throw Error("combine: the output " + out_dir + " is also an input; write the combined summary to a directory of its own");
  }
  if (fs::exists(out)) {
    if (!fs::is_directory(out)) throw Error("combine: the output " + out_dir + " exists and is not a directory");
    for (const char* own : {"sweep.json", "points", "run.json"})
      if (fs::exists(out / own))
        throw Error("combine: the output " + out_dir + " holds " + own + " (a sweep or run directory); write the combined summary to a directory of its own");
    if (!fs::exists(out / "combined.json") && !fs::is_empty(out))
      throw Error("combine: the output " + out_dir + " is not empty and is no earlier combine's (it has no combined.json); name a new or empty directory");
  }
  std::vector<NamedSummary> read;  // each input read and checked once, before anything is written
  std::map<std::string, std::string> names;
  for (const std::string& in : inputs) {
    read.push_back({summary_input_name(in), in, read_sweep_summary(in)});
    for (SummaryPoint& p : read.back().summary.points)  // a summary from before R_s's flag (scan limit L/2)
      if (!p.R_s_box_limited) set_R_s_box_limited(p, 0.5 * p.box_length);
    const auto [it, fresh] = names.emplace(read.back().name, in);
    if (!fresh) throw Error("combine: " + it->second + " and " + in + " have the same name, " + it->first + ", which the points' dir would not tell apart; rename one");
  }
  // one physics: the inputs may differ in box size and in the method's settings, not in the
  // perturbation, the contact law or the packing (their points would be fitted as one series)
  std::map<std::string, std::pair<std::string, std::string>> seen;  // key -> (value, input)
  for (const std::string& in : inputs) {
    const auto keys = physics_of(in);
    if (keys.empty())
      std::fprintf(stderr, "greenpack: warning: combine: %s has no sweep.json or sweep.toml, so its perturbation, contact law and "
                   "packing cannot be checked against the other inputs'\n", in.c_str());
    for (const auto& [key, value] : keys) {
      const auto [it, fresh] = seen.emplace(key, std::pair{value, in});
      if (!fresh && it->second.first != value)
        throw Error("combine: " + it->second.second + " and " + in + " differ in " + key + " (" + it->second.first + " against " +
                    value + "): their points are different physics, not the same points in another box; combine inputs of one " +
                    key);
    }
  }
  fs::create_directories(out);
  const SweepSummary sum = combine_summaries(read, out_dir);
  write_all_points(read, sum, out_dir);
  nlohmann::json rec = {{"version", version}, {"commit", build_commit()}, {"inputs", nlohmann::json::array()},
                        {"rule", "per (friction, force_target) the point of the largest N; the first input listed wins a tie"},
                        {"all_points", std::string(all_points_file) + ": every input's points, the smaller boxes' too"}};
  for (const NamedSummary& in : read) {
    std::size_t kept = 0;
    for (const auto& p : sum.points) kept += p.dir.rfind(in.name + "/", 0) == 0;
    // path: where the report looks for the points' run directories (PATH/points/...), relative to
    // the combined directory, so that a committed or moved pair of directories still finds them
    const fs::path rel = fs::absolute(in.dir).lexically_normal().lexically_relative(fs::absolute(out).lexically_normal());
    rec["inputs"].push_back({{"dir", in.dir}, {"path", rel.empty() ? fs::absolute(in.dir).lexically_normal().string() : rel.string()}, {"name", in.name},
                             {"points", in.summary.points.size()}, {"points_kept", kept}});
  }
  write_json_file((out / "combined.json").string(), rec);
  std::printf("greenpack combine: %zu points from %zu inputs\n  summary: %s\n", sum.points.size(), inputs.size(),
              fs::absolute(out / "summary.csv").string().c_str());
  print_fits(out);
  return 0;
}

}  // namespace greenpack
