#pragma once
// CSV tables for profiles, maps and scans: a '#' comment line (what the table
// is and its units), a header of column names, then one row per entry with
// full double precision. Written to PATH.tmp and renamed.
#include <string>
#include <vector>

namespace greenpack {

struct CsvColumn {
  std::string name;
  const std::vector<double>* values;
};

void write_csv(const std::string& path, const std::string& comment, const std::vector<CsvColumn>& columns);

// A table written by write_csv: column names and values ("nan" read as NaN).
struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>& operator[](const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};
CsvTable read_csv(const std::string& path);

}  // namespace greenpack
