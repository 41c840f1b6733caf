// `greenpack sweep`: the mu x F_app grid, one run directory per point, run
// as child processes (`greenpack run`), --jobs at a time with the cores
// shared out. Resumable: a point is finished when its run.json exists (run
// writes it last and atomically), so a sweep killed at any moment -- kill -9
// included; the children die with it -- restarts with only the missing
// points. Ends with the sweep summary (summary.csv, summary.json, power laws).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fcntl.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis_step.hpp"
#include "cg_step.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "io/csv.hpp"
#include "io/json_file.hpp"
#include "report/report.hpp"
#include "sweep/power_law.hpp"

namespace greenpack {

namespace {

namespace fs = std::filesystem;

std::vector<double> number_list(const std::string& s, const std::string& key, bool positive) {
  std::string t = s;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  std::vector<double> v;
  for (std::string w; in >> w;) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(w, &used);
    } catch (const std::exception&) {
    }
    if (used != w.size() || !(positive ? x > 0 : x >= 0))
      throw Error(key + ": '" + w + "' is not a " + (positive ? "positive" : "non-negative") + " number");
    v.push_back(x);
  }
  if (v.empty()) throw Error(key + " is empty");
  return v;
}

std::string point_name(double mu, double force) {
  char b[96];
  std::snprintf(b, sizeof b, "mu_%g_F_%g", mu, force);
  return b;
}

bool finished(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    return j.contains("converged");
  } catch (const std::exception&) {
    return false;
  }
}

struct Point {
  double mu, force;
  std::string name;
};

// The ranks of an mpirun (OpenMPI's environment): they share the points,
// point i going to rank i mod size; no MPI library is needed for that.
struct Ranks {
  int rank = 0, size = 1, local_size = 1;
  std::string job;
};

Ranks mpi_ranks() {
  Ranks r;
  auto env = [](const char* k) { const char* v = std::getenv(k); return v ? std::string(v) : std::string(); };
  if (!env("OMPI_COMM_WORLD_SIZE").empty()) {
    r.size = std::max(1, std::atoi(env("OMPI_COMM_WORLD_SIZE").c_str()));
    r.rank = std::atoi(env("OMPI_COMM_WORLD_RANK").c_str());
    r.local_size = std::max(1, std::atoi(env("OMPI_COMM_WORLD_LOCAL_SIZE").c_str()));
    r.job = env("PMIX_NAMESPACE").empty() ? env("OMPI_MCA_ess_base_jobid") : env("PMIX_NAMESPACE");
  }
  return r;
}

nlohmann::json fit_json(const PowerLaw& f) {
  if (!f.valid) return {{"valid", false}, {"points", f.points}};
  return {{"valid", true}, {"points", f.points}, {"exponent", f.exponent}, {"exponent_error", f.exponent_error},
          {"prefactor", f.prefactor}, {"r_squared", f.r_squared}};
}

}  // namespace

