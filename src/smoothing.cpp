#include "gearquad/smoothing.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"
#include "detail/smoothing_global.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gearquad {
namespace {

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

} // namespace

double relaxation(const Smoothing_options& o) {
  if (o.relaxation != 0.0) return o.relaxation;
  return o.power >= 2 ? 1.7 : 1.0;
}

Smoothing_report smooth_oddy(Mesh& m, const Section& section, const Smoothing_options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.sweeps < 0) throw Error("smoothing sweeps = " + std::to_string(o.sweeps) + ": must be zero or more");
  Smoothing_report rep;
  const Gear_maps M = gear_maps(m, "smooth_oddy");
  const std::size_t nv = m.number_of_vertices() + m.number_of_removed_vertices();
  std::vector<Vec2> pos(nv);
  for (Vertex_index v : m.vertices()) pos[v.idx()] = {m.point(v).x(), m.point(v).y()};
  std::vector<std::array<int, 4>> faces;
  faces.reserve(m.number_of_faces());
  std::vector<int> count(nv + 1, 0);
  for (Face_index f : m.faces()) {
    std::array<int, 4> q{};
    int k = 0;
    for (Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k >= 4) throw Error("smoothing needs an all-quad mesh");
      q[k++] = static_cast<int>(v.idx());
    }
    if (k != 4) throw Error("smoothing needs an all-quad mesh");
    faces.push_back(q);
    for (int v : q) ++count[v + 1];
  }
  for (std::size_t i = 0; i < nv; ++i) count[i + 1] += count[i];
  std::vector<int> adj(count[nv]);
  {
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (std::size_t f = 0; f < faces.size(); ++f) for (int v : faces[f]) adj[fill[v]++] = static_cast<int>(f);
  }
  // Free and sliding nodes; sliding ones keep their curve and the t-range between neighbours.
  struct Slide { int curve = -1, tooth = 0; double t = 0, lo = 0, hi = 1; int slot = -1; };
  // The curves the sliding nodes move on, made (and rotated to their tooth) once, not per move.
  std::vector<Curve> curves;
  std::vector<std::pair<int, int>> curve_keys;
  auto curve_slot = [&](int tooth, int curve) {
    for (std::size_t i = 0; i < curve_keys.size(); ++i)
      if (curve_keys[i] == std::make_pair(tooth, curve)) return static_cast<int>(i);
    curve_keys.emplace_back(tooth, curve);
    curves.push_back(section.curve(tooth, static_cast<Boundary_curve>(curve)));
    return static_cast<int>(curves.size()) - 1;
  };
  std::vector<Slide> slide(nv);
  std::vector<char> kind(nv, 0); // 0 fixed, 1 free, 2 sliding
  for (Vertex_index v : m.vertices()) {
    if (o.is_constrained && o.is_constrained(v.idx())) continue; // the caller's constrained vertices stay
    if (!m.is_border(v, false)) { kind[v.idx()] = 1; ++rep.free_nodes; continue; }
    if (o.boundary != Boundary_motion::slide) continue;
    const Boundary_param b = M.boundary[v];
    if (b.curve < 0 || !(b.t > 0.0 && b.t < 1.0)) continue;
    // Both boundary neighbours on the same curve: the node is inside it.
    double lo = -1, hi = 2;
    bool ok = true;
    for (auto h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
      if (!m.is_border(m.edge(h))) continue;
      const Boundary_param nb = M.boundary[m.source(h)];
      const Boundary_tag tag = M.curve[m.edge(h)];
      if (tag.curve != b.curve || tag.tooth != b.tooth) { ok = false; break; }
      const double tn = nb.curve == b.curve ? nb.t : (norm(section.curve(b.tooth, static_cast<Boundary_curve>(b.curve)).start() -
                                                           Vec2{m.point(m.source(h)).x(), m.point(m.source(h)).y()}) < 1e-9 ? 0.0 : 1.0);
      if (tn < b.t) lo = std::max(lo, tn); else hi = std::min(hi, tn);
    }
    if (!ok || lo < 0 || hi > 1) continue;
    slide[v.idx()] = {b.curve, b.tooth, b.t, lo, hi, curve_slot(b.tooth, b.curve)};
    kind[v.idx()] = 2;
    ++rep.sliding_nodes;
  }
  Local L{faces, pos};
  Node_faces NF;
  if (!(o.relaxation == 0.0 || (o.relaxation >= 1.0 && o.relaxation < 2.0)))
    throw Error("smoothing relaxation = " + std::to_string(o.relaxation) + ": must be 0 (automatic) or within [1, 2)");
  if (o.global_steps < 0) throw Error("smoothing global_steps = " + std::to_string(o.global_steps) + ": must be zero or more");
  if (!(o.global_tolerance >= 0)) throw Error("smoothing global_tolerance = " + std::to_string(o.global_tolerance) + ": must be zero or more");
  if (o.power < 1 || o.power > 16) throw Error("smoothing power = " + std::to_string(o.power) + ": must be within 1..16");
  NF.power = o.power;
  NF.corner_sum = o.power >= 2; // power 1 stays the paper's objective, the average f_O at the node
  auto stats = [&] {
    double s = 0, mx = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) { const double q = L.face_oddy(static_cast<int>(f), -1, {}); s += q; mx = std::max(mx, q); }
    rep.oddy_avg.push_back(faces.empty() ? 0 : s / faces.size());
    rep.oddy_max.push_back(mx);
  };
  stats();
  // Sliding neighbours' t-ranges follow the nodes that moved.
  auto update_ranges = [&] {
    if (o.boundary != Boundary_motion::slide) return;
    for (Vertex_index v : m.vertices()) {
      if (kind[v.idx()] != 2) continue;
      Slide& s = slide[v.idx()];
      s.lo = 0; s.hi = 1;
      for (auto h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
        if (!m.is_border(m.edge(h))) continue;
        const std::size_t w = m.source(h).idx();
        const double tn = kind[w] == 2 ? slide[w].t : M.boundary[m.source(h)].t;
        if (M.boundary[m.source(h)].curve != s.curve && kind[w] != 2) continue;
        if (tn < s.t) s.lo = std::max(s.lo, tn); else s.hi = std::min(s.hi, tn);
      }
    }
  };
  // A node whose element neighbourhood did not move during the last sweep is at its local
  // optimum already: only nodes near a move are revisited.
  std::vector<char> dirty(nv, 1), moved(nv, 0);
  // Over-relaxation (SOR): the Newton step times omega first. One node's step to its own optimum
  // leaves its neighbours' errors, which Gauss-Seidel removes slowly; 1.7 reached in 10 sweeps
  // about what 25 plain sweeps reach (README, "Mesh quality"). Power 1 keeps the paper's step.
  const double omega = relaxation(o);
  // A step that fails the tests is tried at 1 (the plain Newton step), then halved.
  auto next_alpha = [](double a) { return a > 1.0 ? 1.0 : 0.5 * a; };
  for (int sweep = 0; sweep < o.sweeps; ++sweep) {
    double max_move = 0;
    std::fill(moved.begin(), moved.end(), 0);
    for (std::size_t vi = 0; vi < nv; ++vi) {
      if (!kind[vi] || !dirty[vi]) continue;
      const int v = static_cast<int>(vi);
      const int* fs = adj.data() + count[vi];
      const int n = count[vi + 1] - count[vi];
      if (n == 0) continue;
      const Vec2 x = pos[vi];
      double h; // local length scale: the shortest edge or diagonal at the node
      NF.set(L, fs, n, v, x, h);
      // Free nodes: the gradient at x comes with the objective there (needed first).
      double f0;
      Vec2 G{0, 0};
      if (kind[vi] == 1) G = NF.gradient(x, &f0); else f0 = NF.objective(x);
      if (!(f0 > 0) || !std::isfinite(f0)) continue;
      if (kind[vi] == 1) {
        if (!(norm(G) * h > 1e-14 * f0)) continue; // stationary
        // Hessian by forward differences of the analytic gradient, symmetrized.
        const double e = 1e-7 * h;
        const Vec2 gx = NF.gradient(x + Vec2{e, 0}), gy = NF.gradient(x + Vec2{0, e});
        double a = (gx.x - G.x) / e, d = (gy.y - G.y) / e;
        double b = 0.5 * ((gx.y - G.y) + (gy.x - G.x)) / e;
        // Positive definite: clamp the eigenvalues of [[a b][b d]].
        const double tr = 0.5 * (a + d), det = std::sqrt(std::max(0.0, 0.25 * (a - d) * (a - d) + b * b));
        double l1 = tr + det, l2 = tr - det;
        const double floor = std::max(std::abs(l1), std::abs(l2)) * 1e-3 + 1e-12;
        Vec2 e1 = std::abs(b) > 1e-300 ? normalized(Vec2{l1 - d, b}) : (a >= d ? Vec2{1, 0} : Vec2{0, 1});
        const Vec2 e2 = perp_left(e1);
        l1 = std::max(std::abs(l1), floor);
        l2 = std::max(std::abs(l2), floor);
        const Vec2 step = -(e1 * (dot(e1, G) / l1) + e2 * (dot(e2, G) / l2));
        double alpha = omega;
        const double cap = 0.5 * h / std::max(norm(step), 1e-300); // never jump past neighbours
        if (cap < alpha) alpha = cap;
        for (int it = 0; it < 30; ++it, alpha = next_alpha(alpha)) {
          const Vec2 y = x + step * alpha;
          if (NF.objective_below(y, f0) && NF.all_positive(y) && NF.shape_ok(y)) {
            pos[vi] = y;
            max_move = std::max(max_move, norm(y - x) / h);
            moved[vi] = 1;
            break;
          }
        }
      } else {
        Slide& s = slide[vi];
        const Curve& c = curves[s.slot];
        const double length = c.length();
        auto at = [&](double t) { return c.point(t); };
        // One sample gives the point and the tangent (the same values as point(t), tangent(t)).
        auto dfdt = [&](double t) { const Curve_sample cs = c.sample(t); return dot(NF.gradient(cs.point), cs.tangent) * length; };
        const double dt = 1e-6 * (s.hi - s.lo);
        const double g = dfdt(s.t);
        const double hh = (dfdt(std::min(s.hi, s.t + dt)) - dfdt(std::max(s.lo, s.t - dt))) / (2 * dt);
        double step = -g / std::max(std::abs(hh), 1e-12 * std::abs(g) + 1e-300);
        double alpha = omega;
        for (int it = 0; it < 30; ++it, alpha = next_alpha(alpha)) {
          double t = s.t + alpha * step;
          t = std::clamp(t, s.lo + 0.1 * (s.t - s.lo), s.hi - 0.1 * (s.hi - s.t));
          const Vec2 y = at(t);
          if (NF.objective_below(y, f0) && NF.all_positive(y) && NF.shape_ok(y)) {
            max_move = std::max(max_move, norm(y - x) / h);
            pos[vi] = y;
            s.t = t;
            moved[vi] = 1;
            break;
          }
        }
      }
    }
    update_ranges();
    std::fill(dirty.begin(), dirty.end(), 0);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& q = faces[f];
      if (moved[q[0]] || moved[q[1]] || moved[q[2]] || moved[q[3]])
        for (int w : q) dirty[w] = 1;
    }
    ++rep.sweeps_done;
    stats();
    if (max_move < o.tolerance) break;
  }
  // The global phase (power >= 2; sweeps = 0 still means no smoothing): L-BFGS over the nodes
  // whose neighbourhood moved in the last sweep, the others are at their local optimum already.
  if (o.power >= 2 && o.global_steps > 0 && o.sweeps > 0) {
    std::vector<detail::Global_slide> gs(nv);
    auto to_global = [&] {
      for (std::size_t v = 0; v < nv; ++v)
        if (kind[v] == 2) gs[v] = {&curves[slide[v].slot], slide[v].t, slide[v].lo, slide[v].hi};
    };
    to_global();
    detail::Global_problem gp{faces, pos, kind, gs, o.power, {}};
    gp.after_step = [&] {
      for (std::size_t v = 0; v < nv; ++v) if (kind[v] == 2) slide[v].t = gs[v].t;
      update_ranges();
      to_global();
    };
    const detail::Global_result gr = detail::smooth_global(gp, dirty, o.global_steps, o.global_tolerance);
    rep.global_steps_done = gr.iterations;
    double s = 0, mx = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) { const double q = L.face_oddy(static_cast<int>(f), -1, {}); s += q; mx = std::max(mx, q); }
    rep.oddy_avg_global = faces.empty() ? 0 : s / faces.size();
    rep.oddy_max_global = mx;
  }
  for (Vertex_index v : m.vertices()) {
    if (!kind[v.idx()]) continue;
    m.point(v) = Point_3(pos[v.idx()].x, pos[v.idx()].y, 0.0);
    if (kind[v.idx()] == 2) M.boundary[v].t = slide[v.idx()].t;
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

} // namespace gearquad
