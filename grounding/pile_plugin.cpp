#include "pileplan/grounding/pile_plugin.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_placement.h"
#include "pileplan/grounding/scene_frames.h"
#include "pileplan/grounding/vertical_extent.h"

namespace pileplan::grounding {

namespace {
// The second look, among the movable objects, after a solution around the fixed ones exists:
// it starts from that solution (a move of the elbow or the hip is usually enough) and tries a
// few random starts, since the step can be done anyway once the objects in the way are gone.
IkOptions quick_options(IkOptions o) {
  o.max_restarts = std::min(o.max_restarts, 3);
  return o;
}
std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
nlohmann::ordered_json pose_json(const HandTarget& t) {
  return {{"position", vec(t.position)}, {"approach", vec(t.approach)}};
}
// The caches of IK answers, shared by prepare()'s threads: an answer is solved once, by the
// first thread that needs it (the others wait for it: steps share problems, a lift's from
// every supporter the same reach), and never changed once added (std::map keeps references to
// it valid). A carry may wait for a reach, nothing waits for a carry, and a reach or a safe
// step's problem waits for nothing: no two threads wait for each other.
template <class Map, class Solve>
const typename Map::mapped_type& solve_once(std::mutex& m, std::condition_variable& solved,
                                            Map& map, std::set<typename Map::key_type>& busy,
                                            const typename Map::key_type& key, Solve solve) {
  std::unique_lock<std::mutex> lock(m);
  for (;;) {
    if (const auto it = map.find(key); it != map.end()) return it->second;
    if (!busy.count(key)) break;
    solved.wait(lock);
  }
  busy.insert(key);
  lock.unlock();
  std::optional<typename Map::mapped_type> value;
  try {
    value.emplace(solve());
  } catch (...) {
    lock.lock();
    busy.erase(key);
    solved.notify_all();
    throw;
  }
  lock.lock();
  busy.erase(key);
  const auto& out = map.emplace(key, std::move(*value)).first->second;
  solved.notify_all();
  return out;
}
}  // namespace

PilePlugin::PilePlugin(const Scene& scene, const SupportGraph& graph, const RobotModel& robot,
                       const BimanualConfig& config, const IkOptions& ik,
                       const Eigen::Isometry3d& base_in_world, PilePluginOptions options)
    : scene_(scene), graph_(graph), base_(base_in_world), options_(std::move(options)) {
  options_.manipulation.validate();
  if (options_.max_detour_blockers < 0)
    throw Error(SourceLocation{"", 0, 0, "max_detour_blockers"}, "must be >= 0");
  if (options_.ik_threads < 0)
    throw Error(SourceLocation{"", 0, 0, "ik_threads"}, "must be >= 0 (0: one per core)");
  const int threads = options_.ik_threads > 0
                          ? options_.ik_threads
                          : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  for (int i = 0; i < threads; ++i)
    arms_.push_back({std::make_unique<BimanualIkSolver>(robot, config, ik),
                     std::make_unique<BimanualIkSolver>(robot, config, quick_options(ik))});
  // Vertices are scene objects, or hands (a corrected graph G_new has the securing hand).
  for (int v = 0; v < graph_.num_vertices(); ++v) {
    const std::string n = lower(graph_.name(v));
    if (n != options_.left_hand && n != options_.right_hand && !object(n))
      throw Error(SourceLocation{"", 0, 0, "graph"},
                  "\"" + graph_.name(v) + "\" is neither a scene object nor a hand");
  }
  for (const auto& o : scene_.objects)
    for (const std::string& h : {options_.left_hand, options_.right_hand})
      if (lower(o.id) == h)
        throw Error(SourceLocation{"", 0, 0, "objects"},
                    "the scene object \"" + o.id + "\" has the name of a hand");
  check_robot_placement();
}

void PilePlugin::check_robot_placement() {
  // Standing on a floor-level slab is fine; standing on the table the pile rests on is a scene
  // whose frame is not the robot's (perception puts the table's top at z = 0).
  for (const auto& e : graph_.edges()) {
    const Object* s = object(lower(graph_.name(e.from)));
    const Object* o = object(lower(graph_.name(e.to)));
    if (!s || !o || !s->is_static || o->is_static || !on_top_of(*s, base_.translation(), 0.02))
      continue;
    const Eigen::Vector3d t = base_.translation();
    std::ostringstream m;
    m << "the robot's base, at (" << t.x() << ", " << t.y() << ", " << t.z() << "), is on top of \""
      << s->id << "\", which " << o->id << " rests on: give the robot's pose in the scene "
      << "(--robot-pose, or the scene file's robot_pose) or stand it at the table "
      << "(--place-robot)";
    throw Error(SourceLocation{"", 0, 0, "robot_pose"}, m.str());
  }
  BimanualIkSolver& solver = *arms_.front().solver;
  if (!solver.clearance()) return;
  // The furniture (static objects) against the robot in its rest posture: a robot whose
  // platform or torso is inside the table plans nothing a real robot could do.
  std::vector<ClearanceObstacle> furniture;
  for (auto& c : obstacles(nullptr, Hand::kLeft, nullptr))
    if (c.object.is_static) furniture.push_back(std::move(c));
  solver.set_obstacles(std::move(furniture));
  const ClearancePair p = solver.clearance()->closest(solver.rest_posture());
  // Touching is standing on it (a floor-level slab): only an overlap deeper than 1 mm counts.
  if (p.b_is_obstacle && p.distance < -1e-3) {
    const Eigen::Vector3d t = base_.translation();
    const double yaw = yaw_of(base_);
    std::ostringstream m;
    m << "the robot, its base at (" << t.x() << ", " << t.y() << ", " << t.z() << ") yaw " << yaw
      << " rad, overlaps the static object \"" << p.b << "\" (" << p.a << " is "
      << std::lround(-p.distance * 1e3) << " mm inside it): give the robot's pose in the scene "
      << "(--robot-pose, or the scene file's robot_pose) or stand it at the table "
      << "(--place-robot)";
    throw Error(SourceLocation{"", 0, 0, "robot_pose"}, m.str());
  }
}

PilePlugin::~PilePlugin() = default;

std::string PilePlugin::pddl_name(const Object& o) const {
  return lower(o.id);
}

const Object* PilePlugin::object(const std::string& name) const {
  for (const auto& o : scene_.objects)
    if (lower(o.id) == name) return &o;
  return nullptr;
}

const Object* PilePlugin::carried_object(const planner::StepQuery& q) const {
  for (const auto& arg : q.args)
    if (const Object* o = object(arg); o && !o->is_static) return o;
  return nullptr;
}

std::vector<planner::PluginObject> PilePlugin::objects() const {
  std::vector<planner::PluginObject> out;
  for (const auto& o : scene_.objects)
    out.push_back({pddl_name(o), o.is_static ? options_.surface_type : options_.item_type});
  out.push_back({options_.left_hand, options_.hand_type});
  out.push_back({options_.right_hand, options_.hand_type});
  return out;
}

std::vector<planner::PluginFact> PilePlugin::initial_facts() const {
  std::vector<planner::PluginFact> out;
  std::set<std::string> busy;  // hands that hold something up
  for (const auto& e : graph_.edges()) {
    const auto c = e.label == SupportLabel::kCertain ? planner::Certainty::kTrue
                                                     : planner::Certainty::kUncertain;
    const std::string from = lower(graph_.name(e.from)), to = lower(graph_.name(e.to));
    if (from == options_.left_hand || from == options_.right_hand) busy.insert(from);
    out.push_back({options_.support_predicate, {from, to}, c});
  }
  for (const std::string& h : {options_.left_hand, options_.right_hand})
    if (!busy.count(h)) out.push_back({options_.free_predicate, {h}, planner::Certainty::kTrue});
  return out;
}

std::vector<ClearanceObstacle> PilePlugin::obstacles(const Object* acted_on, Hand acting,
                                                     const Object* secured) const {
  const Eigen::Isometry3d to_base = base_.inverse();
  const auto& acting_links =
      acting == Hand::kLeft ? solver().left_hand_links() : solver().right_hand_links();
  const auto& other_links =
      acting == Hand::kLeft ? solver().right_hand_links() : solver().left_hand_links();
  // What the acted-on object holds up (transitively, in the support graph) is gone before the
  // step, or is the secured object, which stays where it is, and with it what rests on it. The
  // acted-on object itself is there, whatever a support cycle says (a mutual pair: the securing
  // hand must keep clear of the one lifted).
  std::set<std::string> gone;
  if (acted_on) {
    const std::string self = lower(acted_on->id), kept = secured ? lower(secured->id) : "";
    std::vector<std::string> todo{self};
    const auto edges = graph_.edges();
    while (!todo.empty()) {
      const std::string v = todo.back();
      todo.pop_back();
      for (const auto& e : edges) {
        const std::string to = lower(graph_.name(e.to));
        if (lower(graph_.name(e.from)) == v && to != self && to != kept && gone.insert(to).second)
          todo.push_back(to);
      }
    }
  }
  std::vector<ClearanceObstacle> out;
  for (const auto& o : scene_.objects) {
    if (gone.count(lower(o.id)) || (!o.is_static && !options_.pile_obstacles)) continue;
    if (options_.carried.count(o.id) && &o != acted_on) continue;  // out of the pile, in a hand
    ClearanceObstacle c;
    c.object = in_frame(o, to_base);
    if (&o == acted_on) c.touching_links = acting_links;
    if (&o == secured)
      c.touching_links.insert(c.touching_links.end(), other_links.begin(), other_links.end());
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// Of the grasp points' answers (the centre's first), none of them clear: the feasible one with
// the fewest objects in the way (the earlier on a tie; the centre's when none is feasible), with
// the other feasible ones as its `others` — ways of their own for the planner, which may clear
// their objects where it cannot clear these (the plugin's answer keeps those that need less).
template <class Point, class Feasible>
Point ways_of_points(std::vector<Point>& points, Feasible feasible) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (feasible(points[i])) order.push_back(i);
  if (order.empty()) return std::move(points.front());
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].blockers.size() < points[b].blockers.size();
  });
  Point out = std::move(points[order[0]]);
  for (std::size_t k = 1; k < order.size(); ++k) out.others.push_back(std::move(points[order[k]]));
  return out;
}

