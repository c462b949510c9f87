// A support graph over a scene as edges to draw: object indices from the graph's names, the
// contact region's centre from the analysis' contact points.
#include <algorithm>
#include <map>

#include "pileplan/error.h"
#include "pileplan/grounding/scene_drawing.h"

namespace pileplan::grounding {

std::vector<DrawnEdge> drawn_edges(const Scene& scene, const SupportGraph& graph,
                                   const std::vector<ContactPair>& contacts,
                                   const std::string& source) {
  std::vector<int> object_of(static_cast<std::size_t>(graph.num_vertices()), -1);
  std::map<std::pair<int, int>, Eigen::Vector3d> centre;
  for (const ContactPair& c : contacts) {
    if (c.points.empty()) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& p : c.points) sum += p;
    centre[{c.a, c.b}] = sum / static_cast<double>(c.points.size());
  }
  std::vector<DrawnEdge> out;
  for (const SupportEdge& e : graph.edges()) {
    for (int v : {e.from, e.to}) {
      int& o = object_of[static_cast<std::size_t>(v)];
      if (o < 0) o = scene.find(graph.name(v));
      // A hand that holds an object (a corrected graph) is no object of the scene: not drawn.
      if (o < 0 && graph.name(v) != "left" && graph.name(v) != "right")
        throw Error(SourceLocation{source, 0, 0, "objects[" + std::to_string(v) + "]"},
                    "the support graph names \"" + graph.name(v) + "\", which the scene lacks");
    }
    const int a = object_of[static_cast<std::size_t>(e.from)];
    const int b = object_of[static_cast<std::size_t>(e.to)];
    if (a < 0 || b < 0) continue;
    DrawnEdge d;
    d.from = a;
    d.to = b;
    d.label = e.label;
    d.support_ratio = e.support_ratio;
    const auto it = centre.find({std::min(a, b), std::max(a, b)});
    if (it != centre.end()) d.contact = it->second;
    out.push_back(d);
  }
  return out;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> edge_arrow(const Scene& scene, const DrawnEdge& e) {
  constexpr double kReach = 0.05;  // [m] into each object at most
  const Object& a = scene.objects[static_cast<std::size_t>(e.from)];
  const Object& b = scene.objects[static_cast<std::size_t>(e.to)];
  const Eigen::Vector3d c = e.contact ? *e.contact : 0.5 * (a.position + b.position);
  auto into = [&](const Eigen::Vector3d& centre) {
    const Eigen::Vector3d d = centre - c;
    const double len = d.norm();
    return len > 1e-9 ? Eigen::Vector3d(c + d / len * std::min(0.7 * len, kReach)) : c;
  };
  Eigen::Vector3d start = into(a.position), end = into(b.position);
  // A static supporter (a table) has its centre far to the side: enter it straight against the
  // supported object instead.
  if (a.is_static) start = c - (end - c);
  if (b.is_static) end = c - (start - c);
  return {start, end};
}

}  // namespace pileplan::grounding
