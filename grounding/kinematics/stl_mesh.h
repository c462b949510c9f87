// Triangle meshes from STL files (binary or ASCII), for URDF collision meshes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace pileplan::grounding {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Reads `path`; vertices are merged where they coincide exactly. Throws pileplan::Error naming
// the file (and the line, for ASCII) when it is not a readable STL file or has no triangle.
TriangleMesh read_stl_file(const std::string& path);

}  // namespace pileplan::grounding
