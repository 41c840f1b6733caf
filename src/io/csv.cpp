#include "io/csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/decimal.hpp"
#include "core/error.hpp"
#include "io/input_file.hpp"
#include "io/atomic_file.hpp"
#include "io/json_file.hpp"

namespace greenpack {

std::string csv_metadata_path(const std::string& csv_path) {
  return (std::filesystem::path(csv_path).parent_path() / "csv-metadata.json").string();
}

namespace {

// What a table is and its units, in the directory's CSVW metadata (W3C "CSV on the Web": a table
// group, one entry per table, the entry of this table replaced), so that the table itself is a
// plain header and rows that every CSV reader takes as it is.
void write_csv_metadata(const std::string& path, const std::string& comment, const std::vector<CsvColumn>& columns) {
  const std::string meta = csv_metadata_path(path);
  const std::string url = std::filesystem::path(path).filename().string();
  nlohmann::json group;
  if (std::ifstream in(meta); in) {
    try {
      in >> group;
    } catch (const std::exception&) {
      group = nullptr;  // not ours, or torn: written anew
    }
  }
  // the entries kept: tables (objects with a string url) other than this one; anything else in
  // the file (not a table group, a malformed entry) is not greenpack's and is written anew
  nlohmann::json tables = nlohmann::json::array();
  if (group.is_object() && group.contains("tables") && group["tables"].is_array())
    for (const auto& t : group["tables"])
      if (t.is_object() && t.contains("url") && t["url"].is_string() && t["url"].get<std::string>() != url) tables.push_back(t);
  nlohmann::json cols = nlohmann::json::array();
  for (const auto& c : columns) cols.push_back({{"name", c.name}, {"titles", c.name}, {"datatype", "double"}});
  tables.push_back({{"url", url}, {"dc:description", comment}, {"null", "nan"}, {"tableSchema", {{"columns", cols}}}});
  std::sort(tables.begin(), tables.end(),
            [](const nlohmann::json& a, const nlohmann::json& b) { return a["url"].get<std::string>() < b["url"].get<std::string>(); });
  write_json_file(meta, {{"@context", "http://www.w3.org/ns/csvw"},
                         {"dc:description", "the CSV tables of this directory (greenpack)"},
                         {"tables", tables}});
}

}  // namespace

void write_csv(const std::string& path, const std::string& comment, const std::vector<CsvColumn>& columns) {
  if (columns.empty()) throw Error("csv " + path + ": no columns");
  const std::size_t rows = columns[0].values->size();
  for (const auto& c : columns)
    if (c.values->size() != rows) throw Error("csv " + path + ": column " + c.name + " has the wrong length");
  write_file_atomically(path, [&](std::ostream& out) {
    for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k].name;
    out << "\n";
    char cell[40];
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const double v = (*columns[k].values)[r];
        if (std::isnan(v)) std::snprintf(cell, sizeof cell, "%snan", k ? "," : "");
        else std::snprintf(cell, sizeof cell, "%s%s", k ? "," : "", shortest_decimal(v).c_str());  // reads back exactly
        out << cell;
      }
      out << "\n";
    }
  });
  write_csv_metadata(path, comment, columns);  // after the table: it describes a table that exists
}

const std::vector<double>& CsvTable::operator[](const std::string& name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns[k];
  throw Error("csv table has no column '" + name + "'");
}

CsvTable read_csv(const std::string& path) {
  check_input_file(path, "the table");
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path);
  CsvTable t;
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) t.names.push_back(c);
  }
  t.columns.resize(t.names.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::size_t k = 0, pos = 0;
    while (k < t.names.size()) {
      const std::size_t end = line.find(',', pos);
      const std::string cell = line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      t.columns[k++].push_back(cell == "nan" ? std::nan("") : std::strtod(cell.c_str(), nullptr));
      if (end == std::string::npos) break;
      pos = end + 1;
    }
    if (k != t.names.size()) throw Error(path + ": a row has " + std::to_string(k) + " of " + std::to_string(t.names.size()) + " columns");
  }
  return t;
}

}  // namespace greenpack
