// Tooth profiles given as points ("unusual profiles").
#include "gearquad/geometry.h"
#include "gearquad/error.h"
#include "detail/exact.h"

#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gearquad {
namespace {

// Shared end points of two curves given in the file may differ by formatting noise only.
constexpr double join_tolerance = 1e-6; // mm

int slot_of(const std::string& name) {
  if (name == "left_fillet") return 0;
  if (name == "left_profile") return 1;
  if (name == "top_land") return 2;
  if (name == "right_profile") return 3;
  if (name == "right_fillet") return 4;
  return -1;
}
const char* slot_name(int s) {
  static const char* n[] = {"left_fillet", "left_profile", "top_land", "right_profile", "right_fillet"};
  return n[s];
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& s, double& v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

std::string where(const Profile_points& pp, int line) { return pp.source + ":" + std::to_string(line); }

std::string source_name(const Profile_points& pp) { return pp.source.empty() ? "profile points" : pp.source; }

// The CSV line of point k of curve slot s when the points were read from a file (the reader
// fills `line` beside `points`), else 0: points built in code have no lines.
int line_of(const Profile_points& pp, int s, int k) {
  const auto& c = pp.curves[s];
  return c.line.size() == c.points.size() && k >= 0 && k < static_cast<int>(c.line.size()) ? c.line[k] : 0;
}

// Where point k of curve slot s is, for messages: "file.csv:12", or "source: left_profile
// point 3 (counting from 0)" for points built in code.
std::string where_point(const Profile_points& pp, int s, int k) {
  const int l = line_of(pp, s, k);
  if (l > 0) return where(pp, l);
  return source_name(pp) + ": " + slot_name(s) + " point " + std::to_string(k) + " (counting from 0)";
}

// The first pair (i, j), i < j, of crossing edges of the closed loop (edge i runs from loop[i]
// to loop[i + 1]; (i, i) for a zero-length edge), in the order of a scan over i then j, or
// {-1, -1} when the loop is simple. Adjacent edges count only when they fold back onto each
// other (collinear, the other ends on the same side of the shared vertex).
// Not detail::first_self_crossing: it tests the adjacent pair (0, n - 1) at the wrong shared
// vertex (it reports a fold whenever edge 0 crosses nothing else) and scans all pairs, which
// takes hours on a profile of 10^5 points; here the candidates come from a sweep over x.
std::pair<int, int> crossing_edges(const std::vector<Vec2>& loop) {
  using detail::Point_2;
  using detail::Segment_2;
  const std::size_t n = loop.size();
  std::vector<Point_2> p;
  p.reserve(n);
  for (const auto& v : loop) p.push_back(detail::to_cgal(v));
  if (CGAL::is_simple_2(p.begin(), p.end(), detail::K())) return {-1, -1};
  auto folds = [&](const Point_2& a, const Point_2& c, const Point_2& b) { // edges a-c and c-b
    return CGAL::collinear(a, c, b) && CGAL::angle(a, c, b) == CGAL::ACUTE;
  };
  auto cross = [&](std::size_t i, std::size_t j) { // i < j
    if (j == i + 1) return folds(p[i], p[j], p[(j + 1) % n]);
    if (i == 0 && j == n - 1) return folds(p[1], p[0], p[n - 1]);
    return CGAL::do_intersect(Segment_2(p[i], p[(i + 1) % n]), Segment_2(p[j], p[(j + 1) % n]));
  };
  // Best (first in scan order) pair so far; a zero-length edge i comes before any (i, j).
  std::pair<std::size_t, std::size_t> best{n, n};
  auto offer = [&](std::size_t i, std::size_t j) {
    if (i < best.first || (i == best.first && j < best.second)) best = {i, j};
  };
  for (std::size_t i = 0; i < n; ++i)
    if (p[i] == p[(i + 1) % n]) offer(i, i);
  // Sweep the edges' x-extents (the comparisons are exact: interval overlap of the coordinates).
  struct Box { double x0, x1, y0, y1; std::size_t e; };
  std::vector<Box> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = loop[i], &b = loop[(i + 1) % n];
    boxes[i] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y), i};
  }
  std::vector<Box> sorted = boxes;
  std::sort(sorted.begin(), sorted.end(), [](const Box& a, const Box& b) { return a.x0 < b.x0; });
  std::vector<Box> active;
  for (const Box& b : sorted) {
    std::size_t keep = 0;
    for (const Box& a : active) {
      if (a.x1 < b.x0) continue; // ends before b starts: never meets a later edge either
      active[keep++] = a;
      if (a.y1 < b.y0 || b.y1 < a.y0) continue;
      const std::size_t i = std::min(a.e, b.e), j = std::max(a.e, b.e);
      if (cross(i, j)) offer(i, j);
    }
    active.resize(keep);
    active.push_back(b);
  }
  if (best.first == n) return {0, 0}; // not simple, but no pair found: report the start
  return {static_cast<int>(best.first), static_cast<int>(best.second)};
}

