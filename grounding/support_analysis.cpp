#include "pileplan/grounding/support_analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contacts.h"
#include "pileplan/error.h"
#include "pileplan/grounding/support_polygon.h"
#include "separating_plane.h"

namespace pileplan::grounding {

const char* to_string(SupportStrategy s) {
  switch (s) {
    case SupportStrategy::kAlpha0:
      return "a0";
    case SupportStrategy::kAlphaNoSupport:
      return "a10n";
    case SupportStrategy::kAlphaSupport:
      return "a10s";
    case SupportStrategy::kEquilibrium:
      return "eq";
  }
  return "?";
}

void SupportParams::validate() const {
  auto bad = [](const char* field, const std::string& why) {
    throw Error(SourceLocation{"", 0, 0, field}, why);
  };
  if (!std::isfinite(alpha_max_deg) || alpha_max_deg < 0 || alpha_max_deg > 90)
    bad("alpha_max", "must be between 0 and 90 degrees");
  if (!std::isfinite(contact_margin) || contact_margin < 0) bad("margin", "must be >= 0 metres");
  if (!std::isfinite(min_support_ratio) || min_support_ratio < 0 || min_support_ratio > 1)
    bad("min_support_ratio", "must be between 0 and 1");
  if (polygon_sides < 3 || polygon_sides > 1024) bad("polygon_sides", "must be between 3 and 1024");
  if (strategy == SupportStrategy::kEquilibrium) equilibrium.validate();
}

namespace {

// The interval the (not inflated) shape covers along the unit vector n.
Extent extent_along(const Object& o, const Eigen::Vector3d& n) {
  const Eigen::Matrix3d R = o.orientation.toRotationMatrix();
  const double c = o.position.dot(n);
  double half = 0;
  switch (o.shape) {
    case ShapeType::kBox:
      for (int i = 0; i < 3; ++i) half += 0.5 * o.extents[i] * std::abs(R.col(i).dot(n));
      break;
    case ShapeType::kCylinder: {
      const double along = std::abs(R.col(2).dot(n));
      half = 0.5 * o.height * along + o.radius * std::sqrt(std::max(0.0, 1 - along * along));
      break;
    }
    case ShapeType::kSphere:
      half = o.radius;
      break;
  }
  return {c - half, c + half};
}

std::vector<std::string> ids(const Scene& scene) {
  std::vector<std::string> out;
  out.reserve(scene.objects.size());
  for (const auto& o : scene.objects) out.push_back(o.id);
  return out;
}

// Uncertainty detection on the base graph: where A supports B but A's support area ratio r_s is
// below r_s,min, A may be held up by B from above, so (B, A) is added as uncertain.
void detect_uncertain_support(const Scene& scene, const SupportParams& params,
                              SupportGraph& graph) {
  const SupportGraph base = graph;
  for (int a = 0; a < base.num_vertices(); ++a) {
    const Object& obj = scene.objects[static_cast<std::size_t>(a)];
    if (obj.is_static) continue;  // surfaces do not fall
    const std::vector<int> above = base.supported(a);
    if (above.empty()) continue;
    std::vector<const Object*> below;
    for (int c : base.supporters(a)) below.push_back(&scene.objects[static_cast<std::size_t>(c)]);
    const double rs = support_area_ratio(obj, below, params.polygon_sides);
    if (rs >= params.min_support_ratio) continue;
    for (int b : above) graph.add_edge({b, a, SupportLabel::kUncertain, rs});
  }
}

}  // namespace

SupportGraph planning_graph(SupportGraph graph, const std::vector<SupportEdge>& held_falls,
                            const std::vector<SupportEdge>& grounded) {
  for (const auto* extra : {&held_falls, &grounded})
    for (const SupportEdge& e : *extra)
      if (!graph.has_edge(e.from, e.to)) graph.add_edge(e);
  return graph;
}

SupportGraph planning_graph(const SupportResult& result) {
  return planning_graph(result.graph, result.held_falls, result.grounded);
}

SupportResult analyse_support(const Scene& scene, const SupportParams& params) {
  params.validate();
  validate_scene(scene);  // FCL and CGAL misbehave far outside a scene's numeric range
  SupportResult result{SupportGraph(ids(scene)), {}, {}, {}, {}};
  if (params.strategy == SupportStrategy::kEquilibrium) {
    EquilibriumSupportParams ep = params.equilibrium;
    ep.patches.broad_phase = params.use_broad_phase;
    EquilibriumSupport eq = equilibrium_support(scene, ep);
    result.graph = std::move(eq.graph);
    result.unstable = eq.unstable;
    result.held_falls = std::move(eq.held_falls);
    result.grounded = std::move(eq.grounded);
    for (const ContactPatch& p : eq.patches) {
      ContactPair pair{p.a, p.b, p.points, Eigen::Vector3d::Zero(), p.normal, 90};
      for (const auto& q : p.points) pair.plane_point += q / static_cast<double>(p.points.size());
      if (pair.plane_normal.z() < 0) pair.plane_normal = -pair.plane_normal;
      pair.plane_angle_deg =
          90 - std::acos(std::min(1.0, pair.plane_normal.z())) * 180 / std::numbers::pi;
      result.contacts.push_back(std::move(pair));
    }
    return result;
  }
  const double alpha_max = params.effective_alpha_max_deg();
  for (const ObjectContacts& c :
       find_contacts(scene, params.contact_margin, params.use_broad_phase)) {
    const SeparatingPlane plane = fit_separating_plane(c.points, c.normals);
    ContactPair pair{c.a, c.b, c.points, plane.point, plane.normal, plane.angle_to_gravity_deg};
    result.contacts.push_back(pair);
    if (plane.angle_to_gravity_deg < alpha_max) {
      // Near-vertical plane: the act relation is unknown.
      if (params.strategy == SupportStrategy::kAlphaSupport) {
        const auto& oa = scene.objects[static_cast<std::size_t>(c.a)];
        const auto& ob = scene.objects[static_cast<std::size_t>(c.b)];
        if (!ob.is_static) result.graph.add_edge({c.a, c.b, SupportLabel::kUnknown, {}});
        if (!oa.is_static) result.graph.add_edge({c.b, c.a, SupportLabel::kUnknown, {}});
      }
      continue;
    }
    // SUPP(A, B) <=> ACT(B, A): the object above is supported by the one below. A static object
    // needs no support, so no edge ends in one.
    const auto& oa = scene.objects[static_cast<std::size_t>(c.a)];
    const auto& ob = scene.objects[static_cast<std::size_t>(c.b)];
    switch (act_relation(plane, oa.position, ob.position, extent_along(oa, plane.normal),
                         extent_along(ob, plane.normal))) {
      case Act::kAOnB:
        if (!oa.is_static) result.graph.add_edge({c.b, c.a, SupportLabel::kCertain, {}});
        break;
      case Act::kBOnA:
        if (!ob.is_static) result.graph.add_edge({c.a, c.b, SupportLabel::kCertain, {}});
        break;
      case Act::kNone:
        break;
    }
  }
  if (params.uncertainty_detection) detect_uncertain_support(scene, params, result.graph);
  return result;
}

}  // namespace pileplan::grounding
