#include "gearquad/pair_analysis.h"
#include "gearquad/error.h"
#include "gearquad/hertz.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gearquad {
namespace {

constexpr double invalid = -1e300;

std::string fmt(double v, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}
std::string mm(double v) { return fmt(v, 7) + " mm"; }
double deg(double r) { return r * 180.0 / pi; }

double wrap(double a) { // to (-pi, pi]
  a = std::fmod(a, 2 * pi);
  if (a > pi) a -= 2 * pi;
  if (a <= -pi) a += 2 * pi;
  return a;
}

// A tooth's drive (right) profile, or its left profile mirrored (x -> -x) for the coast side;
// tip (t = 0) towards root (t = 1), radius decreasing.
struct Flank_view {
  const Curve* c = nullptr;
  double sx = 1.0;
  double r_tip = 0, r_root = 0;
  std::vector<double> tab; // radius at t = i / N
  static constexpr int N = 64;

  Flank_view(const Curve& curve, bool mirror) : c(&curve), sx(mirror ? -1.0 : 1.0) {
    tab.resize(N + 1);
    for (int i = 0; i <= N; ++i) tab[i] = norm(curve.point(static_cast<double>(i) / N));
    r_tip = tab.front();
    r_root = tab.back();
    for (int i = 1; i <= N; ++i)
      if (!(tab[i] < tab[i - 1]))
        throw Error("pair analysis: a profile's radius does not fall monotonically from the tip to the root");
  }
  Curve_sample sample(double t) const {
    Curve_sample s = c->sample(t);
    s.point.x *= sx;
    s.tangent.x *= sx;
    return s;
  }
  Vec2 point(double t) const { return sample(t).point; }
  // t where |p(t)| = r, r in [r_root, r_tip]: table bracket, then safeguarded Newton.
  double t_at_radius(double r) const {
    int i = 0;
    {
      int lo = 0, hi = N; // tab decreasing: find i with tab[i] >= r >= tab[i+1]
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        (tab[mid] >= r ? lo : hi) = mid;
      }
      i = lo;
    }
    double a = static_cast<double>(i) / N, b = static_cast<double>(i + 1) / N;
    double t = a + (b - a) * (tab[i] - r) / std::max(1e-300, tab[i] - tab[i + 1]);
    const double L = c->length();
    for (int it = 0; it < 60; ++it) {
      const Curve_sample s = c->sample(t);
      const double rr = norm(s.point);
      const double f = rr - r;
      if (f > 0) a = t; else b = t;
      if (std::abs(f) < 1e-15 * std::max(1.0, r)) break;
      const double df = dot(s.point, s.tangent) / rr * L; // d|p|/dt < 0
      double tn = df < 0 ? t - f / df : 0.5 * (a + b);
      if (!(tn > a && tn < b)) tn = 0.5 * (a + b);
      if (std::abs(tn - t) < 1e-16) { t = tn; break; }
      t = tn;
    }
    return t;
  }
};

struct Touch {
  bool valid = false;
  double value = invalid; // gear 2 rotation (beyond pi + pi/z2) at which the pair touches
  double t1 = 0, t2 = 0;
  bool interior = false;
  Vec2 world, normal;     // contact point and gear 1's flank normal there (pair frame)
};

// The drive side of one pair of flank views (the coast side passes mirrored views).
struct Mesh_geometry {
  Flank_view F1, F2;
  int z1, z2;
  double a;
  double p1, p2, base2;
  Vec2 O2;
  Mesh_geometry(const Curve& f1, const Curve& f2, bool mirror, int z1_, int z2_, double a_)
      : F1(f1, mirror), F2(f2, mirror), z1(z1_), z2(z2_), a(a_), p1(2 * pi / z1_), p2(2 * pi / z2_),
        base2(pi + pi / z2_), O2(0.0, a_) {}

