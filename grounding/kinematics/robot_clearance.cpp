// Link shapes posed by forward kinematics of one chain per shaped link, distances by FCL. A pair
// is handed to FCL only when the two boxes bounding its shapes (axis-aligned in the base frame,
// then oriented with each shape) are closer than the distance asked about: most pairs of a pile
// are far apart, and a tilted box's axis-aligned bounds are loose.
#include "pileplan/grounding/robot_clearance.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <set>

#include "oriented_box.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> geometry(const LinkShape& s) {
  switch (s.type) {
    case LinkShapeType::kBox:
      return std::make_shared<fcl::Boxd>(s.extents);
    case LinkShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case LinkShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(s.radius);
    case LinkShapeType::kMesh: {
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      m->beginModel();
      for (const auto& t : s.triangles)
        m->addTriangle(s.vertices[static_cast<std::size_t>(t[0])],
                       s.vertices[static_cast<std::size_t>(t[1])],
                       s.vertices[static_cast<std::size_t>(t[2])]);
      m->endModel();
      return m;
    }
  }
  return nullptr;
}

std::shared_ptr<fcl::CollisionGeometryd> geometry(const Object& o) {
  switch (o.shape) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(o.extents);
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(o.radius, o.height);
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(o.radius);
  }
  return nullptr;
}

