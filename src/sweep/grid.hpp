#pragma once
// The mu x F_app grid of a sweep: its points, their directory names, and
// whether a point is finished (its run.json exists and parses: `greenpack
// run` writes it last, atomically).
#include <string>
#include <vector>

namespace greenpack {

struct SweepPoint {
  double friction = 0, force = 0;
  std::string name;  // directory under SWEEP_DIR/points
};

// "0 0.05, 10" -> {0, 0.05, 10}; errors name the key.
std::vector<double> parse_number_list(const std::string& s, const std::string& key, bool positive);
// Every force x every friction, forces outermost.
std::vector<SweepPoint> sweep_grid(const std::vector<double>& frictions, const std::vector<double>& forces);
bool point_finished(const std::string& dir);

}  // namespace greenpack
