#include "sweep/grid.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/config.hpp"

namespace greenpack {

namespace fs = std::filesystem;

std::vector<double> parse_number_list(const std::string& s, const std::string& key, bool positive) {
  std::vector<double> v;
  for (const std::string& w : split_list(s)) {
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

static std::string point_name(double mu, double force) {
  char b[96];
  std::snprintf(b, sizeof b, "mu_%g_F_%g", mu, force);
  return b;
}

std::vector<SweepPoint> sweep_grid(const std::vector<double>& frictions, const std::vector<double>& forces) {
  std::vector<SweepPoint> all;
  for (double f : forces)
    for (double m : frictions) all.push_back({m, f, point_name(m, f)});
  return all;
}

bool point_finished(const std::string& dir_name) {
  const fs::path dir(dir_name);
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

}  // namespace greenpack
