// Scene pictures of one or more panels as PNG, SVG or PDF: one Cairo painter, three surfaces.
// SVG gets what Cairo leaves out (it writes glyph outlines): every object and edge as a named
// group with a <title>, labels as <text>, so that a reader can search, select and hover.
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <sstream>

#include "file_output.h"
#include "pileplan/error.h"
#include "pileplan/grounding/scene_drawing.h"
#include "scene_painter.h"

namespace pileplan::grounding {

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << v;
  return s.str();
}

// The searchable layer over Cairo's drawing: invisible shapes with titles and transparent text.
std::string svg_layer(const std::vector<PaintedScene>& painted, const std::vector<double>& x0) {
  std::ostringstream s;
  s << "<g id=\"pileplan-annotations\" fill-opacity=\"0\" stroke-opacity=\"0\" "
       "font-family=\"DejaVu Sans\">\n";
  for (std::size_t p = 0; p < painted.size(); ++p) {
    const std::string at = painted.size() > 1 ? "panel-" + std::to_string(p + 1) + "-" : "";
    s << "<g class=\"panel\" transform=\"translate(" << number(x0[p]) << ",0)\">\n";
    if (!painted[p].title.empty())
      s << "<text class=\"title\" x=\"10\" y=\"22\" font-size=\"17\">"
        << markup_escape(painted[p].title) << "</text>\n";
    for (const PaintedItem& o : painted[p].objects) {
      s << "<g class=\"object\" id=\"" << at << "object-" << markup_escape(o.id) << "\"><title>"
        << markup_escape(o.title) << "</title>";
      if (o.outline.size() >= 3) {
        s << "<polygon points=\"";
        for (std::size_t i = 0; i < o.outline.size(); ++i)
          s << (i ? " " : "") << number(o.outline[i].x()) << "," << number(o.outline[i].y());
        s << "\" pointer-events=\"all\"/>";
      }
      if (o.label_at)
        s << "<text x=\"" << number(o.label_at->x()) << "\" y=\"" << number(o.label_at->y())
          << "\" font-size=\"" << number(o.font_size)
          << "\" text-anchor=\"middle\" dominant-baseline=\"central\">" << markup_escape(o.id)
          << "</text>";
      s << "</g>\n";
    }
    for (const PaintedItem& e : painted[p].edges) {
      if (e.id.empty()) {  // an r_s tag
        if (e.label_at)
          s << "<text class=\"ratio\" x=\"" << number(e.label_at->x()) << "\" y=\""
            << number(e.label_at->y()) << "\" font-size=\"" << number(e.font_size)
            << "\" text-anchor=\"middle\" dominant-baseline=\"central\">" << markup_escape(e.title)
            << "</text>\n";
        continue;
      }
      s << "<g class=\"edge\" id=\"" << at << "edge-" << markup_escape(e.id) << "\"><title>"
        << markup_escape(e.title) << "</title>";
      if (e.outline.size() == 2)
        s << "<line x1=\"" << number(e.outline[0].x()) << "\" y1=\"" << number(e.outline[0].y())
          << "\" x2=\"" << number(e.outline[1].x()) << "\" y2=\"" << number(e.outline[1].y())
          << "\" stroke=\"#000\" stroke-width=\"6\" pointer-events=\"stroke\"/>";
      s << "</g>\n";
    }
    s << "</g>\n";
  }
  s << "</g>\n";
  return s.str();
}

}  // namespace

PictureFormat picture_format_for(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "png") return PictureFormat::kPng;
  if (ext == "svg") return PictureFormat::kSvg;
  if (ext == "pdf") return PictureFormat::kPdf;
  throw Error(SourceLocation{path, 0, 0, ""},
              "cannot tell the picture format: the name must end in .png, .svg or .pdf");
}

std::vector<std::uint8_t> render_scene_picture(const Scene& scene,
                                               const std::vector<SceneDrawingOptions>& panels,
                                               PictureFormat format) {
  if (panels.empty()) throw Error("scene drawing: no panel to draw");
  int width = 0, height = 0;
  std::vector<double> x0;
  for (const auto& p : panels) {
    picture_camera(scene, p);  // checks before a surface of the asked size exists
    x0.push_back(width);
    width += p.width;
    height = std::max(height, p.height);
  }
  if (width > 16384) throw Error("scene drawing: the panels are wider than 16384 px together");
  std::vector<std::uint8_t> out;
  using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
  Surface surface(nullptr, cairo_surface_destroy);
  switch (format) {
    case PictureFormat::kPng:
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
      break;
    case PictureFormat::kSvg:
      surface.reset(cairo_svg_surface_create_for_stream(append, &out, width, height));
      // Pixels, not points: a browser shows the picture at the size asked for.
      cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
      break;
    case PictureFormat::kPdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append, &out, width, height));
      // A fixed date: the same input gives the same bytes.
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE,
                                     "2018-01-01T00:00:00");
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "pileplan");
      break;
  }
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("scene drawing: cannot create the picture: ") +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  std::vector<PaintedScene> painted(panels.size());
  {
    const std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                                cairo_destroy);
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    for (std::size_t i = 0; i < panels.size(); ++i) {
      cairo_save(cr.get());
      cairo_translate(cr.get(), x0[i], 0);
      cairo_rectangle(cr.get(), 0, 0, panels[i].width, panels[i].height);
      cairo_clip(cr.get());
      paint_scene(cr.get(), scene, panels[i], &painted[i]);
      cairo_restore(cr.get());
      if (i > 0) {  // a thin rule between the panels
        cairo_move_to(cr.get(), x0[i] + 0.5, 0);
        cairo_line_to(cr.get(), x0[i] + 0.5, height);
        cairo_set_source_rgb(cr.get(), 0.7, 0.7, 0.7);
        cairo_set_line_width(cr.get(), 1);
        cairo_stroke(cr.get());
      }
    }
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw Error(std::string("scene drawing: ") + cairo_status_to_string(cairo_status(cr.get())));
  }
  if (format == PictureFormat::kPng) {
    cairo_surface_flush(surface.get());
    const cairo_status_t st = cairo_surface_write_to_png_stream(surface.get(), append, &out);
    if (st != CAIRO_STATUS_SUCCESS)
      throw Error(std::string("scene drawing: PNG encoding failed: ") + cairo_status_to_string(st));
    return out;
  }
  cairo_surface_finish(surface.get());
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("scene drawing: ") +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  if (format == PictureFormat::kSvg) {
    const std::string text(out.begin(), out.end());
    const auto end = text.rfind("</svg>");
    if (end == std::string::npos) throw Error("scene drawing: Cairo wrote no SVG document");
    const std::string layer = svg_layer(painted, x0);
    std::string doc = text.substr(0, end) + layer + text.substr(end);
    out.assign(doc.begin(), doc.end());
  }
  return out;
}

void write_scene_picture(const Scene& scene, const std::vector<SceneDrawingOptions>& panels,
                         const std::string& path) {
  write_scene_picture(scene, panels, path, picture_format_for(path));
}

void write_scene_picture(const Scene& scene, const std::vector<SceneDrawingOptions>& panels,
                         const std::string& path, PictureFormat format) {
  const std::vector<std::uint8_t> bytes = render_scene_picture(scene, panels, format);
  write_file_beside(path,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace pileplan::grounding
