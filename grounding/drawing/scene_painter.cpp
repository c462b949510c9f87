#include "scene_painter.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "depth_order.h"
#include "label_placement.h"
#include "pileplan/error.h"
#include "projected_scene.h"

namespace pileplan::grounding {

namespace {

constexpr int kMinPicture = 16, kMaxPicture = 8192;
constexpr double kArrowLength = 0.12;  // [m] a hand marker's arrow, back along the approach
constexpr double kGhostAlpha = 0.3;
// A key light from above, left and behind the eye (camera frame: x right, y down, z forward)
// and a weaker one at the eye: top faces brightest, faces towards the camera next, left faces
// lighter than right ones, and no visible face black.
const Eigen::Vector3d kLightInCamera = Eigen::Vector3d(-0.35, -0.6, -0.7).normalized();
constexpr double kAmbient = 0.50, kKey = 0.30, kHeadlight = 0.30;
constexpr const char* kFont = "DejaVu Sans";

bool contains_index(const std::vector<int>& v, int i) {
  return std::find(v.begin(), v.end(), i) != v.end();
}

void set(cairo_t* cr, const Rgb& c, double scale = 1, double alpha = 1) {
  cairo_set_source_rgba(cr, std::clamp(c.r * scale, 0.0, 1.0), std::clamp(c.g * scale, 0.0, 1.0),
                        std::clamp(c.b * scale, 0.0, 1.0), alpha);
}

void polygon_path(cairo_t* cr, const Polygon2& p) {
  cairo_new_path(cr);
  for (std::size_t i = 0; i < p.size(); ++i)
    (i == 0 ? cairo_move_to : cairo_line_to)(cr, p[i].x(), p[i].y());
  cairo_close_path(cr);
}

void rounded_box(cairo_t* cr, double x, double y, double w, double h, double r) {
  cairo_new_path(cr);
  cairo_arc(cr, x + w - r, y + r, r, -std::numbers::pi / 2, 0);
  cairo_arc(cr, x + w - r, y + h - r, r, 0, std::numbers::pi / 2);
  cairo_arc(cr, x + r, y + h - r, r, std::numbers::pi / 2, std::numbers::pi);
  cairo_arc(cr, x + r, y + r, r, std::numbers::pi, 3 * std::numbers::pi / 2);
  cairo_close_path(cr);
}

// A painter's context: the camera, the scale of lines and text, the light.
struct Canvas {
  cairo_t* cr;
  const CameraProjection& camera;
  double unit;            // 1 at 720 px high: line widths and font sizes scale with it
  Eigen::Vector3d light;  // towards the key light, in the world