  // theta1 - theta2 about O2 for gear 1's flank point t1 (gear 1 at phi): the rotation of
  // gear 2 that brings its flank k2 onto that point.
  double gap(int k1, int k2, double phi, double t1, double* t2 = nullptr) const {
    const Vec2 w = rotate(F1.point(t1), phi - k1 * p1);
    const Vec2 d = w - O2;
    const double rho = norm(d);
    if (rho > F2.r_tip || rho < F2.r_root) return invalid;
    const double tt = F2.t_at_radius(rho);
    if (t2) *t2 = tt;
    const Vec2 q = rotate(F2.point(tt), base2 - k2 * p2);
    return wrap(std::atan2(d.y, d.x) - std::atan2(q.y, q.x));
  }

  // Derivative of gap() along gear 1's flank (per unit arc length), from the tangents: exact
  // to first order, so its sign is reliable where the gap itself is flat (at its maximum).
  double dgap(int k1, int k2, double phi, double t1) const {
    const Curve_sample s1 = F1.sample(t1);
    const Vec2 w = rotate(s1.point, phi - k1 * p1), dw = rotate(s1.tangent, phi - k1 * p1);
    const Vec2 u = w - O2;
    const double rho = norm(u);
    const double t2 = F2.t_at_radius(std::clamp(rho, F2.r_root, F2.r_tip));
    const Curve_sample s2 = F2.sample(t2);
    const Vec2 q = rotate(s2.point, base2 - k2 * p2), dq = rotate(s2.tangent, base2 - k2 * p2);
    const double dth1 = cross(u, dw) / (rho * rho), drho = dot(u, dw) / rho;
    const double dth2_drho = (cross(q, dq) / (rho * rho)) / (dot(q, dq) / rho);
    return dth1 - dth2_drho * drho;
  }
  bool valid_at(int k1, double phi, double t1) const {
    const double rho = norm(rotate(F1.point(t1), phi - k1 * p1) - O2);
    return rho <= F2.r_tip && rho >= F2.r_root;
  }

