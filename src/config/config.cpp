#include "config/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>
#include <variant>

#include "core/decimal.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "config/config_schema.hpp"

namespace greenpack {

std::vector<std::string> split_list(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

std::vector<double> parse_numbers(const std::string& s, const std::string& key, const std::string& requirement,
                                  const std::function<bool(double)>& accept) {
  std::vector<double> v;
  for (const std::string& w : split_list(s)) {
    // strtod, not stod: a subnormal number (1e-320) is a number, as it is to the TOML reader of
    // every other key (stod refuses it for its ERANGE); one that rounds to 0 is not taken as 0
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(w.c_str(), &end);
    const bool underflow = errno == ERANGE && x == 0;
    if (end == w.c_str() || end != w.c_str() + w.size() || !std::isfinite(x)) throw Error(key + ": '" + w + "' is not " + requirement);
    if (underflow)
      throw Error(key + ": '" + w + "' is below the smallest positive double (4.9e-324) and would be read as 0; write 0 if 0 is meant");
    if (accept && !accept(x)) throw Error(key + ": '" + w + "' is not " + requirement);
    v.push_back(x);
  }
  return v;
}

std::vector<double> parse_number_list(const std::string& s, const std::string& key, bool positive, const std::string& note) {
  const std::vector<double> v = parse_numbers(s, key, (positive ? "a positive finite number" : "a non-negative finite number") + note,
                                              [positive](double x) { return positive ? x > 0 : x >= 0; });
  const std::vector<std::string> words = split_list(s);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (std::find(v.begin(), v.begin() + std::ptrdiff_t(k), v[k]) != v.begin() + std::ptrdiff_t(k))
      throw Error(key + ": the value " + words[k] + " is listed twice");
  if (v.empty()) throw Error(key + " is empty");
  return v;
}

namespace {

using config_schema::Key;
using config_schema::schema;

std::string range_text(const Key& k) {
  if (std::holds_alternative<bool*>(k.target)) return "true or false";
  if (std::holds_alternative<std::string*>(k.target)) {
    if (k.choices.empty()) return "a string";
    std::string s = "one of";
    for (const auto& c : k.choices) s += " \"" + c + "\"";
    return s;
  }
  std::ostringstream o;
  o << (std::holds_alternative<std::int64_t*>(k.target) ? "an integer in " : "a number in ");
  o << (k.lo_open ? "(" : "[") << k.lo << ", ";
  if (std::isinf(k.hi)) o << "inf)"; else o << k.hi << (k.hi_open ? ")" : "]");
  return o.str();
}

// what a value of the wrong type is, for the message: its type with its article, and a text's own
// words (a number too large for a double arrives as text)
std::string got(const toml::node& node) {
  if (auto sv = node.value_exact<std::string>()) {
    char* end = nullptr;
    const double v = std::strtod(sv->c_str(), &end);
    if (!sv->empty() && end && *end == '\0' && std::isnan(v)) return "got " + *sv + ", which is not a number";
    if (!sv->empty() && end && *end == '\0' && !std::isfinite(v)) return "got " + *sv + ", which is beyond the range of a double";
    return "got the text \"" + *sv + "\"";
  }
  switch (node.type()) {
    case toml::node_type::integer: return "got an integer";
    case toml::node_type::floating_point: {
      const double v = *node.value_exact<double>();
      std::ostringstream o;
      o << "got " << v;
      if (std::isnan(v)) return o.str() + ", which is not a number";
      if (!std::isfinite(v)) return o.str() + ", which is not finite";
      if (v == std::floor(v)) return o.str() + ", a whole number beyond the range of the integers read here";
      return o.str() + ", a number with a fraction";
    }
    case toml::node_type::boolean: return "got true/false";
    case toml::node_type::array: return "got a list";
    case toml::node_type::table: return "got a table";
    default: return "got a " + std::string(toml::impl::node_type_friendly_names[int(node.type())]);
  }
}

// whether V is in K's range (an "inf" bound means "unbounded", never infinity itself)
bool in_range(const Key& k, double v) {
  return (k.lo_open ? v > k.lo : v >= k.lo) && (k.hi_open ? v < k.hi : v <= k.hi) && std::isfinite(v);
}

void assign(const Key& k, const toml::node& node, const std::string& where) {
  const std::string pre = where + k.name + ": ";
  auto check_range = [&](double v) {
    if (!in_range(k, v)) {
      std::ostringstream o;
      o << pre << "value " << v << " is out of range; allowed: " << range_text(k) << " (" << k.help << ")";
      throw Error(o.str());
    }
  };
  if (auto* d = std::get_if<double*>(&k.target)) {
    double v;
    if (auto f = node.value_exact<double>()) v = *f;
    else if (auto i = node.value_exact<std::int64_t>()) v = double(*i);
    else throw Error(pre + "expected " + range_text(k) + ", " + got(node));
    check_range(v);
    **d = v;
  } else if (auto* b = std::get_if<bool*>(&k.target)) {
    auto bv = node.value_exact<bool>();
    if (!bv) throw Error(pre + "expected " + range_text(k) + ", " + got(node));
    **b = *bv;
  } else if (auto* i = std::get_if<std::int64_t*>(&k.target)) {
    auto iv = node.value_exact<std::int64_t>();
    // an integral number written with a point (cells = 6.0) is that integer
    if (auto f = node.value_exact<double>(); !iv && f && std::isfinite(*f) && *f == std::floor(*f) && std::fabs(*f) < 9.0e15)
      iv = std::int64_t(*f);
    if (!iv) throw Error(pre + "expected " + range_text(k) + ", " + got(node));
    check_range(double(*iv));
    **i = *iv;
  } else {
    auto sv = node.value_exact<std::string>();
    if (!sv) throw Error(pre + "expected " + range_text(k) + ", " + got(node));
    if (!k.choices.empty()) {
      bool ok = false;
      for (const auto& c : k.choices) ok = ok || c == *sv;
      if (!ok) throw Error(pre + "value \"" + *sv + "\" is not allowed; allowed: " + range_text(k));
    }
    *std::get<std::string*>(k.target) = *sv;
  }
}

void apply(Config& c, const std::string& key, const toml::node& node, const std::string& where) {
  auto keys = schema(c);
  for (const auto& k : keys)
    if (k.name == key) {
      assign(k, node, where);
      if (!c.was_given(key)) c.given.push_back(key);
      return;
    }
  // unknown: list the keys of the same section
  const std::string section = key.substr(0, key.find('.'));
  std::string known;
  for (const auto& k : keys)
    if (k.name.substr(0, k.name.find('.')) == section) known += (known.empty() ? "" : ", ") + k.name;
  if (known.empty())
    for (const auto& k : keys) {
      const std::string s = k.name.substr(0, k.name.find('.'));
      if (known.find(s) == std::string::npos) known += (known.empty() ? "" : ", ") + s;
    }
  throw Error(where + "unknown key \"" + key + "\"; known " +
              (known.find('.') == std::string::npos ? "sections: " : "keys: ") + known);
}

void walk(Config& c, const toml::table& t, const std::string& prefix, const std::string& where) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto* sub = v.as_table()) walk(c, *sub, key, where);
    else apply(c, key, v, where);
  }
}

