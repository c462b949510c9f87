#include "shape_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <utility>

namespace pileplan::grounding {

namespace {

// A facet seam turns by 360/segments degrees; a real edge by far more.
constexpr double kCreaseCos = 0.82;  // about 35 degrees

void add_face(ShapeMesh& m, std::vector<int> vertices) {
  MeshFace f;
  f.centroid = Eigen::Vector3d::Zero();
  for (int v : vertices) f.centroid += m.vertices[v];
  f.centroid /= static_cast<double>(vertices.size());
  // Newell's method: robust for the slightly non-planar quads of a tilted sphere band.
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d& p = m.vertices[vertices[i]];
    const Eigen::Vector3d& q = m.vertices[vertices[(i + 1) % vertices.size()]];
    n += (p - q).cross(p + q);
  }
  f.normal = n.normalized();
  f.vertices = std::move(vertices);
  m.faces.push_back(std::move(f));
}

// Pairs the faces along each shared edge; the mesh is closed, so every edge has two.
void build_edges(ShapeMesh& m) {
  std::map<std::pair<int, int>, int> open;  // directed edge (a, b) -> face
  for (int fi = 0; fi < static_cast<int>(m.faces.size()); ++fi) {
    const std::vector<int>& vs = m.faces[fi].vertices;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const int a = vs[i], b = vs[(i + 1) % vs.size()];
      auto it = open.find({b, a});
      if (it != open.end()) {
        MeshEdge e;
        e.a = b;
        e.b = a;
        e.left = it->second;
        e.right = fi;
        e.crease = m.faces[e.left].normal.dot(m.faces[e.right].normal) < kCreaseCos;
        m.edges.push_back(e);
        open.erase(it);
      } else {
        open[{a, b}] = fi;
      }
    }
  }
}

ShapeMesh local_mesh(const Object& o, int n) {
  ShapeMesh m;
  switch (o.shape) {
    case ShapeType::kBox: {
      const Eigen::Vector3d h = o.extents / 2;
      for (int i = 0; i < 8; ++i)
        m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                (i & 4) ? h.z() : -h.z());
      add_face(m, {0, 2, 3, 1});  // -z
      add_face(m, {4, 5, 7, 6});  // +z
      add_face(m, {0, 1, 5, 4});  // -y
      add_face(m, {2, 6, 7, 3});  // +y
      add_face(m, {0, 4, 6, 2});  // -x
      add_face(m, {1, 3, 7, 5});  // +x
      break;
    }
    case ShapeType::kCylinder: {
      const double hz = o.height / 2;
      for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        m.vertices.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), -hz);
        m.vertices.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), hz);
      }
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        add_face(m, {2 * i, 2 * j, 2 * j + 1, 2 * i + 1});
      }
      std::vector<int> bottom, top;
      for (int i = 0; i < n; ++i) {
        bottom.push_back(2 * (n - 1 - i));
        top.push_back(2 * i + 1);
      }
      add_face(m, bottom);
      add_face(m, top);
      break;
    }
    case ShapeType::kSphere: {
      const int rings = std::max(4, n / 2);  // latitude bands
      m.vertices.emplace_back(0, 0, -o.radius);
      for (int r = 1; r < rings; ++r) {
        const double lat = -std::numbers::pi / 2 + std::numbers::pi * r / rings;
        for (int i = 0; i < n; ++i) {
          const double a = 2 * std::numbers::pi * i / n;
          m.vertices.emplace_back(o.radius * std::cos(lat) * std::cos(a),
                                  o.radius * std::cos(lat) * std::sin(a), o.radius * std::sin(lat));
        }
      }
      m.vertices.emplace_back(0, 0, o.radius);
      const int south = 0, north = static_cast<int>(m.vertices.size()) - 1;
      auto at = [n](int ring, int i) { return 1 + (ring - 1) * n + (i % n); };
      for (int i = 0; i < n; ++i) add_face(m, {south, at(1, i + 1), at(1, i)});
      for (int r = 1; r + 1 < rings; ++r)
        for (int i = 0; i < n; ++i)
          add_face(m, {at(r, i), at(r, i + 1), at(r + 1, i + 1), at(r + 1, i)});
      for (int i = 0; i < n; ++i) add_face(m, {at(rings - 1, i), at(rings - 1, i + 1), north});
      break;
    }
  }
  return m;
}

}  // namespace

ShapeMesh shape_mesh(const Object& object, int segments) {
  ShapeMesh m = local_mesh(object, std::max(8, segments));
  const Eigen::Isometry3d pose = object.pose();
  for (Eigen::Vector3d& v : m.vertices) v = pose * v;
  for (MeshFace& f : m.faces) {
    f.normal = (pose.linear() * f.normal).normalized();
    f.centroid = pose * f.centroid;
  }
  build_edges(m);
  return m;
}

std::optional<double> ray_entry(const ShapeMesh& mesh, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& direction) {
  double t_in = 0, t_out = std::numeric_limits<double>::infinity();
  for (const MeshFace& f : mesh.faces) {
    // Inside the face's half-space: n·(p - c) <= 0.
    const double dist = f.normal.dot(origin - f.centroid);
    const double rate = f.normal.dot(direction);
    if (std::abs(rate) < 1e-15) {
      if (dist > 0) return std::nullopt;
      continue;
    }
    const double t = -dist / rate;
    if (rate < 0)
      t_in = std::max(t_in, t);
    else
      t_out = std::min(t_out, t);
    if (t_in > t_out) return std::nullopt;
  }
  return t_in;
}

bool contains(const Object& o, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p = o.pose().inverse() * point;
  switch (o.shape) {
    case ShapeType::kBox:
      return (p.cwiseAbs().array() < (o.extents / 2).array()).all();
    case ShapeType::kCylinder:
      return std::abs(p.z()) < o.height / 2 && p.head<2>().norm() < o.radius;
    case ShapeType::kSphere:
      return p.norm() < o.radius;
  }
  return false;
}

}  // namespace pileplan::grounding