// "hand_r_base and box_2, -3 mm apart": the closest pair of an IK result, for reasons.
std::string closest_text(const IkResult& r) {
  if (!r.clearance_checked) return "";
  return r.clearance.a + " and " + r.clearance.b + ", " +
         std::to_string(static_cast<long>(std::lround(r.clearance.distance * 1e3))) + " mm apart";
}

// Both hands within the tolerances: an infeasible result that reached is one that collides.
bool hands_reached(const IkResult& r, const IkOptions& o) {
  return r.left.position <= o.position_tolerance && r.right.position <= o.position_tolerance &&
         r.left.orientation <= o.orientation_tolerance &&
         r.right.orientation <= o.orientation_tolerance;
}

std::string join_ids(const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

nlohmann::ordered_json clearance_json(const IkResult& r) {
  if (!r.clearance_checked) return nullptr;
  return {{"distance", r.clearance.distance}, {"between", {r.clearance.a, r.clearance.b}}};
}

}  // namespace

std::vector<IkResult> PilePlugin::solve_around(
    const std::vector<std::pair<IkTarget, IkTarget>>& targets,
    const std::vector<ClearanceObstacle>& obstacles, const std::set<std::string>& keep,
    std::vector<std::string>& blockers, Arms& arms) {
  BimanualIkSolver& full = *arms.solver;
  BimanualIkSolver& quick = *arms.quick;
  // Each pose after the first starts where the one before ended: the hand moves on from the
  // pre-pose along its approach. `seeds` (when given) start each pose instead.
  // `enough`, when given, ends a run early once the poses so far say all it needs to know.
  auto solve_all = [&](BimanualIkSolver& solver, const std::vector<IkResult>* seeds,
                       const std::function<bool(const std::vector<IkResult>&)>& enough = {}) {
    std::vector<IkResult> results;
    for (const auto& [l, r] : targets) {
      const std::size_t i = results.size();
      results.push_back(seeds   ? solver.solve(l, r, (*seeds)[i].joint_values)
                        : i > 0 ? solver.solve(l, r, results[i - 1].joint_values)
                                : solver.solve(l, r));
      // Past a pose it missed, a run is no answer; one that reached but came too close goes
      // on when seeded, to see what is in the way at every pose.
      if (!results.back().feasible && (!seeds || !hands_reached(results.back(), solver.options())))
        break;
      if (enough && enough(results)) break;
    }
    return results;
  };
  auto all_feasible = [&](const std::vector<IkResult>& rs) {
    return rs.size() == targets.size() &&
           std::all_of(rs.begin(), rs.end(), [](const IkResult& r) { return r.feasible; });
  };
  // The movable objects that results reaching every pose come too close to; none when they
  // miss a pose or come too close to a link or to something that stays.
  const RobotClearance* clearance = full.clearance();  // null: reach only
  // Of the first poses only when `partial`.
  auto in_way_of = [&](const std::vector<IkResult>& rs,
                       bool partial = false) -> std::optional<std::set<std::string>> {
    if (!partial && rs.size() != targets.size()) return std::nullopt;
    std::set<std::string> ids;
    for (const IkResult& r : rs) {
      if (!hands_reached(r, full.options())) return std::nullopt;
      for (const auto& n : clearance->near(r.joint_values, full.options().min_clearance)) {
        if (!n.pair.b_is_obstacle || keep.count(n.pair.b)) return std::nullopt;
        ids.insert(n.pair.b);
      }
    }
    for (const auto& c : obstacles)
      if (c.object.is_static && ids.count(c.object.id)) return std::nullopt;
    return ids;
  };
  // What can never move (static objects, the objects the step acts on and secures) first:
  // without a solution there, the step is out of reach whatever is put away.
  std::vector<ClearanceObstacle> fixed;
  for (const auto& c : obstacles)
    if (c.object.is_static || keep.count(c.object.id)) fixed.push_back(c);
  full.set_obstacles(fixed);
  std::vector<IkResult> around_fixed = solve_all(full, nullptr);
  if (!clearance || !all_feasible(around_fixed) || fixed.size() == obstacles.size())
    return around_fixed;
  // That solution among the movable objects too: usually clear, and then it is the answer.
  full.set_obstacles(obstacles);
  const std::set<std::string> in_way = in_way_of(around_fixed).value_or(std::set<std::string>{});
  if (in_way.empty()) {
    for (IkResult& r : around_fixed) r.clearance = clearance->closest(r.joint_values);
    return around_fixed;
  }
  // Another way around them, from that solution and a few restarts. Else the objects in the
  // way of the closest miss (the fewest) or of the solution around the fixed ones must be put
  // away first; that solution holds once they are.
  auto put_away_first = [&](std::vector<IkResult>& chosen, const std::set<std::string>& away) {
    blockers.assign(away.begin(), away.end());
    std::vector<ClearanceObstacle> staying;
    for (const auto& c : obstacles)
      if (!away.count(c.object.id)) staying.push_back(c);
    full.set_obstacles(std::move(staying));
    for (IkResult& r : chosen) {
      r.feasible = true;  // once the objects in the way are gone
      r.clearance = clearance->closest(r.joint_values);
    }
    return chosen;
  };
  // Through more objects than that, a way around is rarely found, and failing to find one
  // costs the most (every restart runs out of iterations).
  if (static_cast<int>(in_way.size()) > options_.max_detour_blockers)
    return put_away_first(around_fixed, in_way);
  quick.set_obstacles(obstacles);
  // Only a way around (every pose clear) or a closest miss with fewer objects in the way
  // changes the answer: once the poses so far miss with as many, the rest need not be solved.
  const auto no_fewer = [&](const std::vector<IkResult>& rs) {
    const auto ids = in_way_of(rs, true);
    return !ids || ids->size() >= in_way.size();
  };
  std::vector<IkResult> around_all = solve_all(quick, &around_fixed, no_fewer);
  if (all_feasible(around_all)) return around_all;
  const auto fewer = in_way_of(around_all);
  std::vector<IkResult>& chosen =
      fewer && fewer->size() < in_way.size() ? around_all : around_fixed;
  return put_away_first(chosen, &chosen == &around_all ? *fewer : in_way);
}

