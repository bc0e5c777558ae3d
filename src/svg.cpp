// SVG pictures of sections and meshes.
#include "gearquad/writers.h"
#include "detail/format.h"
#include "detail/svg_canvas.h"

#include <cstdio>
#include <sstream>

namespace gearquad {
namespace detail {

void Svg_canvas::fit(const std::vector<Vec2>& pts, double width_px, double margin_frac) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& p : pts) {
    x0 = std::min(x0, p.x); x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
  }
  const double w = std::max(x1 - x0, 1e-9), h = std::max(y1 - y0, 1e-9);
  const double margin = margin_frac * std::max(w, h);
  minx = x0 - margin; maxy = y1 + margin;
  scale = width_px / (w + 2 * margin);
  width = width_px;
  height = (h + 2 * margin) * scale;
}

std::string Svg_canvas::num(double v) {
  char b[64];
  return std::string(b, fixed(b, v, 2)); // as %.2f
}

std::string Svg_canvas::header() const {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\"" << num(height)
    << "\" viewBox=\"0 0 " << num(width) << ' ' << num(height) << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  return o.str();
}

std::string Svg_canvas::polyline(const std::vector<Vec2>& pts, const std::string& style) const {
  std::string s = "<polyline fill=\"none\" " + style + " points=\"";
  for (const auto& p : pts) s += num(X(p.x)) + "," + num(Y(p.y)) + " ";
  return s + "\"/>\n";
}

std::string Svg_canvas::text(Vec2 p, const std::string& t, const std::string& style) const {
  return "<text x=\"" + num(X(p.x)) + "\" y=\"" + num(Y(p.y)) + "\" " + style + ">" + t + "</text>\n";
}

std::string Svg_canvas::dot(Vec2 p, double r, const std::string& fill) const {
  return "<circle cx=\"" + num(X(p.x)) + "\" cy=\"" + num(Y(p.y)) + "\" r=\"" + num(r) + "\" fill=\"" + fill + "\"/>\n";
}

} // namespace detail

std::string section_svg(const Section& s) {
  static const char* colours[boundary_curve_count] = {"#d62728", "#1f77b4", "#2ca02c", "#1f77b4",
                                                      "#d62728", "#7f7f7f", "#7f7f7f", "#9467bd"};
  std::vector<Vec2> all;
  for (int k : s.indices)
    for (int c = 0; c < boundary_curve_count; ++c)
      for (const auto& p : s.curve(k, static_cast<Boundary_curve>(c)).polyline(64)) all.push_back(p);
  detail::Svg_canvas cv;
  cv.fit(all, s.size() > 3 ? 1400 : 900);
  std::string out = cv.header();
  for (int k : s.indices) {
    for (int c = 0; c < boundary_curve_count; ++c) {
      const auto bc = static_cast<Boundary_curve>(c);
      out += cv.polyline(s.curve(k, bc).polyline(128),
                         std::string("stroke=\"") + colours[c] + "\" stroke-width=\"2\"");
    }
    if (s.size() <= 5)
      for (int i = 1; i <= 8; ++i) {
        const Vec2 p = s.point(k, i);
        out += cv.dot(p, 3.5, "black");
        out += cv.text(p, "P" + std::to_string(i), "font-family=\"sans-serif\" font-size=\"13\" dx=\"5\" dy=\"-4\"");
      }
  }
  // Legend.
  double y = 20;
  for (int c = 0; c < boundary_curve_count; ++c) {
    if (c == 3 || c == 4 || c == 6) continue; // same colour as their left counterparts
    out += "<rect x=\"10\" y=\"" + detail::Svg_canvas::num(y - 9) + "\" width=\"14\" height=\"4\" fill=\"" + colours[c] + "\"/>\n";
    std::string label = to_string(static_cast<Boundary_curve>(c));
    if (label.rfind("left_", 0) == 0) label = label.substr(5);
    out += "<text x=\"30\" y=\"" + detail::Svg_canvas::num(y - 3) + "\" font-family=\"sans-serif\" font-size=\"12\">" + label + "</text>\n";
    y += 16;
  }
  return out + "</svg>\n";
}

} // namespace gearquad
