// Scene file reading and writing, validated strictly: every error names the file and the field.
#include "pileplan/grounding/scene.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "json_util.h"
#include "pileplan/error.h"

namespace pileplan::grounding {

using nlohmann::json;

const char* to_string(ShapeType t) {
  switch (t) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kSphere:
      return "sphere";
  }
  return "?";
}

Eigen::Isometry3d Object::pose() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.toRotationMatrix();
  t.translation() = position;
  return t;
}

double Object::volume() const {
  switch (shape) {
    case ShapeType::kBox:
      return extents.prod();
    case ShapeType::kCylinder:
      return std::numbers::pi * radius * radius * height;
    case ShapeType::kSphere:
      return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  }
  return 0;
}

double Object::mass_or(double default_density) const {
  if (mass) return *mass;
  return density.value_or(default_density) * volume();
}

int Scene::find(const std::string& id) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {

// Object ids become PDDL object names: a letter, then letters, digits, '_' or '-'.
bool valid_id(const std::string& id) {
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) return false;
  for (char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Pose read_pose(const JsonReader& r, const json& j, const std::string& field) {
  r.require_object(j, field);
  r.allow_keys(j, field, {"position", "orientation"});
  Pose p;
  p.position = r.vector3(r.at(j, "position", field), field + ".position");
  if (j.contains("orientation"))
    p.orientation = r.quaternion(j.at("orientation"), field + ".orientation");
  return p;
}

Object read_object(const JsonReader& r, const json& j, const std::string& field) {
  r.require_object(j, field);
  Object o;
  o.id = r.string(r.at(j, "id", field), field + ".id");
  if (!valid_id(o.id))
    r.fail(field + ".id",
           "\"" + o.id + "\" is not a valid id (a letter, then letters, digits, '_' or '-')");
  const std::string f = field + " \"" + o.id + "\"";
  const std::string shape = r.string(r.at(j, "shape", f), f + ".shape");
  if (shape == "box") {
    o.shape = ShapeType::kBox;
    r.allow_keys(
        j, f, {"id", "shape", "extents", "position", "orientation", "static", "mass", "density"});
    o.extents = r.vector3(r.at(j, "extents", f), f + ".extents");
    for (int k = 0; k < 3; ++k)
      if (!(o.extents[k] > 0)) r.fail(f + ".extents", "every extent must be positive");
  } else if (shape == "cylinder") {
    o.shape = ShapeType::kCylinder;
    r.allow_keys(j, f,
                 {"id", "shape", "radius", "height", "position", "orientation", "static", "mass",
                  "density"});
    o.radius = r.positive(r.at(j, "radius", f), f + ".radius");
    o.height = r.positive(r.at(j, "height", f), f + ".height");
  } else if (shape == "sphere") {
    o.shape = ShapeType::kSphere;
    r.allow_keys(j, f,
                 {"id", "shape", "radius", "position", "orientation", "static", "mass", "density"});
    o.radius = r.positive(r.at(j, "radius", f), f + ".radius");
  } else {
    r.fail(f + ".shape", "unknown shape \"" + shape + "\" (expected box, cylinder or sphere)");
  }
  o.position = r.vector3(r.at(j, "position", f), f + ".position");
  if (j.contains("orientation"))
    o.orientation = r.quaternion(j.at("orientation"), f + ".orientation");
  if (j.contains("static")) o.is_static = r.boolean(j.at("static"), f + ".static");
  if (j.contains("mass")) o.mass = r.positive(j.at("mass"), f + ".mass");
  if (j.contains("density")) o.density = r.positive(j.at("density"), f + ".density");
  if (o.mass && o.density) r.fail(f + ".mass", "give mass or density, not both");
  return o;
}

}  // namespace

void validate_scene(const Scene& scene, const std::string& source) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::string f = "objects[" + std::to_string(i) + "] \"" + o.id + "\"";
    auto fail = [&](const std::string& field, const std::string& m) {
      throw Error(SourceLocation{source, 0, 0, f + "." + field}, m);
    };
    auto size = [&](const std::string& field, double v) {
      if (!(v > 0) || !(v <= kMaxSize))
        fail(field,
             "must be positive and at most " + std::to_string(static_cast<int>(kMaxSize)) + " m");
    };
    switch (o.shape) {
      case ShapeType::kBox:
        for (int k = 0; k < 3; ++k) size("extents", o.extents[k]);
        break;
      case ShapeType::kCylinder:
        size("radius", o.radius);
        size("height", o.height);
        break;
      case ShapeType::kSphere:
        size("radius", o.radius);
        break;
    }
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(o.position[k]) <= kMaxCoordinate))
        fail("position",
             "must lie within ±" + std::to_string(static_cast<int>(kMaxCoordinate)) + " m");
    if (!(std::abs(o.orientation.norm() - 1) < 1e-6))
      fail("orientation", "must be a unit quaternion");
  }
}

