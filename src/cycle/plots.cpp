// The cycle's pictures: figures against the roll angle, with the single-contact limits of the
// geometry marked (LPSTC and HPSTC of gear 1).
#include "gearquad/cycle.h"
#include "gearquad/error.h"
#include "detail/svg_canvas.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace gearquad {

namespace {

using detail::Svg_canvas;

struct Series {
  std::string name, colour;
  bool dashed = false;
  std::vector<Vec2> points;
};

const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};

// Round tick spacing for a range: 1, 2 or 5 times a power of ten, about five ticks.
double tick(double span) {
  const double raw = span / 5, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string chart(const Cycle_setup& s, const std::string& title, const std::string& ylabel, const std::vector<Series>& series,
                  bool from_zero) {
  const double W = 780, H = 440, x0 = 80, x1 = 760, y0 = 50, y1 = 370;
  double xa = std::min(s.roll_deg.front(), s.roll_deg.back()), xb = std::max(s.roll_deg.front(), s.roll_deg.back());
  if (!(xb > xa)) { xa -= 0.5; xb += 0.5; }
  double ya = from_zero ? 0.0 : 1e300, yb = from_zero ? 0.0 : -1e300;
  for (const Series& r : series)
    for (const Vec2& p : r.points)
      if (std::isfinite(p.y)) { ya = std::min(ya, p.y); yb = std::max(yb, p.y); }
  if (ya > yb) { ya = 0; yb = 1; }
  const double pad = 0.08 * std::max(yb - ya, 1e-9 + 1e-3 * std::abs(yb));
  yb += pad;
  if (!from_zero) ya -= pad;
  auto X = [&](double x) { return x0 + (x - xa) / (xb - xa) * (x1 - x0); };
  auto Y = [&](double y) { return y1 - (y - ya) / (yb - ya) * (y1 - y0); };
  auto n = Svg_canvas::num;
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + n(W) +
                  "\" height=\"" + n(H) + "\" viewBox=\"0 0 " + n(W) + " " + n(H) + "\" font-family=\"sans-serif\">\n" +
                  "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o += "<text x=\"" + n(0.5 * (x0 + x1)) + "\" y=\"24\" font-size=\"15\" text-anchor=\"middle\">" + title + "</text>\n";
  // Double-contact zones shaded: outside [begin, end] of each single-contact interval.
  for (double b : s.single_begin_deg)
    for (double e : s.single_end_deg)
      if (e > b && e - b < s.pitch1 * 180.0 / pi) {
        o += "<rect x=\"" + n(X(b)) + "\" y=\"" + n(y0) + "\" width=\"" + n(X(e) - X(b)) + "\" height=\"" + n(y1 - y0) +
             "\" fill=\"#f2f2f2\"/>\n";
        o += "<text x=\"" + n(0.5 * (X(b) + X(e))) + "\" y=\"" + n(y0 + 14) + "\" font-size=\"11\" text-anchor=\"middle\" fill=\"#666\">single contact</text>\n";
      }
  for (const auto* v : {&s.single_begin_deg, &s.single_end_deg})
    for (double m : *v) {
      o += "<line x1=\"" + n(X(m)) + "\" y1=\"" + n(y0) + "\" x2=\"" + n(X(m)) + "\" y2=\"" + n(y1) +
           "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n";
      o += "<text x=\"" + n(X(m)) + "\" y=\"" + n(y1 + 30) + "\" font-size=\"10\" text-anchor=\"middle\" fill=\"#555\">" +
           (v == &s.single_begin_deg ? "LPSTC" : "HPSTC") + "</text>\n";
    }
  o += "<rect x=\"" + n(x0) + "\" y=\"" + n(y0) + "\" width=\"" + n(x1 - x0) + "\" height=\"" + n(y1 - y0) + "\" fill=\"none\" stroke=\"#000\"/>\n";
  const double tx = tick(xb - xa), ty = tick(yb - ya);
  for (double x = std::ceil(xa / tx) * tx; x <= xb + 1e-9 * tx; x += tx)
    o += "<text x=\"" + n(X(x)) + "\" y=\"" + n(y1 + 16) + "\" font-size=\"11\" text-anchor=\"middle\">" + Svg_canvas::num(x) + "</text>\n";
  for (double y = std::ceil(ya / ty) * ty; y <= yb + 1e-9 * ty; y += ty) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::abs(y) < 1e-12 * ty ? 0.0 : y);
    o += "<line x1=\"" + n(x0) + "\" y1=\"" + n(Y(y)) + "\" x2=\"" + n(x1) + "\" y2=\"" + n(Y(y)) + "\" stroke=\"#ddd\"/>\n";
    o += "<text x=\"" + n(x0 - 6) + "\" y=\"" + n(Y(y) + 4) + "\" font-size=\"11\" text-anchor=\"end\">" + b + "</text>\n";
  }
  o += "<text x=\"" + n(0.5 * (x0 + x1)) + "\" y=\"" + n(H - 12) +
       "\" font-size=\"13\" text-anchor=\"middle\">roll angle of gear 1 from the pitch point (deg)</text>\n";
  o += "<text x=\"18\" y=\"" + n(0.5 * (y0 + y1)) + "\" font-size=\"13\" text-anchor=\"middle\" transform=\"rotate(-90 18 " +
       n(0.5 * (y0 + y1)) + ")\">" + ylabel + "</text>\n";
  double ly = y0 + 16;
  for (const Series& r : series) {
    const std::string style = "stroke=\"" + r.colour + "\" stroke-width=\"2\"" + (r.dashed ? " stroke-dasharray=\"7,4\"" : "");
    std::string pts;
    for (const Vec2& p : r.points)
      if (std::isfinite(p.y)) pts += n(X(p.x)) + "," + n(Y(p.y)) + " ";
    o += "<polyline fill=\"none\" " + style + " points=\"" + pts + "\"/>\n";
    if (!r.dashed)
      for (const Vec2& p : r.points)
        if (std::isfinite(p.y)) o += "<circle cx=\"" + n(X(p.x)) + "\" cy=\"" + n(Y(p.y)) + "\" r=\"3\" fill=\"" + r.colour + "\"/>\n";
    o += "<line x1=\"" + n(x1 - 210) + "\" y1=\"" + n(ly - 4) + "\" x2=\"" + n(x1 - 185) + "\" y2=\"" + n(ly - 4) + "\" " + style + "/>\n";
    o += "<text x=\"" + n(x1 - 180) + "\" y=\"" + n(ly) + "\" font-size=\"11\">" + r.name + "</text>\n";
    ly += 15;
  }
  return o + "</svg>\n";
}

