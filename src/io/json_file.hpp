#pragma once
// Atomic JSON output: written to PATH.tmp, then renamed over PATH.
#include <string>

#include <nlohmann/json.hpp>

namespace greenpack {
void write_json_file(const std::string& path, const nlohmann::json& j);
}