const PilePlugin::Reached& PilePlugin::reach(const Object& target, Approach approach, Hand acting,
                                             Arms& arms) {
  const auto key = std::make_tuple(target.id, static_cast<int>(approach), static_cast<int>(acting));
  return solve_once(cache_mutex_, cache_solved_, step_cache_, step_busy_, key, [&] {
    const auto obstacles_here = obstacles(&target, acting, nullptr);
    const HandTarget at = target_pose(target, approach, base_, options_.manipulation);
    const IkTarget idle = idle_hand(acting);
    auto reach_at = [&](int grasp, const Eigen::Vector3d& offset) {
      Reached s;
      s.grasp = grasp;
      s.target_pose = at;
      s.target_pose.position += offset;
      s.pre_pose = pre_pose(s.target_pose, options_.manipulation);
      std::vector<std::pair<IkTarget, IkTarget>> targets;
      for (const HandTarget* pose : {&s.pre_pose, &s.target_pose}) {
        const IkTarget a = to_ik_target(*pose, base_);
        targets.push_back(acting == Hand::kLeft ? std::pair{a, idle} : std::pair{idle, a});
      }
      const auto results = solve_around(targets, obstacles_here, {target.id}, s.blockers, arms);
      s.pre = results[0];
      // A failed pre-pose leaves the target pose unsolved: report the pre-pose's result for both.
      s.at = results.size() > 1 ? results[1] : results[0];
      return s;
    };
    auto clear_answer = [](const Reached& s) {
      return s.pre.feasible && s.at.feasible && s.blockers.empty();
    };
    Reached centre = reach_at(0, Eigen::Vector3d::Zero());
    if (approach != Approach::kFromAbove || clear_answer(centre)) return centre;
    // Another point of the top (as for safe steps, solve).
    const auto offsets = grasp_offsets(target);
    std::vector<Reached> points{std::move(centre)};
    for (std::size_t k = 1; k < offsets.size(); ++k) {
      Reached s = reach_at(static_cast<int>(k), offsets[k]);
      s.points = static_cast<int>(k) + 1;
      if (clear_answer(s)) return s;
      points.push_back(std::move(s));
    }
    Reached out =
        ways_of_points(points, [](const Reached& r) { return r.pre.feasible && r.at.feasible; });
    out.points = static_cast<int>(offsets.size());
    return out;
  });
}

