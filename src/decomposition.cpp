#include "gearquad/decomposition.h"
#include "gearquad/base_mesh.h"
#include "gearquad/error.h"
#include "detail/cgal_compat.h"
#include "detail/exact.h"

#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace gearquad {
namespace {

using BC = Boundary_curve;

// Patches in Fig. 2b; corners counter-clockwise from computational (0,0). Sides are
// bottom, right, top, left with the curve they lie on and whether they run against it.
const std::array<Patch, 8> patch_table = {{
    {'A', {3, 10, 9, 1}, {{{18, false}, {15, true}, {4, false}, {3, true}}}},
    {'B', {10, 4, 2, 9}, {{{19, false}, {6, true}, {5, false}, {15, true}}}},
    {'C', {11, 13, 10, 3}, {{{20, false}, {16, true}, {18, false}, {2, true}}}},
    {'D', {13, 12, 4, 10}, {{{21, false}, {7, true}, {19, false}, {16, true}}}},
    {'E', {14, 13, 11, 5}, {{{22, false}, {20, true}, {1, true}, {9, true}}}},
    {'F', {13, 15, 6, 12}, {{{23, false}, {10, true}, {8, false}, {21, false}}}},
    {'G', {7, 16, 13, 14}, {{{13, false}, {17, true}, {22, false}, {11, true}}}},
    {'H', {16, 8, 15, 13}, {{{14, false}, {12, true}, {23, false}, {17, true}}}},
}};

// c_k = [start, end] point ids.
const std::array<std::array<int, 2>, 24> curve_ends = {{
    {0, 0},   {11, 5},  {3, 11},  {1, 3},   {1, 9},   {9, 2},   {2, 4},   {4, 12},  {12, 6},
    {5, 14},  {6, 15},  {14, 7},  {15, 8},  {7, 16},  {16, 8},  {9, 10},  {10, 13}, {13, 16},
    {3, 10},  {10, 4},  {11, 13}, {13, 12}, {14, 13}, {13, 15},
}};

// Intersection of the line through p with direction u and the axis Y_L (x = 0).
Vec2 meet_axis(const Vec2& p, const Vec2& u, const char* what) {
  using namespace detail;
  const K::Line_2 line(to_cgal(p), K::Vector_2(u.x, u.y));
  const K::Line_2 axis(K::Point_2(0, 0), K::Point_2(0, 1));
  const auto hit = CGAL::intersection(line, axis);
  if (hit) {
    if (const K::Point_2* q = detail::get_if<K::Point_2>(*hit)) return {0.0, q->y()};
  }
  throw Error(std::string("the normal at ") + what + " is parallel to the tooth axis Y_L: the decomposition needs it to cross the axis");
}

// Unit tangent of c at t, least-squares fitted (x and y quadratic in the arc length) to 65 points
// of the window [t0, t1] of c around t: the tangent of a tooth from points, where the spline's
// own tangent follows the last point spacing and 2 um of noise on points 50 um apart turned the
// normal at P3 by 0.04 rad, moved Q10 by up to 74 um and changed the counts by 20 %.
Vec2 fitted_tangent(const Curve& c, double t, double t0, double t1) {
  const int m = 64;
  const double L = c.length();
  const Vec2 o = c.point(t);
  double S[5] = {0, 0, 0, 0, 0}, X[3] = {0, 0, 0}, Y[3] = {0, 0, 0};
  for (int k = 0; k <= m; ++k) {
    const double tk = t0 + (t1 - t0) * k / m, u = (tk - t) * L;
    const Vec2 p = c.point(tk) - o;
    double uk = 1;
    for (int e = 0; e < 5; ++e, uk *= u) S[e] += uk;
    X[0] += p.x; X[1] += p.x * u; X[2] += p.x * u * u;
    Y[0] += p.y; Y[1] += p.y * u; Y[2] += p.y * u * u;
  }
  // Normal equations of p = c0 + c1 u + c2 u^2; the tangent is (c1x, c1y), by Cramer's rule (the
  // common factor 1 / det A, positive for a Gram matrix, drops out in the normalization).
  const double A[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
  auto det3 = [](const double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  auto slope = [&](const double* b) {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[i][j] = j == 1 ? b[i] : A[i][j];
    return det3(M);
  };
  const Vec2 tan{slope(X), slope(Y)};
  const double n = norm(tan);
  return n > 0 && dot(tan, c.tangent(t)) > 0 ? tan / n : c.tangent(t);
}

// The left normal used for the auxiliary points: the curve's own on analytic teeth (the paper's
// steps, bit for bit), the fitted one on teeth from points, over a fifth of the curve.
Vec2 construction_normal(const Tooth& tooth, const Curve& c, double t) {
  if (!tooth.from_points) return c.left_normal(t);
  const double w = 0.2;
  const double t0 = std::max(0.0, std::min(t - 0.5 * w, 1.0 - w)), t1 = std::min(1.0, t0 + w);
  return perp_left(fitted_tangent(c, t, t0, t1));
}

// The smallest of side * x along c (side -1: the left fillet's distance from the axis Y_L): the
// samples bracket each local minimum, bisection on the sign of the tangent's x (the derivative)
// then finds it to rounding, so a neck between two samples is not missed by a sample's spacing.
double smallest_half_width(const Curve& c, double side) {
  const int n = 256;
  std::vector<double> v(n + 1);
  for (int i = 0; i <= n; ++i) v[i] = side * c.point(static_cast<double>(i) / n).x;
  double best = *std::min_element(v.begin(), v.end());
  for (int i = 1; i < n; ++i) {
    if (!(v[i] <= v[i - 1] && v[i] <= v[i + 1])) continue;
    double a = (i - 1.0) / n, b = (i + 1.0) / n;
    if (!(side * c.tangent(a).x < 0 && side * c.tangent(b).x > 0)) continue;
    for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
      const double m = 0.5 * (a + b);
      (side * c.tangent(m).x < 0 ? a : b) = m;
    }
    best = std::min(best, side * c.point(0.5 * (a + b)).x);
  }
  return best;
}

// The fillets' smallest half-widths from the tooth axis (left, right): the neck below the
// tooth, negative where a fillet passes beyond the axis.
std::pair<double, double> neck_half_widths(const Tooth& t) {
  return {smallest_half_width(t.curve(BC::left_fillet), -1.0), smallest_half_width(t.curve(BC::right_fillet), 1.0)};
}

// A neck below 0.15 module (a tooth from points: 1/15 of its height, the same for a standard
// tooth) leaves no room for the patches below the fillets (Q11-Q13 crowd together, patch E
// folds or crosses an auxiliary curve); robustness_sweep.py confirms it with its own trochoid.
double neck_limit(const Tooth& t) { return t.module > 0 ? 0.15 * t.module : (t.tip_radius - t.root_radius) / 15.0; }

// Refuses a pinched tooth before any auxiliary point is placed: whether patches E-H fold
// depends on the counts, the neck does not.
void refuse_pinched(const Tooth& t) {
  const auto [left, right] = neck_half_widths(t);
  const double limit = neck_limit(t);
  if (!(left > 0 && right > 0)) {
    // An asymmetric neck off the axis: Y_L, on which c15-c17 and Q10, Q13, Q16 lie, leaves the
    // tooth there, whatever its width (seed 21's z 6 with 14/27 deg: -0.021 + 0.184 m).
    char b[320];
    std::snprintf(b, sizeof b, "the %s fillet passes %.4g mm beyond the tooth axis Y_L (smallest half-widths %.4g + %.4g mm)",
                  left <= 0 ? "left" : "right", -std::min(left, right), left, right);
    throw Error("decomposition: the tooth is pinched off its axis: " + std::string(b) +
                "; the decomposition's inner curves run along that axis, so it cannot mesh this tooth: raise the profile "
                "shift or the number of teeth, or lower the fillet radius");
  }
  if (left + right >= limit) return;
  char b[320];
  std::snprintf(b, sizeof b,
                "%.4g mm (the fillets' smallest half-widths from the tooth axis %.4g + %.4g mm), below the %.4g mm "
                "(%s) the patches below the fillets need",
                left + right, left, right, limit, t.module > 0 ? "0.15 module" : "1/15 of the tooth height");
  throw Error("decomposition: the tooth is pinched: its undercut fillets leave a neck of " + std::string(b) +
              "; such a tooth cannot be meshed by the decomposition (nor carry load): raise the profile shift or "
              "the number of teeth, or lower the fillet radius");
}

// Steps i-vii of §2.1 with Q11, Q12 at the fillet parameters s11, s12 (the paper: 0.5, 0.5).
// guarded_at (0..1, or negative for the band's nearer end): where the guard below puts Q13 in
// its band when it fires; the paper's steps, which do not fire it, ignore it.
// q13_at: Q13 placed there instead (the search for a spine off the axis below), every curve
// from it built as usual.
Decomposition place_points(const Tooth& t, double s11, double s12, double guarded_at = -1.0,
                           const Vec2* q13_at = nullptr) {
  Decomposition d;
  d.q11_parameter = s11;
  d.q12_parameter = s12;
  auto& X = d.points;
  for (int i = 1; i <= 8; ++i) X[i] = t.P[i];
  const Curve& LF = t.curve(BC::left_fillet);
  const Curve& RF = t.curve(BC::right_fillet);
  // i. Q9 in the middle of the top land.
  X[9] = t.curve(BC::top_land).point(0.5);
  // ii. Normals at P3 and P4 from the profile curves; their crossings with Y_L; Q10 between.
  const Vec2 u3 = construction_normal(t, t.curve(BC::left_profile), 1.0);
  const Vec2 u4 = construction_normal(t, t.curve(BC::right_profile), 1.0);
  d.P3p = meet_axis(X[3], u3, "P3");
  d.P4p = meet_axis(X[4], u4, "P4");
  X[10] = (d.P3p + d.P4p) * 0.5;
  // iii-iv. Q11, Q12 in the middle of the fillets; their normals meet Y_L at Q11', Q12'.
  X[11] = LF.point(s11);
  X[12] = RF.point(s12);
  d.Q11p = meet_axis(X[11], construction_normal(t, LF, s11), "Q11");
  d.Q12p = meet_axis(X[12], construction_normal(t, RF, s12), "Q12");
  X[13] = (d.Q11p + d.Q12p) * 0.5;
  // v-vi. d_A and Q14, Q15 on the rim sides.
  d.d_A = 0.5 * (norm(X[3] - X[10]) + norm(X[4] - X[10]));
  const double Lrim_l = t.curve(BC::left_rim_side).length(), Lrim_r = t.curve(BC::right_rim_side).length();
  if (!(d.d_A < Lrim_l) || !(d.d_A < Lrim_r))
    throw Error("the rim is too thin for the decomposition: d_A = " + std::to_string(d.d_A) +
                " mm is not shorter than the rim side (" + std::to_string(std::min(Lrim_l, Lrim_r)) +
                " mm); lower rim_inner_radius");
  const double tl = d.d_A / Lrim_l, tr = d.d_A / Lrim_r;
  X[14] = t.curve(BC::left_rim_side).point(tl);
  X[15] = t.curve(BC::right_rim_side).point(tr);
  // vii. Q16 where Y_L meets the bottom rim (the rim arc is symmetric about Y_L).
  X[16] = t.curve(BC::bottom_rim).point(0.5);
  // Guard (not in the paper): when the middle of a fillet lies on a long root-circle arc its
  // normal is radial and Q11'/Q12' fall towards the gear centre, below the rim. Keep Q13 on
  // Y_L between the rim-side points and Q10, a tenth of that span away from either end.
  {
    const double y_rim = std::max(X[14].y, X[15].y), span = X[10].y - y_rim;
    const double lo = y_rim + 0.1 * span, hi = X[10].y - 0.1 * span;
    if (span > 0 && (X[13].y < lo || X[13].y > hi)) {
      X[13].y = guarded_at >= 0 ? lo + guarded_at * (hi - lo) : std::clamp(X[13].y, lo, hi);
      d.q13_guarded = true;
    }
  }
  if (q13_at) X[13] = *q13_at;

  auto on = [&](int c, BC bc, double t0, double t1) {
    d.on_boundary[c] = {static_cast<int>(bc), t0, t1};
    d.curves[c] = t.curve(bc).sub(t0, t1);
  };
  on(1, BC::left_fillet, s11, 1.0);
  on(2, BC::left_fillet, 0.0, s11);
  on(3, BC::left_profile, 0.0, 1.0);
  on(4, BC::top_land, 0.0, 0.5);
  on(5, BC::top_land, 0.5, 1.0);
  on(6, BC::right_profile, 0.0, 1.0);
  on(7, BC::right_fillet, 0.0, s12);
  on(8, BC::right_fillet, s12, 1.0);
  on(9, BC::left_rim_side, 0.0, tl);
  on(10, BC::right_rim_side, 0.0, tr);
  on(11, BC::left_rim_side, tl, 1.0);
  on(12, BC::right_rim_side, tr, 1.0);
  on(13, BC::bottom_rim, 0.0, 0.5);
  on(14, BC::bottom_rim, 0.5, 1.0);
  d.ends = curve_ends;
  for (int c = 15; c <= 23; ++c) {
    const Vec2 a = X[curve_ends[c][0]], b = X[curve_ends[c][1]];
    if (a == b) throw Error("curve c" + std::to_string(c) + " has coincident ends " + point_name(curve_ends[c][0]) +
                            " and " + point_name(curve_ends[c][1]) + ": the decomposition degenerates");
    d.curves[c] = Curve::line(a, b);
  }
  return d;
}

// The checks: sampled curves with their ends replaced by the exact shared points.
void check_patches(const Decomposition& d) {
  const auto& X = d.points;
  const int ns = 48;
  std::array<std::vector<Vec2>, 24> poly;
  for (int c = 1; c <= 23; ++c) {
    poly[c] = d.curves[c].polyline(d.curves[c].piece_count() > 1 || c <= 14 ? ns : 1);
    poly[c].front() = X[curve_ends[c][0]];
    poly[c].back() = X[curve_ends[c][1]];
  }
  using namespace detail;
  for (int a = 1; a <= 23; ++a)
    for (int b = a + 1; b <= 23; ++b) {
      int shared = -1;
      for (int ea : curve_ends[a])
        for (int eb : curve_ends[b])
          if (ea == eb) shared = ea;
      for (std::size_t i = 0; i + 1 < poly[a].size(); ++i) {
        const Segment_2 sa(to_cgal(poly[a][i]), to_cgal(poly[a][i + 1]));
        for (std::size_t j = 0; j + 1 < poly[b].size(); ++j) {
          const Segment_2 sb(to_cgal(poly[b][j]), to_cgal(poly[b][j + 1]));
          if (!CGAL::do_intersect(sa, sb)) continue;
          if (shared > 0) {
            const Point_2 s = to_cgal(X[shared]);
            const bool a_at = sa.source() == s || sa.target() == s;
            const bool b_at = sb.source() == s || sb.target() == s;
            if (a_at && b_at) {
              // Touching at the shared point only: not collinear overlapping.
              const auto other_a = sa.source() == s ? sa.target() : sa.source();
              const auto other_b = sb.source() == s ? sb.target() : sb.source();
              if (!(CGAL::collinear(s, other_a, other_b) &&
                    CGAL::angle(other_a, s, other_b) == CGAL::ACUTE))
                continue;
            }
          }
          const std::string where = "curve c" + std::to_string(a) + " crosses curve c" + std::to_string(b) + " (near " +
                                    std::to_string(poly[a][i].x) + ", " + std::to_string(poly[a][i].y) + ")";
          throw Error("decomposition: " + where + "; the auxiliary points Q9-Q16 do not split this tooth into valid patches");
        }
      }
    }
  for (const Patch& p : patch_table) {
    std::vector<Point_2> loop;
    for (int s = 0; s < 4; ++s) {
      const Patch_side ps = p.sides[s];
      // Walk the loop counter-clockwise: bottom and right forwards, top and left backwards.
      const bool forward = (s < 2) != ps.reversed;
      const auto& pl = poly[ps.curve];
      for (std::size_t i = 0; i + 1 < pl.size(); ++i) loop.push_back(to_cgal(forward ? pl[i] : pl[pl.size() - 1 - i]));
    }
    if (!CGAL::is_simple_2(loop.begin(), loop.end(), K()))
      throw Error(std::string("decomposition: patch ") + p.name + " is not a simple polygon");
    if (CGAL::orientation_2(loop.begin(), loop.end(), K()) != CGAL::COUNTERCLOCKWISE)
      throw Error(std::string("decomposition: patch ") + p.name + " is inverted (its corners run clockwise)");
  }
}


} // namespace

const std::array<Patch, 8>& patches() { return patch_table; }

std::string point_name(int id) {
  return (id <= 8 ? "P" : "Q") + std::to_string(id);
}

double patch_map_quality(const Decomposition& d, int n) {
  double q = 1.0;
  std::vector<Vec2> g(static_cast<std::size_t>(n + 1) * (n + 1));
  auto sj = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    const Vec2 u = b - a, v = c - a;
    const double l = norm(u) * norm(v);
    return l > 0 ? (u.x * v.y - u.y * v.x) / l : -1.0;
  };
  for (int pi = 0; pi < 8; ++pi) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) g[j * (n + 1) + i] = patch_point(d, pi, static_cast<double>(i) / n, static_cast<double>(j) / n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec2 &a = g[j * (n + 1) + i], &b = g[j * (n + 1) + i + 1], &c = g[(j + 1) * (n + 1) + i + 1],
                   &e = g[(j + 1) * (n + 1) + i];
        q = std::min({q, sj(a, b, e), sj(b, c, a), sj(c, e, b), sj(e, a, c)});
      }
  }
  return q;
}

