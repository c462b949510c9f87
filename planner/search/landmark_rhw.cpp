// RHW landmarks (Richter, Helmert & Westphal 2008, as Fast Downward's lm_rhw builds them) over
// the propositions of the relaxation. From the goals backwards: for a landmark L not true at the
// start, a relaxed exploration that never makes L true tells which achievers of L can apply
// before L first holds (its first achievers); their shared preconditions are landmarks ordered
// greedy-necessarily before L, and a set of 2-4 propositions of one predicate that each first
// achiever needs one of is a disjunctive landmark, ordered likewise. What that exploration
// cannot reach is ordered naturally after L. Then reasonable orderings (Hoffmann et al. 2004, as
// FD approximates them) and the removal of cycles, weakest ordering first.
//
// The exploration runs over groups of relaxed operators with the same preconditions (as the
// relaxation heuristics do): a group's counter is shared, its members fire one by one, so that
// L's achievers can be left out.
#include <algorithm>
#include <deque>
#include <iterator>
#include <map>

#include "landmark_graph.h"

namespace pileplan::planner::search {

namespace {

using RelaxedOperator = RelaxationHeuristic::RelaxedOperator;

enum Edge : std::uint8_t { kReasonable = 1, kNatural = 2, kGreedyNecessary = 3 };

struct Node {
  std::vector<FactId> props;  // sorted
  bool goal = false;
  bool open = false;            // in the queue of landmarks to back-chain from
  bool explored = false;        // `unreached` is set
  std::vector<Word> unreached;  // propositions the exploration without this landmark missed
};

class Rhw {
 public:
  Rhw(std::size_t num_props, const std::vector<RelaxedOperator>& ops,
      const std::vector<FactId>& facts, const std::vector<FactId>& initial,
      const std::vector<FactId>& goals, const RhwInput& in)
      : n_(num_props), ops_(ops), facts_(facts), goals_(goals), in_(in) {
    init_.assign(n_, 0);
    for (FactId p : initial) init_[p] = 1;
    build_groups();
    reached_.assign(n_, 0);
    blocked_.assign(n_, 0);
    excluded_.assign(ops_.size(), 0);
    simple_of_.assign(n_, -1);
    disj_of_.assign(n_, -1);
  }

  LandmarkGraph run();

 private:
  void build_groups();
  // Relaxed reachability from the initial state without the relaxed operators that add one of
  // `props` (and with `props` never reached). Leaves reached_ and unsat_ behind.
  void explore(const std::vector<FactId>& props);
  bool first_achiever(std::uint32_t u) const { return unsat_[group_of_[u]] == 0; }
  void add_edge(std::uint32_t from, std::uint32_t to, Edge t);
  std::uint32_t new_node(std::vector<FactId> props);
  void found_simple(FactId a, std::uint32_t b, Edge t);
  void found_disjunctive(const std::vector<FactId>& a, std::uint32_t b, Edge t);
  void back_chain(std::uint32_t l);
  void forward_orders();
  bool interferes(std::uint32_t a, std::uint32_t b) const;
  void reasonable_orders();
  void remove_cycles();
  LandmarkGraph output() const;

  std::size_t n_;
  const std::vector<RelaxedOperator>& ops_;
  const std::vector<FactId>& facts_;
  const std::vector<FactId>& goals_;
  const RhwInput& in_;
  std::vector<std::uint8_t> init_;

  // Groups: members, preconditions (of the first member), and "precondition of" lists.
  std::vector<std::uint32_t> group_of_, member_begin_, members_, group_pre_begin_, group_pre_;
  std::vector<std::uint32_t> pre_of_begin_, pre_of_, add_of_begin_, add_of_;
  std::vector<std::int32_t> num_pre_, unsat_;
  std::vector<std::uint8_t> reached_, blocked_, excluded_, reachable_op_;
  std::vector<FactId> queue_;

