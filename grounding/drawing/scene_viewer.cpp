// The interactive viewer's page: the scene, its support edges, a cloud and the plan's steps as
// JSON data, three.js and the page script (scene_viewer.js) inlined, so that the file works
// offline. The scripts are embedded at build time (cmake/EmbedFiles.cmake).
#include "pileplan/grounding/scene_viewer.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <tuple>

#include "file_output.h"
#include "pileplan/error.h"

namespace pileplan::embedded {
extern const unsigned char kThreeModule[];
extern const std::size_t kThreeModule_size;
extern const unsigned char kOrbitControls[];
extern const std::size_t kOrbitControls_size;
extern const unsigned char kViewerScript[];
extern const std::size_t kViewerScript_size;
}  // namespace pileplan::embedded

namespace pileplan::grounding {

namespace {

using Json = nlohmann::ordered_json;

std::string_view embedded(const unsigned char* bytes, std::size_t size) {
  return {reinterpret_cast<const char*>(bytes), size};
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += kDigits[(v >> 6) & 63];
    out += kDigits[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kDigits[v >> 18];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string hex_colour(const Rgb& c) {
  auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return s;
}

// Micrometres are plenty for a picture and keep the page free of 1.2000000000000002.
double rounded(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0 ? 0.0 : r;  // no "-0.0"
}
Json vec3(const Eigen::Vector3d& v) {
  return Json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())});
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// JSON inside <script>: a "<" only occurs in strings, where \u003c reads the same, and then no
// "</script>" can end the element early.
std::string script_safe_json(const Json& j) {
  const std::string text = j.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

Json object_json(const Scene& scene, int index) {
  const Object& o = scene.objects[static_cast<std::size_t>(index)];
  Json size = Json::array();
  switch (o.shape) {
    case ShapeType::kBox:
      size = vec3(o.extents);
      break;
    case ShapeType::kCylinder:
      size = Json::array({rounded(o.radius), rounded(o.height)});
      break;
    case ShapeType::kSphere:
      size = Json::array({rounded(o.radius)});
      break;
  }
  const Eigen::Quaterniond q = o.orientation.normalized();
  Json j;
  j["id"] = o.id;
  j["shape"] = to_string(o.shape);
  j["size"] = size;
  j["position"] = vec3(o.position);
  // three.js order: x, y, z, w.
  j["quaternion"] = Json::array({rounded(q.x()), rounded(q.y()), rounded(q.z()), rounded(q.w())});
  j["colour"] = hex_colour(object_colour(scene, index));
  j["static"] = o.is_static;
  return j;
}

// "three finite numbers" at `field` of a step's details.
Eigen::Vector3d detail_vector(const nlohmann::json& parent, const char* key,
                              const SourceLocation& where) {
  const auto it = parent.find(key);
  if (it == parent.end() || !it->is_array() || it->size() != 3)
    throw Error(where, std::string("expected an array of three numbers"));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const auto& e = (*it)[static_cast<std::size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw Error(where, "expected three finite numbers");
    v[i] = e.get<double>();
  }
  return v;
}

std::optional<Hand> hand_named(const std::string& name) {
  const std::string n = lower(name);
  if (n == "left") return Hand::kLeft;
  if (n == "right") return Hand::kRight;
  return std::nullopt;
}

// The hand markers' arrows, as in the PNG pictures [m] (scene_viewer.js draws them).
constexpr double kHandArrow = 0.12;

const char* kStyle = R"(
html, body { margin: 0; height: 100%; overflow: hidden; background: #ffffff;
  font: 14px/1.35 system-ui, sans-serif; color: #222; }
body { display: flex; flex-direction: column; }
#main { position: relative; flex: 1; min-height: 0; }
#view, #labels { position: absolute; inset: 0; }
#labels { pointer-events: none; overflow: hidden; }
.label { position: absolute; left: 0; top: 0; white-space: nowrap; padding: 1px 4px;
  background: rgba(255, 255, 255, 0.85); border: 1px solid #999; border-radius: 3px;
  font-size: 12px; }
.label.static { color: #666; }
.label.hidden { opacity: 0.4; }
.label.acted { font-weight: bold; border-color: currentColor; }
.label.edge { font-size: 11px; border: none; background: rgba(255, 255, 255, 0.7); }
.label.hand { font-weight: bold; border-color: currentColor; }
#bar { flex: none; padding: 6px 10px; border-bottom: 1px solid #ddd; }
#heading { font-weight: bold; }
#stepper { display: flex; align-items: center; gap: 6px; margin-top: 4px; }
#step { flex: 1; max-width: 520px; }
#toggles { margin-top: 2px; font-size: 12px; color: #555; }
#toggles label { margin-right: 10px; }
#legend { position: absolute; right: 10px; top: 10px; padding: 6px 8px; font-size: 12px;
  background: rgba(255, 255, 255, 0.88); border: 1px solid #ddd; border-radius: 4px; }
#legend div { white-space: nowrap; }
.swatch { display: inline-block; width: 22px; height: 0; margin-right: 6px;
  vertical-align: middle; border-top: 3px solid; }
.swatch.dashed { border-top-style: dashed; }
.swatch.dot { width: 10px; height: 10px; border: none; border-radius: 50%; }
#status { position: absolute; left: 10px; right: 10px; top: 45%; text-align: center;
  color: #a00; }
body[data-status="ready"] #status { display: none; }
)";

}  // namespace

const char* viewer_three_version() {
  return "0.170.0";
}

std::vector<ViewerEdge> viewer_edges(const Scene& scene, const SupportGraph& graph,
                                     const std::vector<ContactPair>& contacts,
                                     const std::string& graph_source) {
  // The pictures' edges and arrows (drawn_edges, edge_arrow).
  const std::vector<DrawnEdge> drawn = drawn_edges(scene, graph, contacts, graph_source);
  std::set<std::pair<int, int>> present;
  for (const DrawnEdge& e : drawn) present.insert({e.from, e.to});
  std::vector<ViewerEdge> out;
  for (const DrawnEdge& e : drawn) {
    ViewerEdge v{e.from, e.to, e.label, e.support_ratio, {}, {}};
    std::tie(v.start, v.end) = edge_arrow(scene, e);
    // An edge and its reverse (UD's top-down edge, α10S's pairs) side by side, not on top of
    // each other: aside along the normal of the pair's direction taken from the lower index,
    // the two to opposite sides. (The pictures do this in the picture; here the view turns.)
    if (present.count({e.to, e.from}) && (v.end - v.start).norm() > 1e-9) {
      const Eigen::Vector3d d = (e.from < e.to ? 1.0 : -1.0) * (v.end - v.start).normalized();
      Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitZ());
      if (side.norm() < 1e-6) side = d.cross(Eigen::Vector3d::UnitX());
      const Eigen::Vector3d shift = (e.from < e.to ? 0.012 : -0.012) * side.normalized();
      v.start += shift;
      v.end += shift;
    }
    out.push_back(v);
  }
  return out;
}

std::vector<ViewerStep> viewer_steps(const Scene& scene, const std::vector<ScenePlanStep>& plan,
                                     const std::string& plan_source) {
  std::map<std::string, int> by_name;  // lower-case id -> first object with it
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    by_name.emplace(lower(scene.objects[i].id), static_cast<int>(i));
  auto at = [&](const std::string& field) { return SourceLocation{plan_source, 0, 0, field}; };
  auto object_named = [&](const std::string& name, const std::string& field) {
    const auto it = by_name.find(lower(name));
    if (it == by_name.end())
      throw Error(at(field), "\"" + name + "\" is not an object of the scene");
    return it->second;
  };
  auto hand = [&](const std::string& name, const std::string& field) {
    const auto h = hand_named(name);
    if (!h) throw Error(at(field), "\"" + name + "\" is not a hand (left or right)");
    return *h;
  };

  std::vector<ViewerStep> out;
  ViewerStep first;
  first.title = plan.empty() ? "the scene"
                             : "initial scene (plan of " + std::to_string(plan.size()) +
                                   (plan.size() == 1 ? " step)" : " steps)");
  out.push_back(first);
  std::set<int> gone, held;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const ScenePlanStep& s = plan[k];
    const std::string f = "steps[" + std::to_string(k) + "]";
    std::vector<int> objects;
    std::optional<Hand> hand_argument;
    for (std::size_t i = 0; i < s.arguments.size(); ++i) {
      const std::string field = f + ".arguments[" + std::to_string(i) + "]";
      if (const auto h = hand_named(s.arguments[i])) {
        if (!hand_argument) hand_argument = *h;
        continue;
      }
      const auto it = by_name.find(lower(s.arguments[i]));
      if (it == by_name.end())
        throw Error(at(field),
                    "\"" + s.arguments[i] + "\" is neither an object of the scene nor a hand");
      objects.push_back(it->second);
    }
    ViewerStep v;
    v.gone.assign(gone.begin(), gone.end());
    v.held.assign(held.begin(), held.end());
    v.acted = objects.empty() ? -1 : objects.front();
    StepSummary summary;
    summary.step = static_cast<int>(k) + 1;
    summary.action = s.action;
    if (v.acted >= 0) summary.object = scene.objects[static_cast<std::size_t>(v.acted)].id;
    summary.acting = hand_argument;
    if (s.safe) {
      const Hand acting = hand(s.acting_hand, f + ".acting_hand");
      const Hand securing = hand(s.securing_hand, f + ".securing_hand");
      const int secured = object_named(s.secured, f + ".secured");
      summary.acting = acting;
      summary.securing = securing;
      summary.secured = scene.objects[static_cast<std::size_t>(secured)].id;
      nlohmann::json details;
      try {
        details = nlohmann::json::parse(s.details.empty() ? "{}" : s.details);
      } catch (const nlohmann::json::exception&) {
        throw Error(at(f + ".details"), "is not valid JSON");
      }
      if (!details.is_object()) throw Error(at(f + ".details"), "must be an object");
      const struct {
        const char* key;
        Hand hand;
        HandRole role;
      } poses[] = {{"acting_pre_pose", acting, HandRole::kActing},
                   {"secure_pose", securing, HandRole::kSecuring}};
      for (const auto& p : poses) {
        const auto it = details.find(p.key);
        if (it == details.end()) continue;  // a plan from elsewhere: no marker for that hand
        const std::string pf = f + ".details." + p.key;
        if (!it->is_object()) throw Error(at(pf), "must be an object");
        ViewerHand h;
        h.hand = p.hand;
        h.role = p.role;
        h.target.position = detail_vector(*it, "position", at(pf + ".position"));
        const Eigen::Vector3d a = detail_vector(*it, "approach", at(pf + ".approach"));
        if (a.norm() < 1e-9) throw Error(at(pf + ".approach"), "must not be zero");
        h.target.approach = a.normalized();
        v.hands.push_back(h);
      }
    }
    v.title = step_title(summary);
    v.summary = std::move(summary);
    out.push_back(std::move(v));
    // What the step leaves behind for the next one.
    if (s.action == "put-away") {
      for (int o : objects) {
        gone.insert(o);
        held.erase(o);
      }
    } else if (s.action == "lift" && !objects.empty()) {
      held.insert(objects.front());
    }
  }
  return out;
}

ViewerCloud cloud_in_world(const PointCloud& cloud, const std::optional<Pose>& sensor_in_world) {
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  if (sensor_in_world) {
    t.linear() = sensor_in_world->orientation.normalized().toRotationMatrix().cast<float>();
    t.translation() = sensor_in_world->position.cast<float>();
  }
  ViewerCloud out;
  const bool colours = cloud.colours.size() == cloud.points.size();
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    out.points.push_back(t * cloud.points[i]);
    if (colours) out.colours.push_back(cloud.colours[i]);
  }
  return out;
}

