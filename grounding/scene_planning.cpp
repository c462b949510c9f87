#include "pileplan/grounding/scene_planning.h"

#include <algorithm>

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "json_util.h"
#include "pileplan/grounding/robot_stands.h"
#include "pileplan/planner/deferred_checks.h"
#include "pileplan/planner/ground_validate.h"
#include "pileplan/planner/plugin_task.h"

namespace pileplan::grounding {

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The pile plugin, with its safe-step answers looked up in and added to a cache that outlives
// the task.
class SceneCachingPlugin : public planner::GroundingPlugin {
 public:
  SceneCachingPlugin(planner::GroundingPlugin& inner, const Scene& scene, SafeStepCache& cache)
      : inner_(inner), scene_(scene), cache_(cache) {}
  std::vector<planner::PluginObject> objects() const override { return inner_.objects(); }
  std::vector<planner::PluginFact> initial_facts() const override { return inner_.initial_facts(); }
  planner::StepAnnotation check_safe_step(const planner::SafeStepQuery& q) override {
    const std::string k = key(q);
    if (auto it = cache_.answers.find(k); it != cache_.answers.end()) {
      ++cache_.hits;
      return it->second;
    }
    return cache_.answers.emplace(k, inner_.check_safe_step(q)).first->second;
  }
  planner::StepAnnotation check_step(const planner::StepQuery& q) override {
    const std::string k = key(q);
    if (auto it = cache_.answers.find(k); it != cache_.answers.end()) {
      ++cache_.hits;
      return it->second;
    }
    return cache_.answers.emplace(k, inner_.check_step(q)).first->second;
  }
  void prepare(const std::vector<planner::StepQuery>& plain,
               const std::vector<planner::SafeStepQuery>& safe) override {
    auto known = [&](const auto& q) { return cache_.answers.count(key(q)) > 0; };
    planner::prepare_unknown(inner_, plain, safe, known, known);
  }

 private:
  std::string key(const planner::SafeStepQuery& q) const {
    std::string k = q.action;
    for (const auto& a : q.args) k += " " + a;
    k += "|" + q.acting_hand + "|" + q.securing_hand + "|" + pose_key(q.supporter) + "|" +
         pose_key(q.secured);
    // The other objects are obstacles of the arms: their poses are part of the question.
    for (const auto& o : scene_.objects) k += "|" + pose_key(lower(o.id));
    return k;
  }
  // A plain step's reach depends on its target's pose and on every object that may be in the
  // way: keyed by the whole scene's poses.
  std::string key(const planner::StepQuery& q) const {
    std::string k = "step|" + q.action;
    for (const auto& a : q.args) k += " " + a;
    k += "|" + q.acting_hand;
    for (const auto& o : scene_.objects) k += "|" + pose_key(lower(o.id));
    return k;
  }
  // The object's name and its pose on a grid of 1 mm and 0.001 (quaternion components).
  std::string pose_key(const std::string& name) const {
    std::string k = name;
    for (const auto& o : scene_.objects) {
      if (lower(o.id) != name) continue;
      Eigen::Quaterniond q = o.orientation.normalized();
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      for (int i = 0; i < 3; ++i) k += " " + std::to_string(std::llround(o.position[i] * 1e3));
      for (int i = 0; i < 4; ++i) k += " " + std::to_string(std::llround(q.coeffs()[i] * 1e3));
      break;
    }
    return k;
  }

  planner::GroundingPlugin& inner_;
  const Scene& scene_;
  SafeStepCache& cache_;
};

}  // namespace

std::string clear_goal(const Scene& scene) {
  // The names the pile plugin declares: lower-case ids of the movable (non-static) objects.
  std::string goal = "(and";
  for (const auto& o : scene.objects)
    if (!o.is_static) goal += " (away " + lower(o.id) + ")";
  return goal + ")";
}

