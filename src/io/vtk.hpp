#pragma once
// VTK XML UnstructuredGrid (.vtu) of particles for ParaView: one vertex cell
// per particle, point arrays given by the caller; appended raw binary data
// (little endian, UInt64 headers). Written to PATH.tmp and renamed.
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace greenpack {

struct VtuArray {
  std::string name;
  int components;                  // 1 or 3
  std::vector<double> values;      // components x N, interleaved
};

void write_vtu(const std::string& path, const std::vector<Vec3>& points, const std::vector<VtuArray>& arrays);

}  // namespace greenpack