  // Where gear 2's flank k2 touches gear 1's flank k1 (gear 1 at phi): the maximum of the gap
  // over the part of gear 1's flank that lies within gear 2's flank radii. Interior when the
  // tangents are parallel strictly inside both flanks (sign change of dgap), else an edge.
  Touch touch(int k1, int k2, double phi) const {
    Touch r;
    const int n = 48;
    int best = -1;
    double bestv = invalid;
    for (int i = 0; i <= n; ++i) {
      const double v = gap(k1, k2, phi, static_cast<double>(i) / n);
      if (v > bestv) { bestv = v; best = i; }
    }
    if (best < 0) return r;
    // The valid run of samples around the best one, its ends refined by bisection.
    int ia = best, ib = best;
    while (ia > 0 && valid_at(k1, phi, (ia - 1.0) / n)) --ia;
    while (ib < n && valid_at(k1, phi, (ib + 1.0) / n)) ++ib;
    auto refine_end = [&](double in, double out) {
      for (int it = 0; it < 56; ++it) {
        const double mid = 0.5 * (in + out);
        (valid_at(k1, phi, mid) ? in : out) = mid;
      }
      return in;
    };
    const double ta = ia > 0 ? refine_end(ia / static_cast<double>(n), (ia - 1.0) / n) : 0.0;
    const double tb = ib < n ? refine_end(ib / static_cast<double>(n), (ib + 1.0) / n) : 1.0;
    const double da = dgap(k1, k2, phi, ta), db = dgap(k1, k2, phi, tb);
    double t1;
    bool root = false;
    if (da <= 0.0 && db >= 0.0) {
      t1 = gap(k1, k2, phi, ta) >= gap(k1, k2, phi, tb) ? ta : tb; // not unimodal here: the better end
    } else if (da <= 0.0) {
      t1 = ta;
    } else if (db >= 0.0) {
      t1 = tb;
    } else {
      double lo = ta, hi = tb;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (dgap(k1, k2, phi, mid) > 0.0 ? lo : hi) = mid;
      }
      t1 = 0.5 * (lo + hi);
      root = true;
    }
    r.t1 = t1;
    r.value = gap(k1, k2, phi, t1, &r.t2);
    if (r.value <= invalid) return r;
    r.valid = true;
    r.interior = root && t1 > 0.0 && t1 < 1.0 && r.t2 > 0.0 && r.t2 < 1.0;
    const Curve_sample s = F1.sample(t1);
    r.world = rotate(s.point, phi - k1 * p1);
    r.normal = rotate(perp_left(s.tangent), phi - k1 * p1);
    return r;
  }

  // The pairs that mesh (k1 + k2 = c) and bind: c from the pair nearest the conjugate estimate.
  int find_partner_sum(double phi) const {
    const double psi0 = -phi * z1 / z2;
    const int K = 3;
    double bestv = invalid;
    int c = 0;
    bool found = false;
    for (int k1 = -K; k1 <= K; ++k1)
      for (int k2 = -K; k2 <= K; ++k2) {
        const Touch t = touch(k1, k2, phi);
        if (!t.valid || std::abs(wrap(t.value - psi0)) >= 0.5 * p2) continue;
        if (t.value > bestv) { bestv = t.value; c = k1 + k2; found = true; }
      }
    if (!found) throw Error("no flank pair meshes");
    return c;
  }
  // Gear 2's rotation with the drive flanks touching: the largest touch value of the pairs.
  double binding(int c, double phi, int K = 3) const {
    double v = invalid;
    const int j0 = static_cast<int>(std::lround(-phi / p1)); // gear 1's tooth nearest the line of centres
    for (int j = j0 - K; j <= j0 + K; ++j) v = std::max(v, touch(j, c - j, phi).value);
    return v;
  }
  // Pair (k1, c - k1) touches on both profiles at phi (the pair alone), and, when `binding`,
  // no other pair holds gear 2 off it by more than tol.
  bool in_contact(int k1, int c, double phi, double tol, bool binding_only) const {
    const Touch t = touch(k1, c - k1, phi);
    if (!t.valid || !t.interior) return false;
    return !binding_only || t.value >= binding(c, phi) - tol;
  }
};

struct Pair_views {
  Mesh_geometry drive, coast;
  Pair_views(const Tooth& g1, const Tooth& g2, double a)
      : drive(g1.curve(Boundary_curve::right_profile), g2.curve(Boundary_curve::right_profile), false, g1.teeth, g2.teeth, a),
        coast(g1.curve(Boundary_curve::left_profile), g2.curve(Boundary_curve::left_profile), true, g1.teeth, g2.teeth, a) {}
  const Mesh_geometry& side(Mesh_side s) const { return s == drive_side ? drive : coast; }
};

struct Sweep { bool found = false; double lo = 0, hi = 0; int k1 = 0, c = 0; };

