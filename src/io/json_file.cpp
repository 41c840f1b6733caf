#include "io/json_file.hpp"

#include <fstream>

#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {

void write_json_file(const std::string& path, const nlohmann::json& j) {
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

nlohmann::json read_json_file(const std::string& path, const std::string& missing) {
  std::ifstream in(path);
  if (!in) throw Error(missing);
  check_input_file(path, "the JSON file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw Error(path + " is not valid JSON: " + e.what());
  }
  return j;
}

}  // namespace greenpack