double box_gap(const fcl::AABBd& a, const fcl::AABBd& b) {
  const Eigen::Vector3d gap =
      (a.min_ - b.max_).cwiseMax(b.min_ - a.max_).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

// The box bounding a posed FCL object: its geometry's local bounds carried by its pose.
OrientedBox bounding_box(const fcl::CollisionObjectd& o) {
  const fcl::AABBd& local = o.collisionGeometry()->aabb_local;
  OrientedBox b;
  b.axes = o.getRotation();
  b.centre = o.getTransform() * local.center();
  b.half = 0.5 * (local.max_ - local.min_);
  return b;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

class RobotClearance::Impl {
 public:
  struct Link {
    std::string name;
    KinematicChain chain;
    std::vector<int> variable;  // per chain joint: index into x, or -1 (held)
    Eigen::VectorXd held;
  };
  struct Shape {
    int link = 0;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    std::unique_ptr<fcl::CollisionObjectd> object;  // posed by pose_all
    mutable OrientedBox box;                        // bounds object, posed with it
  };
  struct Obstacle {
    std::unique_ptr<fcl::CollisionObjectd> object;
    OrientedBox box;
    std::set<int> touching;  // links allowed to touch it
  };

  int n = 0;
  std::vector<Link> links;
  std::vector<Shape> shapes;
  std::vector<std::pair<int, int>> self_pairs;  // shape indices
  std::vector<ClearanceObstacle> given;
  std::vector<Obstacle> obstacles;

  Eigen::VectorXd chain_values(const Link& l, const Eigen::VectorXd& x) const {
    Eigen::VectorXd q = l.held;
    for (int k = 0; k < q.size(); ++k)
      if (l.variable[static_cast<std::size_t>(k)] >= 0)
        q[k] = x[l.variable[static_cast<std::size_t>(k)]];
    return q;
  }

  void pose_all(const Eigen::VectorXd& x) const {
    if (x.size() != n) throw Error("clearance: wrong number of joint values");
    std::vector<Eigen::Isometry3d> pose(links.size());
    for (std::size_t i = 0; i < links.size(); ++i)
      pose[i] = links[i].chain.forward(chain_values(links[i], x));
    for (const Shape& s : shapes) {
      const Eigen::Isometry3d t = pose[static_cast<std::size_t>(s.link)] * s.origin;
      s.object->setTransform(t.linear(), t.translation());
      s.object->computeAABB();
      s.box = bounding_box(*s.object);
    }
  }

  // FCL's signed distance and witness points of two posed objects.
  // `may_overlap` false: their bounding boxes are apart, so the collision test is skipped.
  static ClearancePair distance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b,
                                bool may_overlap = true) {
    // Overlapping shapes: the depth and witness points from the contact of FCL's collision
    // test, not from the signed distance's EPA, which asserts — aborts the program — on some
    // touching cylinder-box pairs (FCL issue #322, "isOutsidePolytopeFace"). The normal points
    // from a into b; the witness points span the penetration along it, as EPA's do.
    fcl::CollisionRequestd overlap(1, true);
    fcl::CollisionResultd contact;
    if (may_overlap && fcl::collide(&a, &b, overlap, contact) > 0) {
      const fcl::Contactd& c = contact.getContact(0);
      const double depth = std::max(c.penetration_depth, 0.0);
      ClearancePair p;
      p.distance = -depth;
      p.point_a = c.pos + 0.5 * depth * c.normal;
      p.point_b = c.pos - 0.5 * depth * c.normal;
      return p;
    }
    fcl::DistanceRequestd request(true, false);  // nearest points of separated shapes
    fcl::DistanceResultd result;
    fcl::distance(&a, &b, request, result);
    ClearancePair p;
    // Unsigned, FCL says -1 for shapes its distance finds overlapping where the collision test
    // did not: they touch.
    p.distance = std::max(result.min_distance, 0.0);
    p.point_a = result.nearest_points[0];
    p.point_b = result.nearest_points[1];
    return p;
  }

  // Linear velocity Jacobian (3 x n) of the point p (base frame) moving with link l.
  Eigen::MatrixXd point_jacobian(int l, const Eigen::Vector3d& p, const Eigen::VectorXd& x) const {
    const Link& link = links[static_cast<std::size_t>(l)];
    Eigen::Isometry3d tip;
    KinematicChain::Jacobian jc;
    link.chain.forward_and_jacobian(chain_values(link, x), tip, jc);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> jp =
        jc.topRows<3>() - skew(p - tip.translation()) * jc.bottomRows<3>();
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(3, n);
    for (int k = 0; k < jc.cols(); ++k)
      if (link.variable[static_cast<std::size_t>(k)] >= 0)
        out.col(link.variable[static_cast<std::size_t>(k)]) += jp.col(k);
    return out;
  }

  // A lower bound on the distance of two posed objects: how far apart their bounding boxes
  // (axis-aligned and oriented) are; 0 when both overlap.
  static double bounds_gap(const fcl::CollisionObjectd& a, const OrientedBox& box_a,
                           const fcl::CollisionObjectd& b, const OrientedBox& box_b,
                           double within) {
    const double aabb = box_gap(a.getAABB(), b.getAABB());
    return aabb > std::max(within, 0.0) ? aabb : std::max(aabb, gap(box_a, box_b));
  }

  // Calls f(pair, link_a, link_b or -1) for every checked pair whose bounding boxes are closer
  // than `within`, read anew for every pair (f may lower it); stops when f returns false.
  template <class F>
  void for_pairs(const double& within, F&& f) const {
    for (const auto& [i, j] : self_pairs) {
      const Shape& a = shapes[static_cast<std::size_t>(i)];
      const Shape& b = shapes[static_cast<std::size_t>(j)];
      const double lower = bounds_gap(*a.object, a.box, *b.object, b.box, within);
      if (lower > std::max(within, 0.0)) continue;
      ClearancePair p = distance(*a.object, *b.object, lower <= 0);
      p.a = links[static_cast<std::size_t>(a.link)].name;
      p.b = links[static_cast<std::size_t>(b.link)].name;
      if (!f(p, a.link, b.link)) return;
    }
    for (std::size_t o = 0; o < obstacles.size(); ++o)
      for (const Shape& a : shapes) {
        if (obstacles[o].touching.count(a.link)) continue;
        const double lower =
            bounds_gap(*a.object, a.box, *obstacles[o].object, obstacles[o].box, within);
        if (lower > std::max(within, 0.0)) continue;
        ClearancePair p = distance(*a.object, *obstacles[o].object, lower <= 0);
        p.a = links[static_cast<std::size_t>(a.link)].name;
        p.b = given[o].object.id;
        p.b_is_obstacle = true;
        if (!f(p, a.link, -1)) return;
      }
  }
};

RobotClearance::RobotClearance(const RobotModel& model, const std::string& base_frame,
                               const std::vector<std::string>& variables,
                               const std::map<std::string, double>& held,
                               const Eigen::VectorXd& reference, double ignore_below,
                               const std::vector<std::pair<std::string, std::string>>& ignore)
    : impl_(std::make_unique<Impl>()) {
  std::set<std::pair<std::string, std::string>> ignored;
  for (auto [a, b] : ignore) {
    for (const std::string* l : {&a, &b})
      if (!model.has_link(*l))
        throw Error(
            SourceLocation{model.source(), 0, 0, {}},
            "collision_ignore names '" + *l + "', not a link of robot '" + model.name() + "'");
    if (b < a) std::swap(a, b);
    ignored.emplace(a, b);
  }
  Impl& m = *impl_;
  m.n = static_cast<int>(variables.size());
  if (reference.size() != m.n) throw Error("clearance: the reference needs one value per variable");
  std::map<std::string, int> link_index;
  for (const LinkShape& s : model.link_shapes()) {
    auto [it, added] = link_index.emplace(s.link, static_cast<int>(m.links.size()));
    if (added) {
      Impl::Link l;
      l.name = s.link;
      l.chain = model.chain(base_frame, s.link);
      const auto& names = l.chain.joint_names();
      l.variable.assign(names.size(), -1);
      l.held = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names.size()));
      for (std::size_t k = 0; k < names.size(); ++k) {
        auto v = std::find(variables.begin(), variables.end(), names[k]);
        if (v != variables.end()) {
          l.variable[k] = static_cast<int>(v - variables.begin());
        } else {
          auto h = held.find(names[k]);
          const RobotJoint& j = model.joint(names[k]);
          l.held[static_cast<Eigen::Index>(k)] =
              std::clamp(h == held.end() ? 0.0 : h->second, j.lower, j.upper);
        }
      }
      m.links.push_back(std::move(l));
    }
    Impl::Shape shape;
    shape.link = it->second;
    shape.origin = s.origin;
    shape.object = std::make_unique<fcl::CollisionObjectd>(geometry(s));
    m.shapes.push_back(std::move(shape));
  }

  // Movable joints between two links: the chain between them, which goes up to their common
  // ancestor and down again, has one entry per movable joint on that path.
  auto joints_between = [&](int a, int b) {
    return model
        .chain(m.links[static_cast<std::size_t>(a)].name, m.links[static_cast<std::size_t>(b)].name)
        .dof();
  };
  m.pose_all(reference);
  for (std::size_t i = 0; i < m.shapes.size(); ++i)
    for (std::size_t j = i + 1; j < m.shapes.size(); ++j) {
      const int la = m.shapes[i].link, lb = m.shapes[j].link;
      if (la == lb || joints_between(la, lb) <= 1) continue;
      std::string na = m.links[static_cast<std::size_t>(la)].name;
      std::string nb = m.links[static_cast<std::size_t>(lb)].name;
      if (nb < na) std::swap(na, nb);
      if (ignored.count({na, nb})) continue;
      if (Impl::distance(*m.shapes[i].object, *m.shapes[j].object).distance < ignore_below)
        continue;
      m.self_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
}

