// Strict JSON reading for pileplan's file formats: every error names the file and the field.
#pragma once

#include <Eigen/Geometry>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "pileplan/planner/pddl.h"

namespace pileplan::grounding {

// Reads a whole file; throws pileplan::Error naming it when it cannot be read.
using planner::read_text_file;

class JsonReader {
 public:
  explicit JsonReader(std::string source) : source_(std::move(source)) {}

  // Parses with line:column on syntax errors, rejects duplicate keys and nesting deeper than 64.
  nlohmann::json parse(const std::string& text) const;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const;
  void require_object(const nlohmann::json& j, const std::string& field) const;
  // Rejects keys of `j` that are not in `allowed`.
  void allow_keys(const nlohmann::json& j, const std::string& field,
                  std::initializer_list<const char*> allowed) const;
  const nlohmann::json& at(const nlohmann::json& j, const char* key,
                           const std::string& field) const;

  std::string string(const nlohmann::json& j, const std::string& field) const;
  bool boolean(const nlohmann::json& j, const std::string& field) const;
  double number(const nlohmann::json& j, const std::string& field) const;  // finite
  double positive(const nlohmann::json& j, const std::string& field) const;
  Eigen::Vector3d vector3(const nlohmann::json& j, const std::string& field) const;
  // {"w","x","y","z"}: rejects a zero quaternion, normalises one that is not unit length.
  Eigen::Quaterniond quaternion(const nlohmann::json& j, const std::string& field) const;

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

}  // namespace pileplan::grounding