// "KEY=VALUE" (spaces around either trimmed) as {KEY, VALUE}; no '=': {"", ""}
std::pair<std::string, std::string> override_parts(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return {};
  auto trim = [](std::string x) {
    const auto a = x.find_first_not_of(" \t"), b = x.find_last_not_of(" \t");
    return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
  };
  return {trim(kv.substr(0, eq)), trim(kv.substr(eq + 1))};
}

// A sweep list whose every entry becomes the key POINT_KEY of one point: each entry is checked
// against that key's range, so that a point is never started with a value its run refuses
std::vector<double> sweep_list(const Config& c, const std::string& list_key, const std::string& point_key, bool positive,
                               const std::string& note) {
  const std::string& text = list_key == "sweep.friction" ? c.sweep.friction : c.sweep.force;
  const std::vector<double> v = parse_number_list(text, list_key, positive, note);
  const std::vector<std::string> words = split_list(text);
  Config scratch;
  for (const Key& k : schema(scratch))
    if (k.name == point_key)
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!in_range(k, v[i]))
          throw Error(list_key + ": the entry '" + words[i] + "' is out of range: each entry is one point's " + point_key +
                      ", which allows " + range_text(k) + " (" + k.help + ")");
  return v;
}

}  // namespace

std::string override_key(const std::string& kv) { return override_parts(kv).first; }

std::vector<double> sweep_frictions(const Config& c) {
  return sweep_list(c, "sweep.friction", "contact.friction", false, "");
}

std::vector<double> sweep_forces(const Config& c) {
  return sweep_list(c, "sweep.force", "perturbation.force", true,
                    " (each entry is one point's perturbation.force, the F_app it is run at; a sweep's points need one above 0)");
}

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  return load(path, overrides, Config());
}