SceneTask build_scene_task(const planner::Domain& domain, const Scene& scene,
                           const SupportGraph& graph, const RobotModel& robot,
                           const BimanualConfig& config, const ScenePlanningOptions& o) {
  // A clearing task's domain without the actions it does without: no steps of them, no checks.
  std::optional<planner::Domain> cleared;
  if (o.clear && !o.clear_left_out.empty()) {
    cleared = domain;
    auto& acts = cleared->actions;
    acts.erase(std::remove_if(acts.begin(), acts.end(),
                              [&](const auto& a) { return o.clear_left_out.count(a.name) > 0; }),
               acts.end());
  }
  const planner::Domain& task_domain = cleared ? *cleared : domain;
  std::vector<Eigen::Isometry3d> stands{o.base_in_world};
  stands.insert(stands.end(), o.other_stands.begin(), o.other_stands.end());
  StandsPlugin pile(std::move(stands), [&](const Eigen::Isometry3d& base) {
    return std::make_unique<PilePlugin>(scene, graph, robot, config, o.ik, base, o.plugin);
  });
  std::optional<SceneCachingPlugin> cached;
  if (o.cache) cached.emplace(pile, scene, *o.cache);
  planner::CachingPlugin plugin(cached ? static_cast<planner::GroundingPlugin&>(*cached) : pile);
  SceneTask st;
  st.goal = o.clear ? clear_goal(scene) : o.goal;
  auto build = [&](planner::GroundingPlugin& p) {
    return planner::build_plugin_task(task_domain, p, st.goal, "--goal", o.extra_problem_text,
                                      o.extra_problem_file, o.limits);
  };
  planner::PluginTask pt;
  if (o.defer_checks) {
    // The rest of a plan being executed is checked first: when it still holds, it stays.
    planner::CandidatePlan candidate;
    if (!o.candidate_plan.empty())
      candidate = [&](const planner::PluginTask& t) -> std::optional<std::vector<std::size_t>> {
        std::vector<std::size_t> ops;
        if (!map_scene_plan_steps(t.task, t.expansion, o.candidate_plan, ops)) return std::nullopt;
        return ops;
      };
    planner::DeferredTask d =
        planner::build_with_deferred_checks(build, plugin, o.search, candidate);
    pt = std::move(d.task);
    st.searches = d.searches;
    st.checked_steps = d.checked;
    st.unchecked_steps = d.unchecked;
  } else {
    pt = build(plugin);
    st.checked_steps = plugin.queries();
  }
  st.task = std::move(pt.task);
  st.expansion = std::move(pt.expansion);
  st.uncertain_facts = pt.uncertain.size();
  st.ik_solves = pile.ik_solves();
  return st;
}

namespace {

// A plan step and the ground operator that is the same step in another task.
std::string step_key(const std::string& ipc, bool safe, const std::string& securing,
                     const std::string& secured) {
  return safe ? ipc + " secured by " + securing + " " + secured : ipc;
}

// The way a step's details name: its grasp point and stand ("" in details that are no JSON).
std::string way_of(const std::string& details) {
  const auto d = nlohmann::json::parse(details, nullptr, false);
  if (d.is_discarded() || !d.is_object()) return "";
  std::string w;
  if (d.contains("grasp")) w += "grasp " + d["grasp"].dump();
  if (d.contains("stand") && d["stand"].is_object() && d["stand"].contains("index"))
    w += " stand " + d["stand"]["index"].dump();
  return w;
}

}  // namespace

bool map_scene_plan_steps(const planner::GroundTask& task, const planner::SafeExpansion& expansion,
                          const std::vector<ScenePlanStep>& steps, std::vector<std::size_t>& ops) {
  // A step may have several operators, one per way of taking it (StepAnnotation::alternatives).
  std::map<std::string, std::vector<std::size_t>> index;
  for (std::size_t i = 0; i < task.operators.size(); ++i) {
    const auto& op = task.operators[i];
    const planner::SafeVariant* v = expansion.find(i);
    index[step_key(op.ipc_string(), v != nullptr, v ? v->securing_hand : "", v ? v->secured : "")]
        .push_back(i);
  }
  auto details_of = [&](std::size_t i) -> std::string {
    if (const planner::SafeVariant* v = expansion.find(i)) return v->details;
    const auto d = expansion.step_details.find(i);
    return d == expansion.step_details.end() ? "" : d->second;
  };
  ops.clear();
  for (const auto& s : steps) {
    const auto it = index.find(step_key(s.ipc(), s.safe, s.securing_hand, s.secured));
    if (it == index.end()) return false;
    // Of its ways, one that can run after the steps before it, the step's own way first (the
    // same grasp point and stand); none, and the first, which the plan's check then refuses.
    std::vector<std::size_t> ways = it->second;
    std::size_t chosen = ways.front();
    if (ways.size() > 1) {
      const std::string own = way_of(s.details);
      std::stable_partition(ways.begin(), ways.end(),
                            [&](std::size_t op) { return way_of(details_of(op)) == own; });
      for (std::size_t op : ways) {
        ops.push_back(op);
        const bool runs = planner::validate_ground_plan(task, ops).failed_step < 0;
        ops.pop_back();
        if (runs) {
          chosen = op;
          break;
        }
      }
    }
    ops.push_back(chosen);
  }
  return true;
}

std::string ScenePlanStep::ipc() const {
  std::string s = "(" + action;
  for (const auto& a : arguments) s += " " + a;
  return s + ")";
}

std::vector<ScenePlanStep> scene_plan_steps(const planner::GroundTask& task,
                                            const planner::SafeExpansion& expansion,
                                            const std::vector<std::size_t>& plan) {
  std::vector<ScenePlanStep> steps;
  for (std::size_t op : plan) {
    const auto& o = task.operators[op];
    if (o.auxiliary) continue;
    ScenePlanStep s;
    s.action = o.name;
    s.arguments = o.args;
    if (const planner::SafeVariant* v = expansion.find(op)) {
      s.safe = true;
      s.acting_hand = v->acting_hand;
      s.securing_hand = v->securing_hand;
      s.supporter = v->supporter;
      s.secured = v->secured;
      s.details = v->details;
    } else if (auto d = expansion.step_details.find(op); d != expansion.step_details.end()) {
      s.details = d->second;  // a plain step the plugin checked: its poses and clearance
    }
    steps.push_back(std::move(s));
  }
  return steps;
}

