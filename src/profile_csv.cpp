// Tooth profiles given as points ("unusual profiles").
#include "gearquad/geometry.h"
#include "gearquad/error.h"
#include "detail/exact.h"
#include "detail/profile_fit.h"

#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gearquad {
namespace {

// The default snap tolerance, relative to the tooth height (about 0.00045 m): covers points
// rounded to 4 decimals (mm) from module 0.2 mm up, far below any designed feature.
constexpr double default_snap_tolerance_per_height = 2e-4;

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

// A length for messages: 6 significant digits (0.0009, 5e-06), not std::to_string's 6 decimals.
std::string mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string where(const Profile_points& pp, int line) { return pp.source + ":" + std::to_string(line); }

std::string source_name(const Profile_points& pp) { return pp.source.empty() ? "profile points" : pp.source; }

// The CSV line of point k of curve slot s when the points were read from a file (the reader
// fills `line` beside `points`), else 0: points built in code have no lines. (Inside
// make_profile_tooth, after close points were dropped, a negative entry -(i + 1) keeps the
// index i of a point built in code: see given_index.)
int line_of(const Profile_points& pp, int s, int k) {
  const auto& c = pp.curves[s];
  return c.line.size() == c.points.size() && k >= 0 && k < static_cast<int>(c.line.size()) ? std::max(c.line[k], 0) : 0;
}

// The index of point k of curve slot s among the points as given.
int given_index(const Profile_points& pp, int s, int k) {
  const auto& c = pp.curves[s];
  if (c.line.size() == c.points.size() && k >= 0 && k < static_cast<int>(c.line.size()) && c.line[k] < 0) return -c.line[k] - 1;
  return k;
}

// Where point k of curve slot s is, for messages: "file.csv:12", or "source: left_profile
// point 3 (counting from 0)" for points built in code.
std::string where_point(const Profile_points& pp, int s, int k) {
  const int l = line_of(pp, s, k);
  if (l > 0) return where(pp, l);
  return source_name(pp) + ": " + slot_name(s) + " point " + std::to_string(given_index(pp, s, k)) + " (counting from 0)";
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
    }
  }
}

// The tolerance within which curve ends are snapped together and onto the rim sides and
// points closer than it to their neighbour are dropped: the user's, or the default relative
// to the tooth height (from the tip and fillet-end radii of the given points).
// Without a fit (with_fit = false) the tolerance for dropping close points: dense measured points
// are what the fit needs.
double snap_tolerance(const Profile_points& pp, const Profile_tooth_params& prm, bool with_fit = true) {
  if (prm.snap_tolerance >= 0) return prm.snap_tolerance;
  double r_tip = 0;
  for (int s : {1, 2, 3})
    for (const auto& p : pp.curves[s].points) r_tip = std::max(r_tip, norm(p));
  const double r_end = std::min(norm(pp.curves[0].points.back()), norm(pp.curves[4].points.back()));
  return default_snap_tolerance_per_height * std::max(0.0, r_tip - r_end) + (with_fit ? 4.0 * prm.fit_tolerance : 0.0);
}

// Drops repeated points and points within `tol` of the previous kept one (rounded or densely
// measured points), keeping both end points of every curve.
void drop_close_points(Profile_points& pp, double tol) {
  for (int s = 0; s < 5; ++s) {
    auto& c = pp.curves[s];
    const bool lines = c.line.size() == c.points.size();
    std::vector<Vec2> pts;
    std::vector<int> line;
    for (std::size_t k = 0; k < c.points.size(); ++k) {
      const bool last = k + 1 == c.points.size();
      if (!pts.empty() && norm(c.points[k] - pts.back()) <= tol) {
        if (!last) continue;
        if (pts.size() > 1) { pts.pop_back(); line.pop_back(); } // keep the end point instead
        else if (c.points[k] == pts.back()) continue;
      }
      pts.push_back(c.points[k]);
      line.push_back(lines ? c.line[k] : -static_cast<int>(k) - 1);
    }
    if (pts.size() < 2 || pts.front() == pts.back())
      throw Error(source_name(pp) + ": curve " + slot_name(s) + " has all its points within " + mm(tol) +
                  " mm of each other; give the curve's points, or a smaller profile_tolerance");
    c.points = std::move(pts);
    c.line = std::move(line);
  }
}

