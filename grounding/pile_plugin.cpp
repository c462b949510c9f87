#include "pileplan/grounding/pile_plugin.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_placement.h"
#include "pileplan/grounding/scene_frames.h"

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
}  // namespace

PilePlugin::PilePlugin(const Scene& scene, const SupportGraph& graph, const RobotModel& robot,
                       const BimanualConfig& config, const IkOptions& ik,
                       const Eigen::Isometry3d& base_in_world, PilePluginOptions options)
    : scene_(scene),
      graph_(graph),
      base_(base_in_world),
      options_(std::move(options)),
      solver_(std::make_unique<BimanualIkSolver>(robot, config, ik)),
      quick_(std::make_unique<BimanualIkSolver>(robot, config, quick_options(ik))) {
  options_.manipulation.validate();
  if (options_.max_detour_blockers < 0)
    throw Error(SourceLocation{"", 0, 0, "max_detour_blockers"}, "must be >= 0");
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
  if (!solver_->clearance()) return;
  // The furniture (static objects) against the robot in its rest posture: a robot whose
  // platform or torso is inside the table plans nothing a real robot could do.
  std::vector<ClearanceObstacle> furniture;
  for (auto& c : obstacles(nullptr, Hand::kLeft, nullptr))
    if (c.object.is_static) furniture.push_back(std::move(c));
  solver_->set_obstacles(std::move(furniture));
  const ClearancePair p = solver_->clearance()->closest(solver_->rest_posture());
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
      acting == Hand::kLeft ? solver_->left_hand_links() : solver_->right_hand_links();
  const auto& other_links =
      acting == Hand::kLeft ? solver_->right_hand_links() : solver_->left_hand_links();
  // What the acted-on object holds up (transitively, in the support graph) is gone before the
  // step, or is the secured object, which stays where it is.
  std::set<std::string> gone;
  if (acted_on) {
    std::vector<std::string> todo{lower(acted_on->id)};
    const auto edges = graph_.edges();
    while (!todo.empty()) {
      const std::string v = todo.back();
      todo.pop_back();
      for (const auto& e : edges)
        if (lower(graph_.name(e.from)) == v && gone.insert(lower(graph_.name(e.to))).second)
          todo.push_back(lower(graph_.name(e.to)));
    }
  }
  if (secured) gone.erase(lower(secured->id));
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
    std::vector<std::string>& blockers) {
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
  const RobotClearance* clearance = solver_->clearance();  // null: reach only
  // Of the first poses only when `partial`.
  auto in_way_of = [&](const std::vector<IkResult>& rs,
                       bool partial = false) -> std::optional<std::set<std::string>> {
    if (!partial && rs.size() != targets.size()) return std::nullopt;
    std::set<std::string> ids;
    for (const IkResult& r : rs) {
      if (!hands_reached(r, solver_->options())) return std::nullopt;
      for (const auto& n : clearance->near(r.joint_values, solver_->options().min_clearance)) {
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
  solver_->set_obstacles(fixed);
  std::vector<IkResult> around_fixed = solve_all(*solver_, nullptr);
  if (!clearance || !all_feasible(around_fixed) || fixed.size() == obstacles.size())
    return around_fixed;
  // That solution among the movable objects too: usually clear, and then it is the answer.
  solver_->set_obstacles(obstacles);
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
    solver_->set_obstacles(std::move(staying));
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
  quick_->set_obstacles(obstacles);
  // Only a way around (every pose clear) or a closest miss with fewer objects in the way
  // changes the answer: once the poses so far miss with as many, the rest need not be solved.
  const auto no_fewer = [&](const std::vector<IkResult>& rs) {
    const auto ids = in_way_of(rs, true);
    return !ids || ids->size() >= in_way.size();
  };
  std::vector<IkResult> around_all = solve_all(*quick_, &around_fixed, no_fewer);
  if (all_feasible(around_all)) return around_all;
  const auto fewer = in_way_of(around_all);
  std::vector<IkResult>& chosen =
      fewer && fewer->size() < in_way.size() ? around_all : around_fixed;
  return put_away_first(chosen, &chosen == &around_all ? *fewer : in_way);
}

const PilePlugin::Reached& PilePlugin::reach(const Object& target, Approach approach, Hand acting) {
  const auto key = std::make_tuple(target.id, static_cast<int>(approach), static_cast<int>(acting));
  if (auto it = step_cache_.find(key); it != step_cache_.end()) return it->second;
  Reached s;
  s.target_pose = target_pose(target, approach, base_, options_.manipulation);
  s.pre_pose = pre_pose(s.target_pose, options_.manipulation);
  const IkTarget idle = idle_hand(acting);
  std::vector<std::pair<IkTarget, IkTarget>> targets;
  for (const HandTarget* pose : {&s.pre_pose, &s.target_pose}) {
    const IkTarget a = to_ik_target(*pose, base_);
    targets.push_back(acting == Hand::kLeft ? std::pair{a, idle} : std::pair{idle, a});
  }
  const auto results =
      solve_around(targets, obstacles(&target, acting, nullptr), {target.id}, s.blockers);
  s.pre = results[0];
  // A failed pre-pose leaves the target pose unsolved: report the pre-pose's result for both.
  s.at = results.size() > 1 ? results[1] : results[0];
  return step_cache_.emplace(key, std::move(s)).first->second;
}

const PilePlugin::Carried& PilePlugin::carry(const Object& target, Hand acting) {
  const auto key = std::make_tuple(target.id, static_cast<int>(acting));
  if (auto it = carry_cache_.find(key); it != carry_cache_.end()) return it->second;
  // Up from where a lift takes the object (a hand that caught it while securing takes it
  // from above too before it carries it off): carry_height up, clear of the pile; if the arm
  // cannot get there, only as far as it must to clear what stays around the object.
  const std::vector<ClearanceObstacle> staying = obstacles(&target, acting, nullptr);
  const HandTarget above = target_pose(target, Approach::kFromAbove, base_, options_.manipulation);
  const HandTarget lift_pre = pre_pose(above, options_.manipulation);
  auto solve_at = [&](const HandTarget& pose) {
    Carried c;
    c.pose = pose;
    if ((lift_pre.position - pose.position).norm() < 1e-9 &&
        (lift_pre.approach - pose.approach).norm() < 1e-9) {
      // The lift's pre-pose among the same obstacles: the lift's answer (its objects in the
      // way go before the lift anyway).
      const Reached& lift = reach(target, Approach::kFromAbove, acting);
      c.ik = lift.pre;
      c.blockers = lift.blockers;
      return c;
    }
    const IkTarget a = to_ik_target(pose, base_), idle = idle_hand(acting);
    ++carry_solves_;
    // The object rides in the hand: it is no obstacle (nor is what it held up, gone before).
    c.ik = solve_around({acting == Hand::kLeft ? std::pair{a, idle} : std::pair{idle, a}}, staying,
                        {target.id}, c.blockers)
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
    if ((low.position - high.position).norm() > 1e-9) c = solve_at(low);
  }
  return carry_cache_.emplace(key, std::move(c)).first->second;
}

IkTarget PilePlugin::idle_hand(Hand acting) const {
  // The other hand stays where the rest posture has it.
  const Eigen::VectorXd& rest = solver_->rest_posture();
  return IkTarget::position_only(
      (acting == Hand::kLeft ? solver_->right_pose(rest) : solver_->left_pose(rest)).translation());
}

std::string PilePlugin::unreached(const IkResult& r, Hand acting, const std::string& where) const {
  const bool reached = hands_reached(r, solver_->options());
  return std::string(reached ? "no collision-free IK solution: " : "no IK solution: ") +
         to_string(acting) + " hand at the " + where +
         (reached ? " (closest: " + closest_text(r) + ")" : " (" + r.status + ")");
}

void PilePlugin::needs_away(planner::StepAnnotation& a, const std::vector<std::string>& blockers,
                            const std::string& who) const {
  for (const auto& b : blockers) a.needs.push_back({options_.away_predicate, {lower(b)}});
  if (!blockers.empty()) a.reason = who + " " + join_ids(blockers) + " now is";
}

planner::StepAnnotation PilePlugin::check_carry(const planner::StepQuery& q, const Object& target,
                                                Hand acting) {
  planner::StepAnnotation a;
  a.applicable = true;
  const Carried& c = carry(target, acting);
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

planner::StepAnnotation PilePlugin::check_step(const planner::StepQuery& q) {
  planner::StepAnnotation a;
  a.applicable = true;
  const bool hand_known =
      q.acting_hand == options_.left_hand || q.acting_hand == options_.right_hand;
  if (!options_.check_plain_steps || !hand_known) return a;
  const Hand acting = q.acting_hand == options_.left_hand ? Hand::kLeft : Hand::kRight;
  if (options_.carry_actions.count(q.action)) {
    // The object is the argument that names a movable scene object (put-away: ?h ?a).
    for (const auto& arg : q.args)
      if (const Object* o = object(arg); o && !o->is_static)
        return options_.carried.count(o->id) ? a : check_carry(q, *o, acting);
    return a;
  }
  const auto it = options_.approach_by_action.find(q.action);
  const Object* target = q.args.empty() ? nullptr : object(q.args[0]);
  if (it == options_.approach_by_action.end() || !target || target->is_static)
    return a;  // nothing the plugin knows how to reach
  const Reached& s = reach(*target, it->second, acting);
  for (const auto& [what, r] : {std::pair{"pre-pose", &s.pre}, std::pair{"target pose", &s.at}}) {
    if (r->feasible) continue;
    a.applicable = false;
    a.reason = unreached(*r, acting, std::string(what) + " of " + q.action + " " + target->id);
    return a;
  }
  nlohmann::ordered_json d;
  d["acting_hand"] = to_string(acting);
  d["target"] = target->id;
  d["approach"] = it->second == Approach::kFromAbove ? "from-above" : "from-front";
  d["pre_pose"] = pose_json(s.pre_pose);
  d["target_pose"] = pose_json(s.target_pose);
  d["clearance"] = {{"pre_pose", clearance_json(s.pre)}, {"target_pose", clearance_json(s.at)}};
  d["needs_away"] = s.blockers;
  a.details = d.dump();
  needs_away(a, s.blockers, "the hand passes where");
  return a;
}

const PilePlugin::Solved& PilePlugin::solve(const Object& target, const Object& secured,
                                            Approach approach, Hand acting) {
  const auto key =
      std::make_tuple(target.id, secured.id, static_cast<int>(approach), static_cast<int>(acting));
  if (auto it = ik_cache_.find(key); it != ik_cache_.end()) return it->second;
  Solved s;
  s.acting_pose =
      pre_pose(target_pose(target, approach, base_, options_.manipulation), options_.manipulation);
  s.securing_pose = secure_pose(secured, base_, options_.manipulation);
  const IkTarget a = to_ik_target(s.acting_pose, base_), b = to_ik_target(s.securing_pose, base_);
  s.ik = solve_around({acting == Hand::kLeft ? std::pair{a, b} : std::pair{b, a}},
                      obstacles(&target, acting, &secured), {target.id, secured.id}, s.blockers)
             .front();
  return ik_cache_.emplace(key, std::move(s)).first->second;
}

planner::StepAnnotation PilePlugin::check_safe_step(const planner::SafeStepQuery& q) {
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
  const Solved& s = solve(*target, *secured, approach, acting);
  const HandAssignment chosen = choose_hands(base_, *target);
  if (!s.ik.feasible) {
    const bool reached = hands_reached(s.ik, solver_->options());
    a.reason = std::string(reached ? "no collision-free bimanual IK solution: "
                                   : "no bimanual IK solution: ") +
               to_string(acting) + " hand at the pre-pose of " + q.action + " " + target->id +
               ", " + to_string(*securing) + " hand securing " + secured->id + " (" +
               (reached ? "closest: " + closest_text(s.ik) : s.ik.status) + ")";
    return a;
  }
  if (options_.prefer_chosen_hands && acting != chosen.acting &&
      solve(*target, *secured, approach, chosen.acting).ik.feasible) {
    a.reason = "ChooseHands: " + target->id + " lies on the " + to_string(chosen.acting) +
               " side, so the " + to_string(chosen.acting) + " hand acts";
    return a;
  }
  a.applicable = true;
  nlohmann::ordered_json d;
  d["acting_hand"] = to_string(acting);
  d["securing_hand"] = to_string(*securing);
  d["target"] = target->id;
  d["secured"] = secured->id;
  d["approach"] = approach == Approach::kFromAbove ? "from-above" : "from-front";
  d["acting_pre_pose"] = pose_json(s.acting_pose);
  d["secure_pose"] = pose_json(s.securing_pose);
  nlohmann::ordered_json ik;
  ik["feasible"] = s.ik.feasible;
  ik["joint_names"] = s.ik.joint_names;
  ik["joint_values"] = std::vector<double>(s.ik.joint_values.data(),
                                           s.ik.joint_values.data() + s.ik.joint_values.size());
  ik["residuals"] = {
      {"left", {{"position", s.ik.left.position}, {"orientation", s.ik.left.orientation}}},
      {"right", {{"position", s.ik.right.position}, {"orientation", s.ik.right.orientation}}}};
  ik["iterations"] = s.ik.iterations;
  ik["restarts"] = s.ik.restarts;
  ik["clearance"] = clearance_json(s.ik);
  d["ik"] = ik;
  d["needs_away"] = s.blockers;
  a.details = d.dump();
  needs_away(a, s.blockers, "the hands pass where");
  return a;
}

}  // namespace pileplan::grounding
