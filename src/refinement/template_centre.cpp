// Placement of template centres (refinement/assembly.cpp, refinement/transitions.cpp): on a
// strongly skewed, curved or stretched element the patch map's centre can leave a piece
// non-convex or below the shape floor (mesh_checks.h), though the element itself is valid. The
// centre is used by the template's pieces only, so it can be moved without touching any
// neighbour. A piece is valid (all four corners turn left) exactly when the centre lies strictly
// left of three lines through its other nodes, so the centres that keep every piece valid form
// a convex polygon, the kernel: it is computed in exact rationals, a point strictly inside it
// is the start, and a search that never leaves the kernel (exact tests) raises the smallest
// scaled Jacobian, then lowers the largest f_O. An empty kernel, or a best point below the floor,
// is reported for the caller to change the template (transitions.cpp).
#include "detail/refiner.h"
#include "detail/exact.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>

namespace gearquad::detail {
namespace {

struct Qpoint { mpq_class x, y; };

// Side of p from the directed line a->b (positive: left), exact.
mpq_class side(const Qpoint& a, const Qpoint& b, const Qpoint& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// The convex polygon `poly` cut to the closed left side of a->b (Sutherland-Hodgman, exact).
std::vector<Qpoint> clip(const std::vector<Qpoint>& poly, const Qpoint& a, const Qpoint& b) {
  std::vector<Qpoint> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Qpoint& p = poly[i];
    const Qpoint& q = poly[(i + 1) % n];
    const mpq_class sp = side(a, b, p), sq = side(a, b, q);
    if (sp >= 0) out.push_back(p);
    if ((sp > 0 && sq < 0) || (sp < 0 && sq > 0)) {
      const mpq_class t = sp / (sp - sq);
      out.push_back({p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t});
    }
  }
  return out;
}

mpq_class twice_area(const std::vector<Qpoint>& poly) {
  mpq_class a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Qpoint& p = poly[i];
    const Qpoint& q = poly[(i + 1) % poly.size()];
    a += p.x * q.y - p.y * q.x;
  }
  return a;
}

struct Evaluation {
  bool valid = false;
  double sj = -1, ratio = 0, oddy = 0;
};

// The pieces with the centre at x.
Evaluation evaluate(const Template_pieces& T, const Vec2* x) {
  Evaluation e;
  e.valid = true;
  e.sj = 1;
  e.ratio = 1;
  for (int p = 0; p < T.count; ++p) {
    std::array<Vec2, 4> q = T.q[p];
    if (x) q[T.at[p]] = *x;
    e.valid = e.valid && quad_is_positive(q);
    double lo = 1e300, hi = 0;
    for (int k = 0; k < 4; ++k) {
      const Vec2 u = q[(k + 1) % 4] - q[k], v = q[(k + 3) % 4] - q[k];
      const double l = norm(u) * norm(v);
      e.sj = std::min(e.sj, l > 0 ? cross(u, v) / l : -1.0);
      lo = std::min(lo, norm(u));
      hi = std::max(hi, norm(u));
    }
    e.ratio = std::min(e.ratio, hi > 0 ? lo / hi : 0.0);
    e.oddy = std::max(e.oddy, quad_oddy(q));
  }
  return e;
}

Evaluation evaluate(const Template_pieces& T, const Vec2& x) { return evaluate(T, &x); }

// Template pieces are held to twice the floor: smoothing moves their nodes afterwards, and a
// piece made just above the floor was measured to end below it (0.0505 -> 0.041 on a stretched
// element after 10 sweeps).
bool meets_floor(const Evaluation& e) {
  return e.valid && e.sj >= 2 * scaled_jacobian_floor && e.ratio >= edge_ratio_floor;
}

// What the search lowers (valid points only): the shortfall of the smallest scaled Jacobian
// below half (an angle of 30 degrees), far above any f_O, then the largest f_O.
double cost(const Evaluation& e) {
  return 1e6 * std::max(0.0, 0.5 - e.sj) + e.oddy;
}

// A point strictly inside the kernel (every piece valid there), or false when the kernel is
// empty or too thin for a double inside it.
bool kernel_point(const Template_pieces& T, Vec2& out) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int p = 0; p < T.count; ++p)
    for (int k = 0; k < 4; ++k)
      if (k != T.at[p]) {
        x0 = std::min(x0, T.q[p][k].x); x1 = std::max(x1, T.q[p][k].x);
        y0 = std::min(y0, T.q[p][k].y); y1 = std::max(y1, T.q[p][k].y);
      }
  // The pieces tile the element, so the centre lies within the box of its other nodes.
  std::vector<Qpoint> poly{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  auto Q = [](const Vec2& v) { return Qpoint{v.x, v.y}; };
  for (int p = 0; p < T.count && poly.size() >= 3; ++p) {
    const auto& q = T.q[p];
    const int i = T.at[p];
    const Vec2 &m2 = q[(i + 2) % 4], &m1 = q[(i + 3) % 4], &p1 = q[(i + 1) % 4];
    poly = clip(poly, Q(m2), Q(m1)); // the turn before the centre
    poly = clip(poly, Q(p1), Q(m1)); // the turn at the centre
    poly = clip(poly, Q(p1), Q(m2)); // the turn after it
  }
  if (poly.size() < 3 || twice_area(poly) <= 0) return false;
  mpq_class sx = 0, sy = 0;
  for (const Qpoint& p : poly) { sx += p.x; sy += p.y; }
  out = {mpq_class(sx / static_cast<long>(poly.size())).get_d(), mpq_class(sy / static_cast<long>(poly.size())).get_d()};
  return evaluate(T, out).valid; // rounding can leave a kernel thinner than a double's spacing
}

} // namespace