// Chains the curves (each starts where the previous one ends, within `tol`) and puts the fillet
// ends on the rim sides. Returns the fillet end radius.
double snap_curve_ends(Profile_points& pp, const Profile_tooth_params& prm, double tol) {
  auto& LF = pp.curves[0]; auto& LP = pp.curves[1]; auto& TL = pp.curves[2];
  auto& RP = pp.curves[3]; auto& RF = pp.curves[4];
  const std::string tol_note = " (tolerance " + mm(tol) + " mm: profile_tolerance in the job)";
  auto join = [&](Profile_points::Curve_points& a, bool a_end, int b_slot, const char* an, const char* bn) {
    Profile_points::Curve_points& b = pp.curves[b_slot];
    Vec2& pa = a_end ? a.points.back() : a.points.front();
    Vec2& pb = b.points.front();
    if (norm(pa - pb) > tol)
      throw Error(where_point(pp, b_slot, 0) + ": " + bn + " must start where " + an + (a_end ? " ends" : " starts") +
                  " (gap " + mm(norm(pa - pb)) + " mm" + tol_note + "); curves run top_land left to right, "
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
  if (off_line(p5, -side) > tol || p5.y <= 0)
    throw Error(where_point(pp, 0, static_cast<int>(LF.points.size()) - 1) + ": left_fillet must end on the left rim side (the radial line at -180/z = " +
                std::to_string(-180.0 / prm.teeth) + " deg from the tooth axis); it is " +
                mm(off_line(p5, -side)) + " mm off" + tol_note);
  if (off_line(p6, side) > tol || p6.y <= 0)
    throw Error(where_point(pp, 4, static_cast<int>(RF.points.size()) - 1) + ": right_fillet must end on the right rim side (the radial line at +180/z = " +
                std::to_string(180.0 / prm.teeth) + " deg from the tooth axis); it is " +
                mm(off_line(p6, side)) + " mm off" + tol_note);
  const double r5 = norm(p5), r6 = norm(p6);
  if (std::abs(r5 - r6) > tol)
    throw Error(where_point(pp, 4, static_cast<int>(RF.points.size()) - 1) + ": the fillets must end at the same radius so that teeth can share rim sides "
                "(left " + mm(r5) + " mm, right " + mm(r6) + " mm" + tol_note + ")");
  const double rf = 0.5 * (r5 + r6);
  p5 = from_polar_y(rf, -side);
  p6 = from_polar_y(rf, side);
  return rf;
}

// Measured points: every curve replaced by its smoothing fit (ends kept). Returns the largest
// RMS and maximum distances of the fit from the points, for the tooth's description.
std::pair<double, double> fit_curves(Profile_points& pp, double rms) {
  double worst_rms = 0, worst_max = 0;
  for (auto& c : pp.curves) {
    const detail::Profile_fit f = detail::fit_profile_points(c.points, rms);
    c.points = f.points;
    worst_rms = std::max(worst_rms, f.rms);
    worst_max = std::max(worst_max, f.max);
  }
  return {worst_rms, worst_max};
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
  if (!std::isfinite(prm.snap_tolerance))
    throw Error("profile_tolerance must be a finite length in mm (or leave it out for the default)");
  if (!std::isfinite(prm.fit_tolerance) || prm.fit_tolerance < 0)
    throw Error("profile_fit = " + std::to_string(prm.fit_tolerance) + " mm: give the points' noise (RMS, mm) >= 0; 0 interpolates them");
  check_points(pp_in);
  Profile_points pp = pp_in;
  const double tol = snap_tolerance(pp, prm);
  drop_close_points(pp, snap_tolerance(pp, prm, false));
  const double rf = snap_curve_ends(pp, prm, tol);
  const auto fit = prm.fit_tolerance > 0 ? fit_curves(pp, prm.fit_tolerance) : std::pair<double, double>{0, 0};
  auto& LF = pp.curves[0]; auto& LP = pp.curves[1]; auto& TL = pp.curves[2];
  auto& RP = pp.curves[3]; auto& RF = pp.curves[4];
  const double side = pi / prm.teeth;
  const Vec2 p5 = LF.points.back(), p6 = RF.points.back();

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
    const auto hit = detail::first_self_crossing(loop);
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
        return o.slot < 0 ? std::string("the rim") : std::string(slot_name(o.slot)) + " point " + std::to_string(given_index(pp, o.slot, o.k));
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
  if (prm.fit_tolerance > 0) {
    char b[160];
    std::snprintf(b, sizeof b, ", fitted to the points (RMS %.3g mm, max %.3g mm)", fit.first, fit.second);
    t.description += b;
  }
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