// Points built in code are not checked by the reader: the same checks here, by point index.
void check_points(const Profile_points& pp) {
  for (int s = 0; s < 5; ++s) {
    const auto& c = pp.curves[s];
    if (c.points.size() < 2)
      throw Error(source_name(pp) + ": curve " + slot_name(s) + " needs at least two points, has " +
                  std::to_string(c.points.size()));
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      const Vec2& p = c.points[k];
      if (!std::isfinite(p.x) || !std::isfinite(p.y))
        throw Error(where_point(pp, s, static_cast<int>(k)) + ": x and y must be finite numbers (mm)");
      if (k > 0 && p == c.points[k - 1])
        throw Error(where_point(pp, s, static_cast<int>(k)) + ": repeats the previous point of " + slot_name(s));
    }
  }
}

} // namespace

Profile_points read_profile_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error("profile file '" + path + "' is a directory; give the CSV file (profile_csv in the job file)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error("cannot open profile file '" + path + "': check the path (profile_csv in the job file)");
  // At most max_profile_bytes are read (a device or FIFO could stream without end).
  constexpr std::size_t max_profile_bytes = std::size_t(64) << 20;
  std::string text;
  {
    std::vector<char> buf(1 << 16);
    while (file.read(buf.data(), static_cast<std::streamsize>(buf.size())) || file.gcount() > 0) {
      text.append(buf.data(), static_cast<std::size_t>(file.gcount()));
      if (text.size() > max_profile_bytes)
        throw Error("profile file '" + path + "' is larger than 64 MiB (about 2 million points); give fewer points");
    }
  }
  std::istringstream in(text);
  Profile_points pp;
  pp.source = path;
  std::string line;
  int no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(t);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(trim(cell));
    if (!header) {
      if (f.size() != 3 || f[0] != "curve" || f[1] != "x" || f[2] != "y")
        throw Error(where(pp, no) + ": expected the header 'curve,x,y'");
      header = true;
      continue;
    }
    if (f.size() != 3) throw Error(where(pp, no) + ": expected 3 fields 'curve,x,y', got " + std::to_string(f.size()));
    const int s = slot_of(f[0]);
    if (s < 0)
      throw Error(where(pp, no) + ": unknown curve '" + f[0] +
                  "'; use left_fillet, left_profile, top_land, right_profile or right_fillet");
    double x, y;
    if (!parse_double(f[1], x) || !parse_double(f[2], y))
      throw Error(where(pp, no) + ": x and y must be numbers (mm), got '" + f[1] + "', '" + f[2] + "'");
    auto& c = pp.curves[s];
    if (!c.points.empty() && c.points.back() == Vec2{x, y})
      throw Error(where(pp, no) + ": repeats the previous point of " + f[0]);
    c.points.push_back({x, y});
    c.line.push_back(no);
  }
  if (!header) throw Error(pp.source + ": empty profile file; expected the header 'curve,x,y' and points");
  for (int s = 0; s < 5; ++s)
    if (pp.curves[s].points.size() < 2)
      throw Error(pp.source + ": curve " + slot_name(s) + " needs at least two points, has " +
                  std::to_string(pp.curves[s].points.size()));
  return pp;
}

