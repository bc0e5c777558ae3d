#include "gearquad/decomposition.h"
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

} // namespace

const std::array<Patch, 8>& patches() { return patch_table; }

std::string point_name(int id) {
  return (id <= 8 ? "P" : "Q") + std::to_string(id);
}

Decomposition decompose_tooth(const Tooth& t) {
  refuse_pinched(t);
  Decomposition d;
  auto& X = d.points;
  for (int i = 1; i <= 8; ++i) X[i] = t.P[i];
  const Curve& LF = t.curve(BC::left_fillet);
  const Curve& RF = t.curve(BC::right_fillet);
  // i. Q9 in the middle of the top land.
  X[9] = t.curve(BC::top_land).point(0.5);
  // ii. Normals at P3 and P4 from the profile curves; their crossings with Y_L; Q10 between.
  const Vec2 u3 = t.curve(BC::left_profile).left_normal(1.0);
  const Vec2 u4 = t.curve(BC::right_profile).left_normal(1.0);
  d.P3p = meet_axis(X[3], u3, "P3");
  d.P4p = meet_axis(X[4], u4, "P4");
  X[10] = (d.P3p + d.P4p) * 0.5;
  // iii-iv. Q11, Q12 in the middle of the fillets; their normals meet Y_L at Q11', Q12'.
  X[11] = LF.point(0.5);
  X[12] = RF.point(0.5);
  d.Q11p = meet_axis(X[11], LF.left_normal(0.5), "Q11");
  d.Q12p = meet_axis(X[12], RF.left_normal(0.5), "Q12");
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
      X[13].y = std::clamp(X[13].y, lo, hi);
      d.q13_guarded = true;
    }
  }

  auto on = [&](int c, BC bc, double t0, double t1) {
    d.on_boundary[c] = {static_cast<int>(bc), t0, t1};
    d.curves[c] = t.curve(bc).sub(t0, t1);
  };
  on(1, BC::left_fillet, 0.5, 1.0);
  on(2, BC::left_fillet, 0.0, 0.5);
  on(3, BC::left_profile, 0.0, 1.0);
  on(4, BC::top_land, 0.0, 0.5);
  on(5, BC::top_land, 0.5, 1.0);
  on(6, BC::right_profile, 0.0, 1.0);
  on(7, BC::right_fillet, 0.0, 0.5);
  on(8, BC::right_fillet, 0.5, 1.0);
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

  // Checks. Sampled curves with their ends replaced by the exact shared points.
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
  return d;
}

} // namespace gearquad
