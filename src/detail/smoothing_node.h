// gearquad internals: the faces around one node while the smoothing (smoothing.cpp) moves it:
// the node's local objective, its analytic gradient and the guards (orientation, shape floor).
#pragma once
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace gearquad::detail::node_smoothing {

constexpr double inf = std::numeric_limits<double>::infinity();

struct Local {
  // Faces are stored as 4 vertex indices in counter-clockwise order.
  const std::vector<std::array<int, 4>>& faces;
  std::vector<Vec2>& pos;

  // f_O of face f, with vertex v at x.
  double face_oddy(int f, int v, const Vec2& x) const {
    const auto& q = faces[f];
    Vec2 p[4];
    for (int k = 0; k < 4; ++k) p[k] = q[k] == v ? x : pos[q[k]];
    double m = 0;
    for (int k = 0; k < 4; ++k) m = std::max(m, oddy_corner(p[(k + 1) % 4] - p[k], p[(k + 3) % 4] - p[k]));
    return m;
  }
};

// Oddy's corner value from the corner's metric terms: oddy_corner's expressions, in its order.
inline double oddy_terms(double g11, double g22, double g12, double J) {
  if (!(J > 0.0)) return inf;
  const double d = g11 - g22;
  return (d * d + 4.0 * g12 * g12) / (2.0 * J * J);
}

// The faces around one node while it is being moved: the other corners do not move, so what
// depends on them only is taken once per node: their points, the corner opposite the node
// (whose f_O does not involve it), the two edges that do not touch the node and their squared
// lengths. Every value is computed by the same expressions, on the same operands, as corner by
// corner from the mesh (oddy_corner(p[k+1] - p[k], p[k+3] - p[k])), so the same doubles; a
// corner's squared edge length is shared with its neighbour corner's (dot(-u, -u) = dot(u, u)
// exactly).
struct Node_faces {
  // The face's corners after the node (P1), opposite (P2) and before it (P3), counter-clockwise.
  struct Face {
    Vec2 P1, P2, P3;
    Vec2 A1, B3;          // P2 - P1 (corner P1's first edge), P2 - P3 (corner P3's second edge)
    double A1A1 = 0, B3B3 = 0;
    double opp = 0;       // f_O of the corner at P2
    bool opp_sure = true; // the corner at P2 turns left clearly (all_positive's rounding bound)
    int kv = 0;           // the node's index among the face's corners
    mutable double fo_last = inf; // f_O at the last point term() took
  };
  // The three corners that move with the node x: their edge vectors and metric terms.
  struct Corners {
    Vec2 u, w;  // P1 - x, P3 - x: the node corner's edges
    Vec2 bu, aw; // x - P1 (corner P1's second edge), x - P3 (corner P3's first edge)
    double uu, ww;
    double c0, c1, c3; // f_O at the node, at P1, at P3
    double g12_0, J0, g12_1, J1, g12_3, J3;
  };
  std::vector<Face> f;
  int n = 0;
  int power = 1; // the objective is the mean of f_O^power over the faces
  // power >= 2: each face's term also sums its four corners' values^power. f_O (the largest
  // corner) alone is not smooth where two corners tie, and the node stops at such kinks with the
  // other corners left as they are; the corner sum gives every corner a say (measured on the
  // 13 meshes of bench/quality.py: f_O max and average lower on every one).
  bool corner_sum = false;

  double pw(double v) const {
    double r = v;
    for (int k = 1; k < power; ++k) r *= v;
    return r;
  }
  // d(v^power)/dv
  double dpw(double v) const {
    double r = power;
    for (int k = 1; k < power; ++k) r *= v;
    return r;
  }

  // The faces fs[0..count) around node v (at x); h: the shortest edge or diagonal from the node
  // to the faces' other corners (the node's length scale).
  void set(const Local& L, const int* fs, int count, int v, const Vec2& x, double& h) {
    n = count;
    if (f.size() < static_cast<std::size_t>(n)) f.resize(n);
    h = inf;
    for (int i = 0; i < n; ++i) {
      const auto& q = L.faces[fs[i]];
      Face& F = f[i];
      F.kv = 0;
      for (int k = 0; k < 4; ++k) if (q[k] == v) F.kv = k;
      F.P1 = L.pos[q[(F.kv + 1) % 4]];
      F.P2 = L.pos[q[(F.kv + 2) % 4]];
      F.P3 = L.pos[q[(F.kv + 3) % 4]];
      F.A1 = F.P2 - F.P1;
      F.B3 = F.P2 - F.P3;
      F.A1A1 = dot(F.A1, F.A1);
      F.B3B3 = dot(F.B3, F.B3);
      const Vec2 a = F.P3 - F.P2, b = F.P1 - F.P2;
      F.opp = oddy_corner(a, b);
      const double c = cross(a, b), bound = 1e-12 * (std::abs(a.x * b.y) + std::abs(a.y * b.x));
      F.opp_sure = c > bound;
      h = std::min(h, norm(F.P1 - x));
      h = std::min(h, norm(F.P2 - x));
      h = std::min(h, norm(F.P3 - x));
    }
    x0 = x;
  }
  Vec2 x0; // the node where set() found it
  // Face F with the node at x at or above both floors, by squares (no roots; the floors raised
  // by 1e-9 so that check_shape_floor's rounding agrees).
  static bool above_floor(const Face& F, const Vec2& x) {
    constexpr double sj2 = scaled_jacobian_floor * scaled_jacobian_floor * (1 + 1e-9);
    constexpr double r2 = edge_ratio_floor * edge_ratio_floor * (1 + 1e-9);
    const Vec2 p[4] = {x, F.P1, F.P2, F.P3};
    double shortest = inf, longest = 0;
    for (int c = 0; c < 4; ++c) {
      const Vec2 a = p[(c + 1) % 4] - p[c], b = p[(c + 3) % 4] - p[c];
      const double aa = dot(a, a), cr = cross(a, b);
      if (!(cr > 0) || !(cr * cr >= sj2 * aa * dot(b, b))) return false;
      shortest = std::min(shortest, aa);
      longest = std::max(longest, aa);
    }
    return shortest >= r2 * longest;
  }
  // The smallest scaled Jacobian and the edge ratio of face F with the node at x, as
  // check_shape_floor computes them.
  static Quad_shape shape(const Face& F, const Vec2& x) { return quad_shape({x, F.P1, F.P2, F.P3}); }
  // No face drops below its shape floor with the node at x (f_O alone lets a move that lowers
  // the node's mean squeeze one element's angle under the floor: two random designs, 0.021).
  // A face above the floor (mesh_checks.h) at x0 stays above it; one below gets no worse.
  // Called after objective_below(x) was true (every face's term taken at x): a corner of f_O
  // <= 100 has scaled Jacobian >= 1/sqrt(51) = 0.14 and its edges' ratio >= 0.070, so the face's
  // edges are within 0.0049 of each other, both far above the floors (0.05, 0.001).
  bool shape_ok(const Vec2& x) const {
    for (int i = 0; i < n; ++i) {
      if (f[i].fo_last <= 100.0 || above_floor(f[i], x)) continue;
      const Quad_shape now = shape(f[i], x), before = shape(f[i], x0);
      if (now.scaled_jacobian < std::min(scaled_jacobian_floor, before.scaled_jacobian) ||
          now.edge_ratio < std::min(edge_ratio_floor, before.edge_ratio))
        return false;
    }
    return true;
  }
  Corners corners(const Face& F, const Vec2& x) const {
    Corners C;
    C.u = F.P1 - x;
    C.w = F.P3 - x;
    C.bu = x - F.P1;
    C.aw = x - F.P3;
    C.uu = dot(C.u, C.u);
    C.ww = dot(C.w, C.w);
    C.g12_0 = dot(C.u, C.w);
    C.J0 = cross(C.u, C.w);
    C.c0 = oddy_terms(C.uu, C.ww, C.g12_0, C.J0);
    C.g12_1 = dot(F.A1, C.bu);
    C.J1 = cross(F.A1, C.bu);
    C.c1 = oddy_terms(F.A1A1, C.uu, C.g12_1, C.J1);
    C.g12_3 = dot(C.aw, F.B3);
    C.J3 = cross(C.aw, F.B3);
    C.c3 = oddy_terms(C.ww, F.B3B3, C.g12_3, C.J3);
    return C;
  }
  // f_O of face i with the node at x. std::max(m, c) keeps m when c is NaN and m never becomes
  // NaN, so the result is the exact maximum of 0 and the non-NaN values: any order gives it.
  double face_oddy(int i, const Vec2& x) const {
    const Corners C = corners(f[i], x);
    return std::max(std::max(std::max(std::max(0.0, C.c0), C.c1), f[i].opp), C.c3);
  }
  // Face i's term of the objective: f_O^power, with corner_sum plus each corner's value^power.
  // Keeps the face's f_O in fo_last (shape_ok).
  double term(int i, const Vec2& x) const {
    if (!corner_sum) return pw(f[i].fo_last = face_oddy(i, x));
    const Corners C = corners(f[i], x);
    const double m = std::max(std::max(std::max(std::max(0.0, C.c0), C.c1), f[i].opp), C.c3);
    f[i].fo_last = m;
    return pw(m) + (((pw(C.c0) + pw(C.c1)) + pw(f[i].opp)) + pw(C.c3));
  }
  double objective(const Vec2& x) const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += term(i, x);
    return s / n;
  }
  // objective(x) < f0. The partial sums of non-negative terms never decrease (rounding is
  // monotone), so once one reaches f0 the whole sum does: the same answer, earlier.
  bool objective_below(const Vec2& x, double f0) const {
    double s = 0;
    for (int i = 0; i < n; ++i) {
      s += term(i, x);
      if (!(s / n < f0)) return false;
    }
    return s / n < f0;
  }
  // d f_O(corner with edges a, b) / da and / db, times wt (power 1: wt = 1, not multiplied).
  void corner_gradient(const Vec2& a, const Vec2& b, double g11, double g22, double g12, double J, double wt,
                       Vec2* fa, Vec2* fb) const {
    const double N = (g11 - g22) * (g11 - g22) + 4 * g12 * g12;
    const double i2 = 1.0 / (2 * J * J), i3 = N / (J * J * J);
    if (fa) {
      const Vec2 dNa = a * (4 * (g11 - g22)) + b * (8 * g12);
      const Vec2 dJa{b.y, -b.x};
      *fa = dNa * i2 - dJa * i3;
      if (power != 1) *fa = *fa * wt;
    }
    if (fb) {
      const Vec2 dNb = b * (-4 * (g11 - g22)) + a * (8 * g12);
      const Vec2 dJb{-a.y, a.x};
      *fb = dNb * i2 - dJb * i3;
      if (power != 1) *fb = *fb * wt;
    }
  }
  // Gradient of the objective with respect to the node (the active corner of each face: the
  // first largest in the face's corner order). With `objective`, also the objective there (the
  // same corner values, summed as objective()).
  Vec2 gradient(const Vec2& x, double* objective = nullptr) const {
    Vec2 g{0, 0};
    double s = 0;
    for (int i = 0; i < n; ++i) {
      const Face& F = f[i];
      const Corners C = corners(F, x);
      // The corner values in the face's own order (node corner at kv), for the tie-breaking.
      double c[4];
      c[F.kv] = C.c0;
      c[(F.kv + 1) % 4] = C.c1;
      c[(F.kv + 2) % 4] = F.opp;
      c[(F.kv + 3) % 4] = C.c3;
      int best = 0;
      double m = -1;
      double fm = 0;
      for (int k = 0; k < 4; ++k) {
        if (c[k] > m) { m = c[k]; best = k; }
        fm = std::max(fm, c[k]);
      }
      const double wt = power == 1 ? 1.0 : dpw(fm);
      Vec2 fa, fb;
      if (corner_sum) {
        // Every corner that moves with the node, weighted by its own value (term()'s sum).
        s += pw(fm) + (((pw(C.c0) + pw(C.c1)) + pw(F.opp)) + pw(C.c3));
        if (C.J0 > 0) { corner_gradient(C.u, C.w, C.uu, C.ww, C.g12_0, C.J0, dpw(C.c0), &fa, &fb); g += -(fa + fb); }
        if (C.J1 > 0) { corner_gradient(F.A1, C.bu, F.A1A1, C.uu, C.g12_1, C.J1, dpw(C.c1), nullptr, &fb); g += fb; }
        if (C.J3 > 0) { corner_gradient(C.aw, F.B3, C.ww, F.B3B3, C.g12_3, C.J3, dpw(C.c3), &fa, nullptr); g += fa; }
      } else {
        s += pw(fm);
      }
      switch ((best - F.kv + 4) % 4) {
        case 0: // the node's own corner: both edges move with it
          if (!(C.J0 > 0)) break;
          corner_gradient(C.u, C.w, C.uu, C.ww, C.g12_0, C.J0, wt, &fa, &fb);
          g += -(fa + fb);
          break;
        case 1: // the corner at P1: its second edge ends at the node
          if (!(C.J1 > 0)) break;
          corner_gradient(F.A1, C.bu, F.A1A1, C.uu, C.g12_1, C.J1, wt, nullptr, &fb);
          g += fb;
          break;
        case 3: // the corner at P3: its first edge ends at the node
          if (!(C.J3 > 0)) break;
          corner_gradient(C.aw, F.B3, C.ww, F.B3B3, C.g12_3, C.J3, wt, &fa, nullptr);
          g += fa;
          break;
        default: break; // the opposite corner does not move with the node
      }
    }
    if (objective) *objective = s / n;
    return g / n;
  }
  bool all_positive(const Vec2& x) const {
    for (int i = 0; i < n; ++i) {
      const Face& F = f[i];
      // A corner whose cross product clearly exceeds the rounding bound turns left; only
      // the doubtful quads go to the exact predicate (the opposite corner's test is taken once).
      bool sure = F.opp_sure;
      auto clear = [&](const Vec2& a, const Vec2& b) {
        const double c = cross(a, b), bound = 1e-12 * (std::abs(a.x * b.y) + std::abs(a.y * b.x));
        return c > bound;
      };
      sure = sure && clear(F.P1 - x, F.P3 - x) && clear(F.A1, x - F.P1) && clear(x - F.P3, F.B3);
      if (sure) continue;
      std::array<Vec2, 4> p;
      p[F.kv] = x;
      p[(F.kv + 1) % 4] = F.P1;
      p[(F.kv + 2) % 4] = F.P2;
      p[(F.kv + 3) % 4] = F.P3;
      if (!quad_is_positive(p)) return false;
    }
    return true;
  }
};

} // namespace gearquad::detail::node_smoothing
