// The Bullet world of a scene. Every choice that affects whether a pile at rest stays at rest is
// a PhysicsParams field; docs/simulation.md has the measurements behind the defaults.
#include "pileplan/grounding/physics_world.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "pileplan/error.h"

namespace pileplan::grounding {

namespace {

btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

btTransform to_bt(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond u = q.normalized();
  return btTransform(
      btQuaternion(btScalar(u.x()), btScalar(u.y()), btScalar(u.z()), btScalar(u.w())), to_bt(p));
}

Pose from_bt(const btTransform& t) {
  Pose p;
  const btVector3& o = t.getOrigin();
  const btQuaternion q = t.getRotation();
  p.position = Eigen::Vector3d(o.x(), o.y(), o.z());
  p.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  return p;
}

double volume(const Object& o) {
  switch (o.shape) {
    case ShapeType::kBox:
      return o.extents.prod();
    case ShapeType::kCylinder:
      return M_PI * o.radius * o.radius * o.height;
    case ShapeType::kSphere:
      return 4.0 / 3.0 * M_PI * o.radius * o.radius * o.radius;
  }
  return 0;
}

// A cylinder as a prism of `sides` faces (its corners on the circle), with the polyhedral
// features that let Bullet clip face against face: a whole contact patch in one step.
std::unique_ptr<btConvexInternalShape> prism(const Object& o, int sides) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    for (double z : {-o.height / 2, o.height / 2})
      hull->addPoint(btVector3(btScalar(o.radius * std::cos(a)), btScalar(o.radius * std::sin(a)),
                               btScalar(z)),
                     false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(0);
  hull->initializePolyhedralFeatures();
  return hull;
}

std::unique_ptr<btCollisionShape> make_shape(const Object& o, const PhysicsParams& p) {
  const double margin = p.cylinder_sides > 0 ? 0.0 : p.collision_margin;
  std::unique_ptr<btConvexInternalShape> s;
  switch (o.shape) {
    case ShapeType::kBox: {
      auto b = std::make_unique<btBoxShape>(to_bt(o.extents / 2));
      if (p.cylinder_sides > 0) {
        b->setMargin(0);
        b->initializePolyhedralFeatures();
        return b;
      }
      s = std::move(b);
      break;
    }
    case ShapeType::kCylinder:
      if (p.cylinder_sides > 0) return prism(o, p.cylinder_sides);
      s = std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(o.radius), btScalar(o.radius), btScalar(o.height / 2)));
      break;
    case ShapeType::kSphere:
      // A sphere's margin is its radius: setMargin does not apply.
      return std::make_unique<btSphereShape>(btScalar(o.radius));
  }
  // Box and cylinder keep their outer size; the margin only rounds their edges inwards.
  s->setMargin(btScalar(
      std::min({margin, o.shape == ShapeType::kBox ? o.extents.minCoeff() / 4 : o.radius / 4})));
  return s;
}

// Bullet combines two bodies' friction as a product and rolling friction as r0 f1 + r1 f0, so
// a body gets sqrt(mu) and a round body r / sqrt(mu): every pair then has mu, and a round
// body on a flat one has r.
struct Material {
  btScalar friction, rolling, spinning;
};
Material material(const Object& o, const PhysicsParams& p) {
  const double f = std::sqrt(p.friction);
  const bool round = o.shape != ShapeType::kBox;
  const double scale = f > 0 ? 1 / f : 0;
  return {btScalar(f), btScalar(round ? p.rolling_friction * scale : 0),
          btScalar(round ? p.spinning_friction * scale : 0)};
}

}  // namespace

void PhysicsParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0)) throw Error(std::string(name) + ": must be positive");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0)) throw Error(std::string(name) + ": must be non-negative");
  };
  positive(time_step, "time_step");
  non_negative(solver_residual, "solver_residual");
  if (time_step > 0.1) throw Error("time_step: must be at most 0.1 s");
  if (cylinder_sides != 0 && (cylinder_sides < 6 || cylinder_sides > 256))
    throw Error("cylinder_sides: must be 0 (round) or 6..256");
  if (solver_iterations < 1 || solver_iterations > 10000)
    throw Error("solver_iterations: must be in 1..10000");
  non_negative(gravity, "gravity");
  non_negative(friction, "friction");
  non_negative(rolling_friction, "rolling_friction");
  non_negative(spinning_friction, "spinning_friction");
  non_negative(restitution, "restitution");
  if (restitution > 1) throw Error("restitution: must be at most 1");
  non_negative(collision_margin, "collision_margin");
  positive(density, "density");
  non_negative(linear_damping, "linear_damping");
  non_negative(angular_damping, "angular_damping");
  if (linear_damping > 1 || angular_damping > 1) throw Error("damping: must be at most 1");
  if (!(std::isfinite(warm_starting_factor) && warm_starting_factor >= 0 &&
        warm_starting_factor <= 1))
    throw Error("warm_starting_factor: must be in [0, 1]");
  if (!(std::isfinite(split_impulse_threshold) && split_impulse_threshold <= 0))
    throw Error("split_impulse_threshold: must be at most 0");
  if (!(std::isfinite(contact_erp) && contact_erp >= 0 && contact_erp <= 1))
    throw Error("contact_erp: must be in [0, 1]");
}