  // Text scales too, but not below what a person can read.
  double text(double size_at_720) const { return std::max(size_at_720 * unit, 0.8 * size_at_720); }
};

// Front faces filled with their shade, then the shape's real edges and its silhouette.
void paint_solid(const Canvas& c, const ProjectedObject& o, const Rgb& colour) {
  cairo_t* cr = c.cr;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t f = 0; f < o.faces.size(); ++f) {
    if (!o.front[f] || o.faces[f].size() < 3) continue;
    const MeshFace& face = o.mesh.faces[f];
    const double shade =
        kAmbient + kKey * std::max(0.0, face.normal.dot(c.light)) +
        kHeadlight * std::max(0.0, face.normal.dot((c.camera.eye() - face.centroid).normalized()));
    set(cr, colour, shade);
    polygon_path(cr, o.faces[f]);
    cairo_fill_preserve(cr);
    // A hair of the face's own colour closes the anti-aliasing seams between facets.
    cairo_set_line_width(cr, 0.7);
    cairo_stroke(cr);
  }
  set(cr, colour, 0.38);
  cairo_set_line_width(cr, std::max(1.0, 1.3 * c.unit));
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_new_path(cr);
  for (const MeshEdge& e : o.mesh.edges) {
    const bool l = o.front[e.left], r = o.front[e.right];
    if (!(l != r || (l && r && e.crease))) continue;
    const auto seg = project_segment(c.camera, o.camera[e.a], o.camera[e.b]);
    if (!seg) continue;
    cairo_move_to(cr, seg->first.x(), seg->first.y());
    cairo_line_to(cr, seg->second.x(), seg->second.y());
  }
  cairo_stroke(cr);
}

// The silhouette in `colour` over a white halo, so it reads on any object colour.
void outline(const Canvas& c, const ProjectedObject& o, const Rgb& colour, double width,
             bool dashed) {
  cairo_t* cr = c.cr;
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  polygon_path(cr, o.outline);
  if (!dashed) {
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_set_line_width(cr, width + 3 * c.unit);
    cairo_stroke_preserve(cr);
  }
  set(cr, colour);
  cairo_set_line_width(cr, width);
  if (dashed) {
    const double dash[] = {6 * c.unit, 4 * c.unit};
    cairo_set_dash(cr, dash, 2, 0);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

void font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// Text in a rounded box centred at `centre`; `fill` the box, `ink` the text.
void tag(cairo_t* cr, const std::string& text, const Eigen::Vector2d& centre, double size,
         const Rgb& fill, double fill_alpha, const Rgb& ink, const Rgb& border, bool bold) {
  font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double pad = 0.35 * size, w = te.x_advance + 2 * pad, h = fe.ascent + fe.descent + pad;
  rounded_box(cr, centre.x() - w / 2, centre.y() - h / 2, w, h, 0.3 * size);
  set(cr, fill, 1, fill_alpha);
  cairo_fill_preserve(cr);
  set(cr, border);
  cairo_set_line_width(cr, std::max(0.6, size / 16));
  cairo_stroke(cr);
  set(cr, ink);
  cairo_move_to(cr, centre.x() - te.x_advance / 2, centre.y() + (fe.ascent - fe.descent) / 2);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

Eigen::Vector2d tag_size(cairo_t* cr, const std::string& text, double size, bool bold) {
  font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, text.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double pad = 0.35 * size;
  return {te.x_advance + 2 * pad, fe.ascent + fe.descent + pad};
}

struct ArrowStyle {
  bool dashed = false;
  Rgb halo{1, 1, 1};
  double halo_width = 3;  // added to the line's width
};

void arrow(cairo_t* cr, const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Rgb& colour,
           double width, double head, const ArrowStyle& style);

void arrow(cairo_t* cr, const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Rgb& colour,
           double width, double head) {
  arrow(cr, from, to, colour, width, head, ArrowStyle{});
}

void arrow(cairo_t* cr, const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Rgb& colour,
           double width, double head, const ArrowStyle& style) {
  Eigen::Vector2d d = to - from;
  const double len = d.norm();
  if (len < 1e-6) return;
  d /= len;
  const Eigen::Vector2d n(-d.y(), d.x());
  const Eigen::Vector2d base = to - d * std::min(head, len);
  for (int pass = 0; pass < 2; ++pass) {  // the halo, then the colour
    const double extra = pass == 0 ? style.halo_width : 0;
    if (pass == 0)
      set(cr, style.halo, 1, 0.95);
    else
      set(cr, colour);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, width + extra);
    if (pass == 1 && style.dashed) {
      const double dash[] = {2.6 * width, 1.8 * width};
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      cairo_set_dash(cr, dash, 2, 0);
    }
    cairo_move_to(cr, from.x(), from.y());
    cairo_line_to(cr, base.x(), base.y());
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    const Polygon2 tip{to + d * extra * 0.5, base + n * (head * 0.45 + extra * 0.5),
                       base - n * (head * 0.45 + extra * 0.5)};
    polygon_path(cr, tip);
    cairo_fill(cr);
  }
}

Eigen::Vector3d arrow_tail(const HandMarker& m) {
  return m.target.position - kArrowLength * m.target.approach.normalized();
}

// The arrow, the target dot and the hand's tag (kept inside the picture, below `top`); returns
// the tag's box, for the labels to avoid.
std::optional<Eigen::AlignedBox2d> paint_hand(const Canvas& c, const HandMarker& m, double top) {
  cairo_t* cr = c.cr;
  const Rgb colour = hand_colour(m.role);
  const auto tip = c.camera.project(m.target.position);
  if (!tip) return std::nullopt;
  const auto tail = c.camera.project(arrow_tail(m));
  const double dot = 5.5 * c.unit;
  Eigen::Vector2d label_at = *tip + Eigen::Vector2d(0, -30 * c.unit);
  if (tail && (*tail - *tip).norm() > 2 * dot) {
    const Eigen::Vector2d d = (*tip - *tail).normalized();
    arrow(cr, *tail, *tip - d * dot, colour, 3.2 * c.unit, 14 * c.unit);
    label_at = *tail - d * 14 * c.unit;
  }
  // The target itself: a dot with a white ring.
  cairo_new_path(cr);
  cairo_arc(cr, tip->x(), tip->y(), dot + 1.5 * c.unit, 0, 2 * std::numbers::pi);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  cairo_arc(cr, tip->x(), tip->y(), dot, 0, 2 * std::numbers::pi);
  set(cr, colour);
  cairo_fill(cr);
  const std::string text =
      std::string(to_string(m.hand)) + (m.role == HandRole::kActing ? " (acting)" : " (securing)");
  const double size = c.text(13);
  const Eigen::Vector2d half = tag_size(cr, text, size, true) / 2;
  label_at.x() = std::clamp(label_at.x(), half.x() + 2,
                            std::max(half.x() + 2, c.camera.width() - half.x() - 2));
  label_at.y() = std::clamp(label_at.y(), top + half.y() + 2,
                            std::max(top + half.y() + 2, c.camera.height() - half.y() - 2));
  tag(cr, text, label_at, size, colour, 0.95, {1, 1, 1}, {1, 1, 1}, true);
  return Eigen::AlignedBox2d(label_at - half, label_at + half);
}

struct LegendEntry {
  enum Kind {
    kActing,
    kSecuring,
    kFell,
    kRemoved,
    kHighlighted,
    kCertain,
    kUnknown,
    kUncertain,
    kMismatch
  } kind;
  std::string text;
};

// A key in the bottom-left corner; returns its box (for the labels to avoid).
Eigen::AlignedBox2d paint_legend(const Canvas& c, const std::vector<LegendEntry>& entries,
                                 bool paint) {
  cairo_t* cr = c.cr;
  const double size = c.text(12), row = 1.6 * size, glyph = 2.2 * size, pad = 0.6 * size;
  double text_w = 0;
  font(cr, size, false);
  for (const LegendEntry& e : entries) {
    cairo_text_extents_t te;
    cairo_text_extents(cr, e.text.c_str(), &te);
    text_w = std::max(text_w, te.x_advance);
  }
  const double w = 2 * pad + glyph + pad + text_w, h = 2 * pad + row * entries.size();
  const double x = 8 * c.unit, y = c.camera.height() - 8 * c.unit - h;
  const Eigen::AlignedBox2d box(Eigen::Vector2d(x, y), Eigen::Vector2d(x + w, y + h));
  if (!paint) return box;
  rounded_box(cr, x, y, w, h, 0.4 * size);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.8 * c.unit);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double cy = y + pad + row * (i + 0.5), gx = x + pad;
    const LegendEntry& e = entries[i];
    switch (e.kind) {
      case LegendEntry::kActing:
      case LegendEntry::kSecuring:
        arrow(cr, {gx, cy}, {gx + glyph, cy},
              hand_colour(e.kind == LegendEntry::kActing ? HandRole::kActing : HandRole::kSecuring),
              2.5 * c.unit, 9 * c.unit);
        break;
      case LegendEntry::kCertain:
      case LegendEntry::kUnknown:
      case LegendEntry::kUncertain:
      case LegendEntry::kMismatch: {
        const SupportLabel l = e.kind == LegendEntry::kUnknown     ? SupportLabel::kUnknown
                               : e.kind == LegendEntry::kUncertain ? SupportLabel::kUncertain
                                                                   : SupportLabel::kCertain;
        ArrowStyle st;
        st.dashed = l == SupportLabel::kUncertain;
        if (e.kind == LegendEntry::kMismatch) {
          st.halo = mismatch_colour();
          st.halo_width = 4.5 * c.unit;
        }
        arrow(cr, {gx, cy}, {gx + glyph, cy}, edge_colour(l), 2 * c.unit, 8 * c.unit, st);
        break;
      }
      default: {
        const Rgb colour = e.kind == LegendEntry::kFell      ? fell_colour()
                           : e.kind == LegendEntry::kRemoved ? Rgb{0.45, 0.45, 0.45}
                                                             : hand_colour(HandRole::kActing);
        cairo_rectangle(cr, gx + 0.15 * glyph, cy - 0.3 * size, 0.7 * glyph, 0.6 * size * 1.2);
        set(cr, colour);
        cairo_set_line_width(cr, 2.2 * c.unit);
        if (e.kind == LegendEntry::kRemoved) {
          const double dash[] = {4 * c.unit, 3 * c.unit};
          cairo_set_dash(cr, dash, 2, 0);
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
    }
    font(cr, size, false);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, gx + glyph + pad, cy + 0.35 * size);
    cairo_show_text(cr, e.text.c_str());
  }
  return box;
}

double title_size(const Canvas& c) {
  return c.text(17);
}
double title_height(const Canvas& c) {
  return 1.9 * title_size(c);
}

// The title band along the top.
void paint_title(const Canvas& c, const std::string& title) {
  cairo_t* cr = c.cr;
  const double size = title_size(c), h = title_height(c);
  cairo_rectangle(cr, 0, 0, c.camera.width(), h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill(cr);
  cairo_move_to(cr, 0, h);
  cairo_line_to(cr, c.camera.width(), h);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  font(cr, size, true);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, 0.6 * size, 1.3 * size);
  cairo_show_text(cr, title.c_str());
}

void check_indices(const Scene& scene, const std::vector<int>& v, const char* what) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] < 0 || v[k] >= static_cast<int>(scene.objects.size()))
      throw Error(std::string("scene drawing: ") + what + "[" + std::to_string(k) +
                  "]: no object with index " + std::to_string(v[k]) + " (the scene has " +
                  std::to_string(scene.objects.size()) + ")");
}

