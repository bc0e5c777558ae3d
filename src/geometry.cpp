#include "gearquad/geometry.h"
#include "gearquad/error.h"
#include "detail/exact.h"

#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gearquad {
namespace detail {

std::pair<int, int> first_crossing(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    const Segment_2 sa(to_cgal(a[i]), to_cgal(a[i + 1]));
    for (std::size_t j = 0; j + 1 < b.size(); ++j) {
      if (CGAL::do_intersect(sa, Segment_2(to_cgal(b[j]), to_cgal(b[j + 1]))))
        return {static_cast<int>(i), static_cast<int>(j)};
    }
  }
  return {-1, -1};
}

// The first pair (i, j), i < j, of crossing edges of the closed loop (edge i runs from loop[i]
// to loop[i + 1]; (i, i) for a zero-length edge), in the order of a scan over i then j, or
// {-1, -1} when the loop is simple. Adjacent edges count only when they fold back onto each
// other (collinear, the other ends on the same side of the shared vertex).
// The candidates come from a sweep over x, not a scan of all pairs: a profile of 10^5 points
// would take hours.
std::pair<int, int> first_self_crossing(const std::vector<Vec2>& loop) {
  const std::size_t n = loop.size();
  std::vector<Point_2> p;
  p.reserve(n);
  for (const auto& v : loop) p.push_back(to_cgal(v));
  if (CGAL::is_simple_2(p.begin(), p.end(), K())) return {-1, -1};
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

} // namespace detail

namespace {


const char* const curve_names[boundary_curve_count] = {
    "left_fillet", "left_profile", "top_land", "right_profile", "right_fillet",
    "left_rim_side", "right_rim_side", "bottom_rim"};

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Flank_geometry {
  Curve profile;    // tip -> P3/P4 (right-flank frame)
  Curve fillet;     // P3/P4 -> rim side top (trochoid then root arc)
  double rb = 0, form_radius = 0, tip_beta = 0;
  bool undercut = false;
  Generating_circle gen;
};

// Fillet point of the right flank for rack normal angle theta in [alpha, pi/2]: the
// rack's tip circle (centre (cx, cy), radius rho) touches the gear where the contact normal
// passes through the pitch point; the rack has moved by -r*phi, the gear turned by phi.
void fillet_eval(const Generating_circle& g, double theta, Vec2& p, Vec2& dp) {
  const double r = g.pitch_radius, st = std::sin(theta), ct = std::cos(theta);
  const double phi = (g.cx + (r - g.cy) * ct / st) / r;
  const double dphi = -(r - g.cy) / (r * st * st);
  const Vec2 pf{g.cx - r * phi - g.radius * ct, g.cy - g.radius * st};
  const Vec2 dpf{-r * dphi + g.radius * st, -g.radius * ct};
  const double c = std::cos(phi), s = std::sin(phi);
  // Gear frame: rotate by -phi.
  p = {pf.x * c + pf.y * s, -pf.x * s + pf.y * c};
  const Vec2 drot{-pf.x * s + pf.y * c, -pf.x * c - pf.y * s};
  dp = Vec2{dpf.x * c + dpf.y * s, -dpf.x * s + dpf.y * c} + drot * dphi;
}

// Polar angle (from +y towards +x) of the right involute at radius r.
double involute_beta(double beta0, double rb, double r) {
  const double eps = std::sqrt(std::max(0.0, r * r - rb * rb)) / rb;
  return beta0 - (eps - std::atan(eps));
}

// Centre of the rack's tip fillet circle, from the tooth axis along the rolling line: the rack
// flank crosses the reference line at pi m / 4 - thinning / 2, the centre lies (hf - rho) below
// it and rho from the flank line.
double generating_centre_x(const Rack_gear_params& P, double alpha, double rho) {
  const double m = P.module, hf = P.dedendum_coef * m;
  return pi * m / 4.0 - P.thinning / 2.0 + (hf - rho) * std::tan(alpha) + rho / std::cos(alpha);
}

// The fillet's pieces, then the root-circle arc to the rim side where the trochoid ends before it.
Curve with_root_arc(std::vector<Curve> pieces, const Generating_circle& g, double rf, double rp, double side_beta) {
  const double root_beta = g.cx / rp;
  if (side_beta - root_beta > 1e-14 * side_beta) pieces.push_back(Curve::arc_y({0, 0}, rf, root_beta, side_beta));
  return Curve::join(pieces);
}

// Rack normal angle in (alpha, pi/2) where the trochoid crosses the base circle, or alpha when
// its start (the image of the flank's lowest straight point) is not outside the base circle.
double base_circle_crossing(const Generating_circle& g, double rb) {
  auto radius = [&](double t) { Vec2 p, dp; fillet_eval(g, t, p, dp); return norm(p); };
  double lo = g.alpha, hi = pi / 2;
  if (!(radius(lo) > rb && radius(hi) < rb)) return g.alpha;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (radius(mid) > rb ? lo : hi) = mid;
  }
  return hi; // the first angle at or inside the base circle
}

