// Robot model read from URDF: the joint tree, forward kinematics and geometric Jacobians of
// serial chains, and the links' collision shapes. No dynamics. SI units: metres, radians.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace pileplan::grounding {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
const char* to_string(JointType t);

// One URDF joint. Its frame is `origin` in the parent link's frame; the child link's frame is
// the joint frame moved by the joint value about (revolute) or along (prismatic) `axis`.
struct RobotJoint {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link;
  std::string child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();          // unit length, in the joint frame
  double lower = -std::numeric_limits<double>::infinity();  // rad or m; ±inf if unlimited
  double upper = std::numeric_limits<double>::infinity();

  bool movable() const { return type != JointType::kFixed; }
  // The child frame relative to the parent frame for joint value q.
  Eigen::Isometry3d transform(double q) const;
};

// One `<collision>` element of a link: a primitive, or a triangle mesh read from an STL file.
enum class LinkShapeType { kBox, kCylinder, kSphere, kMesh };
const char* to_string(LinkShapeType t);

struct LinkShape {
  std::string link;
  LinkShapeType type = LinkShapeType::kBox;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();         // box: full sizes
  double radius = 0;                                         // cylinder, sphere
  double length = 0;                                         // cylinder, along its local z
  std::vector<Eigen::Vector3d> vertices;                     // mesh (scaled, link frame units)
  std::vector<std::array<int, 3>> triangles;                 // mesh, indices into vertices
};

// A serial chain of the model between two links, with fixed joints folded into constant
// transforms. The base may be any link: the chain goes up from the base to the common ancestor
// and down to the tip, joints on the way up acting reversed. Values are in chain order.
class KinematicChain {
 public:
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

  const std::string& base() const { return base_; }
  const std::string& tip() const { return tip_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  // Names of the movable joints in chain order (the order of q).
  const std::vector<std::string>& joint_names() const { return joint_names_; }

  // Pose of the tip frame in the base frame.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  // Geometric Jacobian of the tip frame in the base frame: rows 0-2 the linear velocity of the
  // tip origin, rows 3-5 the angular velocity, one column per chain joint.
  Jacobian jacobian(const Eigen::VectorXd& q) const;
  // Both in one pass.
  void forward_and_jacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& tip,
                            Jacobian& jacobian) const;

 private:
  friend class RobotModel;
  struct Step {
    Eigen::Isometry3d before = Eigen::Isometry3d::Identity();  // constant, then the motion
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // negated for reversed joints
    bool prismatic = false;
  };
  void check_size(const Eigen::VectorXd& q) const;

  std::string base_, tip_;
  std::vector<Step> joints_;
  std::vector<std::string> joint_names_;
  Eigen::Isometry3d after_ = Eigen::Isometry3d::Identity();  // constant after the last joint
};

class RobotModel {
 public:
  // Reads a URDF file. Throws pileplan::Error naming the file, with urdfdom's message for a
  // malformed file, or naming the joint for unsupported content (floating/planar joints), or
  // the link for a collision shape that cannot be used (a size that is not positive, a mesh
  // that is not a readable STL file).
  static RobotModel from_urdf_file(const std::string& path);
  // `source` names the text in diagnostics; mesh file names are relative to `mesh_directory`
  // (from_urdf_file: the URDF's own directory).
  static RobotModel from_urdf_string(const std::string& xml, const std::string& source,
                                     const std::string& mesh_directory = ".");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& root_link() const { return root_link_; }
  const std::vector<std::string>& link_names() const { return link_names_; }  // sorted
  const std::vector<RobotJoint>& joints() const { return joints_; }           // sorted by name
  // Every link's collision shapes, by link name, each link's in file order.
  const std::vector<LinkShape>& link_shapes() const { return shapes_; }
  // The joint whose child is `link`, or nullptr for the root.
  const RobotJoint* parent_joint(const std::string& link) const;

  bool has_link(const std::string& name) const;
  bool has_joint(const std::string& name) const;
  // Throws pileplan::Error if there is no such joint.
  const RobotJoint& joint(const std::string& name) const;

  // The chain from `base_link` to `tip_link`. Throws pileplan::Error naming a link that does
  // not exist.
  KinematicChain chain(const std::string& base_link, const std::string& tip_link) const;

 private:
  std::string name_, source_, root_link_;
  std::vector<std::string> link_names_;
  std::vector<RobotJoint> joints_;
  std::vector<LinkShape> shapes_;
};

}  // namespace pileplan::grounding
