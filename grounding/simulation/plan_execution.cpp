// Plan steps executed in the Bullet world: trajectories of the acting hand, the securing hand's
// hold and force trace, Algorithm 1's update, and the motion of everything else.
#include "pileplan/grounding/plan_execution.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_stands.h"
#include "pileplan/grounding/support_analysis.h"
#include "pileplan/grounding/vertical_extent.h"
#include "pileplan/grounding/way_out.h"

namespace pileplan::grounding {

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A smooth start and stop: the share of the way covered at fraction u of the time.
double smooth(double u) {
  return 0.5 * (1 - std::cos(std::numbers::pi * std::clamp(u, 0.0, 1.0)));
}

}  // namespace

void ExecutionParams::validate() const {
  auto bad = [](const char* f, const char* m) { throw Error(SourceLocation{"", 0, 0, f}, m); };
  auto non_negative = [&](double v, const char* f) {
    if (!std::isfinite(v) || v < 0) bad(f, "must be a finite number >= 0");
  };
  auto positive = [&](double v, const char* f) {
    if (!std::isfinite(v) || v <= 0) bad(f, "must be a finite number > 0");
  };
  physics.validate();
  non_negative(lift_height, "lift_height");
  positive(lift_seconds, "lift_seconds");
  non_negative(push_distance, "push_distance");
  positive(push_seconds, "push_seconds");
  non_negative(hold_seconds, "hold_seconds");
  non_negative(monitor_seconds, "monitor_seconds");
  non_negative(settle_seconds, "settle_seconds");
  non_negative(initial_settle_seconds, "initial_settle_seconds");
  non_negative(motion.distance, "motion.distance");
  non_negative(motion.angle_deg, "motion.angle_deg");
  positive(lost_depth, "lost_depth");
  fall_detector.validate();
  manipulation.validate();
  support.validate();
}

struct PlanExecutor::Impl {
  // What a hand has: an object it caught while securing it (held in the world), or one it
  // lifted (carried out of the world, in the hand until put away).
  struct HandState {
    int object = -1;
    bool caught = false;
    // Lifted: the object is out of the pile, in the hand (a caught one stays where it is).
    bool carries() const { return object >= 0 && !caught; }
  };

  Scene scene;
  Eigen::Isometry3d base;
  ExecutionParams params;
  ReachCheck* reach = nullptr;
  PhysicsWorld world;
  std::map<std::string, int> by_name;  // lower-case id -> object index
  HandState hands[2];                  // indexed by Hand
  std::set<int> away, pushed, lost_set;
  std::vector<std::string> fallen, lost;
  std::set<std::string> fallen_set;
  // What monitoring learnt: (supporter, secured) -> whether the secured object fell.
  std::map<std::pair<int, int>, bool> learnt;
  // (object, what is above it) for objects that could not be taken out: the latter goes first.
  std::set<std::pair<int, int>> blocked;
  double floor_z = -std::numeric_limits<double>::infinity();