Flank_geometry make_flank(const Rack_gear_params& P, Flank side, double side_beta) {
  const char* name = side == left_flank ? "left" : "right";
  const Flank_params& F = P.flank[side];
  const double m = P.module, z = P.teeth;
  const double alpha = F.pressure_angle_deg * pi / 180.0;
  const double rp = m * z / 2.0;
  const double rho = F.fillet_radius_coef * m;
  const double hf = P.dedendum_coef * m;
  const double xm = P.profile_shift * m;
  const double ra = rp + (P.addendum_coef + P.profile_shift) * m;
  const double rf = rp + xm - hf;

  Flank_geometry out;
  out.rb = rp * std::cos(alpha);
  // Half thickness on the rolling line, i.e. the rack flank's crossing of the rolling line.
  const double x_pitch = pi * m / 4.0 + xm * std::tan(alpha) - P.thinning / 2.0;
  const double beta0 = x_pitch / rp + involute_fn(alpha);

  Generating_circle& g = out.gen;
  g.pitch_radius = rp;
  g.radius = rho;
  g.alpha = alpha;
  g.cy = rf + rho;
  // The centre lies (hf - rho) below the rack reference line and rho from the flank line.
  g.cx = generating_centre_x(P, alpha, rho);
  if (g.cx - rho * std::cos(alpha) < 0.0 && g.cx < 0.0)
    throw Error(std::string("the rack tooth tip is too narrow for the ") + name + " flank: reduce dedendum_coef");

  // Undercut: the rack flank's lowest straight point lies below the interference point.
  const double depth_T = rp - (g.cy - rho * std::sin(alpha));
  const double depth_N = rp * std::sin(alpha) * std::sin(alpha);
  out.undercut = depth_T > depth_N;

  auto eval = [g](double th, Vec2& p, Vec2& dp) { fillet_eval(g, th, p, dp); };
  double theta_start = alpha;
  if (out.undercut) {
    // Locate the crossing of the trochoid with the involute by exact segment predicates on
    // fine polylines, then refine on the analytic curves by bisection.
    const int n = 400;
    std::vector<Vec2> fil(n + 1), inv(n + 1);
    std::vector<double> th(n + 1);
    for (int i = 0; i <= n; ++i) {
      th[i] = alpha + (pi / 2 - alpha) * i / n;
      Vec2 dp; fillet_eval(g, th[i], fil[i], dp);
    }
    for (int j = 0; j <= n; ++j) {
      const double r = out.rb + (ra - out.rb) * j / n;
      inv[j] = from_polar_y(r, involute_beta(beta0, out.rb, r));
    }
    const auto hit = detail::first_crossing(fil, inv);
    // g(theta) > 0 while the fillet point lies outside the involute (towards the space).
    auto side_fn = [&](double t) {
      Vec2 p, dp; fillet_eval(g, t, p, dp);
      const double r = norm(p);
      if (r <= out.rb) return -1.0;
      return polar_y(p) - involute_beta(beta0, out.rb, r);
    };
    double lo = alpha, hi = alpha;
    if (hit.first < 0) {
      // Slight undercut: the rack's straight flank reaches just below the interference point and
      // the trochoid passes the base circle within micrometres of the involute's start, so the
      // polylines miss the crossing (54 of 4216 runs of the robustness sweep were refused so).
      // Inside the involute at the base circle: the crossing lies between alpha and there.
      // Outside (the trochoid never crosses the involute): the involute starts at the base
      // circle and the fillet runs from there along it to the trochoid (a bridge of
      // micrometres: what the flank's end cuts), then down the trochoid.
      const double theta_b = base_circle_crossing(g, out.rb);
      Vec2 pb, dpb;
      fillet_eval(g, theta_b, pb, dpb);
      const double beta_b = involute_beta(beta0, out.rb, out.rb);
      if (!(theta_b > alpha) || !(side_fn(alpha) > 0.0))
        throw Error(std::string("undercut on the ") + name + " flank, but the fillet does not meet the involute below the tip; "
                    "increase profile_shift or teeth");
      if (polar_y(pb) >= beta_b) {
        out.form_radius = out.rb;
        g.theta_start = theta_b;
        out.profile = Curve::involute_y(out.rb, beta0, ra, out.rb, false);
        const Curve bridge = Curve::arc_y({0, 0}, out.rb, beta_b, polar_y(pb));
        out.tip_beta = involute_beta(beta0, out.rb, ra);
        out.fillet = with_root_arc({bridge, Curve::numeric(eval, theta_b, pi / 2)}, g, rf, rp, side_beta);
        return out;
      }
      hi = theta_b;
    } else {
      lo = th[std::max(0, hit.first - 1)];
      hi = th[std::min(n, hit.first + 2)];
      if (!(side_fn(lo) > 0.0 && side_fn(hi) <= 0.0)) lo = alpha;
    }
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      (side_fn(mid) > 0.0 ? lo : hi) = mid;
    }
    theta_start = hi;
  }
  g.theta_start = theta_start;
  Vec2 p_start, dp;
  fillet_eval(g, theta_start, p_start, dp);
  out.form_radius = norm(p_start);
  if (out.form_radius >= ra)
    throw Error(std::string("the ") + name + " fillet reaches the tip circle: no involute is left; "
                "reduce dedendum_coef or fillet_radius_coef, or increase addendum_coef");
  out.tip_beta = involute_beta(beta0, out.rb, ra);
  // Without undercut the fillet ends exactly on the involute: take its radius for the
  // profile's end, so that both curves share P3/P4.
  out.profile = Curve::involute_y(out.rb, beta0, ra, std::max(out.form_radius, out.rb), false);
  out.fillet = with_root_arc({Curve::numeric(eval, theta_start, pi / 2)}, g, rf, rp, side_beta);
  return out;
}