struct PhysicsWorld::Impl {
  struct Body {
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
    btScalar mass = 0;
    btVector3 inertia{0, 0, 0};
    bool present = true;
    bool kinematic = false;
    Pose last;                            // the pose when removed
    std::unique_ptr<btRigidBody> anchor;  // the securing hand's fixed end
    std::unique_ptr<btGeneric6DofSpring2Constraint> hold;
    std::unique_ptr<btJointFeedback> feedback;
  };

  Scene scene;
  PhysicsParams params;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btEmptyShape anchor_shape;
  std::vector<Body> bodies;
  long long steps = 0;

  ~Impl() {
    for (auto& b : bodies) {
      if (b.hold) world.removeConstraint(b.hold.get());
      if (b.present) world.removeRigidBody(b.body.get());
    }
  }

  Body& at(int object) {
    if (object < 0 || object >= static_cast<int>(bodies.size()))
      throw std::out_of_range("PhysicsWorld: object index " + std::to_string(object));
    return bodies[static_cast<std::size_t>(object)];
  }
  Body& movable(int object, const char* what) {
    Body& b = at(object);
    const std::string id = scene.objects[static_cast<std::size_t>(object)].id;
    if (!b.present) throw Error(std::string(what) + ": \"" + id + "\" was removed");
    if (scene.objects[static_cast<std::size_t>(object)].is_static)
      throw Error(std::string(what) + ": \"" + id + "\" is static");
    return b;
  }
  void hold(int object, const Eigen::Vector3d& hand_point, bool free_rotation);
  void release(Body& b) {
    if (!b.hold) return;
    world.removeConstraint(b.hold.get());
    b.hold.reset();
    b.anchor.reset();
    b.feedback.reset();
  }
};

PhysicsWorld::PhysicsWorld(const Scene& scene, const PhysicsParams& params)
    : impl_(std::make_unique<Impl>()) {
  validate_scene(scene);
  params.validate();
  Impl& w = *impl_;
  w.scene = scene;
  w.params = params;
  w.world.setGravity(btVector3(0, 0, btScalar(-params.gravity)));
  btContactSolverInfo& si = w.world.getSolverInfo();
  si.m_numIterations = params.solver_iterations;
  si.m_leastSquaresResidualThreshold = btScalar(params.solver_residual);
  // No random constraint order: the same scene gives the same motion, bit for bit.
  si.m_solverMode = SOLVER_SIMD;
  if (params.warm_starting_factor > 0) si.m_solverMode |= SOLVER_USE_WARMSTARTING;
  if (params.two_friction_directions) si.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (params.interleave_friction)
    si.m_solverMode |= SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS;
  if (params.friction_direction_caching)
    si.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING |
                       SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION;
  si.m_warmstartingFactor = btScalar(params.warm_starting_factor);
  si.m_splitImpulse = params.split_impulse ? 1 : 0;
  si.m_splitImpulsePenetrationThreshold = btScalar(params.split_impulse_threshold);
  si.m_erp2 = btScalar(params.contact_erp);
  si.m_restitution = btScalar(params.restitution);

  w.bodies.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    auto& b = w.bodies[i];
    b.shape = make_shape(o, params);
    b.mass = o.is_static ? 0 : btScalar(params.density * volume(o));
    if (b.mass > 0) {
      if (o.shape == ShapeType::kCylinder) {
        // The solid cylinder's inertia (a hull's would be its bounding box's).
        const double m = b.mass, r2 = o.radius * o.radius, h2 = o.height * o.height;
        b.inertia = btVector3(btScalar(m * (3 * r2 + h2) / 12), btScalar(m * (3 * r2 + h2) / 12),
                              btScalar(m * r2 / 2));
      } else {
        b.shape->calculateLocalInertia(b.mass, b.inertia);
      }
    }
    btRigidBody::btRigidBodyConstructionInfo info(b.mass, nullptr, b.shape.get(), b.inertia);
    info.m_startWorldTransform = to_bt(o.position, o.orientation);
    const Material m = material(o, params);
    info.m_friction = m.friction;
    info.m_rollingFriction = m.rolling;
    info.m_spinningFriction = m.spinning;
    info.m_restitution = btScalar(params.restitution);
    info.m_linearDamping = btScalar(params.linear_damping);
    info.m_angularDamping = btScalar(params.angular_damping);
    b.body = std::make_unique<btRigidBody>(info);
    b.body->setUserIndex(static_cast<int>(i));
    if (!params.sleeping) b.body->setActivationState(DISABLE_DEACTIVATION);
    b.last = Pose{o.position, o.orientation.normalized()};
    // In scene order: Bullet's results depend on the order bodies enter the world.
    w.world.addRigidBody(b.body.get());
  }
}