  Impl(const Scene& s, const Eigen::Isometry3d& b, const ExecutionParams& p, ReachCheck* r)
      : scene(s), base(b), params(p), reach(r), world(s, p.physics) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const std::string n = lower(scene.objects[i].id);
      if (n == "left" || n == "right")
        throw Error(SourceLocation{"", 0, 0, "objects"},
                    "the scene object \"" + scene.objects[i].id + "\" has the name of a hand");
      by_name.emplace(n, static_cast<int>(i));
    }
    // Below the lowest static object (or the lowest object when none is static) is off the pile.
    double z = std::numeric_limits<double>::infinity();
    for (const auto& o : scene.objects)
      if (o.is_static) z = std::min(z, vertical_extent(o).first);
    if (!std::isfinite(z))
      for (const auto& o : scene.objects) z = std::min(z, vertical_extent(o).first);
    if (std::isfinite(z)) floor_z = z - params.lost_depth;
    if (params.initial_settle_seconds > 0) wait(params.initial_settle_seconds, -1, nullptr);
  }

  const Object& obj(int i) const { return scene.objects[static_cast<std::size_t>(i)]; }
  Object now(int i) const {
    Object o = obj(i);
    const Pose p = world.pose(i);
    o.position = p.position;
    o.orientation = p.orientation;
    return o;
  }
  std::optional<Hand> hand_holding(int object) const {
    for (Hand h : {Hand::kLeft, Hand::kRight})
      if (hands[static_cast<int>(h)].object == object) return h;
    return std::nullopt;
  }
  HandState& state(Hand h) { return hands[static_cast<int>(h)]; }

  // One time step; the securing hand's sensor reads the force along gravity.
  // The securing hand of the step under way: it waits at the secure pose, off the object's
  // surface, and catches the object once it moved (fell into the hand).
  struct Securing {
    int object = -1;
    Pose rest;
    Eigen::Vector3d hand_point = Eigen::Vector3d::Zero();
    bool caught = false;
  };
  Securing securing;

  // One time step; the securing hand's sensor reads the force along gravity.
  void step(int monitored, std::vector<ForceSample>* trace) {
    world.run(params.physics.time_step);
    Securing& s = securing;
    if (s.object >= 0 && !s.caught) {
      const Displacement d = displacement(obj(s.object), s.rest, world.pose(s.object));
      if (d.distance > params.catch_distance || d.angle_deg > params.catch_angle_deg) {
        world.hold_centre(s.object);
        s.caught = true;
      }
    }
    if (trace) trace->push_back({world.time(), s.caught ? world.hold_force(monitored).z() : 0.0});
  }
  void wait(double seconds, int monitored, std::vector<ForceSample>* trace) {
    const double dt = params.physics.time_step;
    const long long n = std::llround(std::ceil(seconds / dt - 1e-9));
    for (long long k = 0; k < n; ++k) step(monitored, trace);
  }
  // Moves a kinematic object by `offset` over `seconds`, one pose per time step.
  void carry(int object, const Eigen::Vector3d& offset, double seconds, int monitored,
             std::vector<ForceSample>* trace) {
    const Pose start = world.pose(object);
    const double dt = params.physics.time_step;
    const long long n = std::max(1LL, std::llround(std::ceil(seconds / dt - 1e-9)));
    for (long long k = 1; k <= n; ++k) {
      Pose p = start;
      p.position += smooth(static_cast<double>(k) / static_cast<double>(n)) * offset;
      world.set_kinematic_pose(object, p);
      step(monitored, trace);
    }
  }
  // Which way the hand can take the object out, away from the middle of the pile, and what is
  // above it (as scene indices).
  WayOut exit_path(int object, const std::vector<int>& held) const {
    const Scene now_scene = world.current_scene();
    int index = -1;
    std::vector<int> held_index;
    Eigen::Vector2d middle = Eigen::Vector2d::Zero();
    int movable = 0;
    std::vector<int> scene_index;  // now_scene index -> scene index
    for (std::size_t i = 0; i < now_scene.objects.size(); ++i) {
      const Object& o = now_scene.objects[i];
      scene_index.push_back(by_name.at(lower(o.id)));
      if (o.id == obj(object).id) index = static_cast<int>(i);
      for (int h : held)
        if (o.id == obj(h).id) held_index.push_back(static_cast<int>(i));
      if (o.is_static) continue;
      middle += o.position.head<2>();
      ++movable;
    }
    if (index < 0) return {{params.lift_height * Eigen::Vector3d::UnitZ()}, {}};
    middle /= std::max(1, movable);
    WayOutParams wp;
    wp.distance = params.lift_height;
    WayOut out = way_out(now_scene, index, now(object).position.head<2>() - middle, wp, held_index);
    for (int& a : out.above) a = scene_index[static_cast<std::size_t>(a)];
    return out;
  }
  // The hand takes the object out of the world along `legs`, the time shared by length.
  void take_away(int object, const std::vector<Eigen::Vector3d>& legs, int monitored,
                 std::vector<ForceSample>* trace) {
    if (auto h = hand_holding(object); h && state(*h).caught) {
      world.release(object);
      state(*h) = {};
    }
    world.make_kinematic(object);
    double length = 0;
    for (const auto& l : legs) length += l.norm();
    for (const auto& l : legs)
      carry(object, l, params.lift_seconds * (length > 0 ? l.norm() / length : 1), monitored,
            trace);
    world.remove(object);
  }
};

PlanExecutor::PlanExecutor(const Scene& scene, const Eigen::Isometry3d& base_in_world,
                           const ExecutionParams& params, ReachCheck* reach) {
  params.validate();
  impl_ = std::make_unique<Impl>(scene, base_in_world, params, reach);
}

PlanExecutor::~PlanExecutor() = default;

