#pragma once
// Atomic JSON output (written to PATH.tmp, then renamed over PATH), and checked JSON input.
#include <string>

#include <nlohmann/json.hpp>

namespace greenpack {
void write_json_file(const std::string& path, const nlohmann::json& j);

// The JSON of PATH; Error MISSING when it cannot be opened, Error naming PATH when it is not JSON.
nlohmann::json read_json_file(const std::string& path, const std::string& missing);
}
