// URDF reading with urdfdom, forward kinematics and geometric Jacobians.
#include "pileplan/grounding/robot_model.h"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "../json_util.h"
#include "pileplan/error.h"
#include "stl_mesh.h"

namespace pileplan::grounding {

const char* to_string(LinkShapeType t) {
  switch (t) {
    case LinkShapeType::kBox:
      return "box";
    case LinkShapeType::kCylinder:
      return "cylinder";
    case LinkShapeType::kSphere:
      return "sphere";
    case LinkShapeType::kMesh:
      return "mesh";
  }
  return "?";
}

const char* to_string(JointType t) {
  switch (t) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "?";
}

namespace {

Eigen::Isometry3d motion(const Eigen::Vector3d& axis, bool prismatic, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (prismatic)
    m.translation() = q * axis;
  else
    m.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  return m;
}

// urdfdom reports parse errors through console_bridge rather than exceptions; collect them so
// that the thrown error carries urdfdom's own words. console_bridge's handler is global.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw Error(SourceLocation{source, 0, 0, {}}, message);
}

}  // namespace

Eigen::Isometry3d RobotJoint::transform(double q) const {
  if (!movable()) return origin;
  return origin * motion(axis, type == JointType::kPrismatic, q);
}

// ---------------------------------------------------------------------------------------------
// KinematicChain

void KinematicChain::check_size(const Eigen::VectorXd& q) const {
  if (q.size() != dof())
    throw Error("chain " + base_ + " -> " + tip_ + " has " + std::to_string(dof()) +
                " joints, got " + std::to_string(q.size()) + " values");
}

Eigen::Isometry3d KinematicChain::forward(const Eigen::VectorXd& q) const {
  check_size(q);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i)
    t = t * joints_[i].before * motion(joints_[i].axis, joints_[i].prismatic, q[i]);
  return t * after_;
}

KinematicChain::Jacobian KinematicChain::jacobian(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d tip;
  Jacobian j;
  forward_and_jacobian(q, tip, j);
  return j;
}

void KinematicChain::forward_and_jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& tip,
                                          Jacobian& jac) const {
  check_size(q);
  // Joint axes and origins in the base frame first; the tip position is known only at the end.
  const int n = dof();
  Eigen::Matrix3Xd axes(3, n), origins(3, n);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    const Step& s = joints_[static_cast<std::size_t>(i)];
    t = t * s.before;
    axes.col(i) = t.linear() * s.axis;
    origins.col(i) = t.translation();
    t = t * motion(s.axis, s.prismatic, q[i]);
  }
  tip = t * after_;
  jac.resize(6, n);
  for (int i = 0; i < n; ++i) {
    if (joints_[static_cast<std::size_t>(i)].prismatic) {
      jac.col(i).head<3>() = axes.col(i);
      jac.col(i).tail<3>().setZero();
    } else {
      jac.col(i).head<3>() = axes.col(i).cross(tip.translation() - origins.col(i));
      jac.col(i).tail<3>() = axes.col(i);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// RobotModel

RobotModel RobotModel::from_urdf_file(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return from_urdf_string(read_text_file(path), path,
                          slash == std::string::npos ? "." : path.substr(0, slash));
}

namespace {
// TinyXML, under urdfdom, parses elements recursively: a file nested thousands of levels deep
// takes seconds or exhausts the stack. A URDF is a few levels deep, so deeper nesting is
// rejected before parsing. Returns the line where the nesting passes `limit`, or 0.
int deep_nesting_line(const std::string& xml, int limit) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    if (xml[i] == '\n') ++line;
    if (xml[i] != '<' || i + 1 >= xml.size()) continue;
    const char next = xml[i + 1];
    if (next == '!' || next == '?') continue;  // comments, declarations
    const std::size_t close = xml.find('>', i);
    if (close == std::string::npos) break;
    if (next == '/')
      --depth;
    else if (xml[close - 1] != '/' && ++depth > limit)
      return line;
  }
  return 0;
}
}  // namespace