const PilePlugin::Carried& PilePlugin::carry(const Object& target, Hand acting, Arms& arms) {
  const auto key = std::make_tuple(target.id, static_cast<int>(acting));
  return solve_once(cache_mutex_, cache_solved_, carry_cache_, carry_busy_, key, [&] {
    // Up from where a lift takes the object (a hand that caught it while securing takes it
    // from above too before it carries it off): carry_height up, clear of the pile; if the arm
    // cannot get there, only as far as it must to clear what stays around the object.
    const std::vector<ClearanceObstacle> staying = obstacles(&target, acting, nullptr);
    const HandTarget above =
        target_pose(target, Approach::kFromAbove, base_, options_.manipulation);
    const HandTarget lift_pre = pre_pose(above, options_.manipulation);
    auto solve_at = [&](const HandTarget& pose) {
      Carried c;
      c.pose = pose;
      if ((lift_pre.position - pose.position).norm() < 1e-9 &&
          (lift_pre.approach - pose.approach).norm() < 1e-9) {
        // The lift's pre-pose among the same obstacles: the lift's answer (its objects in the
        // way go before the lift anyway).
        const Reached& lift = reach(target, Approach::kFromAbove, acting, arms);
        c.ik = lift.pre;
        c.blockers = lift.blockers;
        return c;
      }
      const IkTarget a = to_ik_target(pose, base_), idle = idle_hand(acting);
      c.solves = 1;
      // The object rides in the hand: it is no obstacle (nor is what it held up, gone before).
      c.ik = solve_around({acting == Hand::kLeft ? std::pair{a, idle} : std::pair{idle, a}},
                          staying, {target.id}, c.blockers, arms)
                 .front();
      return c;
    };
    HandTarget high = above;
    high.position.z() += options_.manipulation.carry_height;
    Carried c = solve_at(high);
    if (!c.ik.feasible) {
      std::set<std::string> staying_ids;
      for (const auto& o : staying) staying_ids.insert(o.object.id);
      std::vector<Object> around;
      for (const auto& o : scene_.objects)
        if (&o != &target && staying_ids.count(o.id)) around.push_back(o);
      const HandTarget low = carry_pose(target, around, base_, options_.manipulation);
      if ((low.position - high.position).norm() > 1e-9) {
        const int before = c.solves;
        c = solve_at(low);
        c.solves += before;
      }
    }
    return c;
  });
}

