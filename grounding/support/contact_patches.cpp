// Contact patches: where two touching shapes meet. The normal is the axis that separates the
// two solids best (boxes exactly, cylinders as prisms; ties averaged, so two board edges that
// meet get the bisector); the patch is the overlap, seen along that normal, of the parts of the
// two solids within a few millimetres of each other's side; round shapes reduce it to what they
// really touch with (a point for a sphere, a segment along a cylinder's side).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "../contacts.h"
#include "../separating_plane.h"
#include "convex_solid.h"
#include "pileplan/grounding/static_equilibrium.h"

namespace pileplan::grounding {

namespace {

using Point2 = Eigen::Vector2d;

double cross2(const Point2& o, const Point2& a, const Point2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain, counter-clockwise, collinear points dropped.
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const Point2& a, const Point2& b) { return (a - b).norm() < 1e-9; }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 1e-14) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 1e-14) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The intersection of two convex counter-clockwise polygons (Sutherland–Hodgman).
std::vector<Point2> clip(const std::vector<Point2>& subject, const std::vector<Point2>& window) {
  std::vector<Point2> out = subject;
  for (std::size_t e = 0; e < window.size() && !out.empty(); ++e) {
    const Point2 a = window[e], b = window[(e + 1) % window.size()];
    std::vector<Point2> next;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Point2 p = out[i], q = out[(i + 1) % out.size()];
      const double fp = cross2(a, b, p), fq = cross2(a, b, q);
      if (fp >= 0) next.push_back(p);
      if ((fp >= 0) != (fq >= 0)) next.push_back(p + (q - p) * (fp / (fp - fq)));
    }
    out = std::move(next);
  }
  return out;
}

// A hull of fewer than three points (an edge, a corner) as a sliver polygon, so that clipping
// treats every case alike.
std::vector<Point2> as_polygon(const std::vector<Point2>& hull) {
  constexpr double kSliver = 1e-7;
  if (hull.size() >= 3) return hull;
  if (hull.size() == 1) {
    const Point2 p = hull[0];
    return {p + Point2(-kSliver, -kSliver), p + Point2(kSliver, -kSliver),
            p + Point2(kSliver, kSliver), p + Point2(-kSliver, kSliver)};
  }
  if (hull.empty()) return {};
  const Point2 d = (hull[1] - hull[0]).normalized(), side(-d.y() * kSliver, d.x() * kSliver);
  return {hull[0] - side, hull[1] - side, hull[1] + side, hull[0] + side};
}

// Where two segments' lines (point, direction) of the plane cross, when that lies on both.
std::optional<Point2> crossing(const Point2& p, const Point2& d, const Point2& q, const Point2& e) {
  const double det = d.x() * e.y() - d.y() * e.x();
  if (std::abs(det) < 1e-12) return std::nullopt;
  const Point2 r = q - p;
  const double t = (r.x() * e.y() - r.y() * e.x()) / det, s = (r.x() * d.y() - r.y() * d.x()) / det;
  if (t < -1e-9 || t > 1 + 1e-9 || s < -1e-9 || s > 1 + 1e-9) return std::nullopt;
  return p + d * t;
}

// The part of segment p0 p1 inside a convex counter-clockwise polygon (Cyrus–Beck): two
// points, one, or none.
std::vector<Point2> clip_segment(const Point2& p0, const Point2& p1,
                                 const std::vector<Point2>& polygon) {
  if (polygon.size() < 3) return {};
  double t0 = 0, t1 = 1;
  for (std::size_t e = 0; e < polygon.size(); ++e) {
    const Point2 a = polygon[e], b = polygon[(e + 1) % polygon.size()];
    const double f0 = cross2(a, b, p0), f1 = cross2(a, b, p1);
    if (f0 < 0 && f1 < 0) return {};
    if (f0 < 0) t0 = std::max(t0, f0 / (f0 - f1));
    if (f1 < 0) t1 = std::min(t1, f0 / (f0 - f1));
  }
  if (t0 > t1) return {};
  if (t1 - t0 < 1e-9) return {p0 + (p1 - p0) * t0};
  return {p0 + (p1 - p0) * t0, p0 + (p1 - p0) * t1};
}

// A segment along `dir` through the hull's centroid, covering the hull's extent along it.
std::vector<Point2> spine(const std::vector<Point2>& hull, const Point2& dir) {
  Point2 c = Point2::Zero();
  for (const auto& p : hull) c += p;
  c /= static_cast<double>(hull.size());
  double lo = 0, hi = 0;
  for (const auto& p : hull) {
    lo = std::min(lo, dir.dot(p - c));
    hi = std::max(hi, dir.dot(p - c));
  }
  if (hi - lo < 1e-6) return {c};
  return {c + dir * lo, c + dir * hi};
}

