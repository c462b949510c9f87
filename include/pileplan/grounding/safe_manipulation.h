// The geometric pieces of the safe manipulation strategy (paper Algorithm 1): which hand acts
// and which secures, the securing hand's pose, and the acting hand's target and pre-pose.
// Poses are computed in the world (scene) frame and handed to IK in the robot's base frame.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pileplan/grounding/bimanual_ik.h"
#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

enum class Hand { kLeft, kRight };
const char* to_string(Hand h);  // "left", "right"
Hand other(Hand h);

// How the acting hand approaches the target object.
enum class Approach {
  kFromAbove,  // lift: the hand comes down onto the object's top
  kFromFront,  // push: the hand comes from the robot's side and pushes away from the robot
};

struct ManipulationParams {
  double approach_distance = 0.10;  // pre-pose: this far back along the approach [m]
  double grasp_clearance = 0.0;     // lift target: this far above the object's top [m]
  double hand_standoff = 0.02;      // secure and push targets: this far off the surface [m]
  // Secure pose height between the secured object's bottom (0) and top (1): below the top, so
  // the hand catches the object as it tips or slides towards the robot.
  double secure_height = 0.5;
  // put-away: the hand carries the object this far straight up from where it took it (the
  // simulation's way out goes as high); where the arm cannot get that high, only until it
  // clears what stands around it, at least approach_distance [m].
  double carry_height = 0.30;
  // ... "around it": objects whose footprint comes within this of the object's [m].
  double carry_reach = 0.10;

  void validate() const;  // throws pileplan::Error naming the parameter
};

struct HandAssignment {
  Hand acting = Hand::kRight;
  Hand securing = Hand::kLeft;
};

// ChooseHands: the acting hand is on the side of the robot base where the target lies (y < 0
// in the base frame, to its right: the right hand), the other hand secures.
HandAssignment choose_hands(const Eigen::Isometry3d& base_in_world, const Object& target);

// A target for one hand in the world frame: where the tool centre point goes and the direction
// the hand's approach axis points along.
struct HandTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();  // unit
};

// The securing hand against the side of `secured` that faces the robot, palm towards it, at
// `secure_height` between its bottom and top. A box's palm lies flat on the face that faces the
// robot most (the approach is that face's inward normal, made horizontal); a cylinder's or a
// sphere's points at the object from the robot.
HandTarget secure_pose(const Object& secured, const Eigen::Isometry3d& base_in_world,
                       const ManipulationParams& params = {});
// Where a securing hand may hold `secured`, tried in this order: secure_pose (the side that
// faces the robot); from above, the palm down over the top's centre (`hand_standoff` above its
// highest point); against the side to its left, then to its right, as the robot sees it (a box's
// face that faces that way most, at `secure_height`). In a pile the side facing the robot is
// often behind a neighbour that the hand would have to pass.
std::vector<HandTarget> secure_poses(const Object& secured, const Eigen::Isometry3d& base_in_world,
                                     const ManipulationParams& params = {});
// secure_poses' way `way` (the side facing the robot for an index out of range): where a plan
// step's securing hand goes on the object as it lies now.
HandTarget secure_target(const Object& secured, const Eigen::Isometry3d& base_in_world,
                         const ManipulationParams& params, int way);
// Where the acting hand executes the action: on top of the object (from above) or against the
// side facing the robot (from the front).
HandTarget target_pose(const Object& target, Approach approach,
                       const Eigen::Isometry3d& base_in_world,
                       const ManipulationParams& params = {});
// Where on its top a hand may take `target` from above: offsets of target_pose's position
// (world frame, horizontal), the centre first, then a quarter of the way to the edge either
// way along each horizontal axis of a box (the longer first) or along a lying cylinder's axis:
// the points tried when a neighbour is in the way of the hand at the centre. Points less than
// 1.5 cm from the centre are left out; a sphere or a standing cylinder has the centre only.
std::vector<Eigen::Vector3d> grasp_offsets(const Object& target);
// target_pose at grasp point `grasp` of grasp_offsets (from above; the centre for an index out
// of range, and for any other approach): where a plan step's hand goes on the object as it
// lies now.
HandTarget grasp_target(const Object& target, Approach approach,
                        const Eigen::Isometry3d& base_in_world, const ManipulationParams& params,
                        int grasp);

// The target pose moved back against its approach direction by `approach_distance`.
HandTarget pre_pose(const HandTarget& target, const ManipulationParams& params = {});

// Where the hand has carried `target` out of the pile: its from-above target pose raised until
// the object's bottom is 1 cm above the top of every object of `around` (those that stay while
// it is carried) whose footprint comes within carry_reach of its own, at least by
// approach_distance, at most by carry_height.
HandTarget carry_pose(const Object& target, const std::vector<Object>& around,
                      const Eigen::Isometry3d& base_in_world,
                      const ManipulationParams& params = {});
// A hand target in the robot's base frame as an IK target (position plus approach axis).
IkTarget to_ik_target(const HandTarget& target, const Eigen::Isometry3d& base_in_world);

// The robot's pose in the world from "x y z yaw" (metres, radians about z).
Eigen::Isometry3d robot_pose(double x, double y, double z, double yaw);
// The yaw of a robot pose: the heading of its x axis about z [rad].
double yaw_of(const Eigen::Isometry3d& base_in_world);

}  // namespace pileplan::grounding