IkTarget PilePlugin::idle_hand(Hand acting) const {
  // The other hand stays where the rest posture has it.
  const Eigen::VectorXd& rest = solver().rest_posture();
  return IkTarget::position_only(
      (acting == Hand::kLeft ? solver().right_pose(rest) : solver().left_pose(rest)).translation());
}

std::string PilePlugin::unreached(const IkResult& r, Hand acting, const std::string& where) const {
  const bool reached = hands_reached(r, solver().options());
  return std::string(reached ? "no collision-free IK solution: " : "no IK solution: ") +
         to_string(acting) + " hand at the " + where +
         (reached ? " (closest: " + closest_text(r) + ")" : " (" + r.status + ")");
}

void PilePlugin::needs_away(planner::StepAnnotation& a, const std::vector<std::string>& blockers,
                            const std::string& who) const {
  for (const auto& b : blockers) a.needs.push_back({options_.away_predicate, {lower(b)}});
  if (!blockers.empty()) a.reason = who + " " + join_ids(blockers) + " now is";
}

void PilePlugin::add_way(planner::StepAnnotation& a, const std::vector<std::string>& blockers,
                         std::string details, const std::string& who) const {
  planner::StepAlternative w;
  for (const auto& b : blockers) w.needs.push_back({options_.away_predicate, {lower(b)}});
  w.details = std::move(details);
  w.reason = who + " " + join_ids(blockers) + " now is";
  a.alternatives.push_back(std::move(w));
}