Config Config::load(const std::string& path, const std::vector<std::string>& overrides, Config base) {
  Config c = std::move(base);
  if (!path.empty()) {
    toml::table t;
    try {
      t = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
      std::ostringstream o;
      o << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
      throw Error(o.str());
    }
    walk(c, t, "", path + ": ");
  }
  // each key once in the overrides, as in a TOML file: a --set overrides the file, not another --set
  std::vector<std::pair<std::string, std::string>> seen;
  for (const auto& o : overrides) {
    const auto [key, value] = override_parts(o);
    if (key.empty()) continue;  // malformed: set() says so
    for (const auto& [k, v] : seen)
      if (k == key)
        throw Error("--set " + key + " is given twice (" + key + "=" + v + " and " + key + "=" + value +
                    "): give each key once (a --set overrides the configuration file's value, not another --set)");
    seen.emplace_back(key, value);
  }
  for (const auto& o : overrides) c.set(o);
  if (c.perturbation.kind == "point_force") c.resolve_point_force_halves(c.was_given("analysis.halves"));
  // the sweep's lists are checked whatever the command, so that a wrong one is an error at once
  sweep_frictions(c);
  sweep_forces(c);
  return c;
}

void Config::set(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set " + kv + ": expected KEY=VALUE, e.g. --set contact.friction=0.1");
  // "packing.cells = 10" is read as "packing.cells=10"
  const auto [key, value] = override_parts(kv);
  if (key.empty()) throw Error("--set " + kv + ": expected KEY=VALUE, e.g. --set contact.friction=0.1");
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    t = toml::table{{"v", value}};  // a bare word is a string
  }
  // a string key given a bare number (--set sweep.force=0.25) takes the text
  bool string_key = false;
  for (const auto& k : schema(*this))
    if (k.name == key) string_key = std::holds_alternative<std::string*>(k.target);
  if (string_key && !t.get("v")->is_string()) t = toml::table{{"v", value}};
  apply(*this, key, *t.get("v"), "--set ");
}

nlohmann::json Config::to_json() const {
  nlohmann::json j;
  auto keys = schema(const_cast<Config&>(*this));
  for (const auto& k : keys) {
    const auto dot = k.name.find('.');
    auto& sec = j[k.name.substr(0, dot)];
    const std::string leaf = k.name.substr(dot + 1);
    std::visit([&](auto* p) { sec[leaf] = *p; }, k.target);
  }
  return j;
}

void Config::set_from_json(const nlohmann::json& echo, const std::string& where) {
  if (!echo.is_object()) throw Error(where + ": expected an object of configuration sections");
  for (const auto& [sec, keys] : echo.items()) {
    if (!keys.is_object()) throw Error(where + ": section " + sec + " is not an object");
    for (const auto& [leaf, v] : keys.items()) {
      const std::string key = sec + "." + leaf;
      if (v.is_boolean()) apply(*this, key, toml::value<bool>(v.get<bool>()), where + ": ");
      else if (v.is_number_integer()) apply(*this, key, toml::value<std::int64_t>(v.get<std::int64_t>()), where + ": ");
      else if (v.is_number()) apply(*this, key, toml::value<double>(v.get<double>()), where + ": ");
      else if (v.is_string()) apply(*this, key, toml::value<std::string>(v.get<std::string>()), where + ": ");
      else throw Error(where + ": " + key + " is neither a number nor a string");
    }
  }
}

namespace {

// Whether KEY is among SELECTED, each entry a section ("analysis": every analysis.* key) or one key
// ("integration.threads").
bool selected(const std::vector<std::string>& selected, const std::string& key) {
  const std::string sec = key.substr(0, key.find('.'));
  return std::find(selected.begin(), selected.end(), sec) != selected.end() ||
         std::find(selected.begin(), selected.end(), key) != selected.end();
}

}  // namespace

void Config::only(const std::vector<std::string>& sections, const std::string& command, const std::string& hint) const {
  for (const std::string& k : given) {
    if (selected(sections, k)) continue;
    std::string list;
    for (const auto& s : sections) list += (list.empty() ? "" : ", ") + (s.find('.') == std::string::npos ? s + ".*" : s);
    throw Error(k + " does not apply to greenpack " + command + " (it takes " + list + " keys)" + (hint.empty() ? "" : "; " + hint));
  }
}

