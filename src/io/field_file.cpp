#include "greenpack_version.hpp"
#include "io/field_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace greenpack {

namespace {

// Component values in the chosen precision, x fastest over the whole grid (an octant's
// unfolded row by row as it is written), NC components interleaved per node. Bounded buffers.
void write_nodes(std::ostream& out, const std::vector<FieldView>& comps, FieldPrecision precision) {
  const int n = comps[0].grid().n;
  const std::size_t nc = comps.size();
  std::vector<std::vector<double>> rows(nc, std::vector<double>(static_cast<std::size_t>(n)));
  std::vector<double> d(nc * std::size_t(n));
  std::vector<float> f(nc * std::size_t(n));
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      for (std::size_t q = 0; q < nc; ++q) {
        const double* r = comps[q].row(y, z, rows[q].data());
        for (int x = 0; x < n; ++x) d[std::size_t(x) * nc + q] = r[x];
      }
      if (precision == FieldPrecision::float64) {
        out.write(reinterpret_cast<const char*>(d.data()), std::streamsize(d.size() * sizeof(double)));
      } else {
        for (std::size_t k = 0; k < d.size(); ++k) f[k] = float(d[k]);
        out.write(reinterpret_cast<const char*>(f.data()), std::streamsize(f.size() * sizeof(float)));
      }
    }
}

std::size_t value_size(FieldPrecision p) { return p == FieldPrecision::float32 ? 4 : 8; }

}  // namespace

FieldPrecision parse_precision(const std::string& s, const std::string& key) {
  if (s == "float32") return FieldPrecision::float32;
  if (s == "float64") return FieldPrecision::float64;
  throw Error(key + ": '" + s + "' is not a precision (allowed: float32, float64)");
}

namespace {

// A VTK XML string array (ascii: the character codes, each string ended by 0).
std::string vtk_string_array(const std::string& name, const std::string& value) {
  std::string o = "<DataArray type=\"String\" Name=\"" + name + "\" NumberOfTuples=\"1\" format=\"ascii\">";
  for (unsigned char c : value) o += std::to_string(int(c)) + " ";
  return o + "0</DataArray>\n";
}

// The conventions every field file states about itself.
const char* field_units = "stress in k/d (k: contact stiffness kn, d: particle diameter); lengths in d";
const char* field_sign = "compression positive";
const char* field_kernel = "Gaussian phi(R) = exp(-|R|^2/w^2)/(pi^(3/2) w^3), w = cg_width (w/sqrt(2) is its standard deviation: MercuryCG's Gaussian of width w/sqrt(2))";

std::string field_description(const std::string& d) { return d.empty() ? "coarse-grained stress sigma" : d; }
// the program that wrote the file: version and commit
std::string field_writer() { return std::string("greenpack ") + version + " (commit " + build_commit() + ")"; }

}  // namespace

