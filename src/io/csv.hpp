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

}  // namespace greenpack
