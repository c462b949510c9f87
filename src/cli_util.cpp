#include "cli_util.h"

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "pileplan/error.h"
#include "pileplan/grounding/robot_placement.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene_frames.h"

namespace pileplan::cli {

void add_support_options(CLI::App* sub, grounding::SupportParams& p, bool with_strategy) {
  using grounding::SupportStrategy;
  if (with_strategy) {
    static const std::map<std::string, SupportStrategy> names{
        {"a0", SupportStrategy::kAlpha0},
        {"a10n", SupportStrategy::kAlphaNoSupport},
        {"a10s", SupportStrategy::kAlphaSupport},
        {"eq", SupportStrategy::kEquilibrium}};
    sub->add_option("--strategy", p.strategy,
                    "a0: no angle threshold; a10n: near-vertical contacts give no support; "
                    "a10s: they give unknown support both ways; eq: static equilibrium "
                    "(removal test; --ud and --alpha-max do not apply)")
        ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
        ->default_str(grounding::to_string(p.strategy));
    sub->add_flag("--ud,!--no-ud", p.uncertainty_detection,
                  "uncertainty detection: add potential top-down support (default on)");
  }
  sub->add_option("--alpha-max", p.alpha_max_deg,
                  "angle between separating plane and gravity below which the act relation "
                  "is unknown [deg] (a10n, a10s)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  sub->add_option("--margin", p.contact_margin,
                  "contact margin δc: shapes are inflated by it [m] (a0, a10n, a10s)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--min-support-ratio", p.min_support_ratio,
                  "r_s,min: UD adds top-down support below this support area ratio")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--polygon-sides", p.polygon_sides,
                  "sides of the polygons that approximate round outlines")
      ->capture_default_str()
      ->check(CLI::Range(3, 1024));
  auto& eq = p.equilibrium;
  sub->add_option("--eq-margin", eq.patches.margin,
                  "eq: every shape is grown by this for the contact patches [m] (the rules' "
                  "--margin is 0.01)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--friction-low", eq.friction_low,
                  "eq: the lowest friction coefficient the pile may have")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--friction-high", eq.friction_high,
                  "eq: the highest; an edge found at one and not the other is uncertain")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  sub->add_option("--rest-friction-steps", eq.rest_friction_steps,
                  "eq: where something cannot rest at --friction-low, the cases start at the "
                  "lowest of this many steps up to --friction-high at which it can, the pile "
                  "being seen at rest (0: at --friction-low)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  sub->add_option("--mass-perturbation", eq.mass_perturbation,
                  "eq: masses also scaled by 1 ± this, heavier at the top or at the bottom "
                  "(0: nominal masses only)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.99));
  sub->add_option("--tilt", eq.tilt_deg,
                  "eq: gravity also tilted by this much towards ±x and ±y [deg]; what falls "
                  "only then rests only just, and its edge is uncertain (0: upright only)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 20.0));
  sub->add_option("--density", eq.equilibrium.default_density,
                  "eq: density of objects without mass or density [kg/m³]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->parse_complete_callback([&eq]() {
    if (eq.friction_high < eq.friction_low)
      throw CLI::ValidationError("--friction-high", "must be at least --friction-low");
  });
}

void add_fall_detector_options(CLI::App* sub, grounding::FallDetectorParams& p,
                               std::vector<double>& gravity) {
  sub->add_option("--short-window", p.short_window, "v: samples of the short median window")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--long-window", p.long_window, "w: samples of the long median window")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--threshold", p.threshold, "F_max: a fall is f̂ above this (sensor unit)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--gravity", gravity,
                  "direction of gravity in the sensor frame, for 4-column traces")
      ->expected(3)
      ->delimiter(' ')
      ->default_str("0 0 -1");
}

