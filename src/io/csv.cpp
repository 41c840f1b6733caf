#include "io/csv.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"

namespace greenpack {

void write_csv(const std::string& path, const std::string& comment, const std::vector<CsvColumn>& columns) {
  if (columns.empty()) throw Error("csv " + path + ": no columns");
  const std::size_t rows = columns[0].values->size();
  for (const auto& c : columns)
    if (c.values->size() != rows) throw Error("csv " + path + ": column " + c.name + " has the wrong length");
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) throw Error("cannot write " + tmp);
  std::fprintf(f, "# %s\n", comment.c_str());
  for (std::size_t k = 0; k < columns.size(); ++k) std::fprintf(f, "%s%s", k ? "," : "", columns[k].name.c_str());
  std::fputc('\n', f);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const double v = (*columns[k].values)[r];
      if (std::isnan(v)) std::fprintf(f, "%snan", k ? "," : "");
      else std::fprintf(f, "%s%.17g", k ? "," : "", v);
    }
    std::fputc('\n', f);
  }
  if (std::fclose(f) != 0) throw Error("write failed: " + tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

}  // namespace greenpack