std::string edge_title(const Scene& scene, const DrawnEdge& e) {
  std::ostringstream t;
  t << scene.objects[static_cast<std::size_t>(e.from)].id << " supports "
    << scene.objects[static_cast<std::size_t>(e.to)].id << ": " << to_string(e.label);
  if (e.support_ratio) {
    t.precision(2);
    t << std::fixed << " (r_s = " << *e.support_ratio << ")";
  }
  if (e.mark == EdgeMark::kMissed) t << ", missed by the hypothesis";
  if (e.mark == EdgeMark::kFalse) t << ", not in the truth";
  return t.str();
}

// Every edge over the objects; an edge whose reverse is drawn too moves aside, so that the two
// arrows of a mutual or doubted pair lie side by side.
// The arrow heads and r_s tags go into `reserved`: labels keep off them.
void paint_edges(const Canvas& c, const Scene& scene, const SceneDrawingOptions& o,
                 PaintedScene* painted, std::vector<Eigen::AlignedBox2d>& reserved) {
  cairo_t* cr = c.cr;
  const double width = 2.2 * c.unit, head = 10 * c.unit;
  std::vector<std::pair<Eigen::Vector2d, const DrawnEdge*>> ratio_tags;
  std::set<std::pair<int, int>> drawn;  // (from, to) of every edge, to find reversed pairs
  for (const DrawnEdge& e : o.edges) drawn.insert({e.from, e.to});
  for (const DrawnEdge& e : o.edges) {
    if (contains_index(o.hidden, e.from) || contains_index(o.hidden, e.to)) continue;
    const auto [s3, t3] = edge_arrow(scene, e);
    const auto seg = project_segment(c.camera, c.camera.to_camera(s3), c.camera.to_camera(t3));
    if (!seg) continue;
    Eigen::Vector2d from = seg->first, to = seg->second;
    if (drawn.count({e.to, e.from}) && (to - from).norm() > 1e-6) {
      // Aside along the normal of the pair's canonical direction: the two go opposite ways.
      Eigen::Vector2d d = (to - from).normalized();
      if (e.from > e.to) d = -d;
      const Eigen::Vector2d n(-d.y(), d.x());
      const double side = e.from < e.to ? 1 : -1;
      from += side * 4.5 * c.unit * n;
      to += side * 4.5 * c.unit * n;
    }
    ArrowStyle st;
    st.dashed = e.label == SupportLabel::kUncertain;
    if (e.mark != EdgeMark::kNone) {
      st.halo = mismatch_colour();
      st.halo_width = 5 * c.unit;
    }
    arrow(cr, from, to, edge_colour(e.label), width, head, st);
    const Eigen::Vector2d pad(head, head);
    reserved.emplace_back(to - pad, to + pad);
    if (e.support_ratio) ratio_tags.emplace_back(0.5 * (from + to), &e);
    if (painted)
      painted->edges.push_back({scene.objects[static_cast<std::size_t>(e.from)].id + "-to-" +
                                    scene.objects[static_cast<std::size_t>(e.to)].id,
                                edge_title(scene, e), Polygon2{from, to}, std::nullopt, 0});
  }
  // r_s beside its edge, after every arrow, so that no arrow crosses a tag.
  for (const auto& [at, e] : ratio_tags) {
    std::ostringstream t;
    t.precision(2);
    t << std::fixed << "r_s " << *e->support_ratio;
    const double size = c.text(11);
    const Eigen::Vector2d p = at + Eigen::Vector2d(0, -12 * c.unit);
    tag(cr, t.str(), p, size, {1, 1, 1}, 0.9, edge_colour(e->label), edge_colour(e->label), false);
    const Eigen::Vector2d half = tag_size(cr, t.str(), size, false) / 2;
    reserved.emplace_back(p - half, p + half);
    if (painted) painted->edges.push_back({"", t.str(), Polygon2{}, p, size});
  }
}