// The summary of a sweep directory: every finished point's scalars, and the
// power laws xi_mu ~ mu^-alpha, theta_mu ~ mu^-beta per F_app series and jointly.
nlohmann::json summarize_sweep(const std::string& sweep_dir) {
  const fs::path root(sweep_dir);
  std::vector<nlohmann::json> rows;
  if (fs::exists(root / "points"))
    for (const auto& e : fs::directory_iterator(root / "points"))
      if (e.is_directory() && finished(e.path())) {
        std::ifstream in(e.path() / "run.json");
        nlohmann::json j;
        in >> j;
        j["_dir"] = e.path().filename().string();
        rows.push_back(std::move(j));
      }
  std::sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    const double fa = a["config"]["perturbation"]["force"], fb = b["config"]["perturbation"]["force"];
    return fa != fb ? fa < fb : a["friction"].get<double>() < b["friction"].get<double>();
  });
  std::vector<double> c[15];
  nlohmann::json points = nlohmann::json::array();
  auto num = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); };
  std::map<double, std::vector<std::size_t>> series;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& j = rows[i];
    const auto& a = j.contains("analysis") ? j["analysis"] : nlohmann::json();
    const bool has = a.is_object();
    const double L = j["box_length"].get<double>();
    const double v[15] = {j["friction"].get<double>(), j["config"]["perturbation"]["force"].get<double>(),
                          j["apparent_force"].get<double>(), j["swelling"].get<double>(), j["converged"].get<bool>() ? 1.0 : 0.0,
                          j["calibrated"].get<bool>() ? 1.0 : 0.0, has ? (a["response"] == "twin-peak" ? 1.0 : 0.0) : std::nan(""),
                          has ? num(a["xi_mu"]) : std::nan(""), has ? num(a["xi_mu"]) / L : std::nan(""),
                          has ? (a["spans_domain"].get<bool>() ? 1.0 : 0.0) : std::nan(""), has ? num(a["theta_mu"]) : std::nan(""),
                          has ? num(a["ell_mu"]) : std::nan(""), has ? num(a["fwhm_ratio"]) : std::nan(""),
                          double(j["particles"].get<std::size_t>()), num(j["timings"]["total_s"])};
    for (int k = 0; k < 15; ++k) c[k].push_back(v[k]);
    series[v[1]].push_back(i);
    points.push_back({{"dir", j["_dir"]}, {"friction", v[0]}, {"force_target", v[1]}, {"apparent_force", v[2]},
                      {"swelling", v[3]}, {"converged", v[4] == 1}, {"calibrated", v[5] == 1},
                      {"response", has ? a["response"] : nlohmann::json(nullptr)}, {"xi_mu", has ? a["xi_mu"] : nlohmann::json(nullptr)},
                      {"xi_mu_over_L", std::isfinite(v[8]) ? nlohmann::json(v[8]) : nlohmann::json(nullptr)},
                      {"spans_domain", has ? a["spans_domain"] : nlohmann::json(nullptr)},
                      {"theta_mu", has ? a["theta_mu"] : nlohmann::json(nullptr)}, {"ell_mu", has ? a["ell_mu"] : nlohmann::json(nullptr)},
                      {"fwhm_ratio", has ? a["fwhm_ratio"] : nlohmann::json(nullptr)}, {"particles", v[13]}, {"wall_s", v[14]}});
  }
  // fits: mu > 0, converged, xi finite and not censored by the domain
  auto usable = [&](std::size_t i, bool for_xi) {
    return c[0][i] > 0 && c[4][i] == 1 && (!for_xi || c[9][i] == 0) && std::isfinite(for_xi ? c[7][i] : c[10][i]);
  };
  nlohmann::json per = nlohmann::json::array();
  std::vector<double> jm, jf, jx;
  for (const auto& [force, idx] : series) {
    std::vector<double> mx, x, mt, t;
    for (std::size_t i : idx) {
      if (usable(i, true)) mx.push_back(c[0][i]), x.push_back(c[7][i]), jm.push_back(c[0][i]), jf.push_back(force), jx.push_back(c[7][i]);
      if (usable(i, false)) mt.push_back(c[0][i]), t.push_back(c[10][i]);
    }
    per.push_back({{"force", force}, {"xi_mu", fit_json(fit_power_law(mx, x))}, {"theta_mu", fit_json(fit_power_law(mt, t))}});
  }
  std::vector<double> am, at;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (usable(i, false)) am.push_back(c[0][i]), at.push_back(c[10][i]);
  const PowerLaw joint = fit_joint_power_law(jm, jf, jx);
  nlohmann::json jj = fit_json(joint);
  if (joint.valid) jj["force_exponent"] = joint.force_exponent, jj["force_exponent_error"] = joint.force_exponent_error;
  nlohmann::json summary = {{"points", points},
                            {"fits", {{"per_force", per}, {"xi_mu_joint", jj}, {"theta_mu_all", fit_json(fit_power_law(am, at))}}},
                            {"paper", {{"alpha", "0.5 +- 0.06"}, {"beta", "0.37 +- 0.07"}}},
                            {"notes", "fits in log-log over mu > 0 and converged points; xi_mu fits leave out isotropic (xi = 0) "
                                      "and domain-spanning (censored) points"}};
  write_csv((root / "summary.csv").string(),
            "greenpack sweep summary: one row per finished point; lengths in d, forces in k d, angles in degrees; response 1 = twin-peak",
            {{"friction", &c[0]}, {"force_target", &c[1]}, {"apparent_force", &c[2]}, {"swelling", &c[3]}, {"converged", &c[4]},
             {"calibrated", &c[5]}, {"twin_peak", &c[6]}, {"xi_mu", &c[7]}, {"xi_mu_over_L", &c[8]}, {"spans_domain", &c[9]},
             {"theta_mu", &c[10]}, {"ell_mu", &c[11]}, {"fwhm_ratio", &c[12]}, {"particles", &c[13]}, {"wall_s", &c[14]}});
  write_json_file((root / "summary.json").string(), summary);
  return summary;
}

