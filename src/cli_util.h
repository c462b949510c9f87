// Small pieces shared by the subcommands: the support-analysis, robot and fall-detector options.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "output_file.h"
#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/fall_detection.h"
#include "pileplan/grounding/robot_model.h"
#include "pileplan/grounding/scene_planning.h"
#include "pileplan/grounding/support_analysis.h"

namespace pileplan::cli {

// Registers --strategy, --ud/--no-ud, --alpha-max, --margin, --min-support-ratio,
// --polygon-sides on `sub`; the values land in `params` when parsed. `with_strategy` false
// leaves out --strategy and --ud (eval --table runs all of them).
void add_support_options(CLI::App* sub, grounding::SupportParams& params,
                         bool with_strategy = true);

// The robot of scene planning: a URDF, its config, where its base stands, the hip's joints.
struct RobotOptions {
  std::string robot, config, hip = "full";
  std::vector<double> pose{0, 0, 0, 0};  // x y z yaw
  bool no_collision = false;             // reach only, the paper's check
  double min_clearance = 0.01;           // m
  bool pile_clearance = true;            // keep the clearance from the movable objects too
  bool check_reach = true;               // check plain lifts and pushes by IK too
  bool check_every_step = false;         // check every step while the task is built
  CLI::Option* pose_option = nullptr;    // --robot-pose, to tell whether it was given
  bool place = false;                    // --place-robot: at the scene's table (place_robot)
  int ik_threads = 0;                    // threads for the IK checks (0: one per core)
  bool clear_pushes = false;             // a clearing plan may push too
  bool walk_around = false;              // steps from the table's other sides too
};
// Registers --robot (when `with_robot`), --config, --robot-pose, --place-robot (when
// `with_placement`: commands with a scene) and --hip; all but --hip need `needs` when given.
void add_robot_options(CLI::App* sub, RobotOptions& o, bool with_robot = true,
                       CLI::Option* needs = nullptr, bool with_placement = true);

struct LoadedRobot {
  grounding::RobotModel model;
  grounding::BimanualConfig config;
  grounding::IkOptions ik;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // in the scene's world frame
  // The pile plugin's checks as the options ask (--no-collision: none of them, as the paper).
  bool pile_obstacles = true, check_plain_steps = true, defer_checks = true;
  int ik_threads = 0;
  std::string placement;  // --place-robot: where the robot was placed, for people
  // --clear-with-pushes: a clearing task keeps every action (ScenePlanningOptions::clear_left_out
  // emptied)
  bool clear_pushes = false;
  // --walk-around: a step the robot cannot take from its base may be taken from another side
  // of the table (other_stands).
  bool walk_around = false;
};
// Reads the URDF and its config (beside it unless --config); throws pileplan::Error. The base
// is --robot-pose, else placed at the scene's table (--place-robot), else the scene's
// robot_pose (when `scene` has one), else the origin.
LoadedRobot load_robot(const RobotOptions& o, const grounding::Scene* scene = nullptr);

// The scene planning options the robot options ask for: IK, base, the plugin's checks, deferred
// checks, pushes in clearing and (walk_around) the other stands at `scene`'s table.
void apply_robot(const LoadedRobot& r, const grounding::Scene& scene,
                 grounding::ScenePlanningOptions& so);

// Registers --short-window, --long-window, --threshold and --gravity (fall detection).
void add_fall_detector_options(CLI::App* sub, grounding::FallDetectorParams& params,
                               std::vector<double>& gravity);
// The --gravity values as a unit vector; throws pileplan::Error for a zero vector.
Eigen::Vector3d gravity_vector(const std::vector<double>& g);

}  // namespace pileplan::cli