nlohmann::json Config::result_keys_of(nlohmann::json j) {
  // a section or key an older echo lacks is simply not there to leave out
  auto drop = [&](const char* sec, const char* key) {
    if (j.contains(sec) && j[sec].is_object()) j[sec].erase(key);
  };
  j.erase("sweep");
  j.erase("simulate");
  drop("integration", "threads");
  drop("packing", "symmetry");  // the wedge equals the full box to round-off: the same point
  // how a result is computed, not what it is -- except the engine, named when it is not the native one
  // (so the hashes of native runs are those they always were)
  const bool native = !(j.contains("engine") && j["engine"].is_object() && j["engine"].contains("name")) ||
                      j["engine"]["name"] == "native";
  if (native) j.erase("engine");
  else j["engine"] = {{"name", j["engine"]["name"]}};
  // the law and the perturbation named only when they are not the ones every earlier point had,
  // likewise (contact.law and perturbation.kind came later)
  auto drop_default = [&](const char* sec, const char* key, const char* value) {
    if (j.contains(sec) && j[sec].is_object() && j[sec].value(key, std::string(value)) == value) j[sec].erase(key);
  };
  drop_default("contact", "law", "hooke");
  drop_default("perturbation", "kind", "swelling");
  // which files a run keeps, not what they hold: the same point
  j.erase("output");
  // the calibration's starting iterate: the calibrated s and F_app it leads to agree with those
  // from perturbation.swelling within perturbation.force_tolerance, not bit for bit -- the same
  // point within the calibration's own tolerance (it is ignored when perturbation.force = 0)
  drop("perturbation", "swelling_guess");
  return j;
}

nlohmann::json Config::result_keys() const { return result_keys_of(to_json()); }

std::string Config::result_hash() const { return hash_hex(result_keys().dump()); }

// A point force's response is odd in z about c0 (Kelvin's, to linear order): folding the two
// halves would average it away and analyse only the nonlinear remainder. It is analysed in the
// half the force points into (+z, where F_app is measured), or in the other one if asked.
void Config::resolve_point_force_halves(bool halves_given) {
  if (analysis.halves != "fold") return;
  if (halves_given)
    throw Error("analysis.halves = fold with perturbation.kind = point_force: a point force's response is odd in z, so "
                "folding the +z and -z halves cancels it; allowed: upper (the +z half the force points into, the "
                "default for a point force) or lower");
  analysis.halves = "upper";
}

bool Config::was_given(const std::string& key) const {
  for (const auto& g : given)
    if (g == key) return true;
  return false;
}

std::string Config::describe_keys() { return describe_keys({}); }

std::string Config::describe_keys(const std::vector<std::string>& sections) {
  Config c;
  std::ostringstream o;
  for (const auto& k : schema(c)) {
    if (!sections.empty() && !selected(sections, k.name)) continue;
    o << "  " << k.name << " = ";
    std::visit([&](auto* p) {
      if constexpr (std::is_same_v<std::decay_t<decltype(*p)>, std::string>) o << '"' << *p << '"';
      else if constexpr (std::is_same_v<std::decay_t<decltype(*p)>, bool>) o << (*p ? "true" : "false");
      else o << *p;
    }, k.target);
    o << "    # " << k.help << "; " << range_text(k) << "\n";
  }
  return o.str();
}

std::string Config::to_toml() const {
  std::ostringstream o;
  std::string section;
  for (const auto& k : schema(const_cast<Config&>(*this))) {
    const std::string sec = k.name.substr(0, k.name.find('.'));
    if (sec != section) o << (section.empty() ? "" : "\n") << "[" << sec << "]\n", section = sec;
    o << k.name.substr(k.name.find('.') + 1) << " = ";
    std::visit([&](auto* p) {
      using T = std::decay_t<decltype(*p)>;
      if constexpr (std::is_same_v<T, std::string>) {
        o << '"';  // a TOML basic string: backslash, quote and control characters escaped
        for (unsigned char ch : *p) {
          if (ch == '"' || ch == '\\') o << '\\' << ch;
          else if (ch < 0x20 || ch == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", ch);
            o << b;
          } else o << ch;
        }
        o << '"';
      } else if constexpr (std::is_same_v<T, bool>) {
        o << (*p ? "true" : "false");
      } else if constexpr (std::is_same_v<T, double>) {
        std::string t = shortest_decimal(*p);
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stays a float in TOML
        o << t;
      } else {
        o << *p;
      }
    }, k.target);
    o << "\n";
  }
  return o.str();
}

}  // namespace greenpack