Curve mirror_x(const Curve& c) {
  // Mirroring reverses orientation, so wrap the point map rather than windowing; each
  // analytic piece is wrapped on its own so that the junctions (trochoid | root arc) survive.
  std::vector<double> cuts = c.junctions();
  cuts.insert(cuts.begin(), 0.0);
  cuts.push_back(1.0);
  std::vector<Curve> parts;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    auto src = std::make_shared<Curve>(c.sub(cuts[i], cuts[i + 1]));
    parts.push_back(Curve::numeric(
        [src](double t, Vec2& p, Vec2& dp) {
          const Curve_sample s = src->sample(t);
          p = {-s.point.x, s.point.y};
          dp = Vec2{-s.tangent.x, s.tangent.y} * src->length();
        },
        0.0, 1.0, 8));
  }
  return Curve::join(parts);
}

} // namespace

const char* to_string(Boundary_curve c) { return curve_names[static_cast<int>(c)]; }

Boundary_curve boundary_curve_from_string(const std::string& name) {
  for (int i = 0; i < boundary_curve_count; ++i)
    if (name == curve_names[i]) return static_cast<Boundary_curve>(i);
  throw Error("unknown curve name '" + name + "'; expected one of left_fillet, left_profile, top_land, "
              "right_profile, right_fillet, left_rim_side, right_rim_side, bottom_rim");
}

bool domain_on_left(Boundary_curve c) {
  switch (c) {
  case Boundary_curve::left_fillet: case Boundary_curve::left_profile:
  case Boundary_curve::left_rim_side: case Boundary_curve::bottom_rim: return true;
  default: return false;
  }
}

Vec2 Tooth::outward_normal(Boundary_curve c, double t) const {
  const Vec2 n = curve(c).left_normal(t);
  return domain_on_left(c) ? -n : n;
}