namespace {

// Below this smallest scaled Jacobian of the patch maps (sampled, patch_map_quality) Q11 and Q12
// are searched along the fillets. The paper's steps give 0.75 on its tooth; on strongly undercut
// pinions (z 6-8, x < -0.4) whose fillets leave a neck above the pinch limit, Q11 and Q12 sit at
// the neck, their normals are horizontal and Q13 falls at the neck's height: the straight c22/c23
// from there to the rim sides then run along the fillets' flaring lower halves and patches E/F
// nearly fold (map quality -0.002 .. 0.057 on seed 7's three, folded base meshes).
constexpr double search_below_quality = 0.15;

// Q11 and Q12 further down the fillets put Q13 below the neck (their normals then point down
// towards the axis): a search over the fillet parameters, symmetric first, then each side around
// the best, keeping the placement whose patch maps are best.
Decomposition search_fillet_points(const Tooth& t, Decomposition d, double q) {
  auto attempt = [&](double s11, double s12) {
    try {
      Decomposition e = place_points(t, s11, s12);
      const double qe = patch_map_quality(e, 12);
      if (qe > q) { q = qe; d = std::move(e); }
    } catch (const Error&) { // a normal parallel to the axis: not a candidate
    }
  };
  for (int k = 2; k <= 18; ++k) attempt(0.05 * k, 0.05 * k);
  const double b11 = d.q11_parameter, b12 = d.q12_parameter;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const double s11 = b11 + 0.05 * i, s12 = b12 + 0.05 * j;
      if ((i || j) && s11 > 0.05 && s11 < 0.95 && s12 > 0.05 && s12 < 0.95) attempt(s11, s12);
    }
  return d;
}

