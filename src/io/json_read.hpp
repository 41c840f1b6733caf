#pragma once
// Checked reads of a JSON object that greenpack wrote (run.json, summary.json): each getter
// throws Error naming the file and the key, and the type it wanted, instead of nlohmann's
// type_error.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace greenpack {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string where, std::string prefix = "")
      : j_(j), where_(std::move(where)), prefix_(std::move(prefix)) {
    if (!j_.is_object()) throw Error(where_ + ": " + (prefix_.empty() ? "not a JSON object" : "\"" + prefix_ + "\" is not an object"));
  }

  double number(const char* k) const {
    const auto& v = at(k, "a number");
    if (!v.is_number()) fail(k, "a number");
    return v.get<double>();
  }
  std::optional<double> number_or_null(const char* k) const {
    const auto& v = at(k, "a number or null");
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) fail(k, "a number or null");
    return v.get<double>();
  }
  std::int64_t integer(const char* k) const {
    const auto& v = at(k, "an integer");
    if (!v.is_number_integer()) fail(k, "an integer");
    return v.get<std::int64_t>();
  }
  std::size_t count(const char* k) const {
    const auto& v = at(k, "a count (an integer >= 0)");
    if (!v.is_number_unsigned()) fail(k, "a count (an integer >= 0)");
    return v.get<std::size_t>();
  }
  bool flag(const char* k) const {
    const auto& v = at(k, "true/false");
    if (!v.is_boolean()) fail(k, "true/false");
    return v.get<bool>();
  }
  std::string text(const char* k) const {
    const auto& v = at(k, "a text");
    if (!v.is_string()) fail(k, "a text");
    return v.get<std::string>();
  }
  const nlohmann::json& array(const char* k) const {
    const auto& v = at(k, "a list");
    if (!v.is_array()) fail(k, "a list");
    return v;
  }
  std::vector<double> numbers(const char* k) const {
    std::vector<double> out;
    for (const auto& x : array(k)) {
      if (!x.is_number()) fail(k, "a list of numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  JsonReader object(const char* k) const {
    const auto& v = at(k, "an object");
    if (!v.is_object()) fail(k, "an object");
    return JsonReader(v, where_, name(k));
  }
  const nlohmann::json& json() const { return j_; }

 private:
  std::string name(const char* k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  const nlohmann::json& at(const char* k, const char* want) const {
    const auto it = j_.find(k);
    if (it == j_.end()) fail(k, want);
    return *it;
  }
  [[noreturn]] void fail(const char* k, const char* want) const {
    throw Error(where_ + ": \"" + name(k) + "\" is missing or not " + want);
  }
  const nlohmann::json& j_;
  std::string where_, prefix_;
};

}  // namespace greenpack
