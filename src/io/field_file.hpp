#pragma once
// A stress field on disk, for ParaView and numpy. Both files are written to
// PATH.tmp and renamed.
//  .vti: VTK XML ImageData, one point array per component named sigma_<ab>
//        (e.g. sigma_zz), appended raw little-endian data, UInt64 headers;
//        extent 0..n-1 per axis, origin 0, spacing L/n (the periodic grid
//        without its repeated face).
//  .npy: numpy format 1.0, shape (n, n, n, components) in Fortran order, so
//        a[ix, iy, iz, c] is component c at node (ix, iy, iz) and the file
//        body is the components one after another, each x fastest.
#include <string>

#include "cg/field.hpp"

namespace greenpack {

enum class FieldPrecision { float32, float64 };

FieldPrecision parse_precision(const std::string& s, const std::string& key = "cg.precision");

void write_field_vti(const std::string& path, const StressField& f, FieldPrecision precision);
void write_field_npy(const std::string& path, const StressField& f, FieldPrecision precision);

// Reads a .npy written by write_field_npy back (float32 or float64): the
// values as doubles in file order, and the shape.
std::vector<double> read_field_npy(const std::string& path, std::vector<std::size_t>* shape = nullptr);

}  // namespace greenpack