planner::StepAnnotation PilePlugin::check_carry(const planner::StepQuery& q, const Object& target,
                                                Hand acting, Arms& arms) {
  planner::StepAnnotation a;
  a.applicable = true;
  const Carried& c = carry(target, acting, arms);
  if (!c.ik.feasible) {
    a.applicable = false;
    a.reason = unreached(c.ik, acting, "carry pose of " + q.action + " " + target.id);
    return a;
  }
  nlohmann::ordered_json d;
  d["acting_hand"] = to_string(acting);
  d["target"] = target.id;
  d["carry_pose"] = pose_json(c.pose);
  d["clearance"] = {{"carry_pose", clearance_json(c.ik)}};
  d["needs_away"] = c.blockers;
  a.details = d.dump();
  needs_away(a, c.blockers, "the hand passes where");
  return a;
}

planner::StepAnnotation PilePlugin::answer_step(const planner::StepQuery& q, Arms& arms) {
  planner::StepAnnotation a;
  a.applicable = true;
  const bool hand_known =
      q.acting_hand == options_.left_hand || q.acting_hand == options_.right_hand;
  if (!options_.check_plain_steps || !hand_known) return a;
  const Hand acting = q.acting_hand == options_.left_hand ? Hand::kLeft : Hand::kRight;
  if (options_.carry_actions.count(q.action)) {
    const Object* o = carried_object(q);
    return !o || options_.carried.count(o->id) ? a : check_carry(q, *o, acting, arms);
  }
  const auto it = options_.approach_by_action.find(q.action);
  const Object* target = q.args.empty() ? nullptr : object(q.args[0]);
  if (it == options_.approach_by_action.end() || !target || target->is_static)
    return a;  // nothing the plugin knows how to reach
  const Reached& s = reach(*target, it->second, acting, arms);
  for (const auto& [what, r] : {std::pair{"pre-pose", &s.pre}, std::pair{"target pose", &s.at}}) {
    if (r->feasible) continue;
    a.applicable = false;
    a.reason = unreached(*r, acting, std::string(what) + " of " + q.action + " " + target->id);
    return a;
  }
  auto details = [&](const Reached& r) {
    nlohmann::ordered_json d;
    d["acting_hand"] = to_string(acting);
    d["target"] = target->id;
    d["approach"] = it->second == Approach::kFromAbove ? "from-above" : "from-front";
    d["grasp"] = r.grasp;
    d["pre_pose"] = pose_json(r.pre_pose);
    d["target_pose"] = pose_json(r.target_pose);
    d["clearance"] = {{"pre_pose", clearance_json(r.pre)}, {"target_pose", clearance_json(r.at)}};
    d["needs_away"] = r.blockers;
    return d.dump();
  };
  a.details = details(s);
  needs_away(a, s.blockers, "the hand passes where");
  for (const Reached& other : s.others)
    add_way(a, other.blockers, details(other), "the hand passes where");
  planner::drop_dominated_ways(a);
  return a;
}

const PilePlugin::Solved& PilePlugin::solve(const Object& target, const Object& secured,
                                            Approach approach, Hand acting, Arms& arms) {
  const auto key =
      std::make_tuple(target.id, secured.id, static_cast<int>(approach), static_cast<int>(acting));
  return solve_once(cache_mutex_, cache_solved_, ik_cache_, ik_busy_, key, [&] {
    const auto obstacles_here = obstacles(&target, acting, &secured);
    const HandTarget at = target_pose(target, approach, base_, options_.manipulation);
    const auto secures = secure_poses(secured, base_, options_.manipulation);
    auto solve_at = [&](int grasp, const Eigen::Vector3d& offset, int secure) {
      Solved s;
      s.grasp = grasp;
      s.secure = secure;
      HandTarget t = at;
      t.position += offset;
      s.acting_pose = pre_pose(t, options_.manipulation);
      s.securing_pose = secures[static_cast<std::size_t>(secure)];
      const IkTarget a = to_ik_target(s.acting_pose, base_),
                     b = to_ik_target(s.securing_pose, base_);
      s.ik = solve_around({acting == Hand::kLeft ? std::pair{a, b} : std::pair{b, a}},
                          obstacles_here, {target.id, secured.id}, s.blockers, arms)
                 .front();
      return s;
    };
    auto clear = [](const Solved& s) { return s.ik.feasible && s.blockers.empty(); };
    Solved first = solve_at(0, Eigen::Vector3d::Zero(), 0);
    if (clear(first)) return first;
    // Another point of the top (from above), where the centre has a neighbour in the hand's
    // way, and then another place for the securing hand, where the side facing the robot is
    // behind a neighbour; none that needs nothing away: each pair's way (ways_of_points).
    const auto offsets = approach == Approach::kFromAbove
                             ? grasp_offsets(target)
                             : std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()};
    // Only the side facing the robot for an object that lies on the lifted one (its centre above
    // the other's top): no hand holds up from above or from a side what is pulled out from under
    // it (Fig. 1's filters on the container, held from above, hung from the hand).
    const std::size_t ways =
        secured.position.z() > vertical_extent(target).second ? 1 : secures.size();
    std::vector<Solved> points{std::move(first)};
    for (std::size_t j = 0; j < ways; ++j)
      for (std::size_t k = 0; k < offsets.size(); ++k) {
        if (j == 0 && k == 0) continue;
        Solved s = solve_at(static_cast<int>(k), offsets[k], static_cast<int>(j));
        s.points = static_cast<int>(points.size()) + 1;
        if (clear(s)) return s;
        points.push_back(std::move(s));
      }
    const int tried = static_cast<int>(points.size());
    Solved out = ways_of_points(points, [](const Solved& r) { return r.ik.feasible; });
    out.points = tried;
    return out;
  });
}