namespace {

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

LinkShape link_shape(const std::string& source, const std::string& mesh_directory,
                     const std::string& link, const urdf::Collision& c) {
  auto bad = [&](const std::string& m) { fail(source, "link '" + link + "': collision " + m); };
  if (!c.geometry) bad("has no geometry");
  LinkShape s;
  s.link = link;
  s.origin = to_isometry(c.origin);
  if (!s.origin.matrix().allFinite()) bad("origin is not finite");
  auto positive = [&](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) bad(std::string(what) + " must be a positive number");
    return v;
  };
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(*c.geometry).dim;
      s.type = LinkShapeType::kBox;
      s.extents = Eigen::Vector3d(positive(d.x, "box size"), positive(d.y, "box size"),
                                  positive(d.z, "box size"));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& g = static_cast<const urdf::Cylinder&>(*c.geometry);
      s.type = LinkShapeType::kCylinder;
      s.radius = positive(g.radius, "cylinder radius");
      s.length = positive(g.length, "cylinder length");
      break;
    }
    case urdf::Geometry::SPHERE:
      s.type = LinkShapeType::kSphere;
      s.radius = positive(static_cast<const urdf::Sphere&>(*c.geometry).radius, "sphere radius");
      break;
    case urdf::Geometry::MESH: {
      const auto& g = static_cast<const urdf::Mesh&>(*c.geometry);
      std::string file = g.filename;
      if (file.rfind("file://", 0) == 0) file = file.substr(7);
      if (file.find("://") != std::string::npos)
        bad("mesh '" + g.filename + "': only file paths (absolute, or relative to the URDF) " +
            "are read, not package:// or other URIs");
      if (file.empty() || file.front() != '/') file = mesh_directory + "/" + file;
      const Eigen::Vector3d scale(positive(g.scale.x, "mesh scale"),
                                  positive(g.scale.y, "mesh scale"),
                                  positive(g.scale.z, "mesh scale"));
      TriangleMesh m;
      try {
        m = read_stl_file(file);
      } catch (const Error& e) {
        throw Error(e.where(),
                    e.message() + " (the collision mesh of link '" + link + "' in " + source + ")");
      }
      s.type = LinkShapeType::kMesh;
      for (const auto& v : m.vertices) s.vertices.push_back(v.cwiseProduct(scale));
      s.triangles = std::move(m.triangles);
      break;
    }
  }
  return s;
}

}  // namespace

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& source,
                                        const std::string& mesh_directory) {
  if (const int line = deep_nesting_line(xml, 256))
    throw Error(SourceLocation{source, line, 0, ""},
                "malformed URDF: elements nested deeper than 256 levels");
  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (...) {
      console_bridge::restorePreviousOutputHandler();
      throw;
    }
    console_bridge::restorePreviousOutputHandler();
    messages = std::move(handler.messages);
  }
  if (!parsed) {
    std::string text = "malformed URDF";
    for (const auto& m : messages) text += ": " + m;
    if (messages.empty()) text += " (urdfdom gave no reason)";
    fail(source, text);
  }

  // urdfdom drops a <collision> whose geometry it cannot read (a <capsule>, say) and only logs
  // it: a link would silently lose its shape.
  for (const auto& m : messages)
    if (m.find("eometry") != std::string::npos || m.find("ollision") != std::string::npos)
      fail(source, "malformed URDF: " + m);
  RobotModel model;
  model.name_ = parsed->getName();
  model.source_ = source;
  model.root_link_ = parsed->getRoot() ? parsed->getRoot()->name : std::string();
  for (const auto& [name, link] : parsed->links_) {
    model.link_names_.push_back(name);
    // urdfdom's `collision_array` holds every element (`collision` is only the first).
    for (const auto& c : link->collision_array)
      if (c) model.shapes_.push_back(link_shape(source, mesh_directory, name, *c));
  }
  for (const auto& [name, uj] : parsed->joints_) {
    RobotJoint j;
    j.name = name;
    j.parent_link = uj->parent_link_name;
    j.child_link = uj->child_link_name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::kFixed;
        break;
      default:
        fail(source, "joint '" + name +
                         "': only revolute, continuous, prismatic and fixed joints are supported");
    }
    if (uj->mimic) fail(source, "joint '" + name + "': mimic joints are not supported");
    const auto& p = uj->parent_to_joint_origin_transform;
    j.origin = Eigen::Isometry3d::Identity();
    j.origin.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    j.origin.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                            .normalized()
                            .toRotationMatrix();
    if (j.movable()) {
      const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!(axis.norm() > 1e-12) || !axis.allFinite())
        fail(source, "joint '" + name + "': axis must be a non-zero vector");
      j.axis = axis.normalized();
    }
    if ((j.type == JointType::kRevolute || j.type == JointType::kPrismatic) && uj->limits) {
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || j.lower > j.upper)
        fail(source, "joint '" + name + "': limit lower must not exceed upper");
    }
    model.joints_.push_back(std::move(j));
  }
  // std::map iteration already gives name order; keep it explicit for readers of the header.
  std::sort(model.link_names_.begin(), model.link_names_.end());
  std::sort(model.joints_.begin(), model.joints_.end(),
            [](const RobotJoint& a, const RobotJoint& b) { return a.name < b.name; });
  return model;
}

