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
// precondition facts, too deep for recursion). Node numbering is a pure function of the task.
void SuccessorGenerator::build(std::vector<Item> items) {
  std::vector<std::pair<std::int32_t, std::vector<Item>>> work;
  nodes_.emplace_back();
  work.emplace_back(0, std::move(items));
  while (!work.empty()) {
    auto [index, its] = std::move(work.back());
    work.pop_back();
    Node node;
    node.ops_begin = static_cast<std::uint32_t>(ops_.size());
    FactId split = static_cast<FactId>(-1);
    for (const Item& it : its) {
      if (it.cursor == pre_[it.op].size())
        ops_.push_back(it.op);
      else
        split = std::min(split, pre_[it.op][it.cursor].fact);
    }
    node.ops_end = static_cast<std::uint32_t>(ops_.size());
    if (split != static_cast<FactId>(-1)) {
      node.fact = split;
      std::vector<Item> parts[3];
      for (const Item& it : its) {
        if (it.cursor == pre_[it.op].size()) continue;
        const Literal& l = pre_[it.op][it.cursor];
        if (l.fact == split)
          parts[l.value ? 1 : 0].push_back({it.op, it.cursor + 1});
        else
          parts[2].push_back(it);
      }
      for (int c = 0; c < 3; ++c) {
        if (parts[c].empty()) continue;
        node.child[c] = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();
        work.emplace_back(node.child[c], std::move(parts[c]));
      }
    }
    nodes_[index] = node;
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
