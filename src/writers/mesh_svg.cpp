// The mesh as SVG, coloured by patch, level or quality, with an optional window (mesh_writers.h).
#include "detail/mesh_write_common.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

namespace gearquad {
using namespace detail;

namespace {

bool in_window(const Mesh& m, Face_index f, const std::array<double, 4>& w) {
  Bbox b;
  for (auto v : quad(m, f)) b.add(m.point(v));
  return b.x1 >= w[0] && b.x0 <= w[2] && b.y1 >= w[1] && b.y0 <= w[3];
}

std::array<double, 4> checked_window(const std::array<double, 4>& w) {
  if (!(w[2] > w[0]) || !(w[3] > w[1]))
    throw Error("SVG window " + detail::g17(w[0]) + "," + detail::g17(w[1]) + "," + detail::g17(w[2]) + "," +
                detail::g17(w[3]) + ": give x0,y0,x1,y1 with x1 > x0 and y1 > y0 (mm)");
  return w;
}

} // namespace

std::size_t svg_element_count(const Mesh& m, const Svg_options& opt) {
  if (!opt.window) return m.number_of_faces();
  const auto w = checked_window(*opt.window);
  std::size_t n = 0;
  for (Face_index f : m.faces()) n += in_window(m, f, w);
  return n;
}

void write_svg(Sink& s, const Mesh& m, const Svg_options& opt) {
  const Mapped mapped(m);
  const Gear_maps& M = mapped.maps;
  detail::Svg_canvas cv;
  if (opt.window) {
    const auto w = checked_window(*opt.window);
    cv.fit({{w[0], w[1]}, {w[2], w[3]}}, opt.width_px, 0.0);
  } else {
    std::vector<Vec2> pts;
    pts.reserve(m.number_of_vertices());
    for (Vertex_index v : m.vertices()) pts.push_back({m.point(v).x(), m.point(v).y()});
    cv.fit(pts, opt.width_px);
  }
  auto drawn = [&](Face_index f) { return !opt.window || in_window(m, f, *opt.window); };
  Text o{s};
  o << cv.header();
  static const char* patch_fill[8] = {"#8dd3c7", "#ffffb3", "#bebada", "#fb8072",
                                      "#80b1d3", "#fdb462", "#b3de69", "#fccde5"};
  static const char* level_fill[6] = {"#f7fbff", "#c6dbef", "#6baed6", "#2171b5", "#08306b", "#041836"};
  double qmax = 0;
  if (opt.colouring == Svg_colouring::quality)
    for (Face_index f : m.faces()) qmax = std::max(qmax, M.quality[f]);
  // Outline width from the number of elements drawn, at most a third of each element's size.
  const std::size_t ndrawn = opt.window ? svg_element_count(m, opt) : m.number_of_faces();
  const double stroke = std::max(0.2, std::min(1.0, 400.0 / std::sqrt(static_cast<double>(ndrawn) + 1)));
  auto px = [&](double v) { char* p = s.reserve(40); s.advance(detail::fixed(p, v, 2)); };
  for (Face_index f : m.faces()) {
    if (!drawn(f)) continue;
    char grey[8];
    const char* fill = "";
    switch (opt.colouring) {
    case Svg_colouring::patch: fill = patch_fill[std::clamp(M.patch[f], 0, 7)]; break;
    case Svg_colouring::level: fill = level_fill[std::clamp(M.level[f], 0, 5)]; break;
    case Svg_colouring::quality: {
      const int g = static_cast<int>(255 * (1.0 - (qmax > 0 ? M.quality[f] / qmax : 0.0)));
      std::snprintf(grey, sizeof grey, "#%02x%02x%02x", g, g, g);
      fill = grey;
    }
    }
    const auto q = quad(m, f);
    // The outline is at most a third of the element's size in pixels.
    double area = 0;
    for (int k = 0; k < 4; ++k) {
      const auto &a = m.point(q[k]), &b = m.point(q[(k + 1) % 4]);
      area += a.x() * b.y() - a.y() * b.x();
    }
    const double size_px = std::sqrt(std::abs(area) / 2) * cv.scale;
    o << "<polygon fill=\"" << fill << "\" stroke=\"#333\" stroke-width=\"";
    px(std::min(stroke, size_px / 3));
    o << "\" points=\"";
    for (auto v : q) {
      const auto& p = m.point(v);
      px(cv.X(p.x()));
      o << ',';
      px(cv.Y(p.y()));
      o << ' ';
    }
    o << "\"/>\n";
  }
  if (opt.draw_nodes)
    for (Vertex_index v : m.vertices()) {
      const auto& p = m.point(v);
      if (opt.window && !(p.x() >= (*opt.window)[0] && p.x() <= (*opt.window)[2] && p.y() >= (*opt.window)[1] &&
                          p.y() <= (*opt.window)[3]))
        continue;
      o << cv.dot({p.x(), p.y()}, 1.6, "#000");
    }
  if (opt.colouring == Svg_colouring::quality) {
    // Grey scale legend (Fig. 13): darker is more distorted, from 0 to the largest f_O.
    for (int i = 0; i <= 10; ++i) {
      const int g = static_cast<int>(255 * (1.0 - i / 10.0));
      char b[16];
      std::snprintf(b, sizeof b, "#%02x%02x%02x", g, g, g);
      o << "<rect x=\"" << detail::Svg_canvas::num(10 + 18 * i) << "\" y=\"10\" width=\"18\" height=\"12\" fill=\"" << b
        << "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
    }
    char t[96];
    std::snprintf(t, sizeof t, "Oddy f_O: 0 .. %.3g", qmax);
    o << "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">" << t << "</text>\n";
  } else if (opt.colouring == Svg_colouring::level) {
    for (int i = 0; i < 6; ++i) {
      o << "<rect x=\"" << detail::Svg_canvas::num(10 + 40 * i) << "\" y=\"10\" width=\"18\" height=\"12\" fill=\""
        << level_fill[i] << "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
      o << "<text x=\"" << detail::Svg_canvas::num(31 + 40 * i) << "\" y=\"21\" font-family=\"sans-serif\" font-size=\"12\">"
        << std::to_string(i) << "</text>\n";
    }
    o << "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">refinement level</text>\n";
  }
  if (opt.colouring == Svg_colouring::patch) {
    // Patch letters at each patch's centroid.
    std::map<std::pair<int, int>, std::pair<Vec2, int>> acc;
    for (Face_index f : m.faces()) {
      if (!drawn(f)) continue;
      Vec2 c;
      for (auto v : quad(m, f)) c += Vec2{m.point(v).x(), m.point(v).y()} * 0.25;
      auto& a = acc[{M.tooth[f], M.patch[f]}];
      a.first += c; a.second++;
    }
    for (auto& kv : acc)
      o << cv.text(kv.second.first / kv.second.second, std::string(1, "ABCDEFGH"[std::clamp(kv.first.second, 0, 7)]),
                   "font-family=\"sans-serif\" font-size=\"16\" text-anchor=\"middle\" fill=\"#000\"");
  }
  o << "</svg>\n";
}

std::string mesh_svg(const Mesh& m, const Svg_options& opt) {
  return written_to_string([&](Sink& s) { write_svg(s, m, opt); });
}


} // namespace gearquad