// The perceived points, each a small square in its colour (grey without colours).
void paint_cloud(const Canvas& c, const SceneDrawingOptions& o) {
  cairo_t* cr = c.cr;
  const double r = std::max(0.8, 1.1 * c.unit);
  const bool coloured = o.cloud_colours.size() == o.cloud.size();
  for (std::size_t i = 0; i < o.cloud.size(); ++i) {
    if (!o.cloud[i].allFinite()) continue;
    const auto p = c.camera.project(o.cloud[i].cast<double>());
    if (!p) continue;
    if (coloured)
      cairo_set_source_rgb(cr, o.cloud_colours[i][0] / 255.0, o.cloud_colours[i][1] / 255.0,
                           o.cloud_colours[i][2] / 255.0);
    else
      cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_rectangle(cr, p->x() - r, p->y() - r, 2 * r, 2 * r);
    cairo_fill(cr);
  }
}

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace

DrawingCamera picture_camera(const Scene& scene, const SceneDrawingOptions& o) {
  if (o.width < kMinPicture || o.height < kMinPicture || o.width > kMaxPicture ||
      o.height > kMaxPicture)
    throw Error("scene drawing: picture size " + std::to_string(o.width) + "x" +
                std::to_string(o.height) + " is outside " + std::to_string(kMinPicture) + ".." +
                std::to_string(kMaxPicture) + " px");
  check_indices(scene, o.hidden, "hidden");
  check_indices(scene, o.removed, "removed");
  check_indices(scene, o.fallen, "fallen");
  check_indices(scene, o.highlighted, "highlighted");
  for (std::size_t k = 0; k < o.edges.size(); ++k) {
    const int n = static_cast<int>(scene.objects.size());
    const DrawnEdge& e = o.edges[k];
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to ||
        (e.contact && !e.contact->allFinite()))
      throw Error("scene drawing: edges[" + std::to_string(k) +
                  "]: needs two different objects of the scene and a finite contact");
  }
  for (std::size_t k = 0; k < o.hands.size(); ++k) {
    const HandTarget& t = o.hands[k].target;
    if (!t.position.allFinite() || !t.approach.allFinite() || t.approach.norm() < 1e-9)
      throw Error("scene drawing: hands[" + std::to_string(k) +
                  "]: target position and approach must be finite, the approach not zero");
  }
  std::vector<Eigen::Vector3d> arrows;
  for (const HandMarker& m : o.hands) {
    arrows.push_back(m.target.position);
    arrows.push_back(arrow_tail(m));
  }
  const DrawingCamera camera =
      o.camera ? *o.camera
               : default_camera(scene, o.robot_base, static_cast<double>(o.width) / o.height,
                                o.default_view, o.hidden, arrows);
  const CameraProjection check(camera, o.width, o.height);  // validates the camera
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i)
    if (!contains_index(o.hidden, i) && contains(scene.objects[i], camera.eye))
      throw Error("scene drawing: the camera's eye " + format_point(camera.eye) +
                  " is inside object \"" + scene.objects[i].id + "\"");
  return camera;
}

