// Bimanual inverse kinematics with a hip: both hands' targets solved at once over the hip and
// both arms, as the feasibility check of safe bimanual actions (paper Sec. IV-B, Algorithm 1).
// The solve is a bound-constrained nonlinear least-squares problem handed to Ipopt; see
// docs/kinematics.md. SI units: metres, radians; targets are in the robot base frame.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "pileplan/grounding/robot_clearance.h"
#include "pileplan/grounding/robot_model.h"

namespace pileplan::grounding {

// Which hip joints the solver may move; the others stay at their rest values.
enum class HipMode {
  kYaw,   // hip yaw only: 15 DOF on ARMAR-III (the paper's "a hip joint"), the default
  kFull,  // pitch, roll and yaw: 17 DOF
};
const char* to_string(HipMode m);
HipMode hip_mode_from_string(const std::string& s);  // "yaw" | "full"; throws pileplan::Error

// How a solution that reaches both targets but comes too close is made clear
// (docs/kinematics.md, "Collision-aware IK", which has the measurement behind the default).
enum class ClearanceMethod {
  kRepair,       // penalty rows for the close pairs in the least-squares problem, then restarts
  kConstraints,  // Ipopt again from it, with d(x) >= min_clearance as inequality constraints;
                 // the default
};
const char* to_string(ClearanceMethod m);
// "repair" | "constraints"; throws pileplan::Error
ClearanceMethod clearance_method_from_string(const std::string& s);

// Names in the URDF's own vocabulary: which links are the hands and the base, which joints
// form the hip. Read from a JSON file (format in docs/kinematics.md) or filled in by hand.
struct BimanualConfig {
  std::string base_frame;
  std::string left_end_effector;
  std::string right_end_effector;
  std::string hip_pitch, hip_roll, hip_yaw;  // joint names; an empty name: the robot lacks it
  // Each hand's approach axis in its end-effector frame, for position+axis targets.
  Eigen::Vector3d left_approach_axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d right_approach_axis = Eigen::Vector3d::UnitZ();
  // Rest posture (joint name -> value): the solver prefers it and holds the hip joints that
  // are not free at it. Joints not named rest at 0, clamped into their limits.
  std::map<std::string, double> rest_posture;
  // Link pairs never checked for clearance (like an SRDF's disabled collisions): links that
  // meet only where the real robot's shape is narrower than its collision shapes.
  std::vector<std::pair<std::string, std::string>> collision_ignore;
  // The height of a table top above the base that the robot works at: where place_robot
  // (robot_placement.h, --place-robot) stands it at a scene's table [m].
  double work_height = 0.8;

  static BimanualConfig from_json_file(const std::string& path);
  static BimanualConfig from_json_string(const std::string& text, const std::string& source);
  // The config beside a URDF: the same path with ".urdf" replaced by ".json".
  static std::string default_path_for(const std::string& urdf_path);
};

// What one hand must reach, in the base frame.
struct IkTarget {
  enum class Kind {
    kPose,          // position and orientation of the end-effector frame
    kPosition,      // position only
    kPositionAxis,  // position, and the hand's approach axis along `axis` (a securing pose)
  };
  Kind kind = Kind::kPosition;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // kPose
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                  // kPositionAxis, unit

