#include "convex_solid.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pileplan::grounding {

namespace {

void add_plane(Solid& s, const Eigen::Vector3d& n, const Eigen::Vector3d& on) {
  s.normals.push_back(n);
  s.offsets.push_back(n.dot(on));
}

}  // namespace

Solid box_solid(const Object& o, double margin) {
  Solid s;
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  const Eigen::Vector3d h = 0.5 * o.extents + Eigen::Vector3d::Constant(margin);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                (i & 4) ? h.z() : -h.z());
    s.vertices.push_back(o.position + R * local);
  }
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) s.edges.emplace_back(i, i | bit);
  for (int k = 0; k < 3; ++k) {
    add_plane(s, R.col(k), o.position + R.col(k) * h[k]);
    add_plane(s, -R.col(k), o.position - R.col(k) * h[k]);
  }
  return s;
}

Solid prism_solid(const Object& o, double margin, int sides) {
  Solid s;
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  const double apothem = o.radius + margin;
  const double corner = apothem / std::cos(std::numbers::pi / sides);
  const double hz = 0.5 * o.height + margin;
  for (int cap = 0; cap < 2; ++cap)
    for (int k = 0; k < sides; ++k) {
      const double t = 2 * std::numbers::pi * (k + 0.5) / sides;
      s.vertices.push_back(o.position + R * Eigen::Vector3d(corner * std::cos(t),
                                                            corner * std::sin(t), cap ? hz : -hz));
    }
  for (int k = 0; k < sides; ++k) {
    const int next = (k + 1) % sides;
    s.edges.emplace_back(k, next);
    s.edges.emplace_back(sides + k, sides + next);
    s.edges.emplace_back(k, sides + k);
    const double t = 2 * std::numbers::pi * (k + 1) / sides;  // between corners k and k+1
    const Eigen::Vector3d n = R * Eigen::Vector3d(std::cos(t), std::sin(t), 0);
    add_plane(s, n, o.position + n * apothem);
  }
  add_plane(s, R.col(2), o.position + R.col(2) * hz);
  add_plane(s, -R.col(2), o.position - R.col(2) * hz);
  return s;
}

std::vector<Eigen::Vector3d> slab_vertices(const Solid& s, const Eigen::Vector3d& n, double level) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& v : s.vertices)
    if (n.dot(v) >= level) out.push_back(v);
  for (const auto& [i, j] : s.edges) {
    const Eigen::Vector3d p = s.vertices[static_cast<std::size_t>(i)];
    const Eigen::Vector3d q = s.vertices[static_cast<std::size_t>(j)];
    const double fp = n.dot(p) - level, fq = n.dot(q) - level;
    if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

double separation(const Solid& a, const Solid& b, const Eigen::Vector3d& n) {
  double hi_a = -1e300, lo_b = 1e300;
  for (const auto& v : a.vertices) hi_a = std::max(hi_a, n.dot(v));
  for (const auto& v : b.vertices) lo_b = std::min(lo_b, n.dot(v));
  return lo_b - hi_a;
}

Eigen::Vector3d separating_axis(const Solid& a, const Solid& b, double tie) {
  std::vector<Eigen::Vector3d> axes;
  auto add = [&](Eigen::Vector3d n) {
    if (n.norm() < 1e-9) return;
    n.normalize();
    for (const auto& m : axes)
      if (std::abs(m.dot(n)) > 1 - 1e-9) return;
    axes.push_back(n);
  };
  for (const auto& n : a.normals) add(n);
  for (const auto& n : b.normals) add(n);
  auto directions = [](const Solid& s) {
    std::vector<Eigen::Vector3d> d;
    for (const auto& [i, j] : s.edges) {
      Eigen::Vector3d e =
          (s.vertices[static_cast<std::size_t>(j)] - s.vertices[static_cast<std::size_t>(i)])
              .normalized();
      bool dup = false;
      for (const auto& k : d) dup = dup || std::abs(k.dot(e)) > 1 - 1e-9;
      if (!dup) d.push_back(e);
    }
    return d;
  };
  for (const auto& ea : directions(a))
    for (const auto& eb : directions(b)) add(ea.cross(eb));
  double best = -1e300;
  std::vector<std::pair<double, Eigen::Vector3d>> scored;
  for (const auto& n : axes) {
    const double s1 = separation(a, b, n), s2 = separation(a, b, -n);
    scored.push_back(s1 >= s2 ? std::make_pair(s1, n) : std::make_pair(s2, Eigen::Vector3d(-n)));
    best = std::max(best, scored.back().first);
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& [sep, n] : scored)
    if (sep >= best - tie) sum += n;
  return sum.norm() > 1e-9 ? sum.normalized() : Eigen::Vector3d(scored.front().second);
}

Solid convex_solid(const Object& o, double margin, int cylinder_sides) {
  return o.shape == ShapeType::kBox ? box_solid(o, margin) : prism_solid(o, margin, cylinder_sides);
}

}  // namespace pileplan::grounding
