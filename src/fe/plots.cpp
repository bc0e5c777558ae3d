// Pictures of a solved pair: pressure along the flank against Hertz (Fig. 14a) and von Mises
// over gear 1 (Fig. 14b).
#include "gearquad/fe_results.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gearquad {

namespace {

// One panel: the contact's FE pressure (points) against Hertz at its FE force (line), at y offset top.
std::string pressure_panel(const Contact_fe_result& c, bool primary, double top) {
  const double x0 = 70, y0 = top + 40, pw = 650, ph = 300;
  const double hb = c.hertz_applies ? c.hertz.half_width : 0.0;
  const double b = std::max({hb, 0.5 * c.width_fit, 0.5 * c.width_nodes, 1e-3});
  const double smin = c.centre_fit - 3 * b, smax = c.centre_fit + 3 * b;
  const double pmax = 1.15 * std::max({c.p_max, c.hertz_applies ? c.hertz.p_max : 0.0, 1.0});
  auto X = [&](double s) { return x0 + (s - smin) / (smax - smin) * pw; };
  auto Y = [&](double p) { return y0 + ph - p / pmax * ph; };
  std::string o;
  char buf[320];
  std::snprintf(buf, sizeof buf, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#000\"/>\n", x0, y0, pw, ph);
  o += buf;
  for (int i = 0; i <= 5; ++i) {
    const double p = pmax * i / 5, s = smin + (smax - smin) * i / 5;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"end\" font-family=\"sans-serif\">%.0f</text>\n", x0 - 5, Y(p) + 4, p);
    o += buf;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" font-size=\"11\" text-anchor=\"middle\" font-family=\"sans-serif\">%.3f</text>\n", X(s), y0 + ph + 16, s);
    o += buf;
  }
  std::snprintf(buf, sizeof buf, "<text x=\"380\" y=\"%g\" font-size=\"13\" text-anchor=\"middle\" font-family=\"sans-serif\">distance along the flank from the contact point (mm)</text>\n", y0 + ph + 34);
  o += buf;
  std::snprintf(buf, sizeof buf, "<text x=\"16\" y=\"%g\" font-size=\"13\" font-family=\"sans-serif\" transform=\"rotate(-90 16 %g)\" text-anchor=\"middle\">contact pressure (MPa)</text>\n", y0 + ph / 2, y0 + ph / 2);
  o += buf;
  if (c.hertz_applies) { // Hertz semi-ellipse at the FE force, centred at the fitted centre
    std::string path = "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" points=\"";
    for (int i = 0; i <= 200; ++i) {
      const double s = c.centre_fit - hb + 2 * hb * i / 200;
      const double u = (s - c.centre_fit) / hb;
      std::snprintf(buf, sizeof buf, "%.2f,%.2f ", X(s), Y(c.hertz.p_max * std::sqrt(std::max(0.0, 1 - u * u))));
      path += buf;
    }
    o += path + "\"/>\n";
  }
  for (const auto& p : c.pressure) {
    if (p.s < smin || p.s > smax) continue;
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.5\" fill=\"#1f77b4\"/>\n", X(p.s), Y(p.pressure));
    o += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"%g\" font-size=\"12\" font-family=\"sans-serif\">teeth %d/%d%s: %.0f N (%.0f %%); FE (points) %.0f MPa, %.3f mm; "
                "Hertz at FE force (line): %s</text>\n",
                x0, top + 28, c.tooth1, c.tooth2, primary ? " (primary)" : "", c.normal_force, 100 * c.share, c.p_max, c.width_fit,
                c.hertz_applies ? (std::to_string(static_cast<long>(std::lround(c.hertz.p_max))) + " MPa, " +
                                   std::to_string(2 * c.hertz.half_width).substr(0, 5) + " mm").c_str()
                                : "does not apply");
  o += buf;
  return o;
}

} // namespace

std::string pressure_svg(const Fe_results& r) {
  // One panel per contact, each against its own Hertz curve (at its FE force).
  const double panel = 400;
  const std::size_t n = std::max<std::size_t>(1, r.contacts.size());
  char head[200];
  std::snprintf(head, sizeof head, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"830\" height=\"%g\">\n",
                panel * n + 20);
  std::string o = head;
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < r.contacts.size(); ++i) o += pressure_panel(r.contacts[i], i == r.primary, panel * i);
  return o + "</svg>\n";
}

std::string von_mises_svg(const Fe_model& m, const Fe_results& r) {
  const Mesh& mesh = m.body[0].mesh;
  const Contact_point& cp = m.contact.contacts[primary_contact(m)];
  // The loaded tooth and its neighbourhood.
  std::vector<Vec2> pts;
  for (Vertex_index v : mesh.vertices()) {
    const Vec2 p{mesh.point(v).x(), mesh.point(v).y()};
    if (norm(p - cp.world) < 6.0) pts.push_back(p);
  }
  detail::Svg_canvas cv;
  cv.fit(pts, 900);
  double vmax = 0;
  for (double v : r.von_mises_nodes1) vmax = std::max(vmax, v);
  std::string o = cv.header();
  auto colour = [&](double v) {
    const double t = std::clamp(v / vmax, 0.0, 1.0);
    // blue -> green -> yellow -> red
    const double rr = std::clamp(2 * t - 0.5, 0.0, 1.0), gg = t < 0.75 ? std::clamp(2 * t, 0.0, 1.0) : 1 - (t - 0.75) * 4,
                 bb = std::clamp(1 - 2 * t, 0.0, 1.0);
    char b[16];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", int(255 * rr), int(255 * std::clamp(gg, 0.0, 1.0)), int(255 * bb));
    return std::string(b);
  };
  for (Face_index f : mesh.faces()) {
    double s = 0;
    std::string poly;
    bool near = false;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      s += 0.25 * r.von_mises_nodes1[v.idx()];
      const Vec2 p{mesh.point(v).x(), mesh.point(v).y()};
      near = near || norm(p - cp.world) < 6.5;
      poly += detail::Svg_canvas::num(cv.X(p.x)) + "," + detail::Svg_canvas::num(cv.Y(p.y)) + " ";
    }
    if (!near) continue;
    o += "<polygon fill=\"" + colour(s) + "\" stroke=\"#222\" stroke-width=\"0.2\" points=\"" + poly + "\"/>\n";
  }
  char buf[200];
  for (int i = 0; i <= 10; ++i)
    o += "<rect x=\"" + detail::Svg_canvas::num(10 + 20 * i) + "\" y=\"10\" width=\"20\" height=\"12\" fill=\"" + colour(vmax * i / 10) + "\"/>\n";
  std::snprintf(buf, sizeof buf, "<text x=\"10\" y=\"38\" font-family=\"sans-serif\" font-size=\"13\">von Mises 0 .. %.0f MPa (gear 1)</text>\n", vmax);
  o += buf;
  return o + "</svg>\n";
}

} // namespace gearquad
