#include "landmark_count_heuristic.h"

#include <algorithm>

namespace pileplan::planner::search {

LandmarkCountHeuristic::LandmarkCountHeuristic(const SearchTask& task, CostType costs)
    : RelaxationHeuristic(task, costs) {
  std::vector<FactId> initial;
  const Word* s0 = task.initial_state().data();
  for (FactId p = 0; p < num_props(); ++p)
    if (prop_holds(s0, p)) initial.push_back(p);
  graph_ = zhu_givan_landmarks(num_props(), relaxed_, facts_, initial, goal_facts_);
  for (const Landmark& l : graph_.landmarks) {
    std::int64_t c = l.achievers.empty() ? 0 : kInfinity;
    for (std::uint32_t u : l.achievers) c = std::min(c, relaxed_[u].base_cost);
    cost_.push_back(c);
  }
  words_ = words_for(graph_.landmarks.size());
  scratch_.assign(words_, 0);
}

Word* LandmarkCountHeuristic::reached(StateId id) {
  const std::size_t end = (static_cast<std::size_t>(id) + 1) * words_;
  if (reached_.size() < end) reached_.resize(std::max(end, 2 * reached_.size()), 0);
  return reached_.data() + static_cast<std::size_t>(id) * words_;
}

void LandmarkCountHeuristic::holding(const Word* s, Word* out) const {
  std::fill(out, out + words_, 0);
  for (FactId i = 0; i < graph_.landmarks.size(); ++i)
    if (prop_holds(s, graph_.landmarks[i].prop)) set_fact(out, i);
}

void LandmarkCountHeuristic::reached_initial(StateId id, const Word* s) {
  holding(s, reached(id));
}

void LandmarkCountHeuristic::reached_by(StateId parent, OpId, StateId child, const Word* s) {
  reached(std::max(parent, child));  // may move reached_: take pointers after
  const Word* p = reached(parent);
  Word* c = reached(child);
  std::copy(p, p + words_, c);
  // A landmark counts as reached when it holds and everything ordered before it was reached
  // on the way: made true too early, it will have to be made true again.
  for (FactId i = 0; i < graph_.landmarks.size(); ++i) {
    if (test_fact(p, i) || !prop_holds(s, graph_.landmarks[i].prop)) continue;
    const auto& before = graph_.landmarks[i].before;
    if (std::all_of(before.begin(), before.end(), [&](std::uint32_t j) { return test_fact(p, j); }))
      set_fact(c, i);
  }
}

std::int64_t LandmarkCountHeuristic::evaluate(const Word* s, std::vector<OpId>* preferred) {
  holding(s, scratch_.data());
  return count(scratch_.data(), s, preferred);
}

std::int64_t LandmarkCountHeuristic::evaluate_state(StateId id, const Word* s,
                                                    std::vector<OpId>* preferred) {
  return count(reached(id), s, preferred);
}

std::int64_t LandmarkCountHeuristic::count(const Word* r, const Word* s,
                                           std::vector<OpId>* preferred) {
  if (!graph_.relaxed_solvable) return kInfinity;
  const auto& lms = graph_.landmarks;
  // Needed again: reached, false now, and a goal or due just before a landmark still to come.
  std::vector<std::uint8_t>& again = needed_again_;
  again.assign(lms.size(), 0);
  for (FactId i = 0; i < lms.size(); ++i) {
    if (test_fact(r, i)) {
      if (lms[i].goal && !prop_holds(s, lms[i].prop)) again[i] = 1;
      continue;
    }
    for (std::uint32_t j : lms[i].just_before)
      if (test_fact(r, j) && !prop_holds(s, lms[j].prop)) again[j] = 1;
  }
  std::int64_t h = 0;
  for (FactId i = 0; i < lms.size(); ++i) {
    const bool open = !test_fact(r, i) || again[i];
    if (!open) continue;
    if (lms[i].achievers.empty()) return kInfinity;  // needed, and nothing makes it true
    h += cost_[i];
  }
  if (preferred) {
    for (FactId i = 0; i < lms.size(); ++i) {
      const bool due =
          !test_fact(r, i) && std::all_of(lms[i].before.begin(), lms[i].before.end(),
                                          [&](std::uint32_t j) { return test_fact(r, j); });
      if (!due && !again[i]) continue;
      for (std::uint32_t u : lms[i].achievers) {
        const RelaxedOperator& o = relaxed_[u];
        bool applicable = true;
        for (std::uint32_t k = o.pre_begin; k < o.pre_end && applicable; ++k)
          applicable = prop_holds(s, facts_[k]);
        if (applicable) preferred->push_back(o.op);
      }
    }
  }
  return h;
}

}  // namespace pileplan::planner::search