ScenePlan plan_scene(const SceneTask& t, const planner::SearchOptions& search) {
  ScenePlan p;
  p.result = planner::plan(t.task, search);
  if (p.result.status != planner::PlanStatus::kSolved) return p;
  // Every plan is checked against the determinised task it was searched in.
  const auto check = planner::validate_ground_plan(t.task, p.result.plan);
  if (!check.valid) throw std::logic_error("plan fails its own task: " + check.message);
  p.steps = scene_plan_steps(t.task, t.expansion, p.result.plan);
  return p;
}

std::string scene_plan_to_text(const std::vector<ScenePlanStep>& steps, std::int64_t cost,
                               bool general_cost) {
  std::ostringstream out;
  for (const auto& s : steps) {
    if (s.safe) {
      const auto d = nlohmann::json::parse(s.details);
      out << "; safe bimanual step (branch point): " << s.acting_hand << " hand acts, "
          << s.securing_hand << " hand secures " << s.secured << "; IK joints";
      for (double q : d["ik"]["joint_values"]) out << " " << std::round(q * 1e4) / 1e4;
      out << "\n";
    }
    if (!s.details.empty()) {
      // A step from another side of the table (--walk-around): where the robot stands for it.
      const auto d = nlohmann::json::parse(s.details, nullptr, false);
      if (d.is_object() && d.contains("stand") && d["stand"].value("index", 0) > 0) {
        out << "; from stand " << d["stand"]["index"] << ": base at";
        for (double v : d["stand"]["base"]) out << " " << std::round(v * 1e4) / 1e4;
        out << "\n";
      }
    }
    out << s.ipc() << "\n";
  }
  out << "; cost = " << cost << (general_cost ? " (general cost)" : " (unit cost)") << "\n";
  return out.str();
}

std::string scene_plan_to_json(const std::vector<ScenePlanStep>& steps, std::int64_t cost) {
  nlohmann::ordered_json j;
  j["steps"] = nlohmann::ordered_json::array();
  for (const auto& step : steps) {
    nlohmann::ordered_json s;
    s["action"] = step.action;
    s["arguments"] = step.arguments;
    s["safe"] = step.safe;
    s["branch_point"] = step.safe;
    if (step.safe) {
      s["acting_hand"] = step.acting_hand;
      s["securing_hand"] = step.securing_hand;
      s["secured"] = step.secured;
      s["details"] = nlohmann::ordered_json::parse(step.details);
    } else {
      s["acting_hand"] = nullptr;
      s["securing_hand"] = nullptr;
      s["secured"] = nullptr;
      // A plain step the plugin checked (plan --check-reach): its poses and clearance.
      if (!step.details.empty()) s["details"] = nlohmann::ordered_json::parse(step.details);
    }
    j["steps"].push_back(std::move(s));
  }
  j["cost"] = cost;
  return j.dump(2) + "\n";
}

std::vector<ScenePlanStep> parse_scene_plan_json(const std::string& text,
                                                 const std::string& source) {
  JsonReader r{source};
  const auto doc = r.parse(text);
  r.require_object(doc, "(document)");
  r.allow_keys(doc, "(document)", {"steps", "cost"});
  const auto& arr = r.at(doc, "steps", "(document)");
  if (!arr.is_array()) r.fail("steps", "must be an array");
  std::vector<ScenePlanStep> steps;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string f = "steps[" + std::to_string(i) + "]";
    const auto& j = arr[i];
    r.require_object(j, f);
    r.allow_keys(j, f,
                 {"action", "arguments", "safe", "branch_point", "acting_hand", "securing_hand",
                  "secured", "details"});
    ScenePlanStep s;
    s.action = r.string(r.at(j, "action", f), f + ".action");
    if (s.action.empty()) r.fail(f + ".action", "must not be empty");
    const auto& args = r.at(j, "arguments", f);
    if (!args.is_array()) r.fail(f + ".arguments", "must be an array of names");
    for (std::size_t k = 0; k < args.size(); ++k)
      s.arguments.push_back(r.string(args[k], f + ".arguments[" + std::to_string(k) + "]"));
    s.safe = r.boolean(r.at(j, "safe", f), f + ".safe");
    if (s.safe) {
      s.acting_hand = r.string(r.at(j, "acting_hand", f), f + ".acting_hand");
      s.securing_hand = r.string(r.at(j, "securing_hand", f), f + ".securing_hand");
      s.secured = r.string(r.at(j, "secured", f), f + ".secured");
      const auto& d = r.at(j, "details", f);
      r.require_object(d, f + ".details");
      // The supporter of the secured edge: the step's target (details.target).
      s.supporter = r.string(r.at(d, "target", f + ".details"), f + ".details.target");
      s.supporter = lower(s.supporter);
      s.details = d.dump();
    }
    steps.push_back(std::move(s));
  }
  return steps;
}

std::vector<ScenePlanStep> load_scene_plan_json(const std::string& path) {
  return parse_scene_plan_json(read_text_file(path), path);
}

}  // namespace pileplan::grounding
