// STL: binary is an 80-byte header, a uint32 count and 50 bytes per triangle (normal, three
// vertices as float32, a uint16); ASCII is "solid ... facet ... vertex x y z ... endsolid".
// A binary file may also start with "solid", so the size decides: a binary file's size is
// exactly 84 + 50 n.
#include "stl_mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
  throw Error(SourceLocation{path, line, 0, {}}, message);
}

class VertexIndex {
 public:
  explicit VertexIndex(TriangleMesh& m) : mesh_(m) {}
  int operator()(const Eigen::Vector3d& v) {
    const auto key = std::array<double, 3>{v.x(), v.y(), v.z()};
    auto [it, added] = index_.emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (added) mesh_.vertices.push_back(v);
    return it->second;
  }

 private:
  TriangleMesh& mesh_;
  std::map<std::array<double, 3>, int> index_;  // ordered: same file, same vertex order
};

float read_float(const char* p) {
  float f;
  std::memcpy(&f, p, sizeof f);  // STL is little-endian, as every platform pileplan builds on
  return f;
}

}  // namespace

TriangleMesh read_stl_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open the STL mesh file");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TriangleMesh mesh;
  VertexIndex index(mesh);
  std::uint32_t count = 0;
  if (data.size() >= 84) std::memcpy(&count, data.data() + 80, sizeof count);
  if (data.size() >= 84 && data.size() == 84 + 50ull * count) {
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* p = data.data() + 84 + 50ull * t + 12;
      std::array<int, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d v(read_float(p + 12 * k), read_float(p + 12 * k + 4),
                                read_float(p + 12 * k + 8));
        if (!v.allFinite())
          fail(path, 0, "triangle " + std::to_string(t) + ": a vertex is not finite");
        tri[static_cast<std::size_t>(k)] = index(v);
      }
      mesh.triangles.push_back(tri);
    }
  } else if (data.rfind("solid", 0) == 0) {
    std::istringstream text(data);
    std::string line;
    int line_no = 0;
    std::array<int, 3> tri{};
    int corners = 0;
    while (std::getline(text, line)) {
      ++line_no;
      std::istringstream words(line);
      std::string word;
      if (!(words >> word)) continue;
      if (word == "vertex") {
        Eigen::Vector3d v;
        if (!(words >> v.x() >> v.y() >> v.z()) || !v.allFinite())
          fail(path, line_no, "a vertex needs three finite numbers");
        if (corners == 3) fail(path, line_no, "a facet has more than three vertices");
        tri[static_cast<std::size_t>(corners++)] = index(v);
      } else if (word == "endfacet") {
        if (corners != 3) fail(path, line_no, "a facet needs three vertices");
        mesh.triangles.push_back(tri);
        corners = 0;
      }
    }
  } else {
    fail(path, 0, "not an STL file (neither binary of size 84 + 50 n nor ASCII \"solid\")");
  }
  if (mesh.triangles.empty()) fail(path, 0, "the STL mesh has no triangle");
  return mesh;
}

}  // namespace pileplan::grounding