// A round shape's line or point of contact as a strip or square `e` to each side.
std::vector<Point2> widen(const std::vector<Point2>& line, double e) {
  if (e <= 0) return line;
  if (line.size() == 1 || (line[1] - line[0]).norm() < 1e-9) {
    const Point2 p = line[0];
    return {p + Point2(-e, -e), p + Point2(e, -e), p + Point2(e, e), p + Point2(-e, e)};
  }
  const Point2 d = (line[1] - line[0]).normalized(), across(-d.y() * e, d.x() * e);
  return {line[0] - across, line[1] - across, line[1] + across, line[0] + across};
}

// A cylinder touches with its side when the contact normal is across its axis (within
// `side_line_deg` of square to it).
bool side_contact(const Object& o, const Eigen::Vector3d& n, double side_line_deg) {
  return o.shape == ShapeType::kCylinder &&
         std::abs(o.orientation.toRotationMatrix().col(2).dot(n)) <
             std::sin(side_line_deg * std::numbers::pi / 180);
}

// Where a cylinder that stands tilted against the contact normal touches with its end: the
// point of its rim furthest along `towards` (the other object). Nothing for a side contact, or
// for an end that lies flat (tilted less than `flat_cap_deg`: the whole cap touches).
std::optional<Eigen::Vector3d> rim_point(const Object& o, const Eigen::Vector3d& towards,
                                         double flat_cap_deg, double side_line_deg) {
  if (o.shape != ShapeType::kCylinder) return std::nullopt;
  Eigen::Vector3d ax = o.orientation.toRotationMatrix().col(2);
  if (ax.dot(towards) < 0) ax = -ax;
  const double c = ax.dot(towards);
  if (c < std::sin(side_line_deg * std::numbers::pi / 180) ||
      c > std::cos(flat_cap_deg * std::numbers::pi / 180))
    return std::nullopt;
  const Eigen::Vector3d q = (towards - c * ax).normalized();
  return Eigen::Vector3d(o.position + ax * (0.5 * o.height) + q * o.radius);
}

bool inside(const std::vector<Point2>& ccw, const Point2& p) {
  for (std::size_t i = 0; i < ccw.size(); ++i)
    if (cross2(ccw[i], ccw[(i + 1) % ccw.size()], p) < -1e-12) return false;
  return true;
}

}  // namespace

