// Applicable-operator lookup: a decision tree over precondition facts (as in Fast Downward's
// successor generator, specialised to binary facts). Each inner node tests one fact and has
// children for "true", "false" and "does not care"; operators whose preconditions are all
// tested sit in the node where their last test ends. A lookup visits only the branches
// consistent with the state, so its cost depends on the applicable operators, not on all of them.
#pragma once

#include <vector>

#include "search_task.h"

namespace pileplan::planner::search {

class SuccessorGenerator {
 public:
  explicit SuccessorGenerator(const SearchTask& task);

  // Appends the operators applicable in `s` to `out` in a fixed order (deterministic; not
  // necessarily increasing).
  void applicable(const Word* s, std::vector<OpId>& out) const;

  std::size_t num_nodes() const { return nodes_.size(); }

 private:
  struct Node {
    FactId fact = 0;
    std::int32_t child[3] = {-1, -1, -1};  // [false, true, don't care]
    std::uint32_t ops_begin = 0, ops_end = 0;
  };
  struct Item {
    OpId op;
    std::uint32_t cursor;
  };
  void build(std::vector<Item> items);

  std::vector<std::vector<Literal>> pre_;  // sorted, duplicate-free preconditions
  std::vector<Node> nodes_;
  std::vector<OpId> ops_;
  mutable std::vector<std::int32_t> stack_;  // scratch for lookups (one search per thread)
};

}  // namespace pileplan::planner::search
