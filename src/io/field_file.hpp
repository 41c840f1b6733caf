#pragma once
// A stress field on disk, for ParaView and numpy. Both files are written to
// PATH.tmp and renamed.
//  .vti: VTK XML ImageData; all six components as one symmetric-tensor
//        point array "sigma" (components XX YY ZZ XY YZ XZ, named in the
//        file), fewer as one scalar array each named sigma_<ab> (e.g.
//        sigma_zz); FieldData states the field, units, sign convention,
//        kernel, CG width and component order; appended raw little-endian
//        data, UInt64 headers; extent 0..n-1 per axis, origin 0, spacing L/n
//        (the periodic grid without its repeated face).
//  .npy: numpy format 1.0, shape (n, n, n, components) in Fortran order, so
//        a[ix, iy, iz, c] is component c at node (ix, iy, iz) and the file
//        body is the components one after another, each x fastest. Its
//        grid and conventions are in field_file_metadata(), which the
//        pipeline writes beside it as NAME.npy.json.
#include <string>

#include <nlohmann/json.hpp>

#include "cg/field.hpp"

namespace greenpack {

enum class FieldPrecision { float32, float64 };

FieldPrecision parse_precision(const std::string& s, const std::string& key = "cg.precision");

// `description` says what the field is (e.g. "sigma_f - sigma_i (response)"); ONLY, when given,
// the components of F to write, in that order (all of F's when empty).
void write_field_vti(const std::string& path, const StressField& f, FieldPrecision precision, const std::string& description = "",
                     const std::vector<StressComponent>& only = {});
// What numpy needs beside the .npy to place it: shape, components, spacing,
// origin, box, width, units, sign convention.
nlohmann::json field_file_metadata(const StressField& f, FieldPrecision precision, const std::string& description = "",
                                   const std::vector<StressComponent>& only = {});
void write_field_npy(const std::string& path, const StressField& f, FieldPrecision precision,
                     const std::vector<StressComponent>& only = {});

// Reads a .npy (format 1.0 to 3.0, dtype <f4 or <f8, C or Fortran order):
// the values as doubles with the FIRST index fastest whatever the file's
// order (the layout write_field_npy writes, so a[ix, iy, iz, c] is at
// ix + n (iy + n (iz + n c))), and the shape. Anything else (another dtype, a
// malformed header, a size that does not match the shape) is an Error naming
// the file.
std::vector<double> read_field_npy(const std::string& path, std::vector<std::size_t>* shape = nullptr);

// The same, and the shape must be `expected` (else an Error naming the file,
// both shapes and `why`, e.g. where the expected grid comes from).
std::vector<double> read_field_npy(const std::string& path, const std::vector<std::size_t>& expected, const std::string& why = "");

}  // namespace greenpack
