// pileplan ik: bimanual inverse kinematics for one pair of hand targets.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <tuple>
#include <vector>

#include "commands.h"
#include "pileplan/error.h"
#include "pileplan/exit_codes.h"
#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/safe_manipulation.h"
#include "pileplan/grounding/scene.h"
#include "pileplan/grounding/scene_frames.h"

namespace pileplan::cli {

namespace {

using grounding::IkTarget;

// "x y z" (position), "x y z ax ay az" (position + approach axis) or "x y z qw qx qy qz"
// (pose); metres, base frame. Commas may separate the numbers too.
IkTarget parse_target(const std::string& text, const std::string& option) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(d))
      throw Error(option + ": '" + word + "' is not a finite number");
    v.push_back(d);
  }
  const Eigen::Vector3d p = v.size() >= 3 ? Eigen::Vector3d(v[0], v[1], v[2]) : Eigen::Vector3d();
  if (v.size() == 3) return IkTarget::position_only(p);
  if (v.size() == 6) {
    const Eigen::Vector3d a(v[3], v[4], v[5]);
    if (!(a.norm() > 1e-9)) throw Error(option + ": the approach axis must not be zero");
    return IkTarget::position_axis(p, a);
  }
  if (v.size() == 7) {
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-9)) throw Error(option + ": the quaternion must not be zero");
    return IkTarget::pose(p, q);
  }
  throw Error(option + ": expected 3 numbers (x y z), 6 (x y z ax ay az) or 7 " +
              "(x y z qw qx qy qz), got " + std::to_string(v.size()));
}

const char* kind_name(IkTarget::Kind k) {
  switch (k) {
    case IkTarget::Kind::kPose:
      return "pose";
    case IkTarget::Kind::kPosition:
      return "position";
    case IkTarget::Kind::kPositionAxis:
      return "position+axis";
  }
  return "?";
}

nlohmann::ordered_json hand_json(const IkTarget& target, const grounding::HandResidual& res,
                                 const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d p = pose.translation();
  nlohmann::ordered_json j;
  j["target"] = kind_name(target.kind);
  j["position_error"] = res.position;
  j["orientation_error"] = res.orientation;
  j["position"] = {p.x(), p.y(), p.z()};
  j["orientation"] = {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
  return j;
}

}  // namespace