Tooth make_rack_tooth(const Rack_gear_params& P) {
  if (!(P.module > 0.0)) throw Error("module = " + fmt(P.module) + " mm: the module must be positive");
  if (P.teeth < 5) throw Error("teeth = " + std::to_string(P.teeth) + ": at least 5 teeth are needed for a rack-generated gear");
  for (int s = 0; s < 2; ++s) {
    const char* name = s == 0 ? "left" : "right";
    const double a = P.flank[s].pressure_angle_deg;
    if (!(a > 0.0 && a < 45.0))
      throw Error(std::string("pressure_angle (") + name + " flank) = " + fmt(a) + " deg: use a value in (0, 45)");
    if (!(P.flank[s].fillet_radius_coef >= 0.0))
      throw Error(std::string("fillet_radius_coef (") + name + " flank) = " + fmt(P.flank[s].fillet_radius_coef) +
                  ": must be zero or positive");
  }
  if (!(P.addendum_coef > 0.0)) throw Error("addendum_coef = " + fmt(P.addendum_coef) + ": must be positive");
  if (!(P.dedendum_coef > 0.0)) throw Error("dedendum_coef = " + fmt(P.dedendum_coef) + ": must be positive");
  if (!(P.thinning >= 0.0)) throw Error("thinning = " + fmt(P.thinning) + " mm: must be zero or positive");
  for (int s = 0; s < 2; ++s)
    if (P.flank[s].fillet_radius_coef > P.dedendum_coef)
      throw Error("fillet_radius_coef exceeds dedendum_coef: the rack's fillet would be higher than its addendum");

  const double m = P.module, z = P.teeth;
  const double rp = m * z / 2.0;
  const double ra = rp + (P.addendum_coef + P.profile_shift) * m;
  const double rf = rp + (P.profile_shift - P.dedendum_coef) * m;
  if (!(rf > 0.0)) throw Error("root radius " + fmt(rf) + " mm is not positive: check dedendum_coef and profile_shift");

  Tooth t;
  t.teeth = P.teeth;
  t.module = m;
  t.pitch_radius = rp;
  t.tip_radius = ra;
  t.root_radius = rf;
  const double height = ra - rf;
  if (P.rim_inner_radius < 0.0) throw Error("rim_inner_radius = " + fmt(P.rim_inner_radius) + " mm: must be positive (or 0 for the default)");
  const double min_rim = P.min_rim_thickness_coef * m;
  if (P.rim_inner_radius > 0.0) {
    t.rim_radius = P.rim_inner_radius;
    if (rf - t.rim_radius < min_rim)
      throw Error("rim_inner_radius = " + fmt(t.rim_radius) + " mm leaves a rim of " + fmt(rf - t.rim_radius) +
                  " mm below the root circle (" + fmt(rf) + " mm); the minimum is " + fmt(min_rim) +
                  " mm (min_rim_thickness_coef x m): lower rim_inner_radius to at most " + fmt(rf - min_rim) + " mm");
  } else {
    // Default: a rim as deep as the tooth, but never inside a quarter of the root radius (small
    // pinions, whose root radius is below the tooth height, would get none, and a rim circle
    // near the centre makes slivers of the bottom patches).
    t.rim_radius = std::max(rf - height, 0.25 * rf);
    if (rf - t.rim_radius < min_rim)
      throw Error("the default rim is " + fmt(rf - t.rim_radius) + " mm thick (inner radius " + fmt(t.rim_radius) +
                  " mm: the root radius " + fmt(rf) + " mm minus the tooth height, at least a quarter of the root radius), "
                  "below the minimum of " + fmt(min_rim) + " mm (min_rim_thickness_coef x m): " +
                  (rf - height >= 0.25 * rf ? "give rim_inner_radius of at most " + fmt(rf - min_rim) + " mm"
                                            : "the root circle is too small for a rim; increase profile_shift or teeth, "
                                              "or lower min_rim_thickness_coef"));
  }

  // The rack tooth that cuts one tooth space: its left side generates this tooth's right flank
  // and its right side the next tooth's left flank. Its tip land (at the dedendum line) between
  // the two tip fillets is pi m / 2 + thinning - hf (tan aL + tan aR) - sum rho (1 - sin a) / cos a;
  // the rack is valid while that land is not negative, wherever it lies in the space (on an
  // asymmetric rack it need not straddle the middle of the space).
  {
    const double hf = P.dedendum_coef * m;
    double sharp = pi * m / 2.0 + P.thinning, k[2], rho[2];
    for (int s = 0; s < 2; ++s) {
      const double al = P.flank[s].pressure_angle_deg * pi / 180.0;
      sharp -= hf * std::tan(al);
      k[s] = (1.0 - std::sin(al)) / std::cos(al);
      rho[s] = P.flank[s].fillet_radius_coef * m;
    }
    const double land = sharp - rho[0] * k[0] - rho[1] * k[1];
    if (!(sharp > 0.0))
      throw Error("the rack tooth is pointed: with pressure_angle " + fmt(P.flank[0].pressure_angle_deg) + "/" +
                  fmt(P.flank[1].pressure_angle_deg) + " deg (left/right) and dedendum_coef " + fmt(P.dedendum_coef) +
                  " its flanks meet " + fmt(-sharp / m) + " m beyond its tip line (tip land " + fmt(sharp) +
                  " mm); reduce dedendum_coef below " + fmt((pi / 2.0 + P.thinning / m) / (std::tan(P.flank[0].pressure_angle_deg * pi / 180.0) + std::tan(P.flank[1].pressure_angle_deg * pi / 180.0))) +
                  " or the pressure angles");
    if (land < 0.0) {
      // Name the flank contributing most, and the largest radius of each with the other kept.
      const int s = rho[1] * k[1] >= rho[0] * k[0] ? 1 : 0;
      const char* nm[2] = {"left", "right"};
      const double max_s = std::max(0.0, (sharp - rho[1 - s] * k[1 - s]) / k[s]) / m;
      const double max_o = std::max(0.0, (sharp - rho[s] * k[s]) / k[1 - s]) / m;
      const double scale = sharp / (rho[0] * k[0] + rho[1] * k[1]);
      throw Error(std::string("fillet_radius_coef (") + nm[s] + " flank) = " + fmt(P.flank[s].fillet_radius_coef) +
                  " is too large: the rack's two tip fillets (" + fmt(P.flank[0].fillet_radius_coef) + "/" +
                  fmt(P.flank[1].fillet_radius_coef) + " m, left/right) overlap, its tip land of " + fmt(sharp) +
                  " mm without fillets would be " + fmt(land) + " mm; use at most " + fmt(max_s) + " on the " + nm[s] +
                  " flank, or " + fmt(max_o) + " on the " + nm[1 - s] + " flank, or both scaled to " +
                  fmt(P.flank[0].fillet_radius_coef * scale) + "/" + fmt(P.flank[1].fillet_radius_coef * scale));
    }
  }

  // Rim sides: the radial lines at -/+ pi/z while the rack's tip land straddles the middle of
  // the space (every symmetric rack); an asymmetric land off the middle moves the rim side to
  // the land's end nearest the middle, so that each fillet still ends on the root circle
  // (the steeper flank's trochoid would otherwise cross the radial line above the root).
  std::array<double, 2> side_beta{};
  {
    std::array<double, 2> cx{};
    for (int s = 0; s < 2; ++s) {
      const double al = P.flank[s].pressure_angle_deg * pi / 180.0, rho = P.flank[s].fillet_radius_coef * m;
      cx[s] = generating_centre_x(P, al, rho);
    }
    for (int s = 0; s < 2; ++s) {
      // In flank s's own frame the land runs from cx[s] / r to 2 pi / z - cx[1 - s] / r.
      side_beta[s] = std::max(cx[s] / rp, std::min(pi / z, 2.0 * pi / z - cx[1 - s] / rp));
    }
  }
  Flank_geometry fl[2] = {make_flank(P, left_flank, side_beta[left_flank]), make_flank(P, right_flank, side_beta[right_flank])};
  // Pointed tooth: the two flanks meet below the tip circle.
  const double tip_half_sum = fl[0].tip_beta + fl[1].tip_beta;
  if (!(tip_half_sum > 0.0))
    throw Error("pointed tooth: the tip thickness is " + fmt(ra * tip_half_sum) +
                " mm; reduce addendum_coef or profile_shift (" + fmt(P.profile_shift) + ")");
  for (int s = 0; s < 2; ++s) {
    t.base_radius[s] = fl[s].rb;
    t.form_radius[s] = fl[s].form_radius;
    t.undercut[s] = fl[s].undercut;
    t.generating[s] = fl[s].gen;
  }
  t.curves[int(Boundary_curve::right_profile)] = fl[1].profile;
  t.curves[int(Boundary_curve::right_fillet)] = fl[1].fillet;
  t.curves[int(Boundary_curve::left_profile)] = mirror_x(fl[0].profile);
  t.curves[int(Boundary_curve::left_fillet)] = mirror_x(fl[0].fillet);
  t.curves[int(Boundary_curve::top_land)] = Curve::arc_y({0, 0}, ra, -fl[0].tip_beta, fl[1].tip_beta);

  t.P[1] = t.curve(Boundary_curve::left_profile).start();
  t.P[2] = t.curve(Boundary_curve::right_profile).start();
  t.P[3] = t.curve(Boundary_curve::left_fillet).start();
  t.P[4] = t.curve(Boundary_curve::right_fillet).start();
  t.P[5] = from_polar_y(rf, -side_beta[left_flank]);
  t.P[6] = from_polar_y(rf, side_beta[right_flank]);
  t.P[7] = from_polar_y(t.rim_radius, -side_beta[left_flank]);
  t.P[8] = from_polar_y(t.rim_radius, side_beta[right_flank]);
  t.curves[int(Boundary_curve::left_rim_side)] = Curve::line(t.P[5], t.P[7]);
  t.curves[int(Boundary_curve::right_rim_side)] = Curve::line(t.P[6], t.P[8]);
  t.curves[int(Boundary_curve::bottom_rim)] = Curve::arc_y({0, 0}, t.rim_radius, -side_beta[left_flank], side_beta[right_flank]);
  t.pitch_thickness = pi * m / 2.0 + P.profile_shift * m * (std::tan(fl[0].gen.alpha) + std::tan(fl[1].gen.alpha)) -
                      P.thinning;

  {
    std::ostringstream d;
    d << "gear m = " << m << " mm, z = " << P.teeth << ", pressure angles " << P.flank[0].pressure_angle_deg << "/"
      << P.flank[1].pressure_angle_deg << " deg, fillet radius coefs " << P.flank[0].fillet_radius_coef << "/"
      << P.flank[1].fillet_radius_coef << ", x = " << P.profile_shift;
    t.description = d.str();
  }
  const std::string bad = check_tooth_simple(t);
  if (!bad.empty())
    throw Error("the tooth boundary intersects itself (" + bad + "): check pressure angles, fillet radius and profile shift");
  return t;
}

