#pragma once
// CSV tables for profiles, maps and scans: a header of column names, then one
// row per entry, each number in the shortest form that reads back exactly
// ("nan" where there is none), so that numpy.genfromtxt(names=True), pandas and
// csv.DictReader read it as it is. What the table is and its units go into
// the directory's csv-metadata.json (W3C CSVW: a table group with each table's
// url, dc:description and tableSchema). Both written to a temporary name and renamed.
#include <string>
#include <vector>

namespace greenpack {

struct CsvColumn {
  std::string name;
  const std::vector<double>* values;
};

void write_csv(const std::string& path, const std::string& comment, const std::vector<CsvColumn>& columns);
// the metadata file of a table written by write_csv: csv-metadata.json in its directory
std::string csv_metadata_path(const std::string& csv_path);

// A table written by write_csv: column names and values ("nan" read as NaN); leading '#' lines
// (tables of earlier greenpack versions) are skipped.
struct CsvTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>& operator[](const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};
CsvTable read_csv(const std::string& path);

}  // namespace greenpack