const PhysicsWorld& PlanExecutor::world() const {
  return impl_->world;
}
const ExecutionParams& PlanExecutor::params() const {
  return impl_->params;
}
bool PlanExecutor::cleared() const {
  const Impl& w = *impl_;
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!w.scene.objects[i].is_static && !w.away.count(k) && !w.lost_set.count(k)) return false;
  }
  return true;
}
const std::vector<std::string>& PlanExecutor::fallen() const {
  return impl_->fallen;
}
const std::vector<std::string>& PlanExecutor::lost() const {
  return impl_->lost;
}

Scene PlanExecutor::planning_scene() const {
  const Impl& w = *impl_;
  Scene s = w.world.current_scene();
  for (Hand h : {Hand::kLeft, Hand::kRight}) {
    const auto& st = w.hands[static_cast<int>(h)];
    if (st.carries()) s.objects.push_back(w.now(st.object));
  }
  return s;
}

SupportGraph PlanExecutor::support_graph() const {
  const Impl& w = *impl_;
  SupportGraph g = planning_graph(analyse_support(w.world.current_scene(), w.params.support));
  for (const auto& [edge, fell] : w.learnt) {
    const int a = g.find(w.obj(edge.first).id), b = g.find(w.obj(edge.second).id);
    if (a < 0 || b < 0 || !g.has_edge(a, b)) continue;
    g.remove_edge(a, b);
    if (fell) g.add_edge({a, b, SupportLabel::kCertain, std::nullopt});
  }
  // An object that could not be taken out holds up, for the planner, what was in its way. If
  // what was in the way may hold it up in turn, that stays, as uncertain: the object in the way
  // is then lifted with the other secured, not plainly (it would fall).
  for (const auto& [below, above] : w.blocked) {
    const int a = g.find(w.obj(below).id), b = g.find(w.obj(above).id);
    if (a < 0 || b < 0) continue;
    if (g.has_edge(b, a)) {
      SupportEdge back = *g.edge(b, a);
      g.remove_edge(b, a);
      if (back.label == SupportLabel::kCertain)
        back.reason = w.obj(above).id + " may hold up " + w.obj(below).id +
                      ", which could not be taken out past it";
      back.label = SupportLabel::kUncertain;
      g.add_edge(back);
    }
    if (g.has_edge(a, b)) g.remove_edge(a, b);
    g.add_edge({a, b, SupportLabel::kCertain, std::nullopt});
  }
  for (Hand h : {Hand::kLeft, Hand::kRight}) {
    const auto& st = w.hands[static_cast<int>(h)];
    if (st.object < 0) continue;
    int v = g.find(w.obj(st.object).id);
    if (v < 0) v = g.add_vertex(w.obj(st.object).id);
    // The hand holds it up: nothing else does.
    for (int u : g.supporters(v)) g.remove_edge(u, v);
    int hv = g.find(to_string(h));
    if (hv < 0) hv = g.add_vertex(to_string(h));
    g.add_edge({hv, v, SupportLabel::kCertain, std::nullopt});
  }
  return g;
}

std::set<std::string> PlanExecutor::carried() const {
  const Impl& w = *impl_;
  std::set<std::string> out;
  for (const auto& st : w.hands)
    if (st.carries()) out.insert(w.obj(st.object).id);
  return out;
}

std::string PlanExecutor::planning_problem() const {
  const Impl& w = *impl_;
  std::string objects, init;
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    const int k = static_cast<int>(i);
    const std::string n = lower(w.scene.objects[i].id);
    if (w.away.count(k) || w.lost_set.count(k)) objects += " " + n;
    if (w.away.count(k)) init += " (away " + n + ")";
    if (w.pushed.count(k)) init += " (pushed " + n + ")";
  }
  for (Hand h : {Hand::kLeft, Hand::kRight}) {
    const auto& st = w.hands[static_cast<int>(h)];
    if (st.carries())
      init += " (holding " + std::string(to_string(h)) + " " + lower(w.obj(st.object).id) + ")";
  }
  std::string text = "(define (problem execution-state)\n";
  if (!objects.empty()) text += "  (:objects" + objects + " - item)\n";
  return text + "  (:init" + init + "))\n";
}

