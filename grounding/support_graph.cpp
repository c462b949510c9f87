#include "pileplan/grounding/support_graph.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/transitive_closure.hpp>
#include <stdexcept>

namespace pileplan::grounding {

const char* to_string(SupportLabel l) {
  switch (l) {
    case SupportLabel::kCertain:
      return "certain";
    case SupportLabel::kUnknown:
      return "unknown";
    case SupportLabel::kUncertain:
      return "uncertain";
  }
  return "?";
}

std::optional<SupportLabel> support_label_from_string(const std::string& s) {
  if (s == "certain") return SupportLabel::kCertain;
  if (s == "unknown") return SupportLabel::kUnknown;
  if (s == "uncertain") return SupportLabel::kUncertain;
  return std::nullopt;
}

namespace {
struct VertexProps {
  std::string name;
};
struct EdgeProps {
  SupportLabel label = SupportLabel::kCertain;
  std::optional<double> support_ratio;
  std::string reason;
};
using Graph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS, VertexProps, EdgeProps>;
}  // namespace

struct SupportGraph::Impl {
  Graph g;
};

SupportGraph::SupportGraph(std::vector<std::string> vertex_names)
    : impl_(std::make_unique<Impl>()) {
  for (auto& n : vertex_names) add_vertex(n);
}
SupportGraph::SupportGraph(const SupportGraph& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
SupportGraph& SupportGraph::operator=(const SupportGraph& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
SupportGraph::SupportGraph(SupportGraph&&) noexcept = default;
SupportGraph& SupportGraph::operator=(SupportGraph&&) noexcept = default;
SupportGraph::~SupportGraph() = default;

int SupportGraph::num_vertices() const {
  return static_cast<int>(boost::num_vertices(impl_->g));
}

const std::string& SupportGraph::name(int v) const {
  if (v < 0 || v >= num_vertices()) throw std::out_of_range("support graph vertex");
  return impl_->g[static_cast<std::size_t>(v)].name;
}

int SupportGraph::find(const std::string& name) const {
  for (int v = 0; v < num_vertices(); ++v)
    if (impl_->g[static_cast<std::size_t>(v)].name == name) return v;
  return -1;
}

int SupportGraph::add_vertex(const std::string& name) {
  return static_cast<int>(boost::add_vertex(VertexProps{name}, impl_->g));
}

bool SupportGraph::add_edge(const SupportEdge& e) {
  if (e.from < 0 || e.to < 0 || e.from >= num_vertices() || e.to >= num_vertices())
    throw std::out_of_range("support graph edge");
  if (has_edge(e.from, e.to)) return false;
  boost::add_edge(static_cast<std::size_t>(e.from), static_cast<std::size_t>(e.to),
                  EdgeProps{e.label, e.support_ratio, e.reason}, impl_->g);
  return true;
}

bool SupportGraph::remove_edge(int from, int to) {
  if (!has_edge(from, to)) return false;
  boost::remove_edge(static_cast<std::size_t>(from), static_cast<std::size_t>(to), impl_->g);
  return true;
}

bool SupportGraph::has_edge(int from, int to) const {
  if (from < 0 || to < 0 || from >= num_vertices() || to >= num_vertices()) return false;
  return boost::edge(static_cast<std::size_t>(from), static_cast<std::size_t>(to), impl_->g).second;
}

std::optional<SupportEdge> SupportGraph::edge(int from, int to) const {
  if (!has_edge(from, to)) return std::nullopt;
  const auto e =
      boost::edge(static_cast<std::size_t>(from), static_cast<std::size_t>(to), impl_->g).first;
  return SupportEdge{from, to, impl_->g[e].label, impl_->g[e].support_ratio, impl_->g[e].reason};
}

std::vector<SupportEdge> SupportGraph::edges() const {
  std::vector<SupportEdge> out;
  for (auto [it, end] = boost::edges(impl_->g); it != end; ++it) {
    const auto& p = impl_->g[*it];
    out.push_back({static_cast<int>(boost::source(*it, impl_->g)),
                   static_cast<int>(boost::target(*it, impl_->g)), p.label, p.support_ratio,
                   p.reason});
  }
  std::sort(out.begin(), out.end(), [](const SupportEdge& a, const SupportEdge& b) {
    return std::pair(a.from, a.to) < std::pair(b.from, b.to);
  });
  return out;
}

std::vector<int> SupportGraph::supporters(int v) const {
  std::vector<int> out;
  for (auto [it, end] = boost::in_edges(static_cast<std::size_t>(v), impl_->g); it != end; ++it)
    out.push_back(static_cast<int>(boost::source(*it, impl_->g)));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> SupportGraph::supported(int v) const {
  std::vector<int> out;
  for (auto [it, end] = boost::out_edges(static_cast<std::size_t>(v), impl_->g); it != end; ++it)
    out.push_back(static_cast<int>(boost::target(*it, impl_->g)));
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

// Reachability of the subgraph whose edges have a label in `labels`, as an adjacency matrix.
std::vector<std::vector<bool>> closure_matrix(const SupportGraph& sg,
                                              std::initializer_list<SupportLabel> labels) {
  const auto n = static_cast<std::size_t>(sg.num_vertices());
  boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS> g(n), tc;
  for (const auto& e : sg.edges())
    if (std::find(labels.begin(), labels.end(), e.label) != labels.end())
      boost::add_edge(static_cast<std::size_t>(e.from), static_cast<std::size_t>(e.to), g);
  boost::transitive_closure(g, tc);
  std::vector<std::vector<bool>> m(n, std::vector<bool>(n, false));
  for (auto [it, end] = boost::edges(tc); it != end; ++it)
    m[boost::source(*it, tc)][boost::target(*it, tc)] = true;
  return m;
}

}  // namespace

SupportGraph SupportGraph::transitive_closure() const {
  // A derived edge is as sure as its surest path: certain if a path of certain edges exists,
  // unknown if one of certain and unknown edges does, uncertain otherwise.
  const auto certain = closure_matrix(*this, {SupportLabel::kCertain});
  const auto known = closure_matrix(*this, {SupportLabel::kCertain, SupportLabel::kUnknown});
  const auto all = closure_matrix(
      *this, {SupportLabel::kCertain, SupportLabel::kUnknown, SupportLabel::kUncertain});
  SupportGraph out;
  for (int v = 0; v < num_vertices(); ++v) out.add_vertex(name(v));
  const auto n = static_cast<std::size_t>(num_vertices());
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t v = 0; v < n; ++v) {
      if (!all[u][v]) continue;
      SupportEdge e{static_cast<int>(u), static_cast<int>(v), SupportLabel::kUncertain, {}};
      if (certain[u][v])
        e.label = SupportLabel::kCertain;
      else if (known[u][v])
        e.label = SupportLabel::kUnknown;
      if (auto direct = edge(e.from, e.to); direct && direct->label == e.label) {
        e.support_ratio = direct->support_ratio;
        e.reason = direct->reason;
      }
      out.add_edge(e);
    }
  }
  return out;
}

SupportGraph SupportGraph::transitive_reduction() const {
  SupportGraph out(*this);
  const int n = num_vertices();
  for (const SupportEdge& e : edges()) {
    if (e.from == e.to) {  // a self-loop never carries reachability
      out.remove_edge(e.from, e.to);
      continue;
    }
    out.remove_edge(e.from, e.to);
    // Is e.to still reachable from e.from?
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    std::vector<int> stack{e.from};
    seen[static_cast<std::size_t>(e.from)] = true;
    bool reachable = false;
    while (!stack.empty() && !reachable) {
      const int u = stack.back();
      stack.pop_back();
      for (int w : out.supported(u)) {
        if (w == e.to) reachable = true;
        if (!seen[static_cast<std::size_t>(w)]) {
          seen[static_cast<std::size_t>(w)] = true;
          stack.push_back(w);
        }
      }
    }
    if (!reachable) out.add_edge(e);
  }
  return out;
}

}  // namespace pileplan::grounding