// Where the guard fires, its band's nearer end is no better a place for Q13 than any other:
// the fillets' normals say nothing there (cycloidal tooth: Q13 clamped a tenth above the
// rim-side points, patches C-F tall and thin, base f_O 10.6 in E). Q13 goes where the patch
// maps are best (patch_map_quality, the search's measure), over 21 heights of the band.
Decomposition place_guarded_q13(const Tooth& t, Decomposition d) {
  double q = patch_map_quality(d, 12);
  for (int k = 0; k <= 20; ++k) {
    try {
      Decomposition e = place_points(t, d.q11_parameter, d.q12_parameter, 0.05 * k);
      const double qe = patch_map_quality(e, 12);
      if (qe > q) { q = qe; d = std::move(e); }
    } catch (const Error&) { // coincident curve ends: not a candidate
    }
  }
  return d;
}

// Where no fillet placement keeps the patch maps from nearly folding, the neck lies off the
// axis: an asymmetric undercut pinion (z 6-7, 24/12.6 deg) whose one fillet bulges to within
// 0.02 mm of Y_L leaves patch D or F a sliver between c16/c21 and that fillet at every nseg.
// Q13 then leaves the axis towards the neck's middle: the heights of its band times positions
// across the neck, keeping the best patch maps whose curves do not cross (check_patches).
Decomposition search_off_axis_q13(const Tooth& t, Decomposition d, double q) {
  const auto [left, right] = neck_half_widths(t);
  const auto& X = d.points;
  const double y_rim = std::max(X[14].y, X[15].y), span = X[10].y - y_rim;
  if (!(span > 0)) return d;
  std::vector<std::pair<double, Decomposition>> better;
  for (int h = 0; h <= 20; ++h)
    for (int w = 1; w <= 9; ++w) {
      const Vec2 at{-left + 0.1 * w * (left + right), y_rim + span * (0.1 + 0.04 * h)};
      try {
        Decomposition e = place_points(t, d.q11_parameter, d.q12_parameter, -1.0, &at);
        const double qe = patch_map_quality(e, 12);
        if (qe > q) better.emplace_back(qe, std::move(e));
      } catch (const Error&) { // coincident curve ends: not a candidate
      }
    }
  std::stable_sort(better.begin(), better.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto& [qe, e] : better) {
    try {
      check_patches(e);
      return std::move(e);
    } catch (const Error&) { // a curve crosses another: the next best
    }
  }
  return d;
}

Decomposition decompose(const Tooth& t, bool best_guarded_q13) {
  refuse_pinched(t);
  Decomposition d = place_points(t, 0.5, 0.5);
  if (best_guarded_q13 && d.q13_guarded) d = place_guarded_q13(t, std::move(d));
  if (double q = patch_map_quality(d, 12); q < search_below_quality) {
    d = search_fillet_points(t, std::move(d), q);
    if (q = patch_map_quality(d, 12); q < search_below_quality) d = search_off_axis_q13(t, std::move(d), q);
  }
  check_patches(d);
  return d;
}

} // namespace

Decomposition decompose_tooth(const Tooth& t) { return decompose(t, false); }

Decomposition decompose_tooth_automatic(const Tooth& t) { return decompose(t, true); }

} // namespace gearquad