namespace {

enum class Action { kLift, kPush, kPutAway };

std::optional<Hand> hand_of(const std::string& n) {
  if (n == "left") return Hand::kLeft;
  if (n == "right") return Hand::kRight;
  return std::nullopt;
}

// A step's names resolved against the scene.
struct ResolvedStep {
  Action action = Action::kLift;
  Hand acting = Hand::kRight;
  int object = -1;
  std::optional<Hand> securing;
  int secured = -1, supporter = -1;
};

ResolvedStep resolve(const std::map<std::string, int>& by_name, const Scene& scene,
                     const ScenePlanStep& step, const std::string& name) {
  auto input_error = [&](const std::string& m) { throw Error(name + ": " + m); };
  auto object_of = [&](const std::string& n) {
    const auto it = by_name.find(lower(n));
    if (it == by_name.end()) input_error("no object \"" + n + "\" in the scene");
    return it->second;
  };
  auto is_static = [&](int i) { return scene.objects[static_cast<std::size_t>(i)].is_static; };
  // Every argument is a hand or a scene object.
  for (const auto& a : step.arguments)
    if (!hand_of(a)) object_of(a);

  ResolvedStep r;
  std::size_t object_arg = 0, hand_arg = 2, arity = 3;
  if (step.action == "lift") {
    r.action = Action::kLift;
  } else if (step.action == "push") {
    r.action = Action::kPush;
  } else if (step.action == "put-away") {
    r.action = Action::kPutAway;
    object_arg = 1;
    hand_arg = 0;
    arity = 2;
  } else {
    input_error("the simulation cannot execute the action \"" + step.action +
                "\" (it executes push, lift and put-away)");
  }
  if (step.arguments.size() != arity) input_error("wrong number of arguments for " + step.action);
  const auto acting = hand_of(step.arguments[hand_arg]);
  if (!acting) input_error("\"" + step.arguments[hand_arg] + "\" is not a hand");
  r.acting = *acting;
  if (hand_of(step.arguments[object_arg]))
    input_error("\"" + step.arguments[object_arg] + "\" is a hand, not an object");
  r.object = object_of(step.arguments[object_arg]);
  if (is_static(r.object)) input_error("\"" + step.arguments[object_arg] + "\" is static");
  if (!step.safe) return r;
  r.securing = hand_of(step.securing_hand);
  if (!r.securing) input_error("\"" + step.securing_hand + "\" is not a hand");
  if (!step.acting_hand.empty() && hand_of(step.acting_hand) != r.acting)
    input_error("the acting hand is not the step's hand argument");
  if (*r.securing == r.acting) input_error("one hand cannot act and secure");
  if (hand_of(step.secured)) input_error("the secured \"" + step.secured + "\" is a hand");
  r.secured = object_of(step.secured);
  if (is_static(r.secured)) input_error("the secured \"" + step.secured + "\" is static");
  r.supporter = step.supporter.empty() ? r.object : object_of(step.supporter);
  if (r.secured == r.object) input_error("the acting hand's object is the secured one");
  return r;
}

// The joints of the plan's IK solution for a safe step (its details, as the pile plugin writes
// them: ik.joint_names, ik.joint_values); empty when the details have none.
// What the step's details say of how it is done (PlannedReach): the IK solution it was
// checked with, the stand, the grasp point, the secure pose.
PlannedReach planned_reach(const ScenePlanStep& step) {
  PlannedReach out;
  if (step.details.empty()) return out;
  out.stand = step_stand(step.details);
  const auto d = nlohmann::json::parse(step.details, nullptr, false);
  if (d.is_discarded() || !d.is_object()) return out;
  if (d.contains("grasp") && d["grasp"].is_number_integer()) out.grasp = d["grasp"].get<int>();
  if (d.contains("secure") && d["secure"].is_number_integer()) out.secure = d["secure"].get<int>();
  if (!d.contains("ik") || !d["ik"].is_object()) return out;
  const auto& ik = d["ik"];
  if (!ik.contains("joint_names") || !ik.contains("joint_values")) return out;
  const auto& names = ik["joint_names"];
  const auto& values = ik["joint_values"];
  if (!names.is_array() || !values.is_array() || names.size() != values.size()) return out;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].is_string() && values[i].is_number())
      out.joints[names[i].get<std::string>()] = values[i].get<double>();
  return out;
}

}  // namespace

void PlanExecutor::check(const ScenePlanStep& step, const std::string& name) const {
  resolve(impl_->by_name, impl_->scene, step, name);
}