void add_robot_options(CLI::App* sub, RobotOptions& o, bool with_robot, CLI::Option* needs,
                       bool with_placement) {
  // --hip has no `needs`: plan took it without --scene before.
  auto need = [&](CLI::Option* opt) {
    if (needs) opt->needs(needs);
  };
  if (with_robot)
    need(sub->add_option("--robot", o.robot, "robot model (URDF) for the safe steps' IK"));
  need(sub->add_option("--config", o.config, "robot config (JSON); default: beside the URDF"));
  o.pose_option = sub->add_option("--robot-pose", o.pose,
                                  "the robot base in the scene: \"x y z yaw\" (default: the "
                                  "scene's robot_pose, else the origin)")
                      ->expected(4)
                      ->delimiter(' ');
  need(o.pose_option);
  if (with_placement)
    need(sub->add_flag("--place-robot", o.place,
                       "stand the robot at the scene's table: at the edge facing the camera (else "
                       "the origin), in line with the pile, as close as its shapes allow, the "
                       "table top at the config's work_height above the base")
             ->excludes(o.pose_option));
  sub->add_option("--hip", o.hip, "hip joints free in safe-step IK: full (3) or yaw")
      ->check(CLI::IsMember({"full", "yaw"}))
      ->capture_default_str();
  need(sub->add_flag("--no-collision", o.no_collision,
                     "the paper's check: IK for reach only (no clearance), plain steps unchecked"));
  need(sub->add_option("--min-clearance", o.min_clearance,
                       "metres the arms keep from each other and from the scene's objects")
           ->check(CLI::NonNegativeNumber)
           ->capture_default_str());
  need(sub->add_flag("--pile-clearance,!--no-pile-clearance", o.pile_clearance,
                     "keep the clearance from the pile's objects too, not only from the table "
                     "(default)"));
  need(sub->add_flag("--check-reach,!--no-reach-check", o.check_reach,
                     "check plain lifts and pushes by IK too, pre-pose and target pose, and "
                     "put-away steps at the carry pose (default)"));
  need(sub->add_flag("--check-every-step", o.check_every_step,
                     "check every step while the task is built, not only those a plan uses"));
  need(sub->add_flag("--clear-with-pushes", o.clear_pushes,
                     "let a clearing plan push too (left out by default: a push moves nothing "
                     "away, and what it shoves may fall)"));
  need(sub->add_flag("--walk-around", o.walk_around,
                     "a step the robot cannot take from its base may be taken from another side "
                     "of the table (a robot that walks around it; the step's details say where)"));
  need(sub->add_option("--ik-threads", o.ik_threads,
                       "threads that check a plan's steps by IK (0: one per core); the plan "
                       "does not depend on it")
           ->check(CLI::NonNegativeNumber)
           ->capture_default_str());
}

LoadedRobot load_robot(const RobotOptions& o, const grounding::Scene* scene) {
  LoadedRobot r{
      grounding::RobotModel::from_urdf_file(o.robot),
      grounding::BimanualConfig::from_json_file(
          o.config.empty() ? grounding::BimanualConfig::default_path_for(o.robot) : o.config),
      {},
      grounding::robot_pose(o.pose[0], o.pose[1], o.pose[2], o.pose[3]),
      true,
      true,
      true,
      o.ik_threads,
      {}};
  r.ik.hip = grounding::hip_mode_from_string(o.hip);
  r.ik.avoid_collisions = !o.no_collision;
  r.ik.min_clearance = o.min_clearance;
  r.pile_obstacles = o.pile_clearance && !o.no_collision;
  r.check_plain_steps = o.check_reach && !o.no_collision;
  r.defer_checks = !o.check_every_step;
  r.clear_pushes = o.clear_pushes;
  r.walk_around = o.walk_around;
  if (o.place) {
    if (!scene) throw Error(SourceLocation{"", 0, 0, "--place-robot"}, "needs a scene");
    const grounding::RobotPlacement p = grounding::place_robot(*scene, r.model, r.config, r.ik);
    r.base = p.base;
    const Eigen::Vector3d t = p.base.translation();
    const double yaw = grounding::yaw_of(p.base);
    std::ostringstream m;
    m << "robot placed at " << t.x() << " " << t.y() << " " << t.z() << " yaw " << yaw << ", "
      << p.edge_distance << " m from the edge of " << p.table << " that faces the " << p.faced_from;
    r.placement = m.str();
  } else if (scene && scene->robot_pose && !(o.pose_option && o.pose_option->count() > 0)) {
    r.base = grounding::to_isometry(*scene->robot_pose);
  }
  return r;
}

void apply_robot(const LoadedRobot& r, const grounding::Scene& scene,
                 grounding::ScenePlanningOptions& so) {
  so.ik = r.ik;
  so.base_in_world = r.base;
  so.plugin.pile_obstacles = r.pile_obstacles;
  so.plugin.check_plain_steps = r.check_plain_steps;
  so.plugin.ik_threads = r.ik_threads;
  so.defer_checks = r.defer_checks;
  if (r.clear_pushes) so.clear_left_out.clear();
  if (r.walk_around)
    so.other_stands = grounding::other_stands(scene, r.base, r.model, r.config, r.ik);
}

Eigen::Vector3d gravity_vector(const std::vector<double>& g) {
  Eigen::Vector3d v(g.at(0), g.at(1), g.at(2));
  if (!(v.norm() > 1e-9)) throw Error(SourceLocation{"", 0, 0, "--gravity"}, "must not be zero");
  return v.normalized();
}

}  // namespace pileplan::cli