planner::StepAnnotation PilePlugin::answer_safe_step(const planner::SafeStepQuery& q, Arms& arms) {
  planner::StepAnnotation a;
  const Object* target = object(q.supporter);
  const Object* secured = object(q.secured);
  if (!target || !secured) {
    a.reason = "the supporter or the secured object is not a scene object";
    return a;
  }
  auto hand_of = [&](const std::string& n) -> std::optional<Hand> {
    if (n == options_.left_hand) return Hand::kLeft;
    if (n == options_.right_hand) return Hand::kRight;
    return std::nullopt;
  };
  const auto securing = hand_of(q.securing_hand);
  if (!securing) {
    a.reason = "\"" + q.securing_hand + "\" is not a hand";
    return a;
  }
  const Hand acting =
      q.acting_hand.empty() ? other(*securing) : hand_of(q.acting_hand).value_or(other(*securing));
  if (acting == *securing) {
    a.reason = "one hand cannot act and secure";
    return a;
  }
  const auto it = options_.approach_by_action.find(q.action);
  const Approach approach =
      it != options_.approach_by_action.end() ? it->second : options_.default_approach;
  const Solved& s = solve(*target, *secured, approach, acting, arms);
  const HandAssignment chosen = choose_hands(base_, *target);
  if (!s.ik.feasible) {
    const bool reached = hands_reached(s.ik, solver().options());
    a.reason = std::string(reached ? "no collision-free bimanual IK solution: "
                                   : "no bimanual IK solution: ") +
               to_string(acting) + " hand at the pre-pose of " + q.action + " " + target->id +
               ", " + to_string(*securing) + " hand securing " + secured->id + " (" +
               (reached ? "closest: " + closest_text(s.ik) : s.ik.status) + ")";
    return a;
  }
  // The mirrored assignment only where the chosen one has no solution, or only one that needs
  // objects away that this one does without: a securing hand held elsewhere can make the chosen
  // hands feasible behind a neighbour that has to wait for this very step.
  const Solved* c = options_.prefer_chosen_hands && acting != chosen.acting
                        ? &solve(*target, *secured, approach, chosen.acting, arms)
                        : nullptr;
  const std::set<std::string> mine(s.blockers.begin(), s.blockers.end());
  if (c && c->ik.feasible &&
      std::all_of(c->blockers.begin(), c->blockers.end(),
                  [&](const std::string& b) { return mine.count(b) > 0; })) {
    a.reason = "ChooseHands: " + target->id + " lies on the " + to_string(chosen.acting) +
               " side, so the " + to_string(chosen.acting) + " hand acts";
    return a;
  }
  a.applicable = true;
  auto details = [&](const Solved& r) {
    nlohmann::ordered_json d;
    d["acting_hand"] = to_string(acting);
    d["securing_hand"] = to_string(*securing);
    d["target"] = target->id;
    d["secured"] = secured->id;
    d["approach"] = approach == Approach::kFromAbove ? "from-above" : "from-front";
    d["grasp"] = r.grasp;
    d["secure"] = r.secure;
    d["acting_pre_pose"] = pose_json(r.acting_pose);
    d["secure_pose"] = pose_json(r.securing_pose);
    nlohmann::ordered_json ik;
    ik["feasible"] = r.ik.feasible;
    ik["joint_names"] = r.ik.joint_names;
    ik["joint_values"] = std::vector<double>(r.ik.joint_values.data(),
                                             r.ik.joint_values.data() + r.ik.joint_values.size());
    ik["residuals"] = {
        {"left", {{"position", r.ik.left.position}, {"orientation", r.ik.left.orientation}}},
        {"right", {{"position", r.ik.right.position}, {"orientation", r.ik.right.orientation}}}};
    ik["iterations"] = r.ik.iterations;
    ik["restarts"] = r.ik.restarts;
    ik["clearance"] = clearance_json(r.ik);
    d["ik"] = ik;
    d["needs_away"] = r.blockers;
    return d.dump();
  };
  a.details = details(s);
  needs_away(a, s.blockers, "the hands pass where");
  for (const Solved& other : s.others)
    add_way(a, other.blockers, details(other), "the hands pass where");
  planner::drop_dominated_ways(a);
  return a;
}