std::vector<ContactPatch> find_contact_patches(const Scene& scene,
                                               const ContactPatchParams& params) {
  std::vector<ContactPatch> out;
  const double m = params.margin;
  for (const ObjectContacts& c : find_contacts(scene, m, params.broad_phase)) {
    const Object& oa = scene.objects[static_cast<std::size_t>(c.a)];
    const Object& ob = scene.objects[static_cast<std::size_t>(c.b)];
    if (oa.is_static && ob.is_static) continue;
    ContactPatch patch;
    patch.a = c.a;
    patch.b = c.b;
    // The separating plane's normal, turned to point from a into b as FCL's normals do.
    Eigen::Vector3d n = fit_separating_plane(c.points, c.normals).normal;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& k : c.normals) mean += k;
    if (mean.squaredNorm() < 1e-12) mean = ob.position - oa.position;
    if (n.dot(mean) < 0) n = -n;
    patch.normal = n;

    if (oa.shape == ShapeType::kSphere || ob.shape == ShapeType::kSphere) {
      // A sphere touches in one point, on its surface along the normal.
      const Eigen::Vector3d on_sphere = oa.shape == ShapeType::kSphere
                                            ? Eigen::Vector3d(oa.position + oa.radius * n)
                                            : Eigen::Vector3d(ob.position - ob.radius * n);
      const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
      const double e = params.rolling_resistance;
      if (e > 0) {
        for (const auto& [su, sw] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
          patch.points.push_back(on_sphere + e * (su * u + sw * w));
      } else {
        patch.points.push_back(on_sphere);
      }
      out.push_back(std::move(patch));
      continue;
    }
    auto solid = [&](const Object& o) {
      return o.shape == ShapeType::kBox ? box_solid(o, 0)
                                        : prism_solid(o, 0, params.cylinder_sides);
    };
    const Solid sa = solid(oa), sb = solid(ob);
    n = separating_axis(sa, sb, 1e-3);
    patch.normal = n;
    // The faces that meet: the part of each solid within patch_depth of its side towards the
    // other, seen along the normal.
    double hi_a = -1e300, lo_b = 1e300;
    for (const auto& v : sa.vertices) hi_a = std::max(hi_a, n.dot(v));
    for (const auto& v : sb.vertices) lo_b = std::min(lo_b, n.dot(v));
    const std::vector<Eigen::Vector3d> face_a = slab_vertices(sa, n, hi_a - params.patch_depth);
    const std::vector<Eigen::Vector3d> face_b = slab_vertices(sb, -n, -(lo_b + params.patch_depth));
    const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
    const Eigen::Vector3d origin = n * (0.5 * (hi_a + lo_b));  // the plane between the two sides
    auto flat = [&](const std::vector<Eigen::Vector3d>& pts) {
      std::vector<Point2> f;
      for (const auto& p : pts) f.emplace_back(u.dot(p), w.dot(p));
      return as_polygon(convex_hull(f));
    };
    std::vector<Point2> hull = convex_hull(clip(flat(face_a), flat(face_b)));
    if (hull.empty()) {
      // The faces do not overlap along the normal (corners that graze): FCL's contact points.
      Eigen::Vector3d mid = Eigen::Vector3d::Zero();
      for (const auto& p : c.points) mid += p;
      mid /= static_cast<double>(c.points.size());
      hull.emplace_back(u.dot(mid), w.dot(mid));
    }

    std::vector<Point2> shape2d = hull;
    const bool side_a = side_contact(oa, n, params.side_line_deg),
               side_b = side_contact(ob, n, params.side_line_deg);
    auto axis_in_plane = [&](const Object& o) {
      const Eigen::Vector3d ax = o.orientation.toRotationMatrix().col(2);
      return Point2(u.dot(ax), w.dot(ax));
    };
    if (hull.size() >= 3 && (side_a || side_b)) {
      // A cylinder's side is round: it touches along a line (a cylinder on a flat face,
      // parallel lying cylinders) or in a point (crossed cylinders), under its axis — not under
      // the middle of the prism faces that stand in for it, which sit off to one side.
      auto axis_segment = [&](const Object& o) {
        const Point2 c(u.dot(o.position), w.dot(o.position));
        const Point2 half = axis_in_plane(o) * (0.5 * o.height);
        return std::pair{Point2(c - half), Point2(c + half)};
      };
      const Point2 da = axis_in_plane(oa), db = axis_in_plane(ob);
      const bool crossed =
          side_a && side_b &&
          !(da.norm() > 1e-6 && db.norm() > 1e-6 &&
            std::abs(da.normalized().dot(db.normalized())) > std::cos(10 * std::numbers::pi / 180));
      std::vector<Point2> line;
      if (crossed) {
        const auto [a0, a1] = axis_segment(oa);
        const auto [b0, b1] = axis_segment(ob);
        if (auto p = crossing(a0, a1 - a0, b0, b1 - b0)) line = {*p};
      } else {
        // The cylinder's axis, within the other's face (a box) or its axis' extent (a
        // parallel cylinder).
        const auto [s0, s1] = axis_segment(side_a ? oa : ob);
        std::vector<Point2> other;
        if (side_a && side_b) {
          const auto [b0, b1] = axis_segment(ob);
          const Point2 d = (b1 - b0).normalized(), across = Point2(-d.y(), d.x()) * ob.radius;
          other = {b0 - across, b1 - across, b1 + across, b0 + across};
          if (cross2(other[0], other[1], other[2]) < 0) std::reverse(other.begin(), other.end());
        } else {
          other = flat(side_a ? face_b : face_a);
        }
        line = clip_segment(s0, s1, other);
      }
      // Where the axis misses the other's face (a cylinder on a box's edge), the line through
      // the middle of where the prism's faces meet it.
      const Point2 d = side_a ? da : db;
      if (line.empty() && d.norm() > 1e-6) line = spine(hull, d.normalized());
      if (!line.empty()) shape2d = widen(line, params.rolling_resistance);
    } else if (hull.size() >= 3) {
      // A tilted cylinder on its rim touches in one point, not along the prism's faces near
      // it: they span a chord of the rim and would give it a base it does not have (a leaning
      // cylinder that rolls off sideways would rest). Where that point is not over the other's
      // face (a rim on an edge) the overlap stands.
      std::optional<Eigen::Vector3d> rim =
          rim_point(oa, n, params.flat_cap_deg, params.side_line_deg);
      if (!rim) rim = rim_point(ob, -n, params.flat_cap_deg, params.side_line_deg);
      if (rim) {
        const Point2 p(u.dot(*rim), w.dot(*rim));
        if (inside(hull, p)) shape2d = widen({p}, params.rolling_resistance);
      }
    }
    // Sliver corners from as_polygon collapse to one point.
    std::vector<Point2> kept;
    for (const auto& p : shape2d) {
      bool dup = false;
      for (const auto& k : kept) dup = dup || (k - p).norm() < 1e-5;
      if (!dup) kept.push_back(p);
    }
    shape2d = kept;
    for (const auto& p : shape2d) patch.points.push_back(origin + p.x() * u + p.y() * w);
    out.push_back(std::move(patch));
  }
  return out;
}

}  // namespace pileplan::grounding
