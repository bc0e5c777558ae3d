#include "gearquad/smoothing.h"
#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"
#include "detail/smoothing_node.h"
#include "detail/smoothing_global.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace gearquad {
namespace {

using detail::node_smoothing::Local;
using detail::node_smoothing::Node_faces;
using detail::node_smoothing::inf;

// The relative index (0 node, 1 P1, 2 P2, 3 P3) of the first largest of v (relative order) in
// the face's own corner order, as Node_faces::gradient picks it.
int first_largest_in_face_order(const double v[4], int kv) {
  int best = 0;
  double m = -1;
  for (int k = 0; k < 4; ++k) {
    const double c = v[(k - kv + 4) % 4];
    if (c > m) { m = c; best = k; }
  }
  return (best - kv + 4) % 4;
}

// Node_faces::gradient for the paper's objective (power 1, f_O alone), the same doubles with
// fewer instructions: the active corner is the only one equal to the largest value (then the
// order does not matter); only ties, or no value above -1 (all NaN), take the face-order search.
// The objective's term, max(0, values) there, is max(m, 0) (NaN values are skipped by both).
template <bool with_objective>
Vec2 gradient_fo(const Node_faces& NF, const Vec2& x, double* objective) {
  Vec2 g{0, 0};
  double s = 0;
  for (int i = 0; i < NF.n; ++i) {
    const Node_faces::Face& F = NF.f[i];
    const Node_faces::Corners C = NF.corners(F, x);
    const double v[4] = {C.c0, C.c1, F.opp, C.c3};
    double m = -1;
    for (double c : v) if (c > m) m = c;
    if (with_objective) s += m > 0 ? m : 0.0;
    const int ties = (v[0] == m) + (v[1] == m) + (v[2] == m) + (v[3] == m);
    const int r = ties != 1 ? first_largest_in_face_order(v, F.kv) : v[0] == m ? 0 : v[1] == m ? 1 : v[2] == m ? 2 : 3;
    Vec2 fa, fb;
    if (r == 0 && C.J0 > 0) {
      NF.corner_gradient(C.u, C.w, C.uu, C.ww, C.g12_0, C.J0, 1.0, &fa, &fb);
      g += -(fa + fb);
    } else if (r == 1 && C.J1 > 0) {
      NF.corner_gradient(F.A1, C.bu, F.A1A1, C.uu, C.g12_1, C.J1, 1.0, nullptr, &fb);
      g += fb;
    } else if (r == 3 && C.J3 > 0) {
      NF.corner_gradient(C.aw, F.B3, C.ww, F.B3B3, C.g12_3, C.J3, 1.0, &fa, nullptr);
      g += fa;
    }
  }
  if (with_objective) *objective = s / NF.n;
  return g / NF.n;
}

// NF.gradient(x, objective), by gradient_fo for the paper's objective.
Vec2 node_gradient(const Node_faces& NF, const Vec2& x, double* objective = nullptr) {
  if (NF.corner_sum || NF.power != 1) return NF.gradient(x, objective);
  return objective ? gradient_fo<true>(NF, x, objective) : gradient_fo<false>(NF, x, nullptr);
}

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
  // Only the sliding nodes (on the boundary) have a Slide: slide_at gives its index.
  std::vector<Slide> slides;
  std::vector<int> slide_at(nv, -1);
  auto slide = [&](std::size_t v) -> Slide& { return slides[slide_at[v]]; };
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
    slide_at[v.idx()] = static_cast<int>(slides.size());
    slides.push_back({b.curve, b.tooth, b.t, lo, hi, curve_slot(b.tooth, b.curve)});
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
      Slide& s = slide(v.idx());
      s.lo = 0; s.hi = 1;
      for (auto h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
        if (!m.is_border(m.edge(h))) continue;
        const std::size_t w = m.source(h).idx();
        const double tn = kind[w] == 2 ? slide(w).t : M.boundary[m.source(h)].t;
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
      if (kind[vi] == 1) G = node_gradient(NF, x, &f0); else f0 = NF.objective(x);
      if (!(f0 > 0) || !std::isfinite(f0)) continue;
      if (kind[vi] == 1) {
        if (!(norm(G) * h > 1e-14 * f0)) continue; // stationary
        // Hessian by forward differences of the analytic gradient, symmetrized.
        const double e = 1e-7 * h;
        const Vec2 gx = node_gradient(NF, x + Vec2{e, 0}), gy = node_gradient(NF, x + Vec2{0, e});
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
        Slide& s = slide(vi);
        const Curve& c = curves[s.slot];
        const double length = c.length();
        auto at = [&](double t) { return c.point(t); };
        // One sample gives the point and the tangent (the same values as point(t), tangent(t)).
        auto dfdt = [&](double t) { const Curve_sample cs = c.sample(t); return dot(node_gradient(NF, cs.point), cs.tangent) * length; };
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
  // The global phase (power >= 2; sweeps = 0 still means no smoothing): L-BFGS over the free
  // nodes whose neighbourhood moved in the last sweep; the others are at their local optimum.
  if (o.power >= 2 && o.global_steps > 0 && o.sweeps > 0) {
    // The sweeps' node-to-face lists are not needed any more: their memory goes before the
    // global phase's (its peak is the command's at 10^6 elements).
    std::vector<int>().swap(adj);
    std::vector<int>().swap(count);
    std::vector<char>().swap(moved);
    detail::Global_problem gp{faces, pos, std::vector<char>(nv, 0), o.power};
    for (std::size_t v = 0; v < nv; ++v) gp.moves[v] = kind[v] == 1 && dirty[v];
    const detail::Global_result gr = detail::smooth_global(gp, o.global_steps, o.global_tolerance);
    rep.global_steps_done = gr.iterations;
    double s = 0, mx = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) { const double q = L.face_oddy(static_cast<int>(f), -1, {}); s += q; mx = std::max(mx, q); }
    rep.oddy_avg_global = faces.empty() ? 0 : s / faces.size();
    rep.oddy_max_global = mx;
  }
  for (Vertex_index v : m.vertices()) {
    if (!kind[v.idx()]) continue;
    m.point(v) = Point_3(pos[v.idx()].x, pos[v.idx()].y, 0.0);
    if (kind[v.idx()] == 2) M.boundary[v].t = slide(v.idx()).t;
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

} // namespace gearquad