Centre_fit fit_template_centre(const Template_pieces& T, const Vec2& start, bool until_floor) {
  Centre_fit fit;
  fit.at = start;
  const Evaluation e0 = evaluate(T, start);
  fit.meets_floor = meets_floor(e0);
  fit.valid = e0.valid;
  fit.scaled_jacobian = e0.sj;
  if (fit.meets_floor) return fit;
  Vec2 x;
  if (!kernel_point(T, x)) return fit; // no centre makes every piece valid
  Evaluation best = evaluate(T, x);
  if (e0.valid && cost(e0) < cost(best)) { x = start; best = e0; }
  auto done = [&] { return until_floor && meets_floor(best); };
  double size = 0;
  for (int p = 0; p < T.count; ++p)
    for (int k = 0; k < 4; ++k) if (k != T.at[p]) size = std::max(size, norm(T.q[p][k] - x));
  // Compass search inside the kernel, the step halved when no direction improves.
  static const double dir[8][2] = {{1, 0}, {0.7071, 0.7071}, {0, 1}, {-0.7071, 0.7071},
                                   {-1, 0}, {-0.7071, -0.7071}, {0, -1}, {0.7071, -0.7071}};
  double step = 0.25 * size;
  for (int it = 0; it < 400 && step > 1e-9 * size && !done(); ++it) {
    Vec2 bx = x;
    Evaluation be = best;
    for (const auto& d : dir) {
      const Vec2 y = x + Vec2{d[0], d[1]} * step;
      const Evaluation ey = evaluate(T, y);
      if (ey.valid && cost(ey) < cost(be)) { be = ey; bx = y; }
    }
    if (cost(be) < cost(best)) { best = be; x = bx; } else step *= 0.5;
  }
  fit.at = x;
  fit.moved = true;
  fit.valid = true;
  fit.meets_floor = meets_floor(best);
  fit.scaled_jacobian = best.sj;
  return fit;
}

bool pieces_meet_floor(const Template_pieces& T) { return meets_floor(evaluate(T, nullptr)); }

int template_layout(const Cell& c, Template_choice tc, std::array<std::array<Dyadic, 4>, 4>& d, std::array<int, 4>& at) {
  const std::uint32_t s = ONE >> c.level, h = s / 2, u0 = c.i * s, v0 = c.j * s;
  const Dyadic cor[4] = {{u0, v0}, {u0 + s, v0}, {u0 + s, v0 + s}, {u0, v0 + s}};
  const Dyadic mid[4] = {{u0 + h, v0}, {u0 + s, v0 + h}, {u0 + h, v0 + s}, {u0, v0 + h}};
  const Dyadic O{u0 + h, v0 + h};
  if (tc.kind == 3) {
    const int e = tc.corner;
    d[0] = {cor[e], mid[e], mid[(e + 2) % 4], cor[(e + 3) % 4]};
    d[1] = {mid[e], cor[(e + 1) % 4], cor[(e + 2) % 4], mid[(e + 2) % 4]};
    at = {-1, -1, -1, -1};
    return 2;
  }
  if (tc.kind == 2) {
    for (int k = 0; k < 4; ++k) { d[k] = {cor[k], mid[k], O, mid[(k + 3) % 4]}; at[k] = 2; }
    return 4;
  }
  const int k = tc.corner;
  d[0] = {cor[k], mid[k], O, mid[(k + 3) % 4]};
  d[1] = {mid[k], cor[(k + 1) % 4], cor[(k + 2) % 4], O};
  d[2] = {O, cor[(k + 2) % 4], cor[(k + 3) % 4], mid[(k + 3) % 4]};
  at = {2, 3, 0, 0};
  return 3;
}

Template_pieces template_pieces(Refiner& r, int ci, Template_choice tc) {
  Template_pieces T;
  std::array<std::array<Dyadic, 4>, 4> d;
  T.count = template_layout(r.cells[ci], tc, d, T.at);
  const auto cn = r.corner_nodes(r.cells[ci]);
  const Cell& c = r.cells[ci];
  std::array<std::uint32_t, 4> U, V;
  r.corners(c, U, V);
  // Corners are the leaf's nodes; midpoints and the centre are looked up, or computed where
  // they are no nodes yet (creating them would mark the edges split: transitions.cpp).
  auto point = [&](const Dyadic& p) {
    for (int q = 0; q < 4; ++q) if (p[0] == U[q] && p[1] == V[q]) return r.pos[cn[q]];
    if (const int* id = r.node_of.find(r.key_of(c.face, p[0], p[1]))) return r.pos[*id];
    return r.tfi_point(c.face, p[0], p[1]);
  };
  for (int p = 0; p < T.count; ++p)
    for (int k = 0; k < 4; ++k) T.q[p][k] = point(d[p][k]);
  return T;
}

} // namespace gearquad::detail