// The interval of gear-1 rotations (in this side's frame) over which one tooth pair touches on
// its profiles, starting from phi0; tol < 0: the pair alone, else binding within tol (rad).
Sweep contact_interval(const Mesh_geometry& g, double phi0, double tol = -1.0) {
  const bool binding_only = tol >= 0.0;
  Sweep s;
  for (int i = 0;; ++i) { // the meshing pairs, from the first position where any pair meshes
    try {
      s.c = g.find_partner_sum(phi0 + i * g.p1 / 8.0);
      break;
    } catch (const Error&) {
      if (i == 7) throw;
    }
  }
  const double h = g.p1 / 32.0;
  // A position with tooth 0 of gear 1 in contact, nearest phi0.
  double start = 0;
  bool ok = false;
  for (int i = 0; i <= 48 && !ok; ++i)
    for (int sg : {1, -1}) {
      const double phi = phi0 + sg * i * h;
      if (g.in_contact(0, s.c, phi, tol, binding_only)) { start = phi; ok = true; break; }
      if (i == 0) break;
    }
  if (!ok) {
    // A contact interval narrower than the scan step: between a position where the pair would
    // touch with an edge on the entering side (gear 1's root end or gear 2's tip) and one on the
    // leaving side (or where it no longer overlaps), the pair touches on both profiles, if
    // anywhere; bisect for it.
    // With phi increasing (against the drive) a pair meets: no overlap, the leaving edge (gear
    // 1's tip or gear 2's root end), contact on both profiles, the entering edge (gear 1's root
    // end or gear 2's tip), no overlap: an order -1 / 0 / +1 to bisect on, no overlap counting
    // as the end of the bracket it is on.
    auto order = [&](double phi, int none) {
      const Touch t = g.touch(0, s.c, phi);
      if (!t.valid) return none;
      if (t.interior) return 0;
      return t.t1 <= 0.0 || t.t2 >= 1.0 ? -1 : 1;
    };
    for (int i = -48; i < 48 && !ok; ++i) {
      double a = phi0 + i * h, b = a + h;
      const bool a_none = !g.touch(0, s.c, a).valid, b_none = !g.touch(0, s.c, b).valid;
      if (a_none && b_none) continue;
      const int none = a_none ? -1 : 1; // which end the non-overlapping positions are on
      const int oa = order(a, -1), ob = order(b, 1);
      if (!(oa < 0 && ob > 0)) continue;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (a + b);
        const int om = order(mid, none);
        if (om == 0) {
          if (g.in_contact(0, s.c, mid, tol, binding_only)) { start = mid; ok = true; }
          break;
        }
        (om < 0 ? a : b) = mid;
      }
    }
    if (!ok) return s;
  }
  s.found = true;
  s.k1 = 0;
  auto edge = [&](double dir) {
    double in = start, out = start;
    const double step = g.p1 / 16.0;
    for (int i = 1; i <= 16 * 4; ++i) {
      out = start + dir * i * step;
      if (!g.in_contact(0, s.c, out, tol, binding_only)) break;
      in = out;
    }
    for (int it = 0; it < 48; ++it) {
      const double mid = 0.5 * (in + out);
      (g.in_contact(0, s.c, mid, tol, binding_only) ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  s.lo = edge(-1.0);
  s.hi = edge(+1.0);
  return s;
}

double pitch_rotation_or(const Tooth& g1, const Tooth& g2, double a, double fallback) {
  try { return rotation_at_pitch_point(g1, g2, a); } catch (const Error&) { return fallback; }
}

struct Backlash { double angle = 0, lever = 0; };

// `sums`: the meshing pairs' index sums (drive, coast) when known (they do not change with the
// centre distance), else found here.
Backlash backlash_at(const Pair_views& v, double phi, std::array<int, 2>* sums = nullptr, bool known = false) {
  const int cd = known ? (*sums)[0] : v.drive.find_partner_sum(phi), cc = known ? (*sums)[1] : v.coast.find_partner_sum(-phi);
  if (sums) *sums = {cd, cc};
  const double r2d = v.drive.binding(cd, phi);
  // Coast: the mirrored pair at -phi; its gear 2 rotation r' is -r in the real pair.
  double bestv = invalid;
  Touch bt;
  const int j0 = static_cast<int>(std::lround(phi / v.coast.p1));
  for (int j = j0 - 3; j <= j0 + 3; ++j) {
    const Touch t = v.coast.touch(j, cc - j, -phi);
    if (t.value > bestv) { bestv = t.value; bt = t; }
  }
  if (r2d <= invalid || bestv <= invalid) throw Error("no flank pair meshes");
  const double r2c = -bestv;
  const double p2 = v.drive.p2;
  double d = std::fmod(r2c - r2d, p2);
  // The coast touch is known modulo the pitch; interference beyond a quarter pitch cannot
  // occur above the tip/root limit, while a large backlash may exceed half a pitch.
  if (d > 0.75 * p2) d -= p2;
  if (d <= -0.25 * p2) d += p2;
  Backlash b;
  b.angle = d;
  b.lever = std::abs(cross(bt.world - v.coast.O2, normalized(bt.normal)));
  return b;
}

void check_teeth(const Tooth& g1, const Tooth& g2, double a) {
  if (!(a > 0.0)) throw Error("centre_distance = " + mm(a) + ": must be positive");
  if (g1.teeth < 1 || g2.teeth < 1) throw Error("pair analysis: both gears need their number of teeth");
}

double tip_root_limit(const Tooth& g1, const Tooth& g2) {
  return std::max(g1.tip_radius + g2.root_radius, g2.tip_radius + g1.root_radius);
}

std::string range_text(const Centre_distance_range& r) {
  std::string s;
  if (std::isnan(r.max_contact_ratio_one))
    s = "no centre distance gives a contact ratio of at least 1 (it is " + fmt(r.contact_ratio_at_min, 4) + " at " + mm(r.min) + ")";
  else
    s = "centre distances from " + mm(r.min) + " to " + mm(r.max_contact_ratio_one) + " mesh with a contact ratio of at least 1";
  if (!std::isnan(r.max_meshing))
    s += "; from " + mm(r.min) + " to " + mm(r.max_meshing) + " the active profiles meet at all";
  s += " (the tip circles overlap up to " + mm(r.max_tips) + ", the tips reach the other root circle below " + mm(r.tip_root_limit) + ")";
  return s;
}

// Root of f(x) = target for f increasing on [lo, hi]; f may be NaN (undefined) towards hi,
// which counts as above the target. Illinois regula falsi while both ends are defined,
// bisection otherwise and every eighth step.
template <class F> double solve_increasing(F f, double lo, double hi, double target, double xtol) {
  double flo = f(lo) - target, fhi = f(hi) - target;
  if (flo >= 0.0) return lo;
  if (fhi < 0.0) return hi;
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > xtol; ++it) {
    double x = 0.5 * (lo + hi);
    if (std::isfinite(flo) && std::isfinite(fhi) && it % 8 != 7) {
      const double xs = lo - flo * (hi - lo) / (fhi - flo);
      if (xs > lo && xs < hi) x = xs;
    }
    const double fx = f(x) - target;
    if (fx < 0.0) {
      lo = x; flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else { // above, or undefined
      hi = x; fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

double involute_ratio(double ra1, double rb1, double ra2, double rb2, double a, double alpha_w, double pb) {
  return (std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) - a * std::sin(alpha_w)) / pb;
}

} // namespace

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

Pair_analysis analyse_pair(const Tooth& g1, const Tooth& g2, double a, const Pair_analysis_options& o) {
  check_teeth(g1, g2, a);
  if (!(o.allowed_interference >= 0.0))
    throw Error("allowed interference = " + mm(o.allowed_interference) + ": must be zero or positive");
  const std::string at = "centre_distance = " + mm(a) + ": ";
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
  Pair_analysis r;
  r.centre_distance = a;
  const int z1 = g1.teeth, z2 = g2.teeth;
  r.operating_pitch_radius1 = a * z1 / (z1 + z2);
  r.operating_pitch_radius2 = a * z2 / (z1 + z2);
  const Pair_views v(g1, g2, a);
  const double p1 = 2 * pi / z1;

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

  // Both sides: operating pressure angle, contact ratio.
  for (int s = 0; s < 2; ++s) {
    Side_analysis& S = r.side[s];
    const Flank f = s == drive_side ? right_flank : left_flank;
    const double rb1 = g1.base_radius[f], rb2 = g2.base_radius[f];
    const bool involute = !g1.from_points && !g2.from_points && rb1 > 0 && rb2 > 0;
    if (involute) {
      const double c = (rb1 + rb2) / a;
      if (c >= 1.0)
        throw Error(at + "smaller than the sum of the base radii (" + mm(rb1 + rb2) + ", " +
                    (s == drive_side ? "right" : "left") + " flanks): the involutes cannot mesh");
      const double aw = std::acos(c);
      S.operating_pressure_angle_deg = deg(aw);
      const double pb = 2 * pi * rb1 / z1;
      if (std::abs(pb - 2 * pi * rb2 / z2) > 1e-9 * pb)
        r.warnings.push_back(std::string("the base pitches of the ") + (s == drive_side ? "right" : "left") + " flanks differ (" +
                             mm(pb) + " and " + mm(2 * pi * rb2 / z2) + "): the involutes are not conjugate");
      S.contact_ratio_tip_circles = involute_ratio(ra1, rb1, ra2, rb2, a, aw, pb);
      // Path of contact on the line of action, from T1 (gear 1's base tangent point).
      const double T = a * std::sin(aw);
      const double rf1 = std::max(g1.form_radius[f], rb1), rf2 = std::max(g2.form_radius[f], rb2);
      const double start = std::max(std::sqrt(rf1 * rf1 - rb1 * rb1), T - std::sqrt(ra2 * ra2 - rb2 * rb2));
      const double end = std::min(std::sqrt(ra1 * ra1 - rb1 * rb1), T - std::sqrt(rf2 * rf2 - rb2 * rb2));
      S.contact_ratio_active = std::max(0.0, end - start) / pb;
    }
    const double phi_s = s == drive_side ? phi : -phi;
    Sweep sw;
    try {
      sw = contact_interval(v.side(static_cast<Mesh_side>(s)), phi_s);
    } catch (const Error&) {
      sw.found = false;
    }
    if (!sw.found) {
      if (s == coast_side) {
        r.warnings.push_back("the coast (left) flanks never touch on their profiles at this centre distance");
        continue;
      }
      throw Error(at + "the active profiles of the right flanks never meet (the tips reach only the other gear's fillets "
                  "or miss its flanks); " + range_text(centre_distance_range(g1, g2, o.allowed_interference)));
    }
    S.contact_ratio = (sw.hi - sw.lo) / p1;
    try {
      const Sweep su = contact_interval(v.side(static_cast<Mesh_side>(s)), phi_s, o.contact_tolerance);
      S.contact_ratio_unloaded = su.found ? (su.hi - su.lo) / p1 : 0.0;
    } catch (const Error&) {
      S.contact_ratio_unloaded = 0.0;
    }
    S.tooth1 = sw.k1;
    S.tooth2 = sw.c - sw.k1;
    S.contact_start_rotation1 = s == drive_side ? sw.lo : -sw.hi;
    S.contact_end_rotation1 = s == drive_side ? sw.hi : -sw.lo;
  }
  if (r.side[drive_side].contact_ratio < 1.0) {
    r.contact_ratio_below_one = true;
    r.warnings.push_back("the transverse contact ratio of the right (drive) flanks is " + fmt(r.side[drive_side].contact_ratio, 4) +
                         " < 1: the mesh is not continuous (between pairs the load passes through a tip edge); "
                         "increase the addendum or reduce centre_distance");
  }
  if (r.side[coast_side].contact_ratio > 0 && r.side[coast_side].contact_ratio < 1.0)
    r.warnings.push_back("the transverse contact ratio of the left (coast) flanks is " + fmt(r.side[coast_side].contact_ratio, 4) + " < 1");

  const Side_analysis& D = r.side[drive_side];
  if (!pitch_on_profile)
    throw Error(at + "the operating pitch circle (radius " + mm(r.operating_pitch_radius1) + " on gear 1) misses gear 1's right profile (radii " +
                mm(norm(g1.curve(Boundary_curve::right_profile).end())) + " to " + mm(norm(g1.curve(Boundary_curve::right_profile).start())) +
                "), so no pair touches at the pitch point; tooth 0 meshes for gear-1 rotations from " + fmt(deg(D.contact_start_rotation1)) +
                " to " + fmt(deg(D.contact_end_rotation1)) + " deg: give one of those as the position ([refinement] rotation)");

  // Backlash or interference.
  std::array<int, 2> sums{};
  const Backlash b = backlash_at(v, phi, &sums);
  r.backlash_angle2 = b.angle;
  r.backlash_circumferential = b.angle * r.operating_pitch_radius2;
  r.backlash_normal = b.angle * b.lever;
  // Within the contact tolerance the coast flanks touch (zero backlash), not interfere.
  if (r.backlash_normal < -o.allowed_interference - o.contact_tolerance * b.lever) {
    const Centre_distance_range cr = centre_distance_range(g1, g2, o.allowed_interference);
    throw Error(at + "the coast (left) flanks interfere by " + mm(-r.backlash_normal) +
                " along the line of action when the drive flanks touch; use a centre distance of at least " + mm(cr.min) +
                (o.allowed_interference > 0 ? " (" + mm(o.allowed_interference) + " interference allowed)" : std::string(" (zero backlash)")) +
                ", thin the teeth (thinning), or allow the interference explicitly");
  }
  {
    // Zero-backlash distance: only the bisection of the range (not the contact ratio limit).
    const double lo0 = tip_root_limit(g1, g2), hi0 = ra1 + ra2, span = hi0 - lo0;
    auto j = [&](double aa) {
      try {
        const Pair_views va(g1, g2, aa);
        std::array<int, 2> s2 = sums;
        const Backlash bb = backlash_at(va, pitch_rotation_or(g1, g2, aa, phi), &s2, true);
        return bb.angle * bb.lever;
      } catch (const Error&) {
        return pair_analysis_nan;
      }
    };
    const double lo = lo0 + 1e-9 * span;
    r.zero_backlash_centre_distance = !(j(lo) < 0) ? lo0 : solve_increasing(j, lo, hi0 - 1e-9 * span, 0.0, 1e-10 * span);
  }

  // The contacts at the position: the tooth contact analysis the FE model uses.
  Contact_result c;
  try {
    c = tooth_contact_analysis(g1, g2, a, phi, o.contact_tolerance);
  } catch (const Error&) {
    c.contacts.clear();
  }
  r.rotation1 = phi;
  r.rotation2 = c.rotation2;
  bool any_on_profiles = false;
  for (const Contact_point& cp : c.contacts) {
    Pair_contact pc;
    pc.point = cp;
    const double d = 1e-9;
    pc.on_profiles = cp.t1 > d && cp.t1 < 1 - d && cp.t2 > d && cp.t2 < 1 - d;
    any_on_profiles = any_on_profiles || pc.on_profiles;
    pc.curvature1 = flank_signed_curvature(g1, Boundary_curve::right_profile, cp.t1);
    pc.curvature2 = flank_signed_curvature(g2, Boundary_curve::right_profile, cp.t2);
    const Vec2 n = rotate(g1.curve(Boundary_curve::right_profile).left_normal(cp.t1), phi - cp.tooth1 * p1);
    pc.lever1 = std::abs(cross(cp.world, n));
    pc.lever2 = std::abs(cross(cp.world - Vec2{0.0, a}, n));
    pc.pressure_angle_deg = deg(std::acos(std::clamp(pc.lever1 / norm(cp.world), -1.0, 1.0)));
    r.contacts.push_back(pc);
  }
  if (!any_on_profiles) {
    const Side_analysis& S = D;
    // Tooth 0 (k1 = tracked tooth) is in contact for rotations [start, end] + k * pitch.
    const double k = std::floor((phi - S.contact_start_rotation1) / p1);
    const double s0 = S.contact_start_rotation1 + k * p1, e0 = S.contact_end_rotation1 + k * p1;
    throw Error(std::string(o.at_pitch_point ? "at the pitch point (" : "at ") + "rotation of gear 1 = " + fmt(deg(phi)) +
                (o.at_pitch_point ? " deg)" : " deg") + ": no tooth pair touches on its profiles there (" +
                (c.contacts.empty() ? std::string("no contact at all") : std::string("only an edge touches")) +
                "); tooth pairs mesh for gear-1 rotations from " + fmt(deg(s0)) + " to " + fmt(deg(e0)) + " deg (repeating every " +
                fmt(deg(p1)) + " deg; contact ratio " + fmt(S.contact_ratio, 4) + "): give a rotation in that range as the position ([refinement] rotation)");
  }
  return r;
}

Iso6336_root_stress iso6336_root_stress(const Tooth& tooth, Flank loaded, double t, double Fn, double b) {
  if (!(Fn >= 0.0)) throw Error("ISO 6336-3 root stress: the normal force " + fmt(Fn) + " N must be zero or positive");
  if (!(b > 0.0)) throw Error("ISO 6336-3 root stress: facewidth = " + mm(b) + " must be positive");
  const Flank other = loaded == right_flank ? left_flank : right_flank;
  const Boundary_curve fil_l = loaded == right_flank ? Boundary_curve::right_fillet : Boundary_curve::left_fillet;
  const Boundary_curve fil_o = loaded == right_flank ? Boundary_curve::left_fillet : Boundary_curve::right_fillet;
  const Boundary_curve prof = loaded == right_flank ? Boundary_curve::right_profile : Boundary_curve::left_profile;
  Iso6336_root_stress r;
  const double tl = iso6336_fillet_t(tooth, loaded), to = iso6336_fillet_t(tooth, other);
  r.tension_point = tooth.curve(fil_l).point(tl);
  r.compression_point = tooth.curve(fil_o).point(to);
  const Vec2 PL = loaded == right_flank ? r.compression_point : r.tension_point;
  const Vec2 PR = loaded == right_flank ? r.tension_point : r.compression_point;
  const Vec2 chord = PR - PL;
  r.s_Fn = norm(chord);
  const Vec2 e = chord / r.s_Fn, n = perp_left(e); // n towards the tip
  const Vec2 M = (PL + PR) * 0.5;
  r.load_point = tooth.curve(prof).point(t);
  r.load_direction = -tooth.outward_normal(prof, t);
  // The load line Q + s d meets the mid-normal M + u n: u = h_F.
  const Vec2 Q = r.load_point, d = r.load_direction;
  const double den = cross(d, n);
  if (std::abs(den) < 1e-12)
    throw Error("ISO 6336-3 root stress: the load line at the flank point is parallel to the tooth centreline");
  r.h_F = cross(d, Q - M) / den;
  const double cos_Fen = std::abs(dot(d, e));
  r.alpha_Fen_deg = deg(std::acos(std::min(1.0, cos_Fen)));
  const double kappa = flank_signed_curvature(tooth, fil_l, tl);
  if (!(kappa < 0.0))
    throw Error(std::string("ISO 6336-3 root stress: the ") + (loaded == right_flank ? "right" : "left") +
                " fillet is not concave at its 30-degree point (curvature " + fmt(kappa) + " 1/mm): no fillet radius rho_F");
  r.rho_F = -1.0 / kappa;
  r.L = r.s_Fn / r.h_F;
  r.q_s = r.s_Fn / (2.0 * r.rho_F);
  r.q_s_in_range = r.q_s >= 1.0 && r.q_s < 8.0;
  r.Y_S = (1.2 + 0.13 * r.L) * std::pow(r.q_s, 1.0 / (1.21 + 2.3 / r.L));
  r.normal_force = Fn;
  r.bending_moment = Fn * cos_Fen * r.h_F;
  r.sigma_F0 = 6.0 * r.bending_moment / (b * r.s_Fn * r.s_Fn) * r.Y_S;
  if (tooth.module > 0.0 && tooth.base_radius[loaded] > 0.0) {
    const double m = tooth.module, alpha_n = std::acos(tooth.base_radius[loaded] / tooth.pitch_radius);
    r.Y_F = 6.0 * (r.h_F / m) * cos_Fen / ((r.s_Fn / m) * (r.s_Fn / m) * std::cos(alpha_n));
    r.tangential_force = Fn * std::cos(alpha_n);
  }
  return r;
}

} // namespace gearquad