  static IkTarget pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
  static IkTarget pose(const Eigen::Isometry3d& t);
  static IkTarget position_only(const Eigen::Vector3d& p);
  static IkTarget position_axis(const Eigen::Vector3d& p, const Eigen::Vector3d& axis);
};

struct IkOptions {
  HipMode hip = HipMode::kYaw;
  double position_tolerance = 1e-3;                         // m
  double orientation_tolerance = std::numbers::pi / 180.0;  // rad (1 deg); also axis angle
  int max_restarts = 20;                                    // random starts after the first one
  int max_iterations = 20;                                  // Ipopt iterations per start
  int seed_iterations = 40;  // Levenberg-Marquardt iterations that seed each Ipopt start
  double rest_weight = 0.1;  // weight of the rest-posture term against the scaled residuals
  // Ipopt stops once both hands are within this fraction of the tolerances.
  double stop_fraction = 0.1;
  // Ipopt solves from a start's seed when both hands are within this many tolerances of
  // their targets; seeds further off count as local minima and the next start follows.
  double ipopt_gate = 2;
  // Clearance (docs/kinematics.md): when the URDF has collision shapes, a solution keeps at
  // least min_clearance between links (pairs that can meet) and from the obstacles; off, the
  // paper's reach-only check.
  bool avoid_collisions = true;
  double min_clearance = 0.01;  // m
  ClearanceMethod clearance_method = ClearanceMethod::kConstraints;
  std::uint64_t seed = 1;  // of the random restarts; same seed, same result
  bool verbose = false;    // let Ipopt print its banner and iteration log
  // Ipopt options (name -> value as text, typed by Ipopt's own option registry), applied
  // after pileplan's settings and so overriding them; names as in Ipopt's documentation.
  std::map<std::string, std::string> ipopt_options;
};

struct HandResidual {
  double position = 0;     // m, distance of the end effector from the target position
  double orientation = 0;  // rad: rotation angle to the target orientation, or angle between
                           // approach axis and target axis; 0 for position-only targets
};

struct IkResult {
  bool feasible = false;  // both hands within the tolerances, joints within their limits,
                          // and (when checked) the clearance kept
  std::vector<std::string> joint_names;  // the solver's variables, see BimanualIkSolver
  Eigen::VectorXd joint_values;          // best solution found (also when infeasible)
  HandResidual left, right;              // of joint_values, computed by forward kinematics
  int iterations = 0;                    // Ipopt iterations over all starts
  int restarts = 0;                      // starts after the first one
  double seconds = 0;                    // wall-clock time of solve()
  std::string status;                    // Ipopt's status of the returned start
  // The closest pair of joint_values (infinite distance when not checked: no link shapes, or
  // avoid_collisions off).
  bool clearance_checked = false;
  ClearancePair clearance;
};

// Solves both hands at once. The variables are the free hip joints, then the left arm's
// joints, then the right arm's (each in chain order from the base). Not thread-safe: use one
// solver per thread.
// Fixed costs of every Ipopt iteration that this build removes (CMake options
// PILEPLAN_IPOPT_WALL_TIMERS and PILEPLAN_MUMPS_NO_SAVE_SIZES; docs/kinematics.md, "Ipopt's
// fixed costs"): Ipopt's CPU timers read the monotonic clock instead of getrusage; MUMPS 5.5
// does not size a save file after every call.
bool ipopt_wall_timers();
bool mumps_save_sizes_skipped();
// Calls into MUMPS so far that took pileplan's lock (mumps_lock.cpp: MUMPS is not
// thread-safe). Once Ipopt has solved, 0 means its calls do not pass the lock (MUMPS linked
// otherwise): then solvers must not run in parallel.
std::size_t mumps_locked_calls();
// Whether this build has the lock (CMake option PILEPLAN_MUMPS_LOCK, default on).
bool mumps_lock_built();

class BimanualIkSolver {
 public:
  // Throws pileplan::Error if a name of the config is not in the model, or a hand's chain
  // does not pass through the hip.
  BimanualIkSolver(const RobotModel& model, const BimanualConfig& config,
                   const IkOptions& options = {});
  ~BimanualIkSolver();
  BimanualIkSolver(BimanualIkSolver&&) noexcept;
  BimanualIkSolver& operator=(BimanualIkSolver&&) noexcept;

  // Starts from the rest posture, then from random postures within the limits.
  IkResult solve(const IkTarget& left, const IkTarget& right);
  // Starts from `initial` (variable order, clamped into the limits), then random restarts.
  IkResult solve(const IkTarget& left, const IkTarget& right, const Eigen::VectorXd& initial);

  const std::vector<std::string>& variable_names() const;
  int dof() const;
  const Eigen::VectorXd& lower_bounds() const;
  const Eigen::VectorXd& upper_bounds() const;
  const Eigen::VectorXd& rest_posture() const;
  const IkOptions& options() const;
  // What the links must keep clear of, in the base frame, until set again (none at first).
  void set_obstacles(std::vector<ClearanceObstacle> obstacles);
  // The links' clearance model; nullptr when it is off or the robot has no link shapes.
  const RobotClearance* clearance() const;
  // The links rigidly attached to each end effector, the hand (sorted): what may touch the
  // object the hand grasps or secures.
  const std::vector<std::string>& left_hand_links() const;
  const std::vector<std::string>& right_hand_links() const;
  // End-effector poses (base frame) for variable values x.
  Eigen::Isometry3d left_pose(const Eigen::VectorXd& x) const;
  Eigen::Isometry3d right_pose(const Eigen::VectorXd& x) const;
  // Residuals of both hands for variable values x (what IkResult reports).
  std::pair<HandResidual, HandResidual> residuals(const IkTarget& left, const IkTarget& right,
                                                  const Eigen::VectorXd& x) const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