void paint_scene(cairo_t* cr, const Scene& scene, const SceneDrawingOptions& o,
                 PaintedScene* painted) {
  const DrawingCamera camera = picture_camera(scene, o);
  const CameraProjection proj(camera, o.width, o.height);
  const Canvas c{cr, proj, std::max(0.5, o.height / 720.0), proj.axes() * kLightInCamera};

  // Consistent text: no hinting that depends on the font's hint tables.
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);

  set(cr, background_colour());
  cairo_paint(cr);

  std::vector<ProjectedObject> objects;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i)
    if (!contains_index(o.hidden, i)) objects.push_back(project_object(scene.objects[i], i, proj));
  const std::vector<int> order = painter_order(objects, proj);
  // With a cloud the shapes are half transparent over it: the picture shows where the points
  // lie against the fitted shapes.
  if (!o.cloud.empty()) {
    paint_cloud(c, o);
    cairo_push_group(cr);
  }
  for (int k : order) {
    const ProjectedObject& po = objects[k];
    const Rgb colour = object_colour(scene, po.index);
    if (contains_index(o.removed, po.index)) {
      // Painted opaque into a group, then laid on faded: inner edges do not double up.
      cairo_push_group(cr);
      paint_solid(c, po, colour);
      cairo_pop_group_to_source(cr);
      cairo_paint_with_alpha(cr, kGhostAlpha);
    } else {
      paint_solid(c, po, colour);
    }
  }

  if (!o.cloud.empty()) {
    cairo_pop_group_to_source(cr);
    cairo_paint_with_alpha(cr, 0.6);
  }

  // Overlays lie on top of every object: what they mark may be partly hidden.
  for (const ProjectedObject& po : objects) {
    if (!po.in_view()) continue;
    if (contains_index(o.removed, po.index))
      outline(c, po, object_colour(scene, po.index), 1.8 * c.unit, true);
    if (contains_index(o.highlighted, po.index))
      outline(c, po, hand_colour(HandRole::kActing), 2.6 * c.unit, false);
    if (contains_index(o.fallen, po.index)) outline(c, po, fell_colour(), 3 * c.unit, false);
  }
  std::vector<Eigen::AlignedBox2d> reserved;
  paint_edges(c, scene, o, painted, reserved);
  const double top = o.title.empty() ? 0 : title_height(c);
  if (!o.title.empty()) reserved.emplace_back(Eigen::Vector2d(0, 0), Eigen::Vector2d(o.width, top));
  for (const HandMarker& m : o.hands)
    if (const auto box = paint_hand(c, m, top)) reserved.push_back(*box);
  std::vector<LegendEntry> legend;
  auto any_hand = [&](HandRole r) {
    return std::any_of(o.hands.begin(), o.hands.end(),
                       [r](const HandMarker& m) { return m.role == r; });
  };
  if (any_hand(HandRole::kActing)) legend.push_back({LegendEntry::kActing, "acting hand's target"});
  if (any_hand(HandRole::kSecuring))
    legend.push_back({LegendEntry::kSecuring, "securing hand's target"});
  if (!o.highlighted.empty()) legend.push_back({LegendEntry::kHighlighted, "acted on"});
  if (!o.removed.empty()) legend.push_back({LegendEntry::kRemoved, "removed in this step"});
  if (!o.fallen.empty()) legend.push_back({LegendEntry::kFell, "fell"});
  auto any_edge = [&](auto pred) { return std::any_of(o.edges.begin(), o.edges.end(), pred); };
  if (any_edge([](const DrawnEdge& e) { return e.label == SupportLabel::kCertain; }))
    legend.push_back({LegendEntry::kCertain, "supports (certain)"});
  if (any_edge([](const DrawnEdge& e) { return e.label == SupportLabel::kUnknown; }))
    legend.push_back({LegendEntry::kUnknown, "may support (unknown, near-vertical)"});
  if (any_edge([](const DrawnEdge& e) { return e.label == SupportLabel::kUncertain; }))
    legend.push_back({LegendEntry::kUncertain, "may support (uncertain, r_s)"});
  if (any_edge([](const DrawnEdge& e) { return e.mark == EdgeMark::kMissed; }))
    legend.push_back({LegendEntry::kMismatch, "missed by the hypothesis"});
  if (any_edge([](const DrawnEdge& e) { return e.mark == EdgeMark::kFalse; }))
    legend.push_back({LegendEntry::kMismatch, "not in the truth"});
  if (o.legend && !legend.empty()) reserved.push_back(paint_legend(c, legend, true));

  if (o.labels) {
    const double size = c.text(12.5);
    std::vector<Eigen::Vector2d> sizes;
    for (const ProjectedObject& po : objects)
      sizes.push_back(tag_size(cr, scene.objects[po.index].id, size, false));
    const auto at = place_labels(objects, sizes, proj, reserved);
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (painted)
        painted->objects.push_back({scene.objects[objects[k].index].id,
                                    scene.objects[objects[k].index].id, objects[k].outline, at[k],
                                    size});
      if (!at[k]) continue;
      const int i = objects[k].index;
      const bool fell = contains_index(o.fallen, i);
      tag(cr, scene.objects[i].id, *at[k], size, {1, 1, 1}, 0.85,
          fell ? fell_colour() : Rgb{0.08, 0.08, 0.08},
          fell ? fell_colour() : Rgb{0.55, 0.55, 0.55}, false);
    }
  }
  if (!o.labels && painted)
    for (const ProjectedObject& po : objects)
      painted->objects.push_back(
          {scene.objects[po.index].id, scene.objects[po.index].id, po.outline, std::nullopt, 0});
  if (!o.title.empty()) paint_title(c, o.title);
  if (painted) painted->title = o.title;
}

}  // namespace pileplan::grounding
