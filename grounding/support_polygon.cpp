#include "pileplan/grounding/support_polygon.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/intersections.h>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pileplan::grounding {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;
using Polygon = CGAL::Polygon_2<K>;

Polygon hull_of(const std::vector<Point>& points) {
  std::vector<Point> hull;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  return Polygon(hull.begin(), hull.end());  // counter-clockwise
}

Polygon to_cgal(const GroundPolygon& p) {
  Polygon out;
  for (const auto& v : p) out.push_back(Point(v.x(), v.y()));
  return out;
}

GroundPolygon from_cgal(const Polygon& p) {
  GroundPolygon out;
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    out.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  return out;
}

// Adds the vertices of the convex polygon P ∩ Q to `out`: the vertices of each inside the other
// and the crossings of their edges. Their convex hull is the intersection.
void add_intersection_points(const Polygon& p, const Polygon& q, std::vector<Point>& out) {
  if (p.size() < 3 || q.size() < 3) return;
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    if (q.bounded_side(*it) != CGAL::ON_UNBOUNDED_SIDE) out.push_back(*it);
  for (auto it = q.vertices_begin(); it != q.vertices_end(); ++it)
    if (p.bounded_side(*it) != CGAL::ON_UNBOUNDED_SIDE) out.push_back(*it);
  for (auto e = p.edges_begin(); e != p.edges_end(); ++e) {
    for (auto f = q.edges_begin(); f != q.edges_end(); ++f) {
      const auto x = CGAL::intersection(*e, *f);
      if (!x) continue;
      if (const Point* pt = boost::get<Point>(&*x)) {
        out.push_back(*pt);
      } else if (const Segment* s = boost::get<Segment>(&*x)) {
        out.push_back(s->source());
        out.push_back(s->target());
      }
    }
  }
}

void add_circle(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                double r, int sides, std::vector<Point>& out) {
  for (int k = 0; k < sides; ++k) {
    const double t = 2 * std::numbers::pi * k / sides;
    const Eigen::Vector3d x = centre + r * (std::cos(t) * u + std::sin(t) * v);
    out.emplace_back(x.x(), x.y());
  }
}

}  // namespace

GroundPolygon ground_projection(const Object& o, int sides) {
  std::vector<Point> pts;
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  switch (o.shape) {
    case ShapeType::kBox:
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner(((i & 1) ? 0.5 : -0.5) * o.extents.x(),
                                     ((i & 2) ? 0.5 : -0.5) * o.extents.y(),
                                     ((i & 4) ? 0.5 : -0.5) * o.extents.z());
        const Eigen::Vector3d w = o.position + R * corner;
        pts.emplace_back(w.x(), w.y());
      }
      break;
    case ShapeType::kCylinder: {
      const Eigen::Vector3d axis = R.col(2);
      for (double s : {-0.5, 0.5})
        add_circle(o.position + s * o.height * axis, R.col(0), R.col(1), o.radius, sides, pts);
      break;
    }
    case ShapeType::kSphere:
      add_circle(o.position, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), o.radius, sides,
                 pts);
      break;
  }
  return from_cgal(hull_of(pts));
}

double polygon_area(const GroundPolygon& polygon) {
  if (polygon.size() < 3) return 0;
  return std::abs(CGAL::to_double(to_cgal(polygon).area()));
}

GroundPolygon support_polygon(const Object& object, const std::vector<const Object*>& supporters,
                              int sides) {
  const Polygon pa = to_cgal(ground_projection(object, sides));
  std::vector<Point> pts;
  for (const Object* c : supporters)
    add_intersection_points(pa, to_cgal(ground_projection(*c, sides)), pts);
  if (pts.size() < 3) return {};
  return from_cgal(hull_of(pts));
}

double support_area_ratio(const Object& object, const std::vector<const Object*>& supporters,
                          int sides) {
  const double area_a = polygon_area(ground_projection(object, sides));
  if (!(area_a > 0)) return 0;
  return std::clamp(polygon_area(support_polygon(object, supporters, sides)) / area_a, 0.0, 1.0);
}

}  // namespace pileplan::grounding
