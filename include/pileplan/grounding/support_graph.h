// The support graph (paper Sec. III-A): vertices are objects, an edge (A, B) says A supports B.
// Stored as a Boost.Graph adjacency list behind this plain interface.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pileplan::grounding {

// certain: from an act relation (black in the paper); unknown: near-vertical separating plane
// under α10S (blue); uncertain: potential top-down support found by UD (red).
enum class SupportLabel { kCertain, kUnknown, kUncertain };

const char* to_string(SupportLabel l);
std::optional<SupportLabel> support_label_from_string(const std::string& s);

struct SupportEdge {
  int from = 0;  // supporter (vertex index)
  int to = 0;    // supported
  SupportLabel label = SupportLabel::kCertain;
  std::optional<double> support_ratio;  // r_s of `from` that made UD add this edge
  std::string reason = std::string();   // why it is uncertain (static equilibrium), or empty
};

class SupportGraph {
 public:
  explicit SupportGraph(std::vector<std::string> vertex_names = {});
  SupportGraph(const SupportGraph& other);
  SupportGraph& operator=(const SupportGraph& other);
  SupportGraph(SupportGraph&&) noexcept;
  SupportGraph& operator=(SupportGraph&&) noexcept;
  ~SupportGraph();

  int num_vertices() const;
  const std::string& name(int v) const;
  int find(const std::string& name) const;  // -1 if absent
  int add_vertex(const std::string& name);

  // Adds (from, to) unless it exists; returns false if it already existed (label unchanged).
  bool add_edge(const SupportEdge& e);
  bool remove_edge(int from, int to);
  bool has_edge(int from, int to) const;
  std::optional<SupportEdge> edge(int from, int to) const;
  // All edges, sorted by (from, to): a deterministic order for output and comparison.
  std::vector<SupportEdge> edges() const;
  std::vector<int> supporters(int v) const;  // sorted
  std::vector<int> supported(int v) const;   // sorted

  // Every (A, C) such that a path A -> ... -> C exists (self-loops only on cycles).
  SupportGraph transitive_closure() const;
  // Removes every edge whose endpoints stay connected without it. Edges are visited in (from, to)
  // order and removed one at a time, so the result keeps the reachability of the input even
  // when it has cycles (where a reduction is not unique).
  SupportGraph transitive_reduction() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