RobotClearance::~RobotClearance() = default;

bool RobotClearance::has_shapes() const {
  return !impl_->shapes.empty();
}

std::vector<std::string> RobotClearance::self_pairs() const {
  std::set<std::string> out;
  for (const auto& [i, j] : impl_->self_pairs) {
    std::string a =
        impl_->links[static_cast<std::size_t>(impl_->shapes[static_cast<std::size_t>(i)].link)]
            .name;
    std::string b =
        impl_->links[static_cast<std::size_t>(impl_->shapes[static_cast<std::size_t>(j)].link)]
            .name;
    if (b < a) std::swap(a, b);
    out.insert(a + "|" + b);
  }
  return {out.begin(), out.end()};
}

void RobotClearance::set_obstacles(std::vector<ClearanceObstacle> obstacles) {
  Impl& m = *impl_;
  m.obstacles.clear();
  for (const auto& o : obstacles) {
    Impl::Obstacle ob;
    const Eigen::Isometry3d t = o.object.pose();
    ob.object =
        std::make_unique<fcl::CollisionObjectd>(geometry(o.object), t.linear(), t.translation());
    ob.object->computeAABB();
    ob.box = bounding_box(*ob.object);
    for (const auto& name : o.touching_links)
      for (std::size_t l = 0; l < m.links.size(); ++l)
        if (m.links[l].name == name) ob.touching.insert(static_cast<int>(l));
    m.obstacles.push_back(std::move(ob));
  }
  m.given = std::move(obstacles);
}

const std::vector<ClearanceObstacle>& RobotClearance::obstacles() const {
  return impl_->given;
}

ClearancePair RobotClearance::closest(const Eigen::VectorXd& x) const {
  impl_->pose_all(x);
  ClearancePair best;
  // Only pairs whose boxes are closer than the best distance so far can beat it.
  impl_->for_pairs(best.distance, [&](const ClearancePair& p, int, int) {
    if (p.distance < best.distance) best = p;
    return true;
  });
  return best;
}

bool RobotClearance::keeps(const Eigen::VectorXd& x, double d) const {
  impl_->pose_all(x);
  bool kept = true;
  impl_->for_pairs(d, [&](const ClearancePair& p, int, int) {
    kept = !(p.distance < d);
    return kept;
  });
  return kept;
}

std::vector<RobotClearance::Near> RobotClearance::near(const Eigen::VectorXd& x,
                                                       double within) const {
  impl_->pose_all(x);
  std::vector<Near> out;
  impl_->for_pairs(within, [&](const ClearancePair& p, int la, int lb) {
    if (!(p.distance < within)) return true;
    Near nr;
    nr.pair = p;
    // d grows along n = (a - b) / |a - b| for separated shapes; FCL's witness points of
    // overlapping shapes span the penetration, so the direction that separates them is reversed.
    Eigen::Vector3d d = p.point_a - p.point_b;
    if (p.distance < 0) d = -d;
    nr.gradient = Eigen::VectorXd::Zero(impl_->n);
    if (d.norm() < 1e-12) {
      out.push_back(std::move(nr));
      return true;
    }
    const Eigen::Vector3d u = d.normalized();
    nr.gradient = (u.transpose() * impl_->point_jacobian(la, p.point_a, x)).transpose();
    if (lb >= 0)
      nr.gradient -= (u.transpose() * impl_->point_jacobian(lb, p.point_b, x)).transpose();
    out.push_back(std::move(nr));
    return true;
  });
  return out;
}

}  // namespace pileplan::grounding
