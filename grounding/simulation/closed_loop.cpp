// Plan, execute, watch, plan again: the loop of `pileplan sim run` and the runner of
// `pileplan sim execute`.
#include "pileplan/grounding/closed_loop.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "pileplan/grounding/reach_check.h"
#include "pileplan/grounding/support_deadlocks.h"
#include "pileplan/planner/ground_validate.h"

namespace pileplan::grounding {

const char* to_string(LoopOutcome o) {
  switch (o) {
    case LoopOutcome::kGoalReached:
      return "goal-reached";
    case LoopOutcome::kPlanExecuted:
      return "plan-executed";
    case LoopOutcome::kNoPlan:
      return "no-plan";
    case LoopOutcome::kStepFailed:
      return "step-failed";
    case LoopOutcome::kUnreachable:
      return "unreachable";
    case LoopOutcome::kReplanLimit:
      return "replan-limit";
    case LoopOutcome::kStepLimit:
      return "step-limit";
    case LoopOutcome::kTimeLimit:
      return "time-limit";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

std::string step_name(std::size_t index, const ScenePlanStep& s) {
  return "step " + std::to_string(index + 1) + " " + s.ipc();
}

void count(ClosedLoopResult& r, const StepRecord& rec) {
  if (rec.step.action == "lift" && !rec.hand_over) ++r.lifts;
  if (rec.step.safe) ++r.safe_steps;
  r.unintended_falls += static_cast<int>(rec.unintended_falls.size());
}

void finish(ClosedLoopResult& r, const PlanExecutor& x) {
  r.fallen = x.fallen();
  r.lost = x.lost();
  r.cleared = x.cleared();
  r.simulated_seconds = x.world().time();
}

// Clearing needs an order of lifts: X can be lifted once nothing rests on it, unless a safe
// lift of X secures what may rest on it. A cycle of such waits (certain edges, or uncertain
// ones without a feasible safe lift) can never be cleared; the search would only find that out
// by exhausting its space, which on a pile of 15 objects takes minutes. Returns the objects of
// one such cycle (scene ids), or nothing.
std::vector<std::string> lift_deadlock(const Scene& scene, const SupportGraph& g,
                                       const SceneTask& task) {
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  std::set<std::pair<std::string, std::string>> safe;  // (supporter, secured) of safe lifts
  for (const auto& v : task.expansion.variants)
    if (task.task.operators[v.op].name == "lift") safe.insert({v.supporter, v.secured});
  std::set<std::string> movable;
  for (const auto& o : scene.objects)
    if (!o.is_static) movable.insert(o.id);
  std::map<int, std::vector<int>> waits;  // X -> what must go before X
  for (const auto& e : g.edges()) {
    const std::string& a = g.name(e.from);
    const std::string& b = g.name(e.to);
    if (!movable.count(a) || !movable.count(b)) continue;
    if (e.label != SupportLabel::kCertain && safe.count({lower(a), lower(b)})) continue;
    waits[e.from].push_back(e.to);
  }
  // Depth-first search for a cycle, in vertex order.
  std::vector<int> state(static_cast<std::size_t>(g.num_vertices()), 0), stack;
  std::vector<std::string> cycle;
  std::function<bool(int)> visit = [&](int v) {
    state[static_cast<std::size_t>(v)] = 1;
    stack.push_back(v);
    for (int w : waits[v]) {
      if (state[static_cast<std::size_t>(w)] == 1) {
        for (auto it = std::find(stack.begin(), stack.end(), w); it != stack.end(); ++it)
          cycle.push_back(g.name(*it));
        return true;
      }
      if (state[static_cast<std::size_t>(w)] == 0 && visit(w)) return true;
    }
    stack.pop_back();
    state[static_cast<std::size_t>(v)] = 2;
    return false;
  };
  for (int v = 0; v < g.num_vertices(); ++v)
    if (state[static_cast<std::size_t>(v)] == 0 && visit(v)) break;
  return cycle;
}

// The same plain lift or push with the other hand; nothing for safe steps (their hands and
// secure pose were chosen together) and put-away (the object is in that hand).
std::optional<ScenePlanStep> with_other_hand(const ScenePlanStep& s) {
  if (s.safe || (s.action != "lift" && s.action != "push") || s.arguments.size() != 3)
    return std::nullopt;
  ScenePlanStep o = s;
  std::string& h = o.arguments[2];
  if (h != "left" && h != "right") return std::nullopt;
  h = h == "left" ? "right" : "left";
  return o;
}

// Executes the step. The planner does not know reach, and the hands are alike in the domain:
// a plain step the planned hand cannot reach is tried with the other hand (the rest of the
// plan then no longer fits the world, and the loop replans). Throws the first StepFailure.
StepRecord execute_in_reach(PlanExecutor& x, const ScenePlanStep& step, std::size_t index) {
  try {
    return x.execute(step, step_name(index, step));
  } catch (const StepFailure& f) {
    const auto other =
        f.kind() == StepFailure::Kind::kUnreachable ? with_other_hand(step) : std::nullopt;
    if (!other) throw;
    try {
      return x.execute(*other, step_name(index, *other));
    } catch (const StepFailure&) {
      throw f;
    }
  }
}

int movable_objects(const Scene& s) {
  return static_cast<int>(std::count_if(s.objects.begin(), s.objects.end(),
                                        [](const Object& o) { return !o.is_static; }));
}

}  // namespace

ClosedLoopResult run_closed_loop(const planner::Domain& domain, const Scene& scene,
                                 const RobotModel& robot, const BimanualConfig& config,
                                 const ClosedLoopOptions& o, const StepObserver& observer) {
  const auto start = Clock::now();
  auto time_left = [&] {
    return o.time_limit_seconds - std::chrono::duration<double>(Clock::now() - start).count();
  };
  const Eigen::Isometry3d& base = o.planning.base_in_world;
  ReachCheck reach(robot, config, o.planning.ik, base, o.execution.manipulation,
                   o.planning.plugin.pile_obstacles);
  PlanExecutor x(scene, base, o.execution, &reach);
  ClosedLoopResult r;
  const int max_steps = o.max_steps > 0 ? o.max_steps : 3 * movable_objects(scene) + 10;

  // The task from the world as it is now: its objects, graph and state. Most objects stay put
  // from one step to the next, and with them the answers of their safe steps' IK.
  SafeStepCache cache;
  // The graph the latest task was built on: what the plan knows at the next step (monitoring's
  // lessons included), which a fall in that step is explained against (before the next build).
  SupportGraph planned_graph;
  // `rest`: the steps of the plan still to run, which the task's checks take first.
  auto build = [&](const std::vector<ScenePlanStep>& rest) {
    ScenePlanningOptions po = o.planning;
    po.candidate_plan = rest;
    po.search = o.search;
    po.search.time_limit_seconds =
        std::min(po.search.time_limit_seconds, std::max(0.0, time_left()));
    po.cache = &cache;
    po.plugin.manipulation = o.execution.manipulation;
    po.plugin.carried = x.carried();  // lifted: out of the pile already
    po.extra_problem_text = x.planning_problem();
    po.extra_problem_file = "(execution state)";
    po.limits.time_limit_seconds = std::max(0.0, time_left());
    planned_graph = x.support_graph();
    return build_scene_task(domain, x.planning_scene(), planned_graph, robot, config, po);
  };
  // Searches; false (with the outcome set) when there is no plan.
  auto search = [&](const SceneTask& t, std::vector<ScenePlanStep>& steps) {
    if (o.planning.clear) {
      // A support cycle or an object without support makes clearing impossible; the search
      // would only find that out by exhausting its space.
      const Scene scene_now = x.planning_scene();
      const SupportGraph graph_now = x.support_graph();
      const auto dead = find_support_deadlocks(scene_now, graph_now);
      std::vector<std::string> ids;
      std::string why;
      if (!dead.empty()) {
        ids = dead.front().objects;
        why = dead.front().reason;
      } else if (t.unchecked_steps == 0) {
        // Only a fully checked task says which safe lifts there are: with deferred checks, the
        // steps no plan needed were left out unchecked, feasible or not.
        ids = lift_deadlock(scene_now, graph_now, t);
        why = "each may hold up the next, and no safe lift secures it";
      }
      if (!ids.empty()) {
        r.plan_status = planner::PlanStatus::kUnsolvable;
        r.outcome = LoopOutcome::kNoPlan;
        std::string list;
        for (const auto& id : ids) list += (list.empty() ? "" : ", ") + id;
        r.message = "no plan" + (r.plans ? " after step " + std::to_string(r.steps.size()) : "") +
                    ": " + list + ": " + why;
        return false;
      }
    }
    planner::SearchOptions so = o.search;
    so.time_limit_seconds = std::min(so.time_limit_seconds, std::max(0.0, time_left()));
    const ScenePlan p = plan_scene(t, so);
    r.plan_status = p.result.status;
    if (p.result.status != planner::PlanStatus::kSolved) {
      r.outcome = p.result.status == planner::PlanStatus::kTimeLimit ? LoopOutcome::kTimeLimit
                                                                     : LoopOutcome::kNoPlan;
      r.message = std::string("no plan") +
                  (r.plans ? " after step " + std::to_string(r.steps.size()) : "") + ": " +
                  planner::to_string(p.result.status);
      // Why, when the relaxation already says so: the goals never reached, and the first
      // step left out by the reach checks.
      if (p.result.status == planner::PlanStatus::kUnsolvable) {
        const auto goals = planner::relaxed_unreachable_goals(t.task);
        for (std::size_t i = 0; i < goals.size(); ++i)
          r.message += (i ? " " : "; never reached: ") + goals[i];
        if (!t.expansion.unreachable.empty()) {
          const auto& [q, why] = t.expansion.unreachable.front();
          r.message += "; " + q.ipc() + " left out: " + why;
        }
      }
      return false;
    }
    ++r.plans;
    steps = p.steps;
    return true;
  };
  auto goal_holds = [](const SceneTask& t) {
    return planner::validate_ground_plan(t.task, {}).valid;
  };

  SceneTask task;
  std::vector<ScenePlanStep> remaining;
  try {
    task = build(remaining);
  } catch (const planner::LimitReached& e) {
    r.outcome = LoopOutcome::kTimeLimit;
    r.plan_status = e.status();
    r.message = e.what();
    finish(r, x);
    return r;
  }
  if (!goal_holds(task) && !search(task, remaining)) {
    finish(r, x);
    return r;
  }
  int plan_index = 0;
  std::size_t executed = 0;
  std::string out_of_reach;  // the step found out of reach since the last one done
  while (true) {
    if (goal_holds(task)) {
      r.outcome = LoopOutcome::kGoalReached;
      r.message = "goal reached after " + std::to_string(executed) + " steps, " +
                  std::to_string(r.replans) + " replans";
      break;
    }
    if (static_cast<int>(executed) >= max_steps) {
      r.outcome = LoopOutcome::kStepLimit;
      r.message = "step limit of " + std::to_string(max_steps) + " reached";
      break;
    }
    if (time_left() <= 0) {
      r.outcome = LoopOutcome::kTimeLimit;
      r.message = "time limit reached after " + std::to_string(executed) + " steps";
      break;
    }
    const ScenePlanStep step = remaining.front();
    remaining.erase(remaining.begin());
    LoopStep ls;
    ls.plan = plan_index;
    bool blocked = false;
    std::optional<Scene> before;
    if (o.explain_falls) before = x.world().current_scene();
    try {
      ls.record = execute_in_reach(x, step, executed);
    } catch (const StepFailure& f) {
      // Out of reach in the world as it is now (objects crept since the plan was checked): a
      // plan checked in this world may go another way. The same step out of reach again, with
      // nothing done between, ends the loop.
      const bool retry = f.kind() == StepFailure::Kind::kUnreachable && out_of_reach != step.ipc();
      if (!retry && (f.kind() != StepFailure::Kind::kBlocked || f.blockers().empty())) {
        r.outcome = f.kind() == StepFailure::Kind::kUnreachable ? LoopOutcome::kUnreachable
                                                                : LoopOutcome::kStepFailed;
        r.message = f.what();
        break;
      }
      // Nothing moved; what is above the object goes first (the executor's graph says so now).
      blocked = true;
      ls.record.step = step;
      ls.record.object = f.object();
      ls.record.scene_after = x.world().current_scene();
      if (retry) {
        out_of_reach = step.ipc();
        ls.replan = std::string("out of reach now: ") + f.what();
      } else {
        std::string ids;
        for (const auto& id : f.blockers()) ids += (ids.empty() ? "" : ", ") + id;
        ls.replan = "blocked: " + ids + " above " + ls.record.object;
      }
    }
    if (!blocked) {
      ++executed;
      count(r, ls.record);
      out_of_reach.clear();
    }
    if (before && !ls.record.unintended_falls.empty())
      ls.falls_explained =
          explain_falls(*before, planned_graph, ls.record.object, ls.record.unintended_falls);

    // What the step taught or upset.
    const auto& m = ls.record.monitor;
    if (m && !m->verdict.fell)
      ls.replan = "no fall: " + m->supporter + " does not support " + m->secured;
    if (!ls.record.unintended_falls.empty()) {
      std::string ids;
      for (const auto& id : ls.record.unintended_falls) ids += (ids.empty() ? "" : ", ") + id;
      ls.replan = "unintended fall: " + ids;
    }
    try {
      // A step that upset the plan replans among every step; else the plan's rest goes first.
      task = build(ls.replan.empty() ? remaining : std::vector<ScenePlanStep>{});
    } catch (const planner::LimitReached& e) {
      r.steps.push_back(ls);
      if (observer) observer(r.steps.back(), x);
      r.outcome = LoopOutcome::kTimeLimit;
      r.plan_status = e.status();
      r.message = e.what();
      break;
    }
    const bool done = goal_holds(task);
    if (!done && ls.replan.empty()) {
      std::vector<std::size_t> ops;
      if (!map_scene_plan_steps(task.task, task.expansion, remaining, ops)) {
        ls.replan = "the next steps are not possible in the world";
      } else if (const auto v = planner::validate_ground_plan(task.task, ops); !v.valid) {
        ls.replan = remaining.empty() ? "the plan ended before the goal held"
                                      : "the rest of the plan fails in the world: " + v.message;
      }
    }
    if (done) ls.replan.clear();
    r.steps.push_back(ls);
    if (observer) observer(r.steps.back(), x);
    if (done || ls.replan.empty()) continue;
    if (r.replans >= o.max_replans) {
      r.outcome = LoopOutcome::kReplanLimit;
      r.message = "replan limit of " + std::to_string(o.max_replans) + " reached";
      break;
    }
    ++r.replans;
    ++plan_index;
    if (!search(task, remaining)) break;
  }
  finish(r, x);
  return r;
}

ClosedLoopResult execute_plan(const Scene& scene, const std::vector<ScenePlanStep>& plan,
                              const Eigen::Isometry3d& base_in_world, const ExecutionParams& params,
                              ReachCheck* reach, const StepObserver& observer) {
  PlanExecutor x(scene, base_in_world, params, reach);
  // Bad names anywhere in the plan are bad input: found before anything moves.
  for (std::size_t i = 0; i < plan.size(); ++i) x.check(plan[i], step_name(i, plan[i]));
  ClosedLoopResult r;
  r.plans = 1;
  r.outcome = LoopOutcome::kPlanExecuted;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    LoopStep ls;
    try {
      ls.record = x.execute(plan[i], step_name(i, plan[i]));
    } catch (const StepFailure& f) {
      r.outcome = f.kind() == StepFailure::Kind::kUnreachable ? LoopOutcome::kUnreachable
                                                              : LoopOutcome::kStepFailed;
      r.message = f.what();
      break;
    }
    count(r, ls.record);
    r.steps.push_back(std::move(ls));
    if (observer) observer(r.steps.back(), x);
  }
  if (r.outcome == LoopOutcome::kPlanExecuted)
    r.message = "all " + std::to_string(plan.size()) + " steps executed";
  finish(r, x);
  return r;
}

}  // namespace pileplan::grounding
