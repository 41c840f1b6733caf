#include "sweep/grid.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/decimal.hpp"
#include "core/error.hpp"
#include "config/config.hpp"

namespace greenpack {

namespace fs = std::filesystem;

static std::string point_name(double mu, double force) {
  return "mu_" + shortest_decimal(mu) + "_F_" + shortest_decimal(force);
}

std::vector<SweepPoint> sweep_grid(const std::vector<double>& frictions, const std::vector<double>& forces) {
  std::vector<SweepPoint> all;
  for (double f : forces)
    for (double m : frictions) all.push_back({m, f, point_name(m, f), {}});
  return all;
}

PointState point_state(const std::string& dir_name, const std::string& hash, RunRecord* run, std::string* why) {
  const fs::path file = fs::path(dir_name) / "run.json";
  std::ifstream in(file);
  if (!in) return PointState::missing;
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    if (why) *why = std::string("not valid JSON (") + e.what() + ")";
    return PointState::unreadable;  // not as a run wrote it (run.json is written whole): damaged since
  }
  RunRecord r;
  try {
    r = RunRecord::from_json(j, file.string());
  } catch (const RunRecordSchemaError& e) {
    if (why) *why = e.what();
    return PointState::stale;
  } catch (const Error& e) {
    if (why) *why = e.what();
    return PointState::unreadable;
  }
  if (r.error) {
    if (why) *why = "a failed run (" + r.error->kind + ")";
    return PointState::failed;
  }
  const bool same = hash.empty() || r.point_hash == hash;
  if (!same && why) *why = "made with another configuration";
  if (run) *run = std::move(r);
  return same ? PointState::finished : PointState::stale;
}

std::vector<SweepPoint> recorded_grid(const std::string& sweep_dir) {
  const fs::path root(sweep_dir);
  std::vector<SweepPoint> out;
  std::ifstream in(root / "sweep.json");
  if (in) {
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      throw Error((root / "sweep.json").string() + " is not valid JSON: " + e.what());
    }
    if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
      throw Error((root / "sweep.json").string() + " has no \"points\" list (is it a greenpack sweep directory?)");
    for (const auto& p : j["points"]) {
      if (!p.is_object() || !p.contains("dir") || !p["dir"].is_string())
        throw Error((root / "sweep.json").string() + ": a point without a \"dir\"");
      SweepPoint s;
      s.name = fs::path(p["dir"].get<std::string>()).filename().string();
      if (p.contains("friction") && p["friction"].is_number()) s.friction = p["friction"];
      if (p.contains("force") && p["force"].is_number()) s.force = p["force"];
      if (p.contains("point_hash") && p["point_hash"].is_string()) s.hash = p["point_hash"];
      out.push_back(s);
    }
    return out;
  }
  if (fs::exists(root / "points"))
    for (const auto& e : fs::directory_iterator(root / "points"))
      if (e.is_directory()) out.push_back({0, 0, e.path().filename().string(), {}});
  std::sort(out.begin(), out.end(), [](const SweepPoint& a, const SweepPoint& b) { return a.name < b.name; });
  return out;
}

}  // namespace greenpack