void write_field_vti(const std::string& path, const StressField& f, FieldPrecision precision, const std::string& description,
                     const std::vector<StressComponent>& only) {
  const std::vector<StressComponent>& components = only.empty() ? f.components : only;
  const int n = f.grid.n;
  const std::uint64_t bytes = f.grid.points() * value_size(precision);
  char spacing[96];
  std::snprintf(spacing, sizeof spacing, "%.17g %.17g %.17g", f.grid.spacing(), f.grid.spacing(), f.grid.spacing());
  const std::string extent = "0 " + std::to_string(n - 1) + " 0 " + std::to_string(n - 1) + " 0 " + std::to_string(n - 1);
  const char* type = precision == FieldPrecision::float32 ? "Float32" : "Float64";
  // all six components: one symmetric-tensor array in VTK's order (what ParaView's tensor filters take)
  const bool tensor = components.size() == 6;
  std::string order;
  for (StressComponent c : tensor ? std::vector<StressComponent>{StressComponent::xx, StressComponent::yy, StressComponent::zz,
                                                                 StressComponent::xy, StressComponent::yz, StressComponent::xz}
                                  : components)
    order += (order.empty() ? "" : " ") + component_name(c);
  std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  head += "<ImageData WholeExtent=\"" + extent + "\" Origin=\"0 0 0\" Spacing=\"" + spacing + "\">\n<FieldData>\n";
  char w[64];
  std::snprintf(w, sizeof w, "%.17g", f.width);
  head += std::string("<DataArray type=\"Float64\" Name=\"cg_width\" NumberOfTuples=\"1\" format=\"ascii\">") + w + "</DataArray>\n";
  head += vtk_string_array("field", field_description(description)) + vtk_string_array("units", field_units) +
          vtk_string_array("sign_convention", field_sign) + vtk_string_array("kernel", field_kernel) +
          vtk_string_array("component_order", order) + vtk_string_array("written_by", field_writer()) + "</FieldData>\n";
  head += "<Piece Extent=\"" + extent + "\">\n";
  std::uint64_t offset = 0;
  if (tensor) {
    head += std::string("<PointData Tensors=\"sigma\">\n<DataArray type=\"") + type +
            "\" Name=\"sigma\" NumberOfComponents=\"6\" ComponentName0=\"XX\" ComponentName1=\"YY\" ComponentName2=\"ZZ\" "
            "ComponentName3=\"XY\" ComponentName4=\"YZ\" ComponentName5=\"XZ\" format=\"appended\" offset=\"0\"/>\n";
  } else {
    head += "<PointData Scalars=\"sigma_" + component_name(components[0]) + "\">\n";
    for (StressComponent c : components) {
      head += std::string("<DataArray type=\"") + type + "\" Name=\"sigma_" + component_name(c) +
              "\" format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
      offset += 8 + bytes;
    }
  }
  head += "</PointData>\n<CellData>\n</CellData>\n</Piece>\n</ImageData>\n<AppendedData encoding=\"raw\">\n_";
  write_file_atomically(path, [&](std::ostream& out) {
    out << head;
    if (tensor) {
      const std::uint64_t all = 6 * bytes;
      out.write(reinterpret_cast<const char*>(&all), 8);
      write_nodes(out, {f.view(StressComponent::xx), f.view(StressComponent::yy), f.view(StressComponent::zz),
                        f.view(StressComponent::xy), f.view(StressComponent::yz), f.view(StressComponent::xz)},
                  precision);
    } else {
      for (StressComponent c : components) {
        out.write(reinterpret_cast<const char*>(&bytes), 8);
        write_nodes(out, {f.view(c)}, precision);
      }
    }
    out << "\n</AppendedData>\n</VTKFile>\n";
  });
}

nlohmann::json field_file_metadata(const StressField& f, FieldPrecision precision, const std::string& description,
                                   const std::vector<StressComponent>& only) {
  const std::vector<StressComponent>& components = only.empty() ? f.components : only;
  nlohmann::json comps = nlohmann::json::array();
  for (StressComponent c : components) comps.push_back(component_name(c));
  const int n = f.grid.n;
  return {{"field", field_description(description)},
          {"shape", {n, n, n, components.size()}},
          {"components", comps},
          {"dtype", precision == FieldPrecision::float32 ? "<f4" : "<f8"},
          {"layout", "a[ix, iy, iz, c] is component c at the node (ix, iy, iz) * spacing + origin (numpy reads the order from the file)"},
          {"spacing", f.grid.spacing()},
          {"origin", {0.0, 0.0, 0.0}},
          {"box_length", f.grid.length},
          {"periodic", true},
          {"cg_width", f.width},
          {"kernel", field_kernel},
          {"units", field_units},
          {"sign_convention", field_sign},
          {"written_by", field_writer()}};
}

void write_field_npy(const std::string& path, const StressField& f, FieldPrecision precision, const std::vector<StressComponent>& only) {
  const std::vector<StressComponent>& components = only.empty() ? f.components : only;
  const std::string n = std::to_string(f.grid.n);
  std::string dict = std::string("{'descr': '") + (precision == FieldPrecision::float32 ? "<f4" : "<f8") +
                     "', 'fortran_order': True, 'shape': (" + n + ", " + n + ", " + n + ", " +
                     std::to_string(components.size()) + "), }";
  // magic (6) + version (2) + header length (2) + dict, padded with spaces and
  // ended by a newline to a multiple of 64 bytes
  std::size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  const std::uint16_t hlen = std::uint16_t(dict.size());
  write_file_atomically(path, [&](std::ostream& out) {
    out.write("\x93NUMPY\x01\x00", 8);
    out.write(reinterpret_cast<const char*>(&hlen), 2);
    out << dict;
    for (StressComponent c : components) write_nodes(out, {f.view(c)}, precision);
  });
}

}  // namespace greenpack