int sweep_command(const std::string& config, const std::vector<std::string>& overrides, const std::string& out_dir, int jobs) {
  const Config cfg = Config::load(config, overrides);
  cg_settings(cfg);  // every setting is checked before the first point starts
  analysis_settings(cfg);
  const auto mus = number_list(cfg.sweep.friction, "sweep.friction", false);
  const auto forces = number_list(cfg.sweep.force, "sweep.force", true);
  if (jobs < 1) throw Error("--jobs must be >= 1 (got " + std::to_string(jobs) + ")");
  const fs::path root(out_dir);
  fs::create_directories(root / "points");
  std::vector<Point> all, todo;
  for (double f : forces)
    for (double m : mus) all.push_back({m, f, point_name(m, f)});
  const Ranks ranks = mpi_ranks();
  nlohmann::json plan = {{"config", cfg.to_json()}, {"points", nlohmann::json::array()}};
  for (const auto& p : all) plan["points"].push_back({{"friction", p.mu}, {"force", p.force}, {"dir", "points/" + p.name}});
  if (ranks.rank == 0) write_json_file((root / "sweep.json").string(), plan);
  std::size_t finished_before = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool f = finished(root / "points" / all[i].name);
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
  std::map<pid_t, Point> running;
  std::size_t next = 0, done = 0, failed = 0;
  const pid_t parent = getpid();
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && int(running.size()) < jobs) {
      const Point& p = todo[next++];
      const fs::path dir = root / "points" / p.name;
      fs::create_directories(dir);
      std::vector<std::string> args{self, "run"};
      if (!config.empty()) args.push_back(config);
      for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
      char mu[64], force[64];
      std::snprintf(mu, sizeof mu, "contact.friction=%.17g", p.mu);
      std::snprintf(force, sizeof force, "perturbation.force=%.17g", p.force);
      args.insert(args.end(), {"--set", mu, "--set", force, "--set", "integration.threads=" + std::to_string(threads), "-o",
                               dir.string(), "--quiet", "--packing-cache", (root / "packings").string()});
      const std::string log = (dir / "run.log").string();
      const pid_t pid = fork();
      if (pid < 0) throw Error("cannot start a sweep point (fork failed)");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed sweep takes its points with it
        if (getppid() != parent) _exit(127);
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(self.c_str(), argv.data());
        _exit(127);
      }
      running[pid] = p;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const bool ok = (rc == 0 || rc == 4) && finished(root / "points" / it->second.name);
    ++done;
    if (!ok) {
      ++failed;
      std::fprintf(stderr, "greenpack sweep: point %s failed (exit %d); see %s\n", it->second.name.c_str(), rc,
                   (root / "points" / it->second.name / "run.log").string().c_str());
    }
    running.erase(it);
    const double secs = std::chrono::duration<double>(clock::now() - t0).count();
    const double eta = done > 0 ? secs / double(done) * double(todo.size() - done) : 0;
    std::fprintf(stderr, "greenpack sweep: %zu/%zu done (%zu failed), %zu running, %.0f s elapsed, ETA ~%.0f s\n",
                 finished_before + done, all.size(), failed, running.size(), secs, eta);
  }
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
  std::printf("greenpack sweep: %zu of %zu points finished%s\n  summary: %s\n", s["points"].size(), all.size(),
              failed ? " (some failed: rerun to retry them)" : "", fs::absolute(root / "summary.csv").string().c_str());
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
