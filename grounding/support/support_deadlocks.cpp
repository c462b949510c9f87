#include "pileplan/grounding/support_deadlocks.h"

#include <algorithm>
#include <functional>

namespace pileplan::grounding {

std::vector<SupportDeadlock> find_support_deadlocks(const Scene& scene, const SupportGraph& graph) {
  std::vector<SupportDeadlock> out;
  const int n = graph.num_vertices();
  auto movable = [&](int v) {
    const int i = scene.find(graph.name(v));
    return i >= 0 && !scene.objects[static_cast<std::size_t>(i)].is_static;
  };
  for (const Object& o : scene.objects) {
    if (o.is_static) continue;
    const int v = graph.find(o.id);
    if (v < 0 || graph.supporters(v).empty())
      out.push_back({{o.id},
                     "nothing supports it in the support graph, and lifting an object needs a "
                     "supporter (is it floating, or did perception lose what it rests on?)"});
  }
  // Strongly connected components of the certain edges between movable objects (Tarjan).
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  for (const SupportEdge& e : graph.edges())
    if (e.label == SupportLabel::kCertain && movable(e.from) && movable(e.to))
      adj[static_cast<std::size_t>(e.from)].push_back(e.to);
  std::vector<int> index(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0);
  std::vector<char> on_stack(static_cast<std::size_t>(n), 0);
  std::vector<int> stack;
  int counter = 0;
  std::function<void(int)> visit = [&](int v) {
    const auto k = static_cast<std::size_t>(v);
    index[k] = low[k] = counter++;
    stack.push_back(v);
    on_stack[k] = 1;
    for (int w : adj[k]) {
      const auto kw = static_cast<std::size_t>(w);
      if (index[kw] < 0) {
        visit(w);
        low[k] = std::min(low[k], low[kw]);
      } else if (on_stack[kw]) {
        low[k] = std::min(low[k], index[kw]);
      }
    }
    if (low[k] != index[k]) return;
    std::vector<int> component;
    for (int w = -1; w != v;) {
      w = stack.back();
      stack.pop_back();
      on_stack[static_cast<std::size_t>(w)] = 0;
      component.push_back(w);
    }
    if (component.size() < 2) return;
    std::sort(component.begin(), component.end(),
              [&](int a, int b) { return scene.find(graph.name(a)) < scene.find(graph.name(b)); });
    SupportDeadlock d;
    for (int w : component) d.objects.push_back(graph.name(w));
    d.reason =
        "they support each other with certain edges: each would have to be lifted before the "
        "other (mark an edge uncertain, or use --strategy eq, whose mutual support is a safe "
        "bimanual step)";
    out.push_back(std::move(d));
  };
  for (int v = 0; v < n; ++v)
    if (index[static_cast<std::size_t>(v)] < 0) visit(v);
  std::stable_sort(out.begin(), out.end(), [&](const SupportDeadlock& a, const SupportDeadlock& b) {
    return scene.find(a.objects.front()) < scene.find(b.objects.front());
  });
  return out;
}

std::string describe_deadlocks(const std::vector<SupportDeadlock>& deadlocks) {
  std::string text;
  for (const auto& d : deadlocks) {
    std::string ids;
    for (const auto& id : d.objects) ids += (ids.empty() ? "" : ", ") + id;
    text += "cannot clear the pile: " + ids + ": " + d.reason + "\n";
  }
  return text;
}

}  // namespace pileplan::grounding