PhysicsWorld::~PhysicsWorld() = default;

const Scene& PhysicsWorld::scene() const {
  return impl_->scene;
}
const PhysicsParams& PhysicsWorld::params() const {
  return impl_->params;
}
double PhysicsWorld::time() const {
  return static_cast<double>(impl_->steps) * impl_->params.time_step;
}

void PhysicsWorld::run(double seconds) {
  Impl& w = *impl_;
  const double dt = w.params.time_step;
  long long n = static_cast<long long>(std::ceil(seconds / dt - 1e-9));
  n = std::max(n, 1LL);
  for (long long k = 0; k < n; ++k) {
    // maxSubSteps 0: exactly one step of dt, no interpolation and no accumulated remainder.
    w.world.stepSimulation(btScalar(dt), 0);
    ++w.steps;
  }
}

bool PhysicsWorld::present(int object) const {
  return impl_->at(object).present;
}

Pose PhysicsWorld::pose(int object) const {
  auto& b = impl_->at(object);
  const Object& o = impl_->scene.objects[std::size_t(object)];
  // A static object never moves: its pose as given, not as Bullet's floats hold it.
  if (o.is_static) return Pose{o.position, o.orientation.normalized()};
  return b.present ? from_bt(b.body->getWorldTransform()) : b.last;
}

Scene PhysicsWorld::current_scene() const {
  Scene s;
  s.description = impl_->scene.description;
  s.camera_pose = impl_->scene.camera_pose;
  s.robot_pose = impl_->scene.robot_pose;
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    if (!impl_->bodies[i].present) continue;
    Object o = impl_->scene.objects[i];
    const Pose p = pose(static_cast<int>(i));
    o.position = p.position;
    o.orientation = p.orientation;
    s.objects.push_back(std::move(o));
  }
  return s;
}

double PhysicsWorld::linear_speed(int object) const {
  auto& b = impl_->at(object);
  return b.present ? b.body->getLinearVelocity().length() : 0.0;
}

double PhysicsWorld::angular_speed(int object) const {
  auto& b = impl_->at(object);
  return b.present ? b.body->getAngularVelocity().length() : 0.0;
}

std::vector<PhysicsWorld::Proximity> PhysicsWorld::proximities(double max_distance) const {
  struct Closest : btCollisionWorld::ContactResultCallback {
    double distance = INFINITY;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      distance = std::min(distance, double(cp.getDistance()));
      return 0;
    }
  };
  Impl& w = *impl_;
  std::vector<Proximity> out;
  const std::size_t n = w.bodies.size();
  for (std::size_t a = 0; a < n; ++a) {
    if (!w.bodies[a].present) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!w.bodies[b].present) continue;
      if (w.scene.objects[a].is_static && w.scene.objects[b].is_static) continue;
      Closest c;
      c.m_closestDistanceThreshold = btScalar(max_distance);
      // A pair test builds its own temporary collision algorithm: the world's contact
      // manifolds (and with them the next step) stay as they were.
      w.world.contactPairTest(w.bodies[a].body.get(), w.bodies[b].body.get(), c);
      if (c.distance < max_distance)
        out.push_back({static_cast<int>(a), static_cast<int>(b), c.distance});
    }
  }
  return out;
}

std::vector<PhysicsWorld::Proximity> PhysicsWorld::penetrations(double tolerance) {
  Impl& w = *impl_;
  w.world.performDiscreteCollisionDetection();
  std::map<std::pair<int, int>, double> deepest;
  btDispatcher* d = w.world.getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
    if (a > b) std::swap(a, b);
    for (int k = 0; k < pm->getNumContacts(); ++k) {
      const double dist = pm->getContactPoint(k).getDistance();
      if (dist < -tolerance) {
        auto [it, fresh] = deepest.try_emplace({a, b}, dist);
        if (!fresh) it->second = std::min(it->second, dist);
      }
    }
  }
  std::vector<Proximity> out;
  for (const auto& [pair, dist] : deepest) out.push_back({pair.first, pair.second, dist});
  return out;
}