std::string check_tooth_simple(const Tooth& t, int samples) {
  // Counter-clockwise loop: P2 -> P1 (top land reversed), left profile, left fillet, left rim
  // side, bottom rim, right rim side reversed, right fillet reversed, right profile reversed.
  struct Leg { Boundary_curve c; bool rev; };
  const Leg legs[] = {{Boundary_curve::top_land, true}, {Boundary_curve::left_profile, false},
                      {Boundary_curve::left_fillet, false}, {Boundary_curve::left_rim_side, false},
                      {Boundary_curve::bottom_rim, false}, {Boundary_curve::right_rim_side, true},
                      {Boundary_curve::right_fillet, true}, {Boundary_curve::right_profile, true}};
  std::vector<Vec2> poly;
  std::vector<int> owner;
  for (int k = 0; k < 8; ++k) {
    const Curve& c = t.curve(legs[k].c);
    for (int i = 0; i < samples; ++i) {
      const double u = static_cast<double>(i) / samples;
      poly.push_back(c.point(legs[k].rev ? 1.0 - u : u));
      owner.push_back(static_cast<int>(legs[k].c));
    }
  }
  const auto hit = detail::first_self_crossing(poly);
  if (hit.first < 0) return {};
  return std::string(curve_names[owner[hit.first]]) + " meets " + curve_names[owner[hit.second]];
}

} // namespace gearquad
