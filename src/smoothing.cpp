#include "gearquad/smoothing.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"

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

// The faces around one node while it is being moved: the other corners do not move, so their
// points and the corner opposite the node (whose f_O does not involve it) are taken once. Every
// value is computed by the same expressions, in the same order, as face by face from the mesh.
struct Node_faces {
  struct Face { Vec2 p[4]; int kv = 0; double opp = 0; };
  std::vector<Face> f;
  int n = 0;
  int power = 1; // the objective is the mean of f_O^power over the faces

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

  void set(const Local& L, const int* fs, int count, int v) {
    n = count;
    if (f.size() < static_cast<std::size_t>(n)) f.resize(n);
    for (int i = 0; i < n; ++i) {
      const auto& q = L.faces[fs[i]];
      Face& F = f[i];
      F.kv = 0;
      for (int k = 0; k < 4; ++k) { if (q[k] == v) F.kv = k; else F.p[k] = L.pos[q[k]]; }
      const int k = (F.kv + 2) % 4;
      F.opp = oddy_corner(F.p[(k + 1) % 4] - F.p[k], F.p[(k + 3) % 4] - F.p[k]);
    }
  }
  // f_O of face i with the node at x.
  double face_oddy(int i, const Vec2& x) const {
    const Face& F = f[i];
    Vec2 p[4] = {F.p[0], F.p[1], F.p[2], F.p[3]};
    p[F.kv] = x;
    const int ko = (F.kv + 2) % 4;
    double m = 0;
    for (int k = 0; k < 4; ++k) m = std::max(m, k == ko ? F.opp : oddy_corner(p[(k + 1) % 4] - p[k], p[(k + 3) % 4] - p[k]));
    return m;
  }
  double objective(const Vec2& x) const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += pw(face_oddy(i, x));
    return s / n;
  }
  // objective(x) < f0. The partial sums of non-negative terms never decrease (rounding is
  // monotone), so once one reaches f0 the whole sum does: the same answer, earlier.
  bool objective_below(const Vec2& x, double f0) const {
    double s = 0;
    for (int i = 0; i < n; ++i) {
      s += pw(face_oddy(i, x));
      if (!(s / n < f0)) return false;
    }
    return s / n < f0;
  }
  // Gradient of the objective with respect to the node (the active corner of each face).
  // With `objective`, also the objective there (the same corner values, summed as objective()).
  Vec2 gradient(const Vec2& x, double* objective = nullptr) const {
    Vec2 g{0, 0};
    double s = 0;
    for (int i = 0; i < n; ++i) {
      const Face& F = f[i];
      Vec2 p[4] = {F.p[0], F.p[1], F.p[2], F.p[3]};
      const int kv = F.kv, ko = (kv + 2) % 4;
      p[kv] = x;
      int best = 0;
      double m = -1;
      double fm = 0;
      for (int k = 0; k < 4; ++k) {
        const double c = k == ko ? F.opp : oddy_corner(p[(k + 1) % 4] - p[k], p[(k + 3) % 4] - p[k]);
        if (c > m) { m = c; best = k; }
        fm = std::max(fm, c);
      }
      s += pw(fm);
      const double w = power == 1 ? 1.0 : dpw(fm);
      const int k = best, n1 = (k + 1) % 4, n2 = (k + 3) % 4;
      if (kv != k && kv != n1 && kv != n2) continue;
      const Vec2 a = p[n1] - p[k], b = p[n2] - p[k];
      const double g11 = dot(a, a), g22 = dot(b, b), g12 = dot(a, b), J = cross(a, b);
      if (!(J > 0)) continue;
      const double N = (g11 - g22) * (g11 - g22) + 4 * g12 * g12;
      const Vec2 dNa = a * (4 * (g11 - g22)) + b * (8 * g12), dNb = b * (-4 * (g11 - g22)) + a * (8 * g12);
      const Vec2 dJa{b.y, -b.x}, dJb{-a.y, a.x};
      const double i2 = 1.0 / (2 * J * J), i3 = N / (J * J * J);
      const Vec2 fa = (dNa * i2 - dJa * i3) * w, fb = (dNb * i2 - dJb * i3) * w;
      if (kv == k) g += -(fa + fb);
      else if (kv == n1) g += fa;
      else g += fb;
    }
    if (objective) *objective = s / n;
    return g / n;
  }
  bool all_positive(const Vec2& x) const {
    for (int i = 0; i < n; ++i) {
      const Face& F = f[i];
      std::array<Vec2, 4> p{F.p[0], F.p[1], F.p[2], F.p[3]};
      p[F.kv] = x;
      // A corner whose cross product clearly exceeds the rounding bound turns left; only
      // the doubtful ones go to the exact predicate.
      bool sure = true;
      for (int k = 0; k < 4 && sure; ++k) {
        const Vec2 a = p[(k + 1) % 4] - p[k], b = p[(k + 3) % 4] - p[k];
        const double c = cross(a, b), bound = 1e-12 * (std::abs(a.x * b.y) + std::abs(a.y * b.x));
        if (c <= bound) sure = false;
      }
      if (!sure && !quad_is_positive(p)) return false;
    }
    return true;
  }
};

} // namespace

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
  if (o.power < 1 || o.power > 16) throw Error("smoothing power = " + std::to_string(o.power) + ": must be within 1..16");
  NF.power = o.power;
  auto stats = [&] {
    double s = 0, mx = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) { const double q = L.face_oddy(static_cast<int>(f), -1, {}); s += q; mx = std::max(mx, q); }
    rep.oddy_avg.push_back(faces.empty() ? 0 : s / faces.size());
    rep.oddy_max.push_back(mx);
  };
  stats();
  // A node whose element neighbourhood did not move during the last sweep is at its local
  // optimum already: only nodes near a move are revisited.
  std::vector<char> dirty(nv, 1), moved(nv, 0);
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
      NF.set(L, fs, n, v);
      // Free nodes: the gradient at x comes with the objective there (needed first).
      double f0;
      Vec2 G{0, 0};
      if (kind[vi] == 1) G = NF.gradient(x, &f0); else f0 = NF.objective(x);
      if (!(f0 > 0) || !std::isfinite(f0)) continue;
      // Local length scale: the shortest edge at the node.
      double h = inf;
      for (int i = 0; i < n; ++i) for (int w : faces[fs[i]]) if (w != v) h = std::min(h, norm(pos[w] - x));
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
        double alpha = 1.0;
        const double cap = 0.5 * h / std::max(norm(step), 1e-300); // never jump past neighbours
        if (cap < alpha) alpha = cap;
        for (int it = 0; it < 30; ++it, alpha *= 0.5) {
          const Vec2 y = x + step * alpha;
          if (NF.objective_below(y, f0) && NF.all_positive(y)) {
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
        double alpha = 1.0;
        for (int it = 0; it < 30; ++it, alpha *= 0.5) {
          double t = s.t + alpha * step;
          t = std::clamp(t, s.lo + 0.1 * (s.t - s.lo), s.hi - 0.1 * (s.hi - s.t));
          const Vec2 y = at(t);
          if (NF.objective_below(y, f0) && NF.all_positive(y)) {
            max_move = std::max(max_move, norm(y - x) / h);
            pos[vi] = y;
            s.t = t;
            moved[vi] = 1;
            break;
          }
        }
      }
    }
    // Sliding neighbours' t-ranges follow the nodes that moved.
    if (o.boundary == Boundary_motion::slide)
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
  for (Vertex_index v : m.vertices()) {
    if (!kind[v.idx()]) continue;
    m.point(v) = Point_3(pos[v.idx()].x, pos[v.idx()].y, 0.0);
    if (kind[v.idx()] == 2) M.boundary[v].t = slide[v.idx()].t;
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

} // namespace gearquad