ViewerCloud thin_cloud(const ViewerCloud& cloud, std::size_t max_points) {
  ViewerCloud out;
  const std::size_t n = cloud.points.size();
  if (max_points == 0 || n == 0) return out;
  const std::size_t every = (n + max_points - 1) / max_points;
  const bool colours = cloud.colours.size() == n;
  for (std::size_t i = 0; i < n; i += every) {
    if (!cloud.points[i].allFinite()) continue;
    out.points.push_back(cloud.points[i]);
    if (colours) out.colours.push_back(cloud.colours[i]);
  }
  return out;
}

std::string scene_viewer_html(const Scene& scene, const SceneViewerOptions& options) {
  static_assert(std::endian::native == std::endian::little,
                "the page reads the cloud as little-endian float32");
  const std::string title = options.title.empty() ? "pileplan view" : options.title;

  std::vector<ViewerEdge> edges;
  if (options.graph)
    edges = viewer_edges(scene, *options.graph, options.contacts, options.graph_source);
  const std::vector<ViewerStep> steps = viewer_steps(scene, options.plan, options.plan_source);

  DrawingCamera camera;
  if (options.camera) {
    camera = *options.camera;
  } else if (!scene.objects.empty()) {
    // The hands of every step in view too (arrow and dot), so that the view need not move.
    std::vector<Eigen::Vector3d> hands;
    for (const auto& s : steps)
      for (const auto& h : s.hands) {
        hands.push_back(h.target.position);
        hands.push_back(h.target.position - kHandArrow * h.target.approach);
      }
    camera = default_camera(scene, options.robot_base, 4.0 / 3.0, {}, {}, hands);
  }
  (void)CameraProjection(camera, 960, 720);  // throws for an invalid camera

  Json data;
  data["format"] = "pileplan-view 1";
  data["title"] = title;
  data["background"] = hex_colour(background_colour());
  data["camera"] = {
      {"eye", vec3(camera.eye)}, {"target", vec3(camera.target)}, {"fov", rounded(camera.fov_deg)}};
  data["hand_arrow"] = kHandArrow;
  data["hand_colours"] = {{"acting", hex_colour(hand_colour(HandRole::kActing))},
                          {"securing", hex_colour(hand_colour(HandRole::kSecuring))}};
  Json objects = Json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    objects.push_back(object_json(scene, static_cast<int>(i)));
  data["objects"] = objects;

  Json edge_list = Json::array();
  std::set<SupportLabel> labels_used;
  for (const auto& e : edges) {
    labels_used.insert(e.label);
    Json j;
    j["from"] = e.from;
    j["to"] = e.to;
    j["from_id"] = scene.objects[static_cast<std::size_t>(e.from)].id;
    j["to_id"] = scene.objects[static_cast<std::size_t>(e.to)].id;
    j["label"] = to_string(e.label);
    j["colour"] = hex_colour(edge_colour(e.label));
    j["support_ratio"] = e.support_ratio ? Json(std::round(*e.support_ratio * 1e4) / 1e4) : Json();
    j["start"] = vec3(e.start);
    j["end"] = vec3(e.end);
    edge_list.push_back(j);
  }
  data["edges"] = edge_list;

  Json step_list = Json::array();
  bool any_hands = false, any_held = false, any_acted = false;
  for (const auto& s : steps) {
    Json j;
    j["title"] = s.title;
    j["gone"] = s.gone;
    j["held"] = s.held;
    j["acted"] = s.acted;
    any_held = any_held || !s.held.empty();
    any_acted = any_acted || s.acted >= 0;
    Json hands = Json::array();
    for (const auto& h : s.hands) {
      any_hands = true;
      hands.push_back({{"hand", to_string(h.hand)},
                       {"role", h.role == HandRole::kActing ? "acting" : "securing"},
                       {"position", vec3(h.target.position)},
                       {"approach", vec3(h.target.approach)},
                       {"colour", hex_colour(hand_colour(h.role))}});
    }
    j["hands"] = hands;
    step_list.push_back(j);
  }
  data["steps"] = step_list;

  // The cloud as base64 little-endian float32 x y z (and r g b bytes).
  const ViewerCloud thinned = thin_cloud(options.cloud, options.max_cloud_points);
  const std::size_t count = thinned.points.size();
  const bool coloured = count && thinned.colours.size() == count;
  std::string xyz, rgb;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f& p = thinned.points[i];
    const float v[3] = {p.x(), p.y(), p.z()};
    xyz.append(reinterpret_cast<const char*>(v), sizeof v);
    if (coloured) rgb.append(reinterpret_cast<const char*>(thinned.colours[i].data()), 3);
  }
  Json cloud;
  cloud["count"] = count;
  cloud["positions"] = base64(xyz);
  cloud["colours"] = coloured ? Json(base64(rgb)) : Json();
  cloud["colour"] = "#808080";
  data["cloud"] = cloud;

  // The legend names what this page uses.
  std::string legend;
  for (SupportLabel l : {SupportLabel::kCertain, SupportLabel::kUnknown, SupportLabel::kUncertain})
    if (labels_used.count(l))
      legend += std::string("<div><span class=\"swatch") +
                (l == SupportLabel::kUncertain ? " dashed" : "") +
                "\" style=\"color:" + hex_colour(edge_colour(l)) + "\"></span>" + to_string(l) +
                " support" + (l == SupportLabel::kUncertain ? " (r_s: UD's support ratio)" : "") +
                "</div>\n";
  if (any_acted)
    legend +=
        "<div><span class=\"swatch\" style=\"color:" + hex_colour(hand_colour(HandRole::kActing)) +
        "\"></span>outline: acted on</div>\n";
  if (any_held) legend += "<div>faded: held in a hand</div>\n";
  if (any_hands)
    for (HandRole r : {HandRole::kActing, HandRole::kSecuring})
      legend += "<div><span class=\"swatch dot\" style=\"background:" + hex_colour(hand_colour(r)) +
                "\"></span>" +
                (r == HandRole::kActing ? "acting hand (pre-pose)" : "securing hand") + "</div>\n";
  if (count) legend += "<div>points: the cloud (" + std::to_string(count) + ")</div>\n";

  const Json imports = {
      {"imports",
       {{"three", "data:text/javascript;base64," +
                      base64(embedded(embedded::kThreeModule, embedded::kThreeModule_size))},
        {"three/addons/controls/OrbitControls.js",
         "data:text/javascript;base64," +
             base64(embedded(embedded::kOrbitControls, embedded::kOrbitControls_size))}}}};

  std::string script(embedded(embedded::kViewerScript, embedded::kViewerScript_size));
  for (std::size_t at = 0; (at = script.find("</", at)) != std::string::npos; at += 3)
    script.replace(at, 2, "<\\/");

  std::string html;
  html.reserve(1200000 + xyz.size() * 2);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"generator\" content=\"pileplan view, three.js " +
          std::string(viewer_three_version()) + "\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + markup_escape(title) + "</title>\n<style>" + kStyle + "</style>\n";
  html += "<!-- three.js " + std::string(viewer_three_version()) +
          " (MIT, Copyright 2010-2024 three.js authors), inlined: the page needs no network -->\n";
  html += "<script type=\"importmap\">" + imports.dump() + "</script>\n</head>\n";
  html += "<body data-status=\"loading\" data-objects=\"" + std::to_string(scene.objects.size()) +
          "\">\n";
  html += "<div id=\"bar\">\n<div id=\"heading\">" + markup_escape(title) + "</div>\n";
  html +=
      "<div id=\"stepper\"><button id=\"prev\" title=\"previous step\">&#9664;</button>"
      "<input type=\"range\" id=\"step\" min=\"0\" max=\"" +
      std::to_string(steps.size() - 1) +
      "\" value=\"0\" aria-label=\"plan step\">"
      "<button id=\"next\" title=\"next step\">&#9654;</button>"
      "<span id=\"step-count\"></span></div>\n";
  html += "<div id=\"step-title\">" + markup_escape(steps.front().title) + "</div>\n";
  html +=
      "<div id=\"toggles\"><label><input type=\"checkbox\" id=\"show-labels\" checked> "
      "labels</label><label><input type=\"checkbox\" id=\"show-edges\" checked> support "
      "edges</label><label><input type=\"checkbox\" id=\"show-cloud\" checked> cloud</label>"
      "drag: orbit, right-drag: pan, wheel: zoom</div>\n</div>\n";
  html += "<div id=\"main\">\n<div id=\"view\"></div>\n<div id=\"labels\"></div>\n";
  if (!legend.empty()) html += "<div id=\"legend\">\n" + legend + "</div>\n";
  html +=
      "<div id=\"status\">Loading the viewer&hellip; If this stays, the browser cannot run "
      "it: it needs JavaScript modules, import maps and WebGL.</div>\n</div>\n";
  html += "<script type=\"application/json\" id=\"pileplan-data\">" + script_safe_json(data) +
          "</script>\n";
  html += "<script type=\"module\">\n" + script + "</script>\n</body>\n</html>\n";
  return html;
}

void write_scene_viewer(const Scene& scene, const SceneViewerOptions& options,
                        const std::string& path) {
  write_file_beside(path, scene_viewer_html(scene, options));
}

}  // namespace pileplan::grounding
