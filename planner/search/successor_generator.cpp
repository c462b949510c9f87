#include "successor_generator.h"

#include <algorithm>

namespace pileplan::planner::search {

SuccessorGenerator::SuccessorGenerator(const SearchTask& task) {
  const auto& ops = task.task().operators;
  pre_.resize(ops.size());
  std::vector<Item> items;
  for (OpId i = 0; i < ops.size(); ++i) {
    auto& p = pre_[i];
    p = ops[i].precondition;
    std::sort(p.begin(), p.end(), [](const Literal& a, const Literal& b) {
      return a.fact != b.fact ? a.fact < b.fact : a.value < b.value;
    });
    p.erase(std::unique(p.begin(), p.end()), p.end());
    bool contradictory = false;
    for (std::size_t k = 1; k < p.size(); ++k) contradictory |= p[k].fact == p[k - 1].fact;
    if (contradictory) continue;
    items.push_back({i, 0});
  }
  if (items.empty()) return;
  build(std::move(items));
}

// Builds the tree for `items` iteratively (a don't-care chain can be as long as the number of
// precondition facts, too deep for recursion). The operators are sorted once by their
// precondition sequences, so that every node's operators form one range of that order with one
// cursor: the ones whose preconditions end there come first, then those whose next fact is the
// node's (the smallest; false before true), then the rest, its don't-care child. Splitting a
// node is then two binary searches, not a copy of everything below it (which made building
// quadratic in the number of facts: 14 s for satellite's million operators). Node numbering and
// the operators' order at each node are those of splitting copies in operator order.
void SuccessorGenerator::build(std::vector<Item> items) {
  std::vector<OpId> order;
  order.reserve(items.size());
  for (const Item& it : items) order.push_back(it.op);
  auto less = [](const Literal& a, const Literal& b) {
    return a.fact != b.fact ? a.fact < b.fact : a.value < b.value;
  };
  std::stable_sort(order.begin(), order.end(), [&](OpId a, OpId b) {
    return std::lexicographical_compare(pre_[a].begin(), pre_[a].end(), pre_[b].begin(),
                                        pre_[b].end(), less);
  });
  struct Work {
    std::int32_t node;
    std::uint32_t begin, end, cursor;
  };
  std::vector<Work> work;
  nodes_.emplace_back();
  work.push_back({0, 0, static_cast<std::uint32_t>(order.size()), 0});
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    Node node;
    node.ops_begin = static_cast<std::uint32_t>(ops_.size());
    std::uint32_t i = w.begin;
    while (i < w.end && pre_[order[i]].size() == w.cursor) ops_.push_back(order[i++]);
    node.ops_end = static_cast<std::uint32_t>(ops_.size());
    if (i < w.end) {
      const FactId split = pre_[order[i]][w.cursor].fact;
      const auto first = order.begin() + i, last = order.begin() + w.end;
      const auto split_end = std::partition_point(
          first, last, [&](OpId op) { return pre_[op][w.cursor].fact == split; });
      const auto true_begin = std::partition_point(
          first, split_end, [&](OpId op) { return !pre_[op][w.cursor].value; });
      const std::uint32_t j = static_cast<std::uint32_t>(split_end - order.begin());
      const std::uint32_t k = static_cast<std::uint32_t>(true_begin - order.begin());
      node.fact = split;
      const Work parts[3] = {
          {0, i, k, w.cursor + 1}, {0, k, j, w.cursor + 1}, {0, j, w.end, w.cursor}};
      for (int c = 0; c < 3; ++c) {
        if (parts[c].begin == parts[c].end) continue;
        node.child[c] = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();
        work.push_back({node.child[c], parts[c].begin, parts[c].end, parts[c].cursor});
      }
    }
    nodes_[w.node] = node;
  }
}

void SuccessorGenerator::applicable(const Word* s, std::vector<OpId>& out) const {
  if (nodes_.empty()) return;
  auto& stack = stack_;
  stack.clear();
  stack.push_back(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    out.insert(out.end(), ops_.begin() + node.ops_begin, ops_.begin() + node.ops_end);
    if (node.child[2] >= 0) stack.push_back(node.child[2]);
    const std::int32_t c = node.child[test_fact(s, node.fact) ? 1 : 0];
    if (c >= 0) stack.push_back(c);
  }
}

}  // namespace pileplan::planner::search
