// The pair analysis (pair_analysis.h): operating pressure angles, contact ratios from the flanks,
// backlash or interference, the centre distances that work, every contact at the position.
#include "detail/pair_geometry.h"
#include "detail/side_work.h"

namespace gearquad {
using namespace detail;

double pair_backlash_normal(const Tooth& g1, const Tooth& g2, double a, double rotation1) {
  check_teeth(g1, g2, a);
  const Pair_views v(g1, g2, a);
  const Backlash b = backlash_at(v, pitch_rotation_or(g1, g2, a, rotation1));
  return b.angle * b.lever;
}

double pair_contact_ratio(const Tooth& g1, const Tooth& g2, double a, Mesh_side side) {
  check_teeth(g1, g2, a);
  const Pair_views v(g1, g2, a);
  double phi = pitch_rotation_or(g1, g2, a, 0.0);
  if (side == coast_side) phi = -phi; // close to the coast pitch point for near-symmetric teeth
  const Sweep s = contact_interval(v.side(side), phi);
  return s.found ? (s.hi - s.lo) / v.drive.p1 : 0.0;
}

Centre_distance_range centre_distance_range(const Tooth& g1, const Tooth& g2, double allowed) {
  Centre_distance_range r;
  r.tip_root_limit = tip_root_limit(g1, g2);
  r.max_tips = g1.tip_radius + g2.tip_radius;
  const double span = r.max_tips - r.tip_root_limit;
  if (!(span > 0)) {
    r.min = r.zero_backlash = r.tip_root_limit;
    return r;
  }
  auto j = [&](double a) {
    try { return pair_backlash_normal(g1, g2, a); } catch (const Error&) { return pair_analysis_nan; }
  };
  // Backlash grows with the centre distance.
  auto solve = [&](double target) {
    return solve_increasing(j, r.tip_root_limit + 1e-9 * span, r.max_tips - 1e-9 * span, target, 1e-10 * span);
  };
  r.zero_backlash = solve(0.0);
  r.min = allowed > 0 ? solve(-allowed) : r.zero_backlash;
  r.min = std::max(r.min, r.tip_root_limit);
  auto eps = [&](double a) {
    try { return pair_contact_ratio(g1, g2, a); } catch (const Error&) { return 0.0; }
  };
  // The contact ratio falls as the centre distance grows: solve -eps = -1 and -eps = 0.
  r.contact_ratio_at_min = eps(r.min + 1e-9 * span);
  if (r.contact_ratio_at_min > 0.0)
    r.max_meshing = solve_increasing([&](double a) { return -eps(a); }, r.min + 1e-9 * span, r.max_tips - 1e-9 * span, -1e-9, 1e-8 * span);
  if (r.contact_ratio_at_min < 1.0) return r;
  const double lo = solve_increasing([&](double a) { return -eps(a); }, r.min + 1e-9 * span, r.max_tips - 1e-9 * span, -1.0, 1e-8 * span);
  r.max_contact_ratio_one = lo;
  return r;
}

Pair_contact describe_contact(const Tooth& g1, const Tooth& g2, double a, double rotation1, const Contact_point& cp) {
  Pair_contact pc;
  pc.point = cp;
  // A contact within 1e-9 of a profile's end is an edge of that profile touching the other flank.
  const double d = 1e-9;
  pc.on_profiles = cp.t1 > d && cp.t1 < 1 - d && cp.t2 > d && cp.t2 < 1 - d;
  pc.curvature1 = flank_signed_curvature(g1, Boundary_curve::right_profile, cp.t1);
  pc.curvature2 = flank_signed_curvature(g2, Boundary_curve::right_profile, cp.t2);
  const double p1 = 2 * pi / g1.teeth;
  const Vec2 n = rotate(g1.curve(Boundary_curve::right_profile).left_normal(cp.t1), rotation1 - cp.tooth1 * p1);
  pc.lever1 = std::abs(cross(cp.world, n));
  pc.lever2 = std::abs(cross(cp.world - Vec2{0.0, a}, n));
  pc.pressure_angle_deg = deg(std::acos(std::clamp(pc.lever1 / norm(cp.world), -1.0, 1.0)));
  return pc;
}

namespace {

// The phases of analyse_pair, in the order it runs them.

// Centre distances at which the tips cannot mesh at all, with the range that works.
void check_tip_circles(const Tooth& g1, const Tooth& g2, double a, const Pair_analysis_options& o, const std::string& at) {
  const double ra1 = g1.tip_radius, ra2 = g2.tip_radius;
  if (a >= ra1 + ra2)
    throw Error(at + "the tip circles (radii " + mm(ra1) + " and " + mm(ra2) + ", sum " + mm(ra1 + ra2) +
                ") do not reach each other, the gears do not mesh; " + range_text(centre_distance_range(g1, g2, o.allowed_interference)));
  if (a <= tip_root_limit(g1, g2)) {
    const bool one = ra1 + g2.root_radius >= ra2 + g1.root_radius;
    throw Error(at + "the tip of gear " + std::string(one ? "1" : "2") + " (radius " + mm(one ? ra1 : ra2) +
                ") reaches below the root circle of gear " + (one ? "2" : "1") + " (radius " +
                mm(one ? g2.root_radius : g1.root_radius) + "); " + range_text(centre_distance_range(g1, g2, o.allowed_interference)));
  }
}

struct Side_context {
  const Tooth& g1;
  const Tooth& g2;
  double a;
  const Pair_views& v;
  const Pair_analysis_options& o;
  const std::string& at;
  double phi; // gear-1 rotation of the position
};

// Involute figures of one side: operating pressure angle, contact ratios from the tip and form circles.
void involute_side_figures(const Side_context& x, int s, Side_analysis& S, std::vector<std::string>& warnings) {
  const Flank f = s == drive_side ? right_flank : left_flank;
  const double rb1 = x.g1.base_radius[f], rb2 = x.g2.base_radius[f];
  const double ra1 = x.g1.tip_radius, ra2 = x.g2.tip_radius, a = x.a;
  const int z1 = x.g1.teeth, z2 = x.g2.teeth;
  const double c = (rb1 + rb2) / a;
  if (c >= 1.0)
    throw Error(x.at + "smaller than the sum of the base radii (" + mm(rb1 + rb2) + ", " +
                (s == drive_side ? "right" : "left") + " flanks): the involutes cannot mesh");
  const double aw = std::acos(c);
  S.operating_pressure_angle_deg = deg(aw);
  const double pb = 2 * pi * rb1 / z1;
  if (std::abs(pb - 2 * pi * rb2 / z2) > 1e-9 * pb)
    warnings.push_back(std::string("the base pitches of the ") + (s == drive_side ? "right" : "left") + " flanks differ (" +
                       mm(pb) + " and " + mm(2 * pi * rb2 / z2) + "): the involutes are not conjugate");
  S.contact_ratio_tip_circles = involute_ratio(ra1, rb1, ra2, rb2, a, aw, pb);
  // Path of contact on the line of action, from T1 (gear 1's base tangent point).
  const double T = a * std::sin(aw);
  const double rf1 = std::max(x.g1.form_radius[f], rb1), rf2 = std::max(x.g2.form_radius[f], rb2);
  const double start = std::max(std::sqrt(rf1 * rf1 - rb1 * rb1), T - std::sqrt(ra2 * ra2 - rb2 * rb2));
  const double end = std::min(std::sqrt(ra1 * ra1 - rb1 * rb1), T - std::sqrt(rf2 * rf2 - rb2 * rb2));
  S.contact_ratio_active = std::max(0.0, end - start) / pb;
}

// One side: operating pressure angle, contact ratio from the flanks as they are, the tracked pair.
void analyse_side(const Side_context& x, int s, Side_analysis& S, std::vector<std::string>& warnings) {
  const Flank f = s == drive_side ? right_flank : left_flank;
  if (!x.g1.from_points && !x.g2.from_points && x.g1.base_radius[f] > 0 && x.g2.base_radius[f] > 0)
    involute_side_figures(x, s, S, warnings);
  const double phi_s = s == drive_side ? x.phi : -x.phi;
  const double p1 = 2 * pi / x.g1.teeth;
  Sweep sw;
  try {
    sw = contact_interval(x.v.side(static_cast<Mesh_side>(s)), phi_s);
  } catch (const Error&) {
    sw.found = false;
  }
  if (!sw.found) {
    if (s == coast_side) {
      warnings.push_back("the coast (left) flanks never touch on their profiles at this centre distance");
      return;
    }
    throw Error(x.at + "the active profiles of the right flanks never meet (the tips reach only the other gear's fillets "
                "or miss its flanks); " + range_text(centre_distance_range(x.g1, x.g2, x.o.allowed_interference)));
  }
  S.contact_ratio = (sw.hi - sw.lo) / p1;
  try {
    const Sweep su = contact_interval(x.v.side(static_cast<Mesh_side>(s)), phi_s, x.o.contact_tolerance);
    S.contact_ratio_unloaded = su.found ? (su.hi - su.lo) / p1 : 0.0;
  } catch (const Error&) {
    S.contact_ratio_unloaded = 0.0;
  }
  S.tooth1 = sw.k1;
  S.tooth2 = sw.c - sw.k1;
  S.contact_start_rotation1 = s == drive_side ? sw.lo : -sw.hi;
  S.contact_end_rotation1 = s == drive_side ? sw.hi : -sw.lo;
}

void warn_contact_ratios(Pair_analysis& r) {
  if (r.side[drive_side].contact_ratio < 1.0) {
    r.contact_ratio_below_one = true;
    r.warnings.push_back("the transverse contact ratio of the right (drive) flanks is " + fmt(r.side[drive_side].contact_ratio, 4) +
                         " < 1: the mesh is not continuous (between pairs the load passes through a tip edge); "
                         "increase the addendum or reduce centre_distance");
  }
  if (r.side[coast_side].contact_ratio > 0 && r.side[coast_side].contact_ratio < 1.0)
    r.warnings.push_back("the transverse contact ratio of the left (coast) flanks is " + fmt(r.side[coast_side].contact_ratio, 4) + " < 1");
}

// Backlash or interference at the position; the centre distance of zero backlash.
void backlash_figures(const Side_context& x, Pair_analysis& r) {
  const Tooth& g1 = x.g1;
  const Tooth& g2 = x.g2;
  const Pair_analysis_options& o = x.o;
  std::array<int, 2> sums{};
  const Backlash b = backlash_at(x.v, x.phi, &sums);
  r.backlash_angle2 = b.angle;
  r.backlash_circumferential = b.angle * r.operating_pitch_radius2;
  r.backlash_normal = b.angle * b.lever;
  // Within the contact tolerance the coast flanks touch (zero backlash), not interfere.
  if (r.backlash_normal < -o.allowed_interference - o.contact_tolerance * b.lever) {
    const Centre_distance_range cr = centre_distance_range(g1, g2, o.allowed_interference);
    throw Error(x.at + "the coast (left) flanks interfere by " + mm(-r.backlash_normal) +
                " along the line of action when the drive flanks touch; use a centre distance of at least " + mm(cr.min) +
                (o.allowed_interference > 0 ? " (" + mm(o.allowed_interference) + " interference allowed)" : std::string(" (zero backlash)")) +
                ", thin the teeth (thinning), or allow the interference explicitly");
  }
  // Zero-backlash distance: only the bisection of the range (not the contact ratio limit).
  const double lo0 = tip_root_limit(g1, g2), hi0 = g1.tip_radius + g2.tip_radius, span = hi0 - lo0;
  auto j = [&](double aa) {
    try {
      const Pair_views va(g1, g2, aa);
      std::array<int, 2> s2 = sums;
      const Backlash bb = backlash_at(va, pitch_rotation_or(g1, g2, aa, x.phi), &s2, true);
      return bb.angle * bb.lever;
    } catch (const Error&) {
      return pair_analysis_nan;
    }
  };
  const double lo = lo0 + 1e-9 * span;
  r.zero_backlash_centre_distance = !(j(lo) < 0) ? lo0 : solve_increasing(j, lo, hi0 - 1e-9 * span, 0.0, 1e-10 * span);
}

// The contacts at the position (the tooth contact analysis the FE model uses); at least one on the profiles.
void contacts_at_position(const Side_context& x, const Contact_result& c, Pair_analysis& r) {
  r.rotation1 = x.phi;
  r.rotation2 = c.rotation2;
  bool any_on_profiles = false;
  for (const Contact_point& cp : c.contacts) {
    r.contacts.push_back(describe_contact(x.g1, x.g2, x.a, x.phi, cp));
    any_on_profiles = any_on_profiles || r.contacts.back().on_profiles;
  }
  if (any_on_profiles) return;
  const Side_analysis& S = r.side[drive_side];
  const double p1 = 2 * pi / x.g1.teeth, phi = x.phi;
  // Tooth 0 (k1 = tracked tooth) is in contact for rotations [start, end] + k * pitch.
  const double k = std::floor((phi - S.contact_start_rotation1) / p1);
  const double s0 = S.contact_start_rotation1 + k * p1, e0 = S.contact_end_rotation1 + k * p1;
  throw Error(std::string(x.o.at_pitch_point ? "at the pitch point (" : "at ") + "rotation of gear 1 = " + fmt(deg(phi)) +
              (x.o.at_pitch_point ? " deg)" : " deg") + ": no tooth pair touches on its profiles there (" +
              (c.contacts.empty() ? std::string("no contact at all") : std::string("only an edge touches")) +
              "); tooth pairs mesh for gear-1 rotations from " + fmt(deg(s0)) + " to " + fmt(deg(e0)) + " deg (repeating every " +
              fmt(deg(p1)) + " deg; contact ratio " + fmt(S.contact_ratio, 4) + "): give a rotation in that range as the position ([refinement] rotation)");
}

} // namespace

Pair_analysis analyse_pair(const Tooth& g1, const Tooth& g2, double a, const Pair_analysis_options& o) {
  check_teeth(g1, g2, a);
  if (!(o.allowed_interference >= 0.0))
    throw Error("allowed interference = " + mm(o.allowed_interference) + ": must be zero or positive");
  const std::string at = "centre_distance = " + mm(a) + ": ";
  check_tip_circles(g1, g2, a, o, at);
  Pair_analysis r;
  r.centre_distance = a;
  const int z1 = g1.teeth, z2 = g2.teeth;
  r.operating_pitch_radius1 = a * z1 / (z1 + z2);
  r.operating_pitch_radius2 = a * z2 / (z1 + z2);
  const Pair_views v(g1, g2, a);

  // The position.
  double phi = o.rotation1;
  bool pitch_on_profile = true;
  if (o.at_pitch_point) {
    try {
      phi = rotation_at_pitch_point(g1, g2, a);
    } catch (const Error&) { // the operating pitch circle misses gear 1's profile
      pitch_on_profile = false;
      phi = 0.0;
    }
  }
  const Side_context x{g1, g2, a, v, o, at, phi};

  // The coast side and the contacts at the position do not depend on the drive side: on a second
  // thread beside it (detail/side_work.h); errors and warnings in the order of one after the other.
  std::vector<std::string> coast_warnings;
  detail::Side_work coast({}, [&](const Stage_progress&) { analyse_side(x, coast_side, r.side[coast_side], coast_warnings); });
  Contact_result c;
  detail::Side_work contacts_at({}, [&](const Stage_progress&) {
    try {
      c = tooth_contact_analysis(g1, g2, a, phi, o.contact_tolerance);
    } catch (const Error&) {
      c.contacts.clear();
    }
  });
  analyse_side(x, drive_side, r.side[drive_side], r.warnings);
  coast.join();
  r.warnings.insert(r.warnings.end(), coast_warnings.begin(), coast_warnings.end());
  warn_contact_ratios(r);

  const Side_analysis& D = r.side[drive_side];
  if (!pitch_on_profile)
    throw Error(at + "the operating pitch circle (radius " + mm(r.operating_pitch_radius1) + " on gear 1) misses gear 1's right profile (radii " +
                mm(norm(g1.curve(Boundary_curve::right_profile).end())) + " to " + mm(norm(g1.curve(Boundary_curve::right_profile).start())) +
                "), so no pair touches at the pitch point; tooth 0 meshes for gear-1 rotations from " + fmt(deg(D.contact_start_rotation1)) +
                " to " + fmt(deg(D.contact_end_rotation1)) + " deg: give one of those as the position ([refinement] rotation)");

  backlash_figures(x, r);
  contacts_at.join();
  contacts_at_position(x, c, r);
  return r;
}

} // namespace gearquad
