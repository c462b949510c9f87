// The physics simulation of a scene (Bullet): every object a rigid body, static objects fixed,
// solver settings chosen so that a pile at rest stays at rest (docs/simulation.md). The
// yardstick for support analysis (removal truth) and for plans (executed, falls counted).
// Bullet's headers stay inside grounding/simulation/*.cpp.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "pileplan/grounding/scene.h"

namespace pileplan::grounding {

struct PhysicsParams {
  double time_step = 1.0 / 240;  // [s]
  int solver_iterations = 50;
  // The solver stops iterating a step early once the squared impulse changes of an iteration sum
  // to less than this [N² s²]; 0: always all iterations.
  double solver_residual = 0;
  double gravity = 9.81;            // [m/s²], along −z
  double friction = 0.6;            // between every pair of bodies
  double rolling_friction = 0.002;  // [m], round shapes only
  double restitution = 0;
  double collision_margin = 0.001;  // [m]
  double density = 500;             // [kg/m³]
  double linear_damping = 0.04;
  double angular_damping = 0.1;
  double spinning_friction = 0.002;  // [m], round shapes only: turning about the contact normal
  // Solver settings that keep a pile at rest (measured in docs/simulation.md).
  bool two_friction_directions = true;
  // Friction directions kept from step to step (not turned with the sliding velocity), so that
  // warm starting also applies to friction.
  bool friction_direction_caching = true;
  // Friction rows solved right after their contact's normal row in every iteration (not all
  // normals first): friction then always works against the current normal impulse.
  bool interleave_friction = false;
  // Cylinders as prisms of this many sides (corners on the circle), clipped face against face:
  // a whole contact patch from the first step, so a scene rebuilt from its poses stands as it
  // stood. 0: Bullet's round cylinder, one new contact point per step.
  int cylinder_sides = 32;
  double warm_starting_factor = 1.0;  // share of the last step's impulses the solver starts from
  bool split_impulse = true;          // push out of penetration without adding velocity
  double split_impulse_threshold = -0.001;  // [m] deeper penetration is resolved with velocity
  double contact_erp = 0.2;                 // share of a penetration corrected per step
  bool sleeping = false;                    // bodies at rest may be frozen (off: never)

  void validate() const;  // throws pileplan::Error naming the parameter
};

// How far a body is from a reference pose. `angle_deg` ignores turning that does not change
// the shape's occupancy: any turning of a sphere, a cylinder's turning about its own axis.
struct Displacement {
  double distance = 0;   // [m], of the centre
  double angle_deg = 0;  // [deg]
};
Displacement displacement(const Object& shape, const Pose& from, const Pose& to);

// "Moved" as the paper's ground truth and the fall count use it: more than 1 cm or 5°.
struct MotionThresholds {
  double distance = 0.01;
  double angle_deg = 5;
  bool exceeded(const Displacement& d) const {
    return d.distance > distance || d.angle_deg > angle_deg;
  }
};

class PhysicsWorld {
 public:
  // Object indices are the scene's. Throws pileplan::Error when the scene is invalid.
  explicit PhysicsWorld(const Scene& scene, const PhysicsParams& params = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const Scene& scene() const;  // as built: ids, shapes, initial poses
  const PhysicsParams& params() const;
  double time() const;  // simulated seconds so far

  // Advances by whole time steps (at least one) covering `seconds`.
  void run(double seconds);

  bool present(int object) const;
  Pose pose(int object) const;  // current pose (the last one if removed)
  // The scene with every present object at its current pose (removed objects left out).
  Scene current_scene() const;
  // Linear and angular speed of a body [m/s], [rad/s].
  double linear_speed(int object) const;
  double angular_speed(int object) const;

  // Pairs of present objects whose shapes are closer than `max_distance` (a negative distance is
  // a penetration, its depth only roughly: Bullet's closest-point tests estimate it), a pair once
  // with its smallest distance, sorted by (a, b) with a < b. Reads the shapes at their current
  // poses; does not change the simulation.
  struct Proximity {
    int a = 0, b = 0;
    double distance = 0;  // [m]
  };
  std::vector<Proximity> proximities(double max_distance) const;
  // Pairs that the simulation's own contact detection, run as the next step runs it, finds
  // penetrating deeper than `tolerance` [m]: distance is the deepest point's (negative). The
  // pair tests above may report a penetration that no step sees where shapes meet edge to
  // edge; this is what the solver will push apart. Runs collision detection on the world.
  std::vector<Proximity> penetrations(double tolerance);

  // Takes the object out of the world (the hand carried it away, or a removal test).
  void remove(int object);

  // The acting hand: the object becomes kinematic (it follows set_kinematic_pose exactly and
  // pushes what it touches) until released back to dynamics.
  void make_kinematic(int object);
  void set_kinematic_pose(int object, const Pose& pose);
  void make_dynamic(int object);

  // The securing hand: a constraint that holds the object at its current pose against every
  // motion, attached at `hand_point` (world frame). hold_force() is the force the hand exerts on
  // the object [N] as Bullet's joint feedback reports it for the last step: what a force/torque
  // sensor in the wrist reads, with the sign flipped.
  void hold(int object, const Eigen::Vector3d& hand_point);
  // A grip on the object's centre of mass: its position is held, it may turn. A rigid hold can
  // carry a tipping object by torque alone, which a force reading does not see; this grip
  // carries every load as force, so hold_force() is all the hand takes (plan execution).
  void hold_centre(int object);
  bool held(int object) const;
  Eigen::Vector3d hold_force(int object) const;
  void release(int object);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pileplan::grounding