void register_ik(CLI::App& app, CommandTable& table) {
  struct Options {
    std::string robot, config, left, right, hip = "yaw", format = "text";
    std::string clearance_method = grounding::to_string(grounding::IkOptions{}.clearance_method);
    std::string base, left_ee, right_ee, hip_joints, scene;
    std::vector<double> robot_pose{0, 0, 0, 0};
    bool no_collision = false;
    std::vector<std::string> ipopt;
    grounding::IkOptions ik;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("ik", "Bimanual inverse kinematics with a hip joint");
  sub->add_option("--robot", o->robot, "robot model (URDF)")->required();
  sub->add_option("--config", o->config,
                  "hands, hip joints and base frame (JSON); default: the URDF's path with .json");
  sub->add_option("--left", o->left, "left hand target: \"x y z [qw qx qy qz | ax ay az]\"")
      ->required();
  sub->add_option("--right", o->right, "right hand target, as --left")->required();
  sub->add_option("--hip", o->hip, "free hip joints: yaw (15 DOF) or full (17 DOF)")
      ->check(CLI::IsMember({"yaw", "full"}))
      ->capture_default_str();
  sub->add_option("--format", o->format, "output format")
      ->check(CLI::IsMember({"json", "text"}))
      ->capture_default_str();
  sub->add_option("--base-frame", o->base, "base link (overrides the config)");
  sub->add_option("--left-end-effector", o->left_ee, "left end-effector link (overrides)");
  sub->add_option("--right-end-effector", o->right_ee, "right end-effector link (overrides)");
  sub->add_option("--hip-joints", o->hip_joints, "\"PITCH,ROLL,YAW\" joint names (overrides)");
  sub->add_option("--position-tolerance", o->ik.position_tolerance, "metres")
      ->capture_default_str();
  sub->add_option("--orientation-tolerance", o->ik.orientation_tolerance, "radians")
      ->capture_default_str();
  sub->add_option("--max-restarts", o->ik.max_restarts, "random restarts")->capture_default_str();
  sub->add_option("--max-iterations", o->ik.max_iterations, "Ipopt iterations per start")
      ->capture_default_str();
  sub->add_option("--seed-iterations", o->ik.seed_iterations,
                  "Levenberg-Marquardt iterations seeding each start (0: Ipopt alone)")
      ->capture_default_str();
  sub->add_option("--rest-weight", o->ik.rest_weight, "weight of the rest posture")
      ->capture_default_str();
  sub->add_option("--seed", o->ik.seed, "seed of the random restarts")->capture_default_str();
  sub->add_option("--ipopt", o->ipopt, "Ipopt option NAME=VALUE (repeatable)");
  sub->add_flag("--verbose", o->ik.verbose, "let Ipopt print its banner and iterations");
  sub->add_option("--scene", o->scene, "scene (JSON) whose objects the links keep clear of");
  sub->add_option("--robot-pose", o->robot_pose, "the robot base in the scene: \"x y z yaw\"")
      ->expected(4)
      ->delimiter(' ');
  sub->add_option("--min-clearance", o->ik.min_clearance,
                  "metres kept between links, and from the scene's objects")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--clearance-method", o->clearance_method,
                  "how a colliding solution is made clear: repair (penalty rows, restarts) or "
                  "constraints (Ipopt with the distances as constraints)")
      ->check(CLI::IsMember({"repair", "constraints"}))
      ->capture_default_str();
  sub->add_flag("--no-collision", o->no_collision,
                "reach only, as in the paper: no clearance between links or from the scene");

  table.add(sub, [o]() {
    using namespace grounding;
    const RobotModel model = RobotModel::from_urdf_file(o->robot);
    const bool overrides_all =
        !o->base.empty() && !o->left_ee.empty() && !o->right_ee.empty() && !o->hip_joints.empty();
    BimanualConfig config;
    if (!o->config.empty() || !overrides_all)
      config = BimanualConfig::from_json_file(
          o->config.empty() ? BimanualConfig::default_path_for(o->robot) : o->config);
    if (!o->base.empty()) config.base_frame = o->base;
    if (!o->left_ee.empty()) config.left_end_effector = o->left_ee;
    if (!o->right_ee.empty()) config.right_end_effector = o->right_ee;
    if (!o->hip_joints.empty()) {
      std::vector<std::string> names(1);
      for (char c : o->hip_joints)
        if (c == ',')
          names.emplace_back();
        else
          names.back() += c;
      if (names.size() != 3)
        throw Error("--hip-joints: expected PITCH,ROLL,YAW (an empty name if missing)");
      config.hip_pitch = names[0];
      config.hip_roll = names[1];
      config.hip_yaw = names[2];
    }
    o->ik.hip = hip_mode_from_string(o->hip);
    o->ik.clearance_method = clearance_method_from_string(o->clearance_method);
    for (const auto& kv : o->ipopt) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw Error("--ipopt: expected NAME=VALUE, got '" + kv + "'");
      o->ik.ipopt_options[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    const IkTarget left = parse_target(o->left, "--left");
    const IkTarget right = parse_target(o->right, "--right");

    o->ik.avoid_collisions = !o->no_collision;
    BimanualIkSolver solver(model, config, o->ik);
    if (!o->scene.empty()) {
      for (double v : o->robot_pose)
        if (!std::isfinite(v)) throw Error("--robot-pose: expected four finite numbers");
      const Eigen::Isometry3d to_base =
          robot_pose(o->robot_pose[0], o->robot_pose[1], o->robot_pose[2], o->robot_pose[3])
              .inverse();
      std::vector<ClearanceObstacle> obstacles;
      for (const Object& ob : load_scene(o->scene).objects)
        obstacles.push_back({in_frame(ob, to_base), {}});
      solver.set_obstacles(std::move(obstacles));
    }
    const IkResult r = solver.solve(left, right);
    const Eigen::Isometry3d pl = solver.left_pose(r.joint_values);
    const Eigen::Isometry3d pr = solver.right_pose(r.joint_values);

    if (o->format == "json") {
      nlohmann::ordered_json j;
      j["feasible"] = r.feasible;
      j["status"] = r.status;
      j["hip"] = o->hip;
      j["joints"] = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < r.joint_names.size(); ++i)
        j["joints"].push_back(
            {{"name", r.joint_names[i]}, {"value", r.joint_values[static_cast<Eigen::Index>(i)]}});
      j["left"] = hand_json(left, r.left, pl);
      j["right"] = hand_json(right, r.right, pr);
      j["iterations"] = r.iterations;
      j["restarts"] = r.restarts;
      j["seconds"] = r.seconds;
      if (r.clearance_checked)
        j["clearance"] = {{"distance", r.clearance.distance},
                          {"between", {r.clearance.a, r.clearance.b}}};
      else
        j["clearance"] = nullptr;
      std::cout << j.dump(2) << "\n";
    } else {
      std::ostringstream out;
      out << std::setprecision(6);
      out << (r.feasible ? "feasible" : "infeasible") << " (" << r.status << "), hip " << o->hip
          << ", " << r.joint_names.size() << " joints\n";
      for (const auto& [name, res, target] :
           {std::tuple{"left", r.left, &left}, std::tuple{"right", r.right, &right}})
        out << name << ": " << kind_name(target->kind) << " target, position error "
            << res.position * 1000 << " mm, orientation error "
            << res.orientation * 180 / std::numbers::pi << " deg\n";
      for (std::size_t i = 0; i < r.joint_names.size(); ++i)
        out << "  " << r.joint_names[i] << " " << r.joint_values[static_cast<Eigen::Index>(i)]
            << "\n";
      if (r.clearance_checked)
        out << "clearance " << r.clearance.distance * 1000 << " mm (" << r.clearance.a << " and "
            << r.clearance.b << "), at least " << o->ik.min_clearance * 1000 << " mm kept\n";
      else
        out << "clearance not checked ("
            << (o->no_collision ? "--no-collision" : "the robot model has no collision shapes")
            << ")\n";
      out << r.iterations << " Ipopt iterations, " << r.restarts << " restarts, "
          << r.seconds * 1000 << " ms\n";
      std::cout << out.str();
    }
    return static_cast<int>(r.feasible ? kExitOk : kExitInfeasible);
  });
}

}  // namespace pileplan::cli