Scene parse_scene(const std::string& json_text, const std::string& source) {
  JsonReader r{source};
  const json doc = r.parse(json_text);
  r.require_object(doc, "(document)");
  r.allow_keys(doc, "(document)", {"objects", "camera_pose", "robot_pose", "description"});
  Scene scene;
  const json& objs = r.at(doc, "objects", "(document)");
  if (!objs.is_array()) r.fail("objects", "must be an array");
  std::map<std::string, std::size_t> seen;  // lower-case id -> index (PDDL is case-insensitive)
  for (std::size_t i = 0; i < objs.size(); ++i) {
    Object o = read_object(r, objs[i], "objects[" + std::to_string(i) + "]");
    auto [it, inserted] = seen.emplace(lower(o.id), i);
    if (!inserted)
      r.fail("objects[" + std::to_string(i) + "].id",
             "duplicate id \"" + o.id + "\" (also objects[" + std::to_string(it->second) +
                 "]; ids are compared case-insensitively)");
    scene.objects.push_back(std::move(o));
  }
  if (doc.contains("camera_pose"))
    scene.camera_pose = read_pose(r, doc.at("camera_pose"), "camera_pose");
  if (doc.contains("robot_pose"))
    scene.robot_pose = read_pose(r, doc.at("robot_pose"), "robot_pose");
  if (doc.contains("description"))
    scene.description = r.string(doc.at("description"), "description");
  validate_scene(scene, source);
  return scene;
}

Scene load_scene(const std::string& path) {
  return parse_scene(read_text_file(path), path);
}

std::string scene_to_json(const Scene& scene) {
  json objs = json::array();
  for (const auto& o : scene.objects) {
    json j;
    j["id"] = o.id;
    j["shape"] = to_string(o.shape);
    switch (o.shape) {
      case ShapeType::kBox:
        j["extents"] = {o.extents.x(), o.extents.y(), o.extents.z()};
        break;
      case ShapeType::kCylinder:
        j["radius"] = o.radius;
        j["height"] = o.height;
        break;
      case ShapeType::kSphere:
        j["radius"] = o.radius;
        break;
    }
    j["position"] = {o.position.x(), o.position.y(), o.position.z()};
    j["orientation"] = {{"w", o.orientation.w()},
                        {"x", o.orientation.x()},
                        {"y", o.orientation.y()},
                        {"z", o.orientation.z()}};
    if (o.is_static) j["static"] = true;
    if (o.mass) j["mass"] = *o.mass;
    if (o.density) j["density"] = *o.density;
    objs.push_back(std::move(j));
  }
  json doc;
  if (!scene.description.empty()) doc["description"] = scene.description;
  doc["objects"] = std::move(objs);
  for (const auto& [key, pose] :
       {std::pair{"camera_pose", &scene.camera_pose}, std::pair{"robot_pose", &scene.robot_pose}}) {
    if (!*pose) continue;
    const auto& p = **pose;
    doc[key] = {{"position", {p.position.x(), p.position.y(), p.position.z()}},
                {"orientation",
                 {{"w", p.orientation.w()},
                  {"x", p.orientation.x()},
                  {"y", p.orientation.y()},
                  {"z", p.orientation.z()}}}};
  }
  return doc.dump(2) + "\n";
}

}  // namespace pileplan::grounding
