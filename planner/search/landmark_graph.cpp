// Label propagation to a fixpoint, driven by a queue of propositions whose label changed: a
// relaxed operator is (re)visited when its last precondition is first reached and whenever one
// of its preconditions' labels shrinks later. Labels are sorted proposition lists.
#include "landmark_graph.h"

#include <algorithm>
#include <deque>
#include <iterator>

namespace pileplan::planner::search {

LandmarkGraph zhu_givan_landmarks(std::size_t num_props,
                                  const std::vector<RelaxationHeuristic::RelaxedOperator>& ops,
                                  const std::vector<FactId>& facts,
                                  const std::vector<FactId>& initial,
                                  const std::vector<FactId>& goals) {
  using Label = std::vector<FactId>;
  std::vector<Label> label(num_props);
  std::vector<std::uint8_t> reached(num_props, 0), counted(num_props, 0), queued(num_props, 0);
  std::vector<std::vector<std::uint32_t>> pre_of(num_props), add_of(num_props);
  std::vector<std::int32_t> unsatisfied(ops.size());
  for (std::uint32_t u = 0; u < ops.size(); ++u) {
    unsatisfied[u] = static_cast<std::int32_t>(ops[u].pre_end - ops[u].pre_begin);
    for (std::uint32_t k = ops[u].pre_begin; k < ops[u].pre_end; ++k) pre_of[facts[k]].push_back(u);
    for (std::uint32_t k = ops[u].eff_begin; k < ops[u].eff_end; ++k) add_of[facts[k]].push_back(u);
  }
  std::deque<FactId> queue;
  auto changed = [&](FactId p) {
    if (!queued[p]) {
      queued[p] = 1;
      queue.push_back(p);
    }
  };
  for (FactId p : initial) {
    if (reached[p]) continue;
    reached[p] = 1;
    label[p] = {p};
    changed(p);
  }
  Label through, candidate, meet;
  auto visit = [&](std::uint32_t u) {
    // What every relaxed path through u has reached: the union of its preconditions' labels.
    through.clear();
    for (std::uint32_t k = ops[u].pre_begin; k < ops[u].pre_end; ++k) {
      const Label& l = label[facts[k]];
      candidate.clear();
      std::set_union(through.begin(), through.end(), l.begin(), l.end(),
                     std::back_inserter(candidate));
      through.swap(candidate);
    }
    for (std::uint32_t k = ops[u].eff_begin; k < ops[u].eff_end; ++k) {
      const FactId e = facts[k];
      candidate = through;
      candidate.insert(std::lower_bound(candidate.begin(), candidate.end(), e), e);
      if (!reached[e]) {
        reached[e] = 1;
        label[e] = candidate;
        changed(e);
        continue;
      }
      meet.clear();
      std::set_intersection(label[e].begin(), label[e].end(), candidate.begin(), candidate.end(),
                            std::back_inserter(meet));
      if (meet.size() < label[e].size()) {
        label[e].swap(meet);
        changed(e);
      }
    }
  };
  for (std::uint32_t u = 0; u < ops.size(); ++u)
    if (unsatisfied[u] == 0) visit(u);
  while (!queue.empty()) {
    const FactId p = queue.front();
    queue.pop_front();
    queued[p] = 0;
    const bool first = !counted[p];
    counted[p] = 1;
    for (std::uint32_t u : pre_of[p])
      if ((first ? --unsatisfied[u] : unsatisfied[u]) == 0) visit(u);
  }

  LandmarkGraph g;
  Label all;
  for (FactId p : goals) {
    if (!reached[p]) {
      g.relaxed_solvable = false;
      continue;
    }
    candidate.clear();
    std::set_union(all.begin(), all.end(), label[p].begin(), label[p].end(),
                   std::back_inserter(candidate));
    all.swap(candidate);
  }
  if (!g.relaxed_solvable) return g;
  std::vector<std::int64_t> index(num_props, -1);
  for (FactId p : all) {
    index[p] = static_cast<std::int64_t>(g.landmarks.size());
    Landmark l;
    l.prop = p;
    l.props = {p};
    g.landmarks.push_back(l);
  }
  for (FactId p : goals) g.landmarks[static_cast<std::size_t>(index[p])].goal = true;
  for (FactId p : initial)
    if (index[p] >= 0) g.landmarks[static_cast<std::size_t>(index[p])].initial = true;
  std::vector<std::uint32_t> count(num_props, 0);
  for (Landmark& l : g.landmarks) {
    // Every proposition in a landmark's label is a landmark too (reaching the goal reaches it
    // first), so the orderings stay inside the graph.
    for (FactId q : label[l.prop])
      if (q != l.prop) l.before.push_back(static_cast<std::uint32_t>(index[q]));
    // Achievers that can apply in the relaxation (their preconditions are all reached).
    std::size_t n = 0;
    for (std::uint32_t u : add_of[l.prop]) {
      if (unsatisfied[u] != 0) continue;
      l.achievers.push_back(u);
      ++n;
      for (std::uint32_t k = ops[u].pre_begin; k < ops[u].pre_end; ++k) ++count[facts[k]];
    }
    if (!l.initial)
      for (std::uint32_t u : l.achievers) {
        for (std::uint32_t k = ops[u].pre_begin; k < ops[u].pre_end; ++k) {
          const FactId q = facts[k];
          if (count[q] == n && index[q] >= 0 && q != l.prop) {
            l.just_before.push_back(static_cast<std::uint32_t>(index[q]));
            count[q] = 0;  // once
          }
        }
      }
    for (std::uint32_t u : l.achievers)
      for (std::uint32_t k = ops[u].pre_begin; k < ops[u].pre_end; ++k) count[facts[k]] = 0;
    std::sort(l.just_before.begin(), l.just_before.end());
  }
  return g;
}

}  // namespace pileplan::planner::search