// One series per physical tooth pair, over the positions where it is in contact.
template <class F>
std::vector<Series> per_pair(const Cycle_result& r, const std::string& suffix, bool dashed, F value) {
  std::map<std::pair<int, int>, Series> by;
  for (const Cycle_position& p : r.positions) {
    if (!p.ok) continue;
    for (const Cycle_pair& q : p.pairs) {
      Series& s = by[{q.tooth1, q.tooth2}];
      s.points.push_back({p.roll_deg, value(q)});
    }
  }
  std::vector<Series> out;
  std::size_t k = 0;
  for (auto& [key, s] : by) {
    s.name = "teeth " + std::to_string(key.first) + "/" + std::to_string(key.second) + suffix;
    s.colour = palette[k++ % 7];
    s.dashed = dashed;
    std::sort(s.points.begin(), s.points.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x; });
    out.push_back(std::move(s));
  }
  return out;
}

template <class F>
Series position_series(const Cycle_result& r, const std::string& name, const std::string& colour, bool dashed, F value) {
  Series s{name, colour, dashed, {}};
  for (const Cycle_position& p : r.positions)
    if (p.ok) s.points.push_back({p.roll_deg, value(p)});
  std::sort(s.points.begin(), s.points.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x; });
  return s;
}

void append(std::vector<Series>& a, std::vector<Series> b) { for (Series& s : b) a.push_back(std::move(s)); }

} // namespace

std::string cycle_svg(const Cycle_result& r, const std::string& what) {
  const Cycle_setup& s = r.setup;
  if (what == "te") {
    return chart(s, "Transmission error (gear 2 behind its rigid kinematic position)", "along the line of action (µm)",
                 {position_series(r, "loaded (FE)", palette[0], false, [](const Cycle_position& p) { return p.te_loaded_um; }),
                  position_series(r, "unloaded (geometry)", palette[1], true, [](const Cycle_position& p) { return p.te_unloaded_um; })},
                 true);
  }
  if (what == "load_share")
    return chart(s, "Load sharing: part of the torque each tooth pair carries", "F_i lever1_i / T",
                 per_pair(r, "", false, [](const Cycle_pair& q) { return q.torque_share; }), true);
  if (what == "contact_pressure") {
    std::vector<Series> v = per_pair(r, " FE", false, [](const Cycle_pair& q) { return q.p_max; });
    std::vector<Series> h = per_pair(r, " Hertz at FE force", true, [](const Cycle_pair& q) { return q.hertz_p_max; });
    for (std::size_t i = 0; i < h.size() && i < v.size(); ++i) h[i].colour = v[i].colour;
    append(v, std::move(h));
    return chart(s, "Maximum contact pressure per tooth pair", "p_max (MPa)", v, true);
  }
  if (what == "root_stress") {
    std::vector<Series> v = per_pair(r, " gear 1", false, [](const Cycle_pair& q) { return q.fillet_max_principal1; });
    std::vector<Series> g2 = per_pair(r, " gear 2", true, [](const Cycle_pair& q) { return q.fillet_max_principal2; });
    for (std::size_t i = 0; i < g2.size() && i < v.size(); ++i) g2[i].colour = v[i].colour;
    append(v, std::move(g2));
    return chart(s, "Maximum principal stress at the loaded fillets", "max principal stress (MPa)", v, true);
  }
  if (what == "mesh_stiffness") {
    std::vector<Series> v{position_series(r, "FE: normal load / (b delta)", palette[0], false,
                                          [](const Cycle_position& p) { return p.mesh_stiffness; })};
    auto flat = [&](const std::string& name, double k, const char* colour) {
      if (std::isfinite(k)) v.push_back({name, colour, true, {{s.roll_deg.front(), k}, {s.roll_deg.back(), k}}});
    };
    flat("ISO 6336-1 c'", r.iso.c_prime, palette[1]);
    flat("ISO 6336-1 c_gamma_alpha", r.iso.c_gamma_alpha, palette[2]);
    return chart(s, "Mesh stiffness", "N/(mm µm)", v, true);
  }
  throw Error("cycle_svg: unknown picture '" + what + "' (te, load_share, contact_pressure, root_stress, mesh_stiffness)");
}

} // namespace gearquad