StepRecord PlanExecutor::execute(const ScenePlanStep& step, const std::string& name) {
  Impl& w = *impl_;
  auto fail = [&](const std::string& m) {
    throw StepFailure(StepFailure::Kind::kNotExecutable, name + ": " + m);
  };
  const ResolvedStep rs = resolve(w.by_name, w.scene, step, name);
  const Action action = rs.action;
  const Hand acting = rs.acting;
  const int object = rs.object;
  const std::optional<Hand> securing = rs.securing;
  const int secured = rs.secured, supporter = rs.supporter;

  // The world must allow the step now.
  const bool present = w.world.present(object);
  const auto holder = w.hand_holding(object);
  // A lift from the hand that carries the object (the domain lets a hand take it from the
  // other one): a hand-over.
  const bool hand_over = action == Action::kLift && !present && holder && *holder != acting &&
                         w.state(*holder).carries() && !securing &&
                         hand_of(step.arguments[1]) == holder;
  if (action == Action::kPutAway) {
    if (holder != acting)
      fail("the " + std::string(to_string(acting)) + " hand does not hold " + w.obj(object).id);
  } else if (hand_over) {
    // The object is passed from one hand to the other: nothing in the world moves.
    if (w.state(acting).object >= 0)
      fail("the " + std::string(to_string(acting)) + " hand is not free");
  } else {
    if (!present) fail(w.obj(object).id + " is no longer in the world");
    if (holder == acting) fail("the " + std::string(to_string(acting)) + " hand holds it already");
    if (action == Action::kLift && w.state(acting).object >= 0)
      fail("the " + std::string(to_string(acting)) + " hand is not free");
    if (action == Action::kPush && holder)
      fail(w.obj(object).id + " is held by the " + to_string(*holder) + " hand");
  }
  if (securing) {
    if (w.state(*securing).object >= 0)
      fail("the securing " + std::string(to_string(*securing)) + " hand is not free");
    if (!w.world.present(secured)) fail(w.obj(secured).id + " is no longer in the world");
  }

  StepRecord rec;
  rec.step = step;
  rec.acting_hand = to_string(acting);
  rec.object = w.obj(object).id;
  rec.hand_over = hand_over;
  const Approach approach = action == Action::kPush ? Approach::kFromFront : Approach::kFromAbove;
  const Object target_now = w.now(object);
  // Where the plan has the robot stand for the step (a robot that walks around the table), and
  // which point of the object's top the hand takes.
  const PlannedReach planned = planned_reach(step);
  const std::optional<Eigen::Isometry3d>& stand = planned.stand;
  const Eigen::Isometry3d base = stand.value_or(w.base);
  if (stand && ((stand->translation() - w.base.translation()).norm() > 1e-6 ||
                !stand->linear().isApprox(w.base.linear(), 1e-6)))
    rec.stand = stand;  // the report names a stand other than the base only
  rec.acting_target =
      grasp_target(target_now, approach, base, w.params.manipulation, planned.grasp);
  std::optional<Object> secured_now;
  if (securing) {
    secured_now = w.now(secured);
    rec.securing_target = secure_target(*secured_now, base, w.params.manipulation, planned.secure);
  }
  // An object already in the hand (put-away) needs no reaching.
  if (w.reach && !(action == Action::kPutAway) && !hand_over) {
    const Scene now = w.world.current_scene();
    if (auto why = w.reach->unreachable(acting, target_now, approach,
                                        secured_now ? &*secured_now : nullptr, &now, planned))
      throw StepFailure(StepFailure::Kind::kUnreachable, name + ": " + *why, {}, rec.object);
  }

  // Poses before the step, and the graph Algorithm 1 corrects.
  std::vector<std::optional<Pose>> before(w.scene.objects.size());
  for (std::size_t i = 0; i < before.size(); ++i)
    if (w.world.present(static_cast<int>(i))) before[i] = w.world.pose(static_cast<int>(i));
  std::vector<char> held_before(w.scene.objects.size(), 0);
  for (Hand h : {Hand::kLeft, Hand::kRight})
    if (w.state(h).object >= 0 && w.state(h).caught)
      held_before[static_cast<std::size_t>(w.state(h).object)] = 1;
  std::optional<SupportGraph> graph_before;
  if (securing) graph_before = support_graph();

  // A lifted object leaves without passing through another one (the secured one included):
  // a kinematic body pushed through the pile would fling it.
  std::vector<Eigen::Vector3d> exit;
  if ((action == Action::kLift && !hand_over) ||
      (action == Action::kPutAway && w.world.present(object))) {
    // Held objects stay put when it is pulled out from under them: the secured one, and what a
    // hand caught earlier.
    std::vector<int> held;
    if (securing) held.push_back(secured);
    for (Hand h : {Hand::kLeft, Hand::kRight})
      if (w.state(h).object >= 0 && w.state(h).caught) held.push_back(w.state(h).object);
    WayOut way = w.exit_path(object, held);
    if (way.legs.empty()) {
      // What is above must go first: the graph says so from now on. A static object above
      // never goes: then the step cannot be executed at all.
      std::vector<std::string> ids;
      std::string list;
      bool movable_above = false;
      for (int a : way.above) {
        list += (list.empty() ? "" : ", ") + w.obj(a).id;
        if (w.obj(a).is_static) continue;
        movable_above = true;
        w.blocked.insert({object, a});
        ids.push_back(w.obj(a).id);
      }
      throw StepFailure(
          movable_above ? StepFailure::Kind::kBlocked : StepFailure::Kind::kNotExecutable,
          name + ": " + w.obj(object).id +
              " cannot be taken out: every way up or out of the pile meets another object" +
              (list.empty() ? "" : " (above it: " + list + ")"),
          ids, w.obj(object).id);
    }
    exit = std::move(way.legs);
  }
  rec.exit_path = exit;

  std::vector<ForceSample> trace;
  std::vector<ForceSample>* monitor = securing ? &trace : nullptr;
  if (securing) {
    w.securing = {secured, w.world.pose(secured), rec.securing_target->position, false};
    w.wait(w.params.hold_seconds, secured, monitor);
  }
  switch (action) {
    case Action::kLift:
      if (hand_over)
        w.state(*holder) = {};
      else
        w.take_away(object, exit, secured, monitor);
      w.state(acting) = {object, false};
      break;
    case Action::kPutAway:
      if (w.world.present(object)) w.take_away(object, exit, secured, monitor);
      w.state(acting) = {};
      w.away.insert(object);
      break;
    case Action::kPush:
      w.world.make_kinematic(object);
      // The push direction: the acting hand's approach from the robot's side.
      w.carry(object, w.params.push_distance * rec.acting_target.approach, w.params.push_seconds,
              secured, monitor);
      w.world.make_dynamic(object);
      w.pushed.insert(object);
      break;
  }
  if (securing) {
    w.wait(w.params.monitor_seconds, secured, monitor);
    MonitorRecord m;
    m.supporter = w.obj(supporter).id;
    m.secured = w.obj(secured).id;
    m.securing_hand = to_string(*securing);
    m.verdict = detect_fall(trace, w.params.fall_detector);
    m.trace = std::move(trace);
    if (m.verdict.fell) {
      if (!w.world.held(secured)) w.world.hold_centre(secured);
      w.state(*securing) = {secured, true};  // it rests in the hand now
    } else {
      w.world.release(secured);
    }
    w.securing = {};
    w.learnt[{supporter, secured}] = m.verdict.fell;
    const int a = graph_before->find(m.supporter), b = graph_before->find(m.secured);
    const auto e = a >= 0 && b >= 0 ? graph_before->edge(a, b) : std::nullopt;
    if (e && e->label != SupportLabel::kCertain) {
      m.graphs = correct_support_graph(*graph_before, {m.supporter, m.secured, m.securing_hand},
                                       m.verdict.fell);
      m.corrected = true;
    }
    rec.monitor = std::move(m);
  }
  w.wait(w.params.settle_seconds, -1, nullptr);

  // Off the surfaces: out of the world.
  for (std::size_t i = 0; i < w.scene.objects.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!w.world.present(k) || w.scene.objects[i].is_static) continue;
    if (w.world.pose(k).position.z() < w.floor_z) {
      if (auto h = w.hand_holding(k)) w.state(*h) = {};
      w.world.remove(k);
      w.lost_set.insert(k);
      w.lost.push_back(w.scene.objects[i].id);
    }
  }
  for (std::size_t i = 0; i < before.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!before[i]) continue;
    const bool lost = w.lost_set.count(k) > 0;  // present before, so lost in this step
    const bool taken = k == object && action != Action::kPush;  // carried away on purpose
    if (taken) continue;
    ObjectMotion m;
    m.id = w.scene.objects[i].id;
    m.displacement = displacement(w.scene.objects[i], *before[i], w.world.pose(k));
    m.lost = lost;
    if (!m.lost && !w.params.motion.exceeded(m.displacement)) continue;
    // What a hand holds (caught while securing it) moves with the hand, not by falling.
    m.unintended = k != object && k != secured && !held_before[i];
    if (m.unintended) {
      rec.unintended_falls.push_back(m.id);
      if (w.fallen_set.insert(m.id).second) w.fallen.push_back(m.id);
    }
    rec.moved.push_back(std::move(m));
  }
  rec.scene_after = w.world.current_scene();
  rec.time_after = w.world.time();
  return rec;
}

}  // namespace pileplan::grounding