void PhysicsWorld::remove(int object) {
  Impl& w = *impl_;
  auto& b = w.at(object);
  if (!b.present) return;
  w.release(b);
  b.last = from_bt(b.body->getWorldTransform());
  w.world.removeRigidBody(b.body.get());
  b.present = false;
}

void PhysicsWorld::make_kinematic(int object) {
  auto& b = impl_->movable(object, "make_kinematic");
  if (b.kinematic) return;
  // Mass 0 makes the solver treat the hand's object as unstoppable; the flag makes Bullet
  // derive its velocity from the poses set between steps, so it pushes what it meets.
  b.body->setMassProps(0, btVector3(0, 0, 0));
  b.body->setCollisionFlags(b.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  b.body->setLinearVelocity(btVector3(0, 0, 0));
  b.body->setAngularVelocity(btVector3(0, 0, 0));
  b.body->setActivationState(DISABLE_DEACTIVATION);
  b.kinematic = true;
}

void PhysicsWorld::set_kinematic_pose(int object, const Pose& pose) {
  auto& b = impl_->movable(object, "set_kinematic_pose");
  if (!b.kinematic)
    throw Error("set_kinematic_pose: \"" + impl_->scene.objects[std::size_t(object)].id +
                "\" is not kinematic");
  b.body->setWorldTransform(to_bt(pose.position, pose.orientation));
}

void PhysicsWorld::make_dynamic(int object) {
  auto& b = impl_->movable(object, "make_dynamic");
  if (!b.kinematic) return;
  b.body->setCollisionFlags(b.body->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
  b.body->setMassProps(b.mass, b.inertia);
  b.body->updateInertiaTensor();
  // The interpolation transform is where the kinematic motion left it; keep its velocity so
  // that a released object moves on as the hand moved it.
  if (!impl_->params.sleeping) b.body->setActivationState(DISABLE_DEACTIVATION);
  b.kinematic = false;
}

void PhysicsWorld::hold(int object, const Eigen::Vector3d& hand_point) {
  impl_->hold(object, hand_point, false);
}

void PhysicsWorld::hold_centre(int object) {
  impl_->hold(object, pose(object).position, true);
}

void PhysicsWorld::Impl::hold(int object, const Eigen::Vector3d& hand_point, bool free_rotation) {
  Impl& w = *this;
  auto& b = w.movable(object, "hold");
  if (!hand_point.allFinite()) throw Error("hold: the hand point is not finite");
  w.release(b);
  const btTransform anchor_frame(btQuaternion::getIdentity(), to_bt(hand_point));
  const btTransform frame_in_object = b.body->getWorldTransform().inverse() * anchor_frame;
  // A fixed body of this world's own (not Bullet's shared static one): worlds in several
  // threads then share nothing.
  b.anchor = std::make_unique<btRigidBody>(0, nullptr, &w.anchor_shape);
  b.hold = std::make_unique<btGeneric6DofSpring2Constraint>(*b.anchor, *b.body, anchor_frame,
                                                            frame_in_object);
  // Lower limit = upper limit: every degree of freedom locked at the pose of now.
  b.hold->setLinearLowerLimit(btVector3(0, 0, 0));
  b.hold->setLinearUpperLimit(btVector3(0, 0, 0));
  // Lower above upper: free (hold_centre's grip lets the object turn).
  const btScalar lo = free_rotation ? 1 : 0, hi = free_rotation ? -1 : 0;
  b.hold->setAngularLowerLimit(btVector3(lo, lo, lo));
  b.hold->setAngularUpperLimit(btVector3(hi, hi, hi));
  b.feedback = std::make_unique<btJointFeedback>();
  b.feedback->m_appliedForceBodyB.setZero();
  b.feedback->m_appliedForceBodyA.setZero();
  b.feedback->m_appliedTorqueBodyA.setZero();
  b.feedback->m_appliedTorqueBodyB.setZero();
  b.hold->setJointFeedback(b.feedback.get());
  b.hold->enableFeedback(true);
  w.world.addConstraint(b.hold.get(), true);
}

bool PhysicsWorld::held(int object) const {
  return impl_->at(object).hold != nullptr;
}

Eigen::Vector3d PhysicsWorld::hold_force(int object) const {
  const auto& b = impl_->at(object);
  if (!b.feedback) return Eigen::Vector3d::Zero();
  const btVector3& f = b.feedback->m_appliedForceBodyB;
  return {f.x(), f.y(), f.z()};
}

void PhysicsWorld::release(int object) {
  impl_->release(impl_->at(object));
}

}  // namespace pileplan::grounding