  std::vector<Node> nodes_;
  std::vector<std::int32_t> simple_of_, disj_of_;  // proposition -> node, -1 if none
  std::map<std::pair<std::uint32_t, std::uint32_t>, Edge> edges_;  // (from, to): sorted
  std::deque<std::uint32_t> open_;
};

void Rhw::build_groups() {
  std::vector<std::uint32_t> order(ops_.size());
  for (std::uint32_t u = 0; u < order.size(); ++u) order[u] = u;
  auto pre_less = [&](std::uint32_t a, std::uint32_t b) {
    const RelaxedOperator& x = ops_[a];
    const RelaxedOperator& y = ops_[b];
    return std::lexicographical_compare(facts_.begin() + x.pre_begin, facts_.begin() + x.pre_end,
                                        facts_.begin() + y.pre_begin, facts_.begin() + y.pre_end);
  };
  std::stable_sort(order.begin(), order.end(), pre_less);
  group_of_.assign(ops_.size(), 0);
  for (std::uint32_t i = 0; i < order.size(); ++i) {
    const std::uint32_t u = order[i];
    if (i == 0 || pre_less(order[i - 1], u)) {
      member_begin_.push_back(i);
      group_pre_begin_.push_back(static_cast<std::uint32_t>(group_pre_.size()));
      group_pre_.insert(group_pre_.end(), facts_.begin() + ops_[u].pre_begin,
                        facts_.begin() + ops_[u].pre_end);
      num_pre_.push_back(static_cast<std::int32_t>(ops_[u].pre_end - ops_[u].pre_begin));
    }
    group_of_[u] = static_cast<std::uint32_t>(member_begin_.size() - 1);
  }
  members_ = std::move(order);
  member_begin_.push_back(static_cast<std::uint32_t>(members_.size()));
  group_pre_begin_.push_back(static_cast<std::uint32_t>(group_pre_.size()));
  // Compressed lists: proposition -> groups needing it, proposition -> operators adding it.
  auto compress = [&](auto each, std::vector<std::uint32_t>& begin,
                      std::vector<std::uint32_t>& list) {
    begin.assign(n_ + 1, 0);
    each([&](FactId p, std::uint32_t) { ++begin[p + 1]; });
    for (std::size_t p = 0; p < n_; ++p) begin[p + 1] += begin[p];
    list.resize(begin.back());
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    each([&](FactId p, std::uint32_t x) { list[fill[p]++] = x; });
  };
  const auto num_groups = static_cast<std::uint32_t>(num_pre_.size());
  compress(
      [&](auto f) {
        for (std::uint32_t g = 0; g < num_groups; ++g)
          for (std::uint32_t k = group_pre_begin_[g]; k < group_pre_begin_[g + 1]; ++k)
            f(group_pre_[k], g);
      },
      pre_of_begin_, pre_of_);
  compress(
      [&](auto f) {
        for (std::uint32_t u = 0; u < ops_.size(); ++u)
          for (std::uint32_t k = ops_[u].eff_begin; k < ops_[u].eff_end; ++k) f(facts_[k], u);
      },
      add_of_begin_, add_of_);
}

void Rhw::explore(const std::vector<FactId>& props) {
  for (FactId p : props) {
    blocked_[p] = 1;
    for (std::uint32_t k = add_of_begin_[p]; k < add_of_begin_[p + 1]; ++k)
      excluded_[add_of_[k]] = 1;
  }
  std::fill(reached_.begin(), reached_.end(), 0);
  unsat_ = num_pre_;
  queue_.clear();
  auto reach = [&](FactId p) {
    if (reached_[p] || blocked_[p]) return;
    reached_[p] = 1;
    queue_.push_back(p);
  };
  auto fire = [&](std::uint32_t g) {
    for (std::uint32_t i = member_begin_[g]; i < member_begin_[g + 1]; ++i) {
      const std::uint32_t u = members_[i];
      if (excluded_[u]) continue;
      for (std::uint32_t k = ops_[u].eff_begin; k < ops_[u].eff_end; ++k) reach(facts_[k]);
    }
  };
  for (FactId p = 0; p < n_; ++p)
    if (init_[p]) reach(p);
  for (std::uint32_t g = 0; g < num_pre_.size(); ++g)
    if (num_pre_[g] == 0) fire(g);
  for (std::size_t i = 0; i < queue_.size(); ++i) {
    const FactId p = queue_[i];
    for (std::uint32_t k = pre_of_begin_[p]; k < pre_of_begin_[p + 1]; ++k)
      if (--unsat_[pre_of_[k]] == 0) fire(pre_of_[k]);
  }
  for (FactId p : props) {
    blocked_[p] = 0;
    for (std::uint32_t k = add_of_begin_[p]; k < add_of_begin_[p + 1]; ++k)
      excluded_[add_of_[k]] = 0;
  }
}

// As FD's edge_add: a stronger ordering replaces a weaker one; a reasonable ordering gives way
// to a stronger one the other way and replaces a weaker one.
void Rhw::add_edge(std::uint32_t from, std::uint32_t to, Edge t) {
  if (from == to) return;
  if (t == kReasonable) {
    const auto back = edges_.find({to, from});
    if (back != edges_.end()) {
      if (back->second > t) return;
      edges_.erase(back);
    }
  }
  auto [it, inserted] = edges_.emplace(std::pair{from, to}, t);
  if (!inserted && it->second < t) it->second = t;
}

std::uint32_t Rhw::new_node(std::vector<FactId> props) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  Node node;
  node.props = std::move(props);
  node.open = true;
  for (FactId p : node.props)
    (node.props.size() == 1 ? simple_of_ : disj_of_)[p] = static_cast<std::int32_t>(id);
  nodes_.push_back(std::move(node));
  open_.push_back(id);
  return id;
}

void Rhw::found_simple(FactId a, std::uint32_t b, Edge t) {
  if (simple_of_[a] >= 0) {
    add_edge(static_cast<std::uint32_t>(simple_of_[a]), b, t);
    return;
  }
  if (disj_of_[a] >= 0) {
    // A simple landmark says more than a disjunctive one holding it: the disjunction becomes
    // {a}. Its orderings to others do not hold for a alone, so they go; it is back-chained
    // again.
    const auto d = static_cast<std::uint32_t>(disj_of_[a]);
    for (FactId q : nodes_[d].props) disj_of_[q] = -1;
    nodes_[d].props = {a};
    simple_of_[a] = static_cast<std::int32_t>(d);
    edges_.erase(edges_.lower_bound({d, 0}), edges_.lower_bound({d + 1, 0}));
    add_edge(d, b, t);
    if (!nodes_[d].open) {
      nodes_[d].open = true;
      open_.push_back(d);
    }
    return;
  }
  add_edge(new_node({a}), b, t);
}

void Rhw::found_disjunctive(const std::vector<FactId>& a, std::uint32_t b, Edge t) {
  for (FactId q : a)
    if (init_[q] || simple_of_[q] >= 0) return;  // true at the start, or a part already known
  for (FactId q : a) {
    if (disj_of_[q] < 0) continue;
    const auto d = static_cast<std::uint32_t>(disj_of_[q]);
    if (nodes_[d].props == a) add_edge(d, b, t);
    return;  // the same one, or one that overlaps: not added
  }
  add_edge(new_node(a), b, t);
}

void Rhw::back_chain(std::uint32_t l) {
  const std::vector<FactId> props = nodes_[l].props;
  explore(props);
  std::vector<std::uint32_t> first;
  for (FactId p : props)
    for (std::uint32_t k = add_of_begin_[p]; k < add_of_begin_[p + 1]; ++k)
      if (first_achiever(add_of_[k])) first.push_back(add_of_[k]);
  std::sort(first.begin(), first.end());
  first.erase(std::unique(first.begin(), first.end()), first.end());
  Node& node = nodes_[l];
  node.explored = true;
  node.unreached.assign(words_for(n_), 0);
  for (FactId p = 0; p < n_; ++p)
    if (!reached_[p]) set_fact(node.unreached.data(), p);
  if (first.empty()) return;
  // Shared preconditions: landmarks, true just before L is first made true.
  std::vector<FactId> shared(facts_.begin() + ops_[first[0]].pre_begin,
                             facts_.begin() + ops_[first[0]].pre_end),
      meet;
  for (std::size_t i = 1; i < first.size() && !shared.empty(); ++i) {
    meet.clear();
    std::set_intersection(shared.begin(), shared.end(), facts_.begin() + ops_[first[i]].pre_begin,
                          facts_.begin() + ops_[first[i]].pre_end, std::back_inserter(meet));
    shared.swap(meet);
  }
  for (FactId q : shared) found_simple(q, l, kGreedyNecessary);
  // Disjunctive preconditions: per class, the preconditions not yet simple landmarks; a class
  // that every first achiever needs one of gives a disjunction.
  struct Candidate {
    std::int32_t cls;
    std::uint32_t achiever;
    FactId prop;
    auto operator<=>(const Candidate&) const = default;
  };
  std::vector<Candidate> cands;
  for (std::uint32_t i = 0; i < first.size(); ++i)
    for (std::uint32_t k = ops_[first[i]].pre_begin; k < ops_[first[i]].pre_end; ++k) {
      const FactId q = facts_[k];
      if (in_.disjunction_class[q] >= 0 && simple_of_[q] < 0)
        cands.push_back({in_.disjunction_class[q], i, q});
    }
  std::sort(cands.begin(), cands.end());
  std::vector<FactId> set;
  for (std::size_t i = 0; i < cands.size();) {
    std::size_t j = i, achievers = 0;
    set.clear();
    for (; j < cands.size() && cands[j].cls == cands[i].cls; ++j) {
      if (j == i || cands[j].achiever != cands[j - 1].achiever) ++achievers;
      set.push_back(cands[j].prop);
    }
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    // As FD: at most 4 propositions, larger ones say little and cost much.
    if (achievers == first.size() && set.size() > 1 && set.size() < 5)
      found_disjunctive(set, l, kGreedyNecessary);
    i = j;
  }
}

// L before X when X cannot be reached without L and no operator adds both.
void Rhw::forward_orders() {
  std::vector<std::uint8_t> adds_l;
  std::vector<OpId> marked;
  for (std::uint32_t l = 0; l < nodes_.size(); ++l) {
    if (!nodes_[l].explored) continue;
    for (FactId p : nodes_[l].props)
      for (std::uint32_t k = add_of_begin_[p]; k < add_of_begin_[p + 1]; ++k) {
        const OpId o = ops_[add_of_[k]].op;
        if (o >= adds_l.size()) adds_l.resize(o + 1, 0);
        adds_l[o] = 1;
        marked.push_back(o);
      }
    for (FactId x = 0; x < n_; ++x) {
      if (simple_of_[x] < 0 || !test_fact(nodes_[l].unreached.data(), x)) continue;
      if (std::binary_search(nodes_[l].props.begin(), nodes_[l].props.end(), x)) continue;
      bool both = false;
      for (std::uint32_t k = add_of_begin_[x]; k < add_of_begin_[x + 1] && !both; ++k) {
        const OpId o = ops_[add_of_[k]].op;
        both = o < adds_l.size() && adds_l[o];
      }
      if (!both) add_edge(l, static_cast<std::uint32_t>(simple_of_[x]), kNatural);
    }
    for (OpId o : marked) adds_l[o] = 0;
    marked.clear();
  }
}

LandmarkGraph Rhw::run() {
  LandmarkGraph g;
  explore({});
  for (FactId p : goals_)
    if (!reached_[p]) g.relaxed_solvable = false;
  if (!g.relaxed_solvable) return g;
  reachable_op_.assign(ops_.size(), 0);
  for (std::uint32_t u = 0; u < ops_.size(); ++u) reachable_op_[u] = first_achiever(u);
  for (FactId p : goals_) {
    if (simple_of_[p] < 0) new_node({p});
    nodes_[static_cast<std::size_t>(simple_of_[p])].goal = true;
  }
  while (!open_.empty()) {
    const std::uint32_t l = open_.front();
    open_.pop_front();
    nodes_[l].open = false;
    const auto& props = nodes_[l].props;
    if (std::none_of(props.begin(), props.end(), [&](FactId p) { return init_[p] != 0; }))
      back_chain(l);
  }
  forward_orders();
  reasonable_orders();
  remove_cycles();
  return output();
}

// Hoffmann et al.'s interference, with the mutexes this task has: a proposition and its
// complement. a interferes with b (achieving b before a means b is lost again on the way to a)
// if a and b are complementary, or every operator that adds a makes b false.
bool Rhw::interferes(std::uint32_t a, std::uint32_t b) const {
  const FactId pa = nodes_[a].props[0], pb = nodes_[b].props[0];
  if (pa == pb) return false;
  if (in_.complement[pa] == static_cast<std::int64_t>(pb)) return true;
  if (add_of_begin_[pa] == add_of_begin_[pa + 1]) return false;
  for (std::uint32_t k = add_of_begin_[pa]; k < add_of_begin_[pa + 1]; ++k) {
    const auto& f = in_.falsified[ops_[add_of_[k]].op];
    if (!std::binary_search(f.begin(), f.end(), pb)) return false;
  }
  return true;
}

// FD's approximate_reasonable_orderings: a goal G is reasonably after every landmark that
// interferes with it; any other simple landmark P is reasonably after the interfering natural
// ancestors of the other parents of the landmarks P is greedy-necessarily before.
void Rhw::reasonable_orders() {
  const auto num = static_cast<std::uint32_t>(nodes_.size());
  std::vector<std::vector<std::uint32_t>> parents(num), gn_children(num);
  for (const auto& [e, t] : edges_) {
    if (t >= kNatural) parents[e.second].push_back(e.first);
    if (t == kGreedyNecessary) gn_children[e.first].push_back(e.second);
  }
  auto simple = [&](std::uint32_t i) { return nodes_[i].props.size() == 1; };
  std::vector<std::uint8_t> seen(num, 0);
  std::vector<std::uint32_t> interesting;
  for (std::uint32_t p = 0; p < num; ++p) {
    if (!simple(p) || init_[nodes_[p].props[0]]) continue;
    if (nodes_[p].goal) {
      for (std::uint32_t q = 0; q < num; ++q)
        if (q != p && simple(q) && interferes(q, p)) add_edge(q, p, kReasonable);
      continue;
    }
    interesting.clear();
    auto take = [&](std::uint32_t q) {
      if (!seen[q]) {
        seen[q] = 1;
        interesting.push_back(q);
      }
    };
    for (std::uint32_t c : gn_children[p])
      for (std::uint32_t q : parents[c]) {
        if (q == p || !simple(q)) continue;
        // q and its natural ancestors.
        std::size_t from = interesting.size();
        take(q);
        for (std::size_t i = from; i < interesting.size(); ++i)
          for (std::uint32_t r : parents[interesting[i]]) take(r);
      }
    std::sort(interesting.begin(), interesting.end());
    for (std::uint32_t q : interesting) {
      seen[q] = 0;
      if (q != p && simple(q) && interferes(q, p)) add_edge(q, p, kReasonable);
    }
  }
}

// Orderings in a cycle cannot all be obeyed: drop the weakest on each cycle found (the last
// reasonable one on it, as FD does; else the last natural one).
void Rhw::remove_cycles() {
  const auto num = static_cast<std::uint32_t>(nodes_.size());
  std::vector<std::vector<std::uint32_t>> children(num);
  std::vector<std::uint8_t> colour(num);  // 0 new, 1 on the stack, 2 done
  std::vector<std::pair<std::uint32_t, std::size_t>> stack;
  for (;;) {
    for (auto& c : children) c.clear();
    for (const auto& [e, t] : edges_) children[e.first].push_back(e.second);
    std::fill(colour.begin(), colour.end(), 0);
    bool removed = false;
    for (std::uint32_t root = 0; root < num && !removed; ++root) {
      if (colour[root]) continue;
      stack.assign(1, {root, 0});
      colour[root] = 1;
      while (!stack.empty() && !removed) {
        auto& [v, next] = stack.back();
        if (next == children[v].size()) {
          colour[v] = 2;
          stack.pop_back();
          continue;
        }
        const std::uint32_t w = children[v][next++];
        if (colour[w] == 0) {
          colour[w] = 1;
          stack.push_back({w, 0});
        } else if (colour[w] == 1) {
          // The cycle: the stack from w to v, then v -> w.
          std::size_t i = stack.size();
          while (stack[i - 1].first != w) --i;
          std::pair<std::uint32_t, std::uint32_t> weakest{};
          Edge weakest_type = kGreedyNecessary;
          bool any = false;
          for (std::size_t k = i - 1; k < stack.size(); ++k) {
            const std::uint32_t from = stack[k].first;
            const std::uint32_t to = k + 1 < stack.size() ? stack[k + 1].first : w;
            const Edge t = edges_.at({from, to});
            if (!any || t <= weakest_type) {
              weakest = {from, to};
              weakest_type = t;
              any = true;
            }
          }
          edges_.erase(weakest);
          removed = true;
        }
      }
    }
    if (!removed) return;
  }
}

LandmarkGraph Rhw::output() const {
  LandmarkGraph g;
  std::vector<std::uint32_t> order(nodes_.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return nodes_[a].props < nodes_[b].props; });
  std::vector<std::uint32_t> index(nodes_.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) index[order[i]] = i;
  for (std::uint32_t i : order) {
    const Node& node = nodes_[i];
    Landmark l;
    l.props = node.props;
    l.prop = node.props[0];
    l.goal = node.goal;
    l.initial =
        std::any_of(node.props.begin(), node.props.end(), [&](FactId p) { return init_[p] != 0; });
    for (FactId p : node.props)
      for (std::uint32_t k = add_of_begin_[p]; k < add_of_begin_[p + 1]; ++k)
        if (reachable_op_[add_of_[k]]) l.achievers.push_back(add_of_[k]);
    std::sort(l.achievers.begin(), l.achievers.end());
    l.achievers.erase(std::unique(l.achievers.begin(), l.achievers.end()), l.achievers.end());
    g.landmarks.push_back(std::move(l));
  }
  for (const auto& [e, t] : edges_) {
    Landmark& to = g.landmarks[index[e.second]];
    const std::uint32_t from = index[e.first];
    if (t == kReasonable) {
      to.reasonable_before.push_back(from);
      continue;
    }
    to.before.push_back(from);
    if (t == kGreedyNecessary && !to.initial) to.just_before.push_back(from);
  }
  for (Landmark& l : g.landmarks) {
    std::sort(l.before.begin(), l.before.end());
    std::sort(l.just_before.begin(), l.just_before.end());
    std::sort(l.reasonable_before.begin(), l.reasonable_before.end());
  }
  return g;
}

}  // namespace

LandmarkGraph rhw_landmarks(std::size_t num_props, const std::vector<RelaxedOperator>& ops,
                            const std::vector<FactId>& facts, const std::vector<FactId>& initial,
                            const std::vector<FactId>& goals, const RhwInput& in) {
  return Rhw(num_props, ops, facts, initial, goals, in).run();
}

}  // namespace pileplan::planner::search