bool RobotModel::has_link(const std::string& name) const {
  return std::binary_search(link_names_.begin(), link_names_.end(), name);
}

bool RobotModel::has_joint(const std::string& name) const {
  return std::any_of(joints_.begin(), joints_.end(),
                     [&](const RobotJoint& j) { return j.name == name; });
}

const RobotJoint& RobotModel::joint(const std::string& name) const {
  for (const auto& j : joints_)
    if (j.name == name) return j;
  fail(source_, "robot '" + name_ + "' has no joint '" + name + "'");
}

const RobotJoint* RobotModel::parent_joint(const std::string& link) const {
  for (const auto& j : joints_)
    if (j.child_link == link) return &j;
  return nullptr;
}

KinematicChain RobotModel::chain(const std::string& base_link, const std::string& tip_link) const {
  for (const std::string* l : {&base_link, &tip_link})
    if (!has_link(*l)) fail(source_, "robot '" + name_ + "' has no link '" + *l + "'");

  // Joints from a link up to the root, nearest first.
  auto up = [&](const std::string& link) {
    std::vector<const RobotJoint*> path;
    for (const RobotJoint* j = parent_joint(link); j; j = parent_joint(j->parent_link))
      path.push_back(j);
    return path;
  };
  std::vector<const RobotJoint*> from_base = up(base_link), from_tip = up(tip_link);
  // Drop the common part above the lowest common ancestor.
  while (!from_base.empty() && !from_tip.empty() && from_base.back() == from_tip.back()) {
    from_base.pop_back();
    from_tip.pop_back();
  }

  KinematicChain c;
  c.base_ = base_link;
  c.tip_ = tip_link;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  // Upwards, each joint acts inverted: (origin * M(q))^-1 = M(-q) * origin^-1.
  for (const RobotJoint* j : from_base) {
    if (j->movable()) {
      KinematicChain::Step s;
      s.before = pending;
      s.axis = -j->axis;
      s.prismatic = j->type == JointType::kPrismatic;
      c.joints_.push_back(s);
      c.joint_names_.push_back(j->name);
      pending = j->origin.inverse();
    } else {
      pending = pending * j->origin.inverse();
    }
  }
  // Downwards from the common ancestor to the tip.
  for (auto it = from_tip.rbegin(); it != from_tip.rend(); ++it) {
    const RobotJoint* j = *it;
    pending = pending * j->origin;
    if (j->movable()) {
      KinematicChain::Step s;
      s.before = pending;
      s.axis = j->axis;
      s.prismatic = j->type == JointType::kPrismatic;
      c.joints_.push_back(s);
      c.joint_names_.push_back(j->name);
      pending = Eigen::Isometry3d::Identity();
    }
  }
  c.after_ = pending;
  return c;
}

}  // namespace pileplan::grounding
