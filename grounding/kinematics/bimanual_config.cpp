// Reading the bimanual config (hands, hip joints, base frame) from JSON, strictly.
#include <cmath>
#include <nlohmann/json.hpp>

#include "../json_util.h"
#include "pileplan/error.h"
#include "pileplan/grounding/bimanual_ik.h"

namespace pileplan::grounding {

const char* to_string(HipMode m) {
  return m == HipMode::kFull ? "full" : "yaw";
}

HipMode hip_mode_from_string(const std::string& s) {
  if (s == "yaw") return HipMode::kYaw;
  if (s == "full") return HipMode::kFull;
  throw Error("hip mode must be 'yaw' or 'full', got '" + s + "'");
}

const char* to_string(ClearanceMethod m) {
  return m == ClearanceMethod::kConstraints ? "constraints" : "repair";
}

ClearanceMethod clearance_method_from_string(const std::string& s) {
  if (s == "repair") return ClearanceMethod::kRepair;
  if (s == "constraints") return ClearanceMethod::kConstraints;
  throw Error("clearance method must be 'repair' or 'constraints', got '" + s + "'");
}

BimanualConfig BimanualConfig::from_json_file(const std::string& path) {
  return from_json_string(read_text_file(path), path);
}

BimanualConfig BimanualConfig::from_json_string(const std::string& text,
                                                const std::string& source) {
  const JsonReader r(source);
  const nlohmann::json j = r.parse(text);
  r.require_object(j, "");
  r.allow_keys(
      j, "",
      {"base_frame", "left_end_effector", "right_end_effector", "hip", "left_approach_axis",
       "right_approach_axis", "rest_posture", "collision_ignore", "work_height"});
  BimanualConfig c;
  c.base_frame = r.string(r.at(j, "base_frame", ""), "base_frame");
  c.left_end_effector = r.string(r.at(j, "left_end_effector", ""), "left_end_effector");
  c.right_end_effector = r.string(r.at(j, "right_end_effector", ""), "right_end_effector");
  const auto& hip = r.at(j, "hip", "");
  r.require_object(hip, "hip");
  r.allow_keys(hip, "hip", {"pitch", "roll", "yaw"});
  auto hip_joint = [&](const char* key) {
    return hip.contains(key) ? r.string(hip[key], std::string("hip.") + key) : std::string();
  };
  c.hip_pitch = hip_joint("pitch");
  c.hip_roll = hip_joint("roll");
  c.hip_yaw = hip_joint("yaw");
  if (c.hip_yaw.empty()) r.fail("hip.yaw", "the hip yaw joint is required");
  auto axis = [&](const char* key, Eigen::Vector3d& out) {
    if (!j.contains(key)) return;
    const Eigen::Vector3d a = r.vector3(j[key], key);
    if (!(a.norm() > 1e-9)) r.fail(key, "must not be the zero vector");
    out = a.normalized();
  };
  axis("left_approach_axis", c.left_approach_axis);
  axis("right_approach_axis", c.right_approach_axis);
  if (j.contains("rest_posture")) {
    const auto& rest = j["rest_posture"];
    r.require_object(rest, "rest_posture");
    for (const auto& [name, value] : rest.items())
      c.rest_posture[name] = r.number(value, "rest_posture." + name);
  }
  if (j.contains("collision_ignore")) {
    const auto& list = j["collision_ignore"];
    if (!list.is_array()) r.fail("collision_ignore", "must be an array of [link, link] pairs");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string field = "collision_ignore[" + std::to_string(k) + "]";
      if (!list[k].is_array() || list[k].size() != 2)
        r.fail(field, "must be a pair of link names [\"a\", \"b\"]");
      c.collision_ignore.emplace_back(r.string(list[k][0], field + "[0]"),
                                      r.string(list[k][1], field + "[1]"));
    }
  }
  if (j.contains("work_height")) {
    c.work_height = r.number(j["work_height"], "work_height");
    if (!(c.work_height > 0) || !std::isfinite(c.work_height))
      r.fail("work_height", "must be a height above the base > 0 (metres)");
  }
  return c;
}

std::string BimanualConfig::default_path_for(const std::string& urdf_path) {
  const std::string ext = ".urdf";
  if (urdf_path.size() > ext.size() &&
      urdf_path.compare(urdf_path.size() - ext.size(), ext.size(), ext) == 0)
    return urdf_path.substr(0, urdf_path.size() - ext.size()) + ".json";
  return urdf_path + ".json";
}

}  // namespace pileplan::grounding
