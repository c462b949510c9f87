// The scene model: objects with a primitive shape and a pose, in the world frame (z up, SI units).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace pileplan::grounding {

enum class ShapeType { kBox, kCylinder, kSphere };

const char* to_string(ShapeType t);

struct Object {
  std::string id;
  ShapeType shape = ShapeType::kBox;
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();  // box: full sizes along local x, y, z
  double radius = 0;                                  // cylinder, sphere
  double height = 0;                                  // cylinder: full length along local z
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit
  bool is_static = false;  // a surface (table, shelf): never moved, never falls
  // What the object weighs: `mass` [kg], or `density` [kg/m³] times its volume; when neither is
  // given, the physics (equilibrium, simulation) uses its own default density.
  std::optional<double> mass;
  std::optional<double> density;

  Eigen::Isometry3d pose() const;
  double volume() const;  // [m³]
  // mass, else density × volume, else default_density × volume.
  double mass_or(double default_density) const;
};

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct Scene {
  std::vector<Object> objects;
  std::optional<Pose> camera_pose;  // set by perception: the camera's pose in the world
  std::string description;
  // Where the robot's base stands in the world, when the scene says (--robot-pose overrides).
  std::optional<Pose> robot_pose;

  // Index of the object with this id, or -1.
  int find(const std::string& id) const;
};

// Limits that keep geometry libraries in their numeric range: coordinates within ±kMaxCoordinate,
// sizes up to kMaxSize (metres).
inline constexpr double kMaxCoordinate = 1e4;
inline constexpr double kMaxSize = 1e3;

// Checks every object: positive finite sizes up to kMaxSize, positions within kMaxCoordinate,
// unit quaternions. Throws pileplan::Error naming `source`, the object and the field.
void validate_scene(const Scene& scene, const std::string& source = "");

// Parses a scene document. `source` names it in error messages (usually the file path).
// Throws pileplan::Error naming the file and the field, e.g. `objects[2] "can": radius: ...`.
Scene parse_scene(const std::string& json_text, const std::string& source);
Scene load_scene(const std::string& path);
std::string scene_to_json(const Scene& scene);

}  // namespace pileplan::grounding