planner::StepAnnotation PilePlugin::check_step(const planner::StepQuery& q) {
  if (auto it = prepared_plain_.find(q); it != prepared_plain_.end()) {
    if (it->second.error) std::rethrow_exception(it->second.error);
    return it->second.answer;
  }
  return answer_step(q, arms_.front());
}

planner::StepAnnotation PilePlugin::check_safe_step(const planner::SafeStepQuery& q) {
  if (auto it = prepared_safe_.find(q); it != prepared_safe_.end()) {
    if (it->second.error) std::rethrow_exception(it->second.error);
    return it->second.answer;
  }
  return answer_safe_step(q, arms_.front());
}

void PilePlugin::prepare(const std::vector<planner::StepQuery>& plain,
                         const std::vector<planner::SafeStepQuery>& safe) {
  // The safe steps first: each solves a bimanual problem, the costlier kind.
  const std::size_t n = safe.size() + plain.size();
  std::vector<Prepared> out(n);
  auto work = [&](std::size_t i, Arms& arms) {
    try {
      out[i].answer = i < safe.size() ? answer_safe_step(safe[i], arms)
                                      : answer_step(plain[i - safe.size()], arms);
    } catch (...) {
      out[i].error = std::current_exception();
    }
  };
  // Steps that share their IK problems go to one thread together: a lift of X from each of its
  // supporters (one reach), a safe step's variants by the other arguments (one solve).
  auto shares = [&](std::size_t i) {
    if (i < safe.size()) {
      const auto& q = safe[i];
      return "safe|" + q.action + "|" + q.supporter + "|" + q.secured + "|" + q.acting_hand + "|" +
             q.securing_hand;
    }
    const auto& q = plain[i - safe.size()];
    const Object* carried = options_.carry_actions.count(q.action) ? carried_object(q) : nullptr;
    const std::string moved = carried ? carried->id : q.args.empty() ? "" : q.args[0];
    return "plain|" + q.action + "|" + moved + "|" + q.acting_hand;
  };
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::string, std::size_t> group_of;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [it, added] = group_of.emplace(shares(i), groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  auto work_group = [&](std::size_t g, Arms& arms) {
    for (std::size_t i : groups[g]) work(i, arms);
  };
  // MUMPS is not thread-safe: the threads share the work only once Ipopt's calls into it are
  // seen to take pileplan's lock (mumps_lock.cpp), i.e. after the first step that solved.
  std::size_t next = 0;
  while (next < groups.size() && (arms_.size() < 2 || mumps_locked_calls() == 0))
    work_group(next++, arms_.front());
  if (next < groups.size()) {
    std::atomic<std::size_t> shared{next};
    auto run = [&](Arms& arms) {
      for (std::size_t g; (g = shared.fetch_add(1)) < groups.size();) work_group(g, arms);
    };
    std::vector<std::thread> helpers;
    try {
      for (std::size_t k = 1; k < arms_.size() && k < groups.size() - next; ++k)
        helpers.emplace_back(run, std::ref(arms_[k]));
    } catch (const std::system_error&) {
      // No more threads to be had: fewer check the steps, with the same answers.
    }
    if (!helpers.empty())
      for (std::size_t g = next; g < groups.size(); ++g) parallel_checks_ += groups[g].size();
    run(arms_.front());
    for (auto& t : helpers) t.join();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i < safe.size())
      prepared_safe_.insert_or_assign(safe[i], std::move(out[i]));
    else
      prepared_plain_.insert_or_assign(plain[i - safe.size()], std::move(out[i]));
  }
}

std::size_t PilePlugin::ik_solves() const {
  const std::lock_guard<std::mutex> lock(cache_mutex_);
  std::size_t n = 0;
  for (const auto& [key, s] : ik_cache_) n += static_cast<std::size_t>(s.points);
  for (const auto& [key, r] : step_cache_) n += 2 * static_cast<std::size_t>(r.points);
  for (const auto& [key, c] : carry_cache_) n += static_cast<std::size_t>(c.solves);
  return n;
}

}  // namespace pileplan::grounding
