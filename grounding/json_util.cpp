#include "json_util.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "pileplan/error.h"

namespace pileplan::grounding {

using nlohmann::json;

namespace {
constexpr int kMaxDepth = 64;

// Line and column (1-based) of a byte offset, for syntax errors.
void line_col(const std::string& text, std::size_t byte, int& line, int& col) {
  line = 1;
  col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
}
}  // namespace

json JsonReader::parse(const std::string& text) const {
  std::vector<std::set<std::string>> keys;  // one set per open object
  std::string duplicate;
  bool too_deep = false;
  auto cb = [&](int depth, json::parse_event_t ev, json& parsed) {
    if (depth > kMaxDepth) too_deep = true;
    switch (ev) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty())
          duplicate = parsed.get<std::string>();
        break;
      default:
        break;
    }
    return !too_deep;
  };
  json doc;
  try {
    doc = json::parse(text, cb);
  } catch (const json::parse_error& e) {
    if (too_deep) fail("(document)", "nesting deeper than " + std::to_string(kMaxDepth));
    int line = 0, col = 0;
    // e.byte is 1-based and points just past the offending character.
    line_col(text, e.byte > 0 ? e.byte - 1 : 0, line, col);
    std::string msg = e.what();
    if (auto p = msg.find("parse error"); p != std::string::npos) msg = msg.substr(p);
    throw Error(SourceLocation{source_, line, col, ""}, "invalid JSON: " + msg);
  } catch (const json::exception& e) {
    throw Error(SourceLocation{source_, 0, 0, ""}, std::string("invalid JSON: ") + e.what());
  }
  if (too_deep) fail("(document)", "nesting deeper than " + std::to_string(kMaxDepth));
  if (!duplicate.empty()) fail("(document)", "duplicate key \"" + duplicate + "\"");
  return doc;
}

void JsonReader::fail(const std::string& field, const std::string& message) const {
  throw Error(SourceLocation{source_, 0, 0, field}, message);
}

void JsonReader::require_object(const json& j, const std::string& field) const {
  if (!j.is_object()) fail(field, "must be a JSON object");
}

void JsonReader::allow_keys(const json& j, const std::string& field,
                            std::initializer_list<const char*> allowed) const {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(field, "unknown field \"" + it.key() + "\" (allowed: " + list + ")");
    }
  }
}

const json& JsonReader::at(const json& j, const char* key, const std::string& field) const {
  if (!j.is_object()) fail(field, "must be a JSON object");
  auto it = j.find(key);
  if (it == j.end()) fail(field, std::string("missing field \"") + key + "\"");
  return *it;
}

std::string JsonReader::string(const json& j, const std::string& field) const {
  if (!j.is_string()) fail(field, "must be a string");
  return j.get<std::string>();
}

bool JsonReader::boolean(const json& j, const std::string& field) const {
  if (!j.is_boolean()) fail(field, "must be true or false");
  return j.get<bool>();
}

double JsonReader::number(const json& j, const std::string& field) const {
  if (!j.is_number()) fail(field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be a finite number");
  return v;
}

double JsonReader::positive(const json& j, const std::string& field) const {
  const double v = number(j, field);
  if (!(v > 0)) fail(field, "must be positive");
  return v;
}

Eigen::Vector3d JsonReader::vector3(const json& j, const std::string& field) const {
  if (!j.is_array() || j.size() != 3) fail(field, "must be an array of three numbers");
  return {number(j[0], field + "[0]"), number(j[1], field + "[1]"), number(j[2], field + "[2]")};
}

Eigen::Quaterniond JsonReader::quaternion(const json& j, const std::string& field) const {
  require_object(j, field);
  allow_keys(j, field, {"w", "x", "y", "z"});
  Eigen::Quaterniond q(
      number(at(j, "w", field), field + ".w"), number(at(j, "x", field), field + ".x"),
      number(at(j, "y", field), field + ".y"), number(at(j, "z", field), field + ".z"));
  const double n = q.norm();
  if (!(n > 1e-9) || !std::isfinite(n)) fail(field, "the quaternion must not be zero");
  q.coeffs() /= n;
  return q;
}

}  // namespace pileplan::grounding