Tooth make_profile_tooth(const Profile_points& pp_in, const Profile_tooth_params& prm) {
  if (prm.teeth < 3) throw Error("teeth = " + std::to_string(prm.teeth) + ": a profile tooth needs the tooth number z >= 3 for its rim sides");
  if (!std::isfinite(prm.rim_inner_radius) || prm.rim_inner_radius < 0)
    throw Error("rim_inner_radius = " + std::to_string(prm.rim_inner_radius) +
                " mm: give a finite radius > 0, or 0 for the root radius minus the tooth height");
  check_points(pp_in);
  Profile_points pp = pp_in;
  auto& LF = pp.curves[0]; auto& LP = pp.curves[1]; auto& TL = pp.curves[2];
  auto& RP = pp.curves[3]; auto& RF = pp.curves[4];
  auto join = [&](Profile_points::Curve_points& a, bool a_end, int b_slot, const char* an, const char* bn) {
    Profile_points::Curve_points& b = pp.curves[b_slot];
    Vec2& pa = a_end ? a.points.back() : a.points.front();
    Vec2& pb = b.points.front();
    if (norm(pa - pb) > join_tolerance)
      throw Error(where_point(pp, b_slot, 0) + ": " + bn + " must start where " + an + (a_end ? " ends" : " starts") +
                  " (gap " + std::to_string(norm(pa - pb)) + " mm); curves run top_land left to right, "
                  "profiles from the tip down, fillets from the profile to the rim side");
    pb = pa;
  };
  join(TL, false, 1, "top_land", "left_profile");
  join(TL, true, 3, "top_land", "right_profile");
  join(LP, true, 0, "left_profile", "left_fillet");
  join(RP, true, 4, "right_profile", "right_fillet");

  // Fillets end on the rim sides: radial lines at -/+ pi / z.
  const double side = pi / prm.teeth;
  Vec2& p5 = LF.points.back();
  Vec2& p6 = RF.points.back();
  auto off_line = [](const Vec2& p, double beta) { return std::abs(p.x * std::cos(beta) - p.y * std::sin(beta)); };
  if (off_line(p5, -side) > join_tolerance || p5.y <= 0)
    throw Error(where_point(pp, 0, static_cast<int>(LF.points.size()) - 1) + ": left_fillet must end on the left rim side (the radial line at -180/z = " +
                std::to_string(-180.0 / prm.teeth) + " deg from the tooth axis); it is " +
                std::to_string(off_line(p5, -side)) + " mm off");
  if (off_line(p6, side) > join_tolerance || p6.y <= 0)
    throw Error(where_point(pp, 4, static_cast<int>(RF.points.size()) - 1) + ": right_fillet must end on the right rim side (the radial line at +180/z = " +
                std::to_string(180.0 / prm.teeth) + " deg from the tooth axis); it is " +
                std::to_string(off_line(p6, side)) + " mm off");
  const double r5 = norm(p5), r6 = norm(p6);
  if (std::abs(r5 - r6) > join_tolerance)
    throw Error(where_point(pp, 4, static_cast<int>(RF.points.size()) - 1) + ": the fillets must end at the same radius so that teeth can share rim sides "
                "(left " + std::to_string(r5) + " mm, right " + std::to_string(r6) + " mm)");
  const double rf = 0.5 * (r5 + r6);
  p5 = from_polar_y(rf, -side);
  p6 = from_polar_y(rf, side);

  // Exact simplicity test on the given points (the closed loop with the rim), so that a
  // crossing is reported at the CSV line that causes it.
  double r_tip = 0;
  for (const auto& p : TL.points) r_tip = std::max(r_tip, norm(p));
  for (const auto& p : LP.points) r_tip = std::max(r_tip, norm(p));
  for (const auto& p : RP.points) r_tip = std::max(r_tip, norm(p));
  const double height = r_tip - rf;
  const double r_rim = prm.rim_inner_radius > 0 ? prm.rim_inner_radius : rf - height;
  if (!(r_rim > 0.0) || !(r_rim < rf))
    throw Error("rim_inner_radius = " + std::to_string(r_rim) + " mm must lie between 0 and the fillet end radius " +
                std::to_string(rf) + " mm");
  {
    std::vector<Vec2> loop;
    struct Origin { int slot, k; }; // the given point behind each loop point; slot -1 for the rim
    std::vector<Origin> origin;
    auto add = [&](int slot, bool rev, bool skip_first, int first = 0, int past = -1) {
      const auto& c = pp.curves[slot];
      const int n = past < 0 ? static_cast<int>(c.points.size()) : past;
      for (int i = (skip_first ? 1 : 0) + first; i < n; ++i) {
        const int k = rev ? n - 1 - i + first : i;
        loop.push_back(c.points[k]);
        origin.push_back({slot, k});
      }
    };
    add(2, true, false);   // top_land, P2 .. P1
    add(1, false, true);   // left_profile, .. P3
    add(0, false, true);   // left_fillet, .. P5
    loop.push_back(from_polar_y(r_rim, -side)); origin.push_back({-1, 0});
    loop.push_back(from_polar_y(r_rim, side)); origin.push_back({-1, 0});
    add(4, true, false);   // right_fillet, P6 .. P4
    add(3, true, false, 1, static_cast<int>(RP.points.size()) - 1); // right_profile without its ends
    const auto hit = crossing_edges(loop);
    if (hit.first >= 0) {
      // From a CSV: the latest line of the two crossing segments' points (the line that causes
      // it). Points built in code: both segments, by curve and point index.
      const std::size_t ends[] = {static_cast<std::size_t>(hit.first), (hit.first + 1) % loop.size(),
                                  static_cast<std::size_t>(hit.second), (hit.second + 1) % loop.size()};
      int l = 0;
      bool all_lines = true, any_given = false;
      for (std::size_t e : ends) {
        const Origin o = origin[e];
        if (o.slot < 0) continue;
        any_given = true;
        const int line = line_of(pp, o.slot, o.k);
        all_lines = all_lines && line > 0;
        l = std::max(l, line);
      }
      if (!any_given) throw Error(source_name(pp) + ": the profile crosses the rim; lower rim_inner_radius");
      if (all_lines)
        throw Error(where(pp, l) + ": the profile crosses itself here (or folds back); points must trace a simple outline");
      auto name = [&](std::size_t e) {
        const Origin o = origin[e];
        return o.slot < 0 ? std::string("the rim") : std::string(slot_name(o.slot)) + " point " + std::to_string(o.k);
      };
      throw Error(source_name(pp) + ": the profile crosses itself (or folds back) between " + name(ends[0]) + " .. " +
                  name(ends[1]) + " and " + name(ends[2]) + " .. " + name(ends[3]) +
                  " (points counted from 0); points must trace a simple outline");
    }
    // Counter-clockwise is required: curves given in the wrong order give a clockwise loop.
    std::vector<detail::Point_2> cg;
    for (const auto& p : loop) cg.push_back(detail::to_cgal(p));
    if (CGAL::orientation_2(cg.begin(), cg.end(), detail::K()) != CGAL::COUNTERCLOCKWISE)
      throw Error(source_name(pp) + ": the outline runs clockwise: give top_land from left to right and the left flank at x < 0");
  }

  Tooth t;
  t.from_points = true;
  t.description = "profile " + source_name(pp) + ", z = " + std::to_string(prm.teeth);
  t.teeth = prm.teeth;
  t.root_radius = rf;
  t.tip_radius = r_tip;
  t.rim_radius = r_rim;
  t.curves[int(Boundary_curve::left_fillet)] = Curve::spline(LF.points);
  t.curves[int(Boundary_curve::left_profile)] = Curve::spline(LP.points);
  t.curves[int(Boundary_curve::top_land)] = Curve::spline(TL.points);
  t.curves[int(Boundary_curve::right_profile)] = Curve::spline(RP.points);
  t.curves[int(Boundary_curve::right_fillet)] = Curve::spline(RF.points);
  t.P[1] = TL.points.front(); t.P[2] = TL.points.back();
  t.P[3] = LF.points.front(); t.P[4] = RF.points.front();
  t.P[5] = p5; t.P[6] = p6;
  t.P[7] = from_polar_y(r_rim, -side); t.P[8] = from_polar_y(r_rim, side);
  t.curves[int(Boundary_curve::left_rim_side)] = Curve::line(t.P[5], t.P[7]);
  t.curves[int(Boundary_curve::right_rim_side)] = Curve::line(t.P[6], t.P[8]);
  t.curves[int(Boundary_curve::bottom_rim)] = Curve::arc_y({0, 0}, r_rim, -side, side);
  t.form_radius = {norm(t.P[3]), norm(t.P[4])};
  t.pitch_radius = 0.5 * (rf + r_tip);
  const std::string bad = check_tooth_simple(t, 128);
  if (!bad.empty())
    throw Error(source_name(pp) + ": the spline through the points intersects itself (" + bad + "); add points where the outline turns sharply");
  return t;
}

} // namespace gearquad
