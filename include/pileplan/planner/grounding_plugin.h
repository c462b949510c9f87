// The planner's interface to a source of facts about the world, such as pileplan's geometric
// grounding (support analysis + bimanual IK). The planner knows nothing of geometry: it asks the
// plugin for objects and facts, and whether a safe bimanual step is feasible.
#pragma once

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace pileplan::planner {

struct PluginObject {
  std::string name;  // a PDDL object name
  std::string type;  // a type of the domain
};

enum class Certainty { kTrue, kUncertain };

// An initial fact. Facts the plugin does not list are false.
struct PluginFact {
  std::string predicate;
  std::vector<std::string> args;
  Certainty certainty = Certainty::kTrue;
};

// A safe bimanual step the planner considers: the ground action `action(args)` executed by
// `acting_hand` (the action's hand argument; empty when it has none) while `securing_hand`
// secures `secured`, the object that might fall if the uncertain atom `(predicate supporter
// secured)` is true.
// "(action arg ...)".
inline std::string ipc_step(const std::string& action, const std::vector<std::string>& args) {
  std::string s = "(" + action;
  for (const auto& a : args) s += " " + a;
  return s + ")";
}

struct SafeStepQuery {
  std::string action;
  std::vector<std::string> args;
  std::string acting_hand;
  std::string securing_hand;
  std::string supporter;  // the object the action moves, which may hold `secured` from above
  std::string secured;

  auto key() const {
    return std::tie(action, args, acting_hand, securing_hand, supporter, secured);
  }
  std::string ipc() const { return ipc_step(action, args); }  // the step made safe
  friend bool operator<(const SafeStepQuery& a, const SafeStepQuery& b) {
    return a.key() < b.key();
  }
  friend bool operator==(const SafeStepQuery& a, const SafeStepQuery& b) {
    return a.key() == b.key();
  }
};

// A plain step (no hand secures anything): the ground action `action(args)` executed by
// `acting_hand`, the action's hand argument.
struct StepQuery {
  std::string action;
  std::vector<std::string> args;
  std::string acting_hand;

  auto key() const { return std::tie(action, args, acting_hand); }
  std::string ipc() const { return ipc_step(action, args); }  // "(lift a b right)"
  friend bool operator<(const StepQuery& a, const StepQuery& b) { return a.key() < b.key(); }
  friend bool operator==(const StepQuery& a, const StepQuery& b) { return a.key() == b.key(); }
};

// Another way to take a step, on conditions of its own (pileplan's: from another stand of the
// robot). The planner makes one operator per way, so that a plan can take whichever way its
// state allows: one way's conditions may close a cycle ("a needs b away, b needs a away") that
// another's does not.
struct StepAlternative {
  std::vector<PluginFact> needs;
  std::string details;
  std::string reason;
};

struct StepAnnotation {
  bool applicable = false;
  std::string reason;   // why not (or a note why yes), for people
  std::string details;  // attached to the plan step as is (pileplan's plugin writes JSON)
  // Facts that must hold for the step to be feasible (e.g. an object in the way put away
  // first), in the domain's vocabulary: the planner adds them to the step's precondition.
  std::vector<PluginFact> needs;
  // Other ways to take the step when this one has conditions (only when `applicable`).
  std::vector<StepAlternative> alternatives;
};

// For a plugin that finds several ways: orders `a.alternatives` by their number of conditions
// (stable) and drops each that needs all that `a` or a kept alternative needs (it adds nothing
// a plan could use). `a` itself should be a way with the fewest conditions.
inline void drop_dominated_ways(StepAnnotation& a) {
  using Facts = std::set<std::pair<std::string, std::vector<std::string>>>;
  auto facts = [](const std::vector<PluginFact>& needs) {
    Facts out;
    for (const auto& f : needs) out.insert({f.predicate, f.args});
    return out;
  };
  std::stable_sort(a.alternatives.begin(), a.alternatives.end(),
                   [](const auto& x, const auto& y) { return x.needs.size() < y.needs.size(); });
  std::vector<Facts> kept{facts(a.needs)};
  std::vector<StepAlternative> out;
  for (auto& w : a.alternatives) {
    Facts f = facts(w.needs);
    if (std::any_of(kept.begin(), kept.end(), [&](const Facts& k) {
          return std::includes(f.begin(), f.end(), k.begin(), k.end());
        }))
      continue;
    kept.push_back(std::move(f));
    out.push_back(std::move(w));
  }
  a.alternatives = std::move(out);
}

class GroundingPlugin {
 public:
  virtual ~GroundingPlugin() = default;
  virtual std::vector<PluginObject> objects() const = 0;
  virtual std::vector<PluginFact> initial_facts() const = 0;
  // Whether the safe step can be executed. The geometry a plugin reasons about does not change
  // with the symbolic state (objects keep their perceived poses), so the answer depends on the
  // query alone: the planner asks once per ground variant, when it builds the task, or (behind
  // DeferredChecks, deferred_checks.h) only for the variants a plan uses.
  virtual StepAnnotation check_safe_step(const SafeStepQuery& query) = 0;
  // Whether a plain step can be executed (the acting hand reaches it); asked once per ground
  // action with a hand argument, when the planner builds the task. An inapplicable step is
  // left out of the task. A plugin that does not check plain steps keeps them all.
  virtual StepAnnotation check_step(const StepQuery&) {
    StepAnnotation a;
    a.applicable = true;
    return a;
  }
  // The steps about to be asked (each one not asked yet): a plugin may check them all at
  // once, e.g. in parallel, and answer the asks from what it found. The answers must be those
  // that asking one by one gives. A plugin that does not is asked one by one.
  virtual void prepare(const std::vector<StepQuery>& /*plain*/,
                       const std::vector<SafeStepQuery>& /*safe*/) {}
};

// A prepare() passed on by a plugin in front of `inner` (a cache): only the steps it cannot
// answer itself (`known` false), and nothing when it can answer all.
template <class KnownPlain, class KnownSafe>
void prepare_unknown(GroundingPlugin& inner, const std::vector<StepQuery>& plain,
                     const std::vector<SafeStepQuery>& safe, KnownPlain known_plain,
                     KnownSafe known_safe) {
  std::vector<StepQuery> p;
  std::vector<SafeStepQuery> s;
  for (const auto& q : plain)
    if (!known_plain(q)) p.push_back(q);
  for (const auto& q : safe)
    if (!known_safe(q)) s.push_back(q);
  if (!p.empty() || !s.empty()) inner.prepare(p, s);
}

// Remembers every answer, so that no query (and no IK problem) is solved twice.
class CachingPlugin : public GroundingPlugin {
 public:
  explicit CachingPlugin(GroundingPlugin& inner) : inner_(inner) {}
  std::vector<PluginObject> objects() const override { return inner_.objects(); }
  std::vector<PluginFact> initial_facts() const override { return inner_.initial_facts(); }
  StepAnnotation check_safe_step(const SafeStepQuery& q) override {
    auto it = cache_.find(q);
    if (it != cache_.end()) {
      ++hits_;
      return it->second;
    }
    return cache_.emplace(q, inner_.check_safe_step(q)).first->second;
  }
  StepAnnotation check_step(const StepQuery& q) override {
    auto it = step_cache_.find(q);
    if (it != step_cache_.end()) {
      ++hits_;
      return it->second;
    }
    return step_cache_.emplace(q, inner_.check_step(q)).first->second;
  }
  void prepare(const std::vector<StepQuery>& plain,
               const std::vector<SafeStepQuery>& safe) override {
    prepare_unknown(
        inner_, plain, safe, [&](const StepQuery& q) { return step_cache_.count(q) > 0; },
        [&](const SafeStepQuery& q) { return cache_.count(q) > 0; });
  }
  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return cache_.size(); }
  std::size_t queries() const { return cache_.size() + step_cache_.size(); }  // distinct ones

 private:
  GroundingPlugin& inner_;
  std::map<SafeStepQuery, StepAnnotation> cache_;
  std::map<StepQuery, StepAnnotation> step_cache_;
  std::size_t hits_ = 0;
};

}  // namespace pileplan::planner
