#pragma once
// Internal to config/config.cpp and config/config_schema.cpp: the table of configuration keys, each
// bound to its field of a Config, with its allowed range or choices and its help text. One
// table serves loading, checking, --help, --print-config and the echo in run.json.
#include <string>
#include <variant>
#include <vector>

#include "config/config.hpp"

namespace greenpack::config_schema {

struct Key {
  std::string name;
  std::variant<double*, std::int64_t*, std::string*, bool*> target;
  double lo, hi;           // allowed range (numbers)
  bool lo_open, hi_open;   // exclusive bounds
  std::vector<std::string> choices;  // allowed strings (empty: any)
  std::string help;
};

// every key of C, in the order --help and --print-config list them
std::vector<Key> schema(Config& c);

}  // namespace greenpack::config_schema
