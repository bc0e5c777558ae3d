#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "detail/exact.h"
#include "detail/side_work.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>

namespace gearquad {
namespace {

detail::Point_2 p2(const Point_3& p) { return {p.x(), p.y()}; }
Vec2 v2(const Point_3& p) { return {p.x(), p.y()}; }

} // namespace

bool quad_is_positive(const std::array<Vec2, 4>& q) {
  for (int k = 0; k < 4; ++k) {
    // The corner's determinant in doubles first: beyond 1e-12 of its terms' sum it is far past
    // its rounding (a few units of 1e-16 of that sum), so the corner turns left; the exact
    // predicate decides the rest, and sums near underflow or overflow (not finite).
    const Vec2& p = q[(k + 3) % 4];
    const double ax = q[k].x - p.x, ay = q[k].y - p.y, bx = q[(k + 1) % 4].x - p.x, by = q[(k + 1) % 4].y - p.y;
    const double terms = std::abs(ax * by) + std::abs(ay * bx);
    if (terms > 1e-280 && terms < 1e280 && ax * by - ay * bx > 1e-12 * terms) continue;
    if (CGAL::orientation(detail::to_cgal(p), detail::to_cgal(q[k]), detail::to_cgal(q[(k + 1) % 4])) != CGAL::LEFT_TURN)
      return false;
  }
  return true;
}

namespace {

// check_mesh after its face loop: isolated vertices, the halfedge structure, boundary loops,
// Euler characteristic, hanging nodes.
Validity check_topology(const Mesh& m, Validity v);

} // namespace

Validity check_mesh(const Mesh& m) {
  Validity v;
  v.conformal = true;
  auto problem = [&](const std::string& s) { if (v.problem.empty()) v.problem = s; };
  for (Face_index f : m.faces()) {
    if (m.degree(f) != 4) { v.conformal = false; problem("a face is not a quadrilateral"); }
    std::array<Vec2, 4> q;
    int k = 0;
    for (Vertex_index u : CGAL::vertices_around_face(m.halfedge(f), m)) { if (k < 4) q[k] = v2(m.point(u)); ++k; }
    if (k == 4 && !quad_is_positive(q)) ++v.inverted;
  }
  return check_topology(m, v);
}

Validity check_mesh(const Mesh& m, const Quality_summary& measured) {
  Validity v;
  v.conformal = true;
  bool quads = true;
  for (Face_index f : m.faces()) quads = quads && m.degree(f) == 4;
  if (!quads) return check_mesh(m); // compute_quality measured only quads: count afresh
  v.inverted = measured.inverted;
  return check_topology(m, v);
}

namespace {

Validity check_topology(const Mesh& m, Validity v) {
  auto problem = [&](const std::string& s) { if (v.problem.empty()) v.problem = s; };
  if (v.inverted) problem(std::to_string(v.inverted) + " inverted elements");
  // CGAL's halfedge check only reads the mesh: on a second thread beside the loops below for
  // large meshes; its problem is still named in the one-thread order.
  bool valid = true;
  std::optional<detail::Side_work> valid_work;
  if (m.number_of_faces() >= 50000) valid_work.emplace(Stage_progress{}, [&](const Stage_progress&) { valid = m.is_valid(false); });
  else valid = m.is_valid(false);
  for (Vertex_index u : m.vertices())
    if (m.is_isolated(u)) { v.conformal = false; problem("an isolated vertex"); }
  bool valid_named = false;
  auto halfedges_checked = [&] { // before the hanging nodes' problem (or at the end without border)
    if (valid_named) return;
    valid_named = true;
    if (valid_work) valid_work->join();
    if (!valid) { v.conformal = false; problem("the halfedge structure is invalid"); }
  };

  // Boundary loops.
  std::vector<char> seen(m.number_of_halfedges(), 0);
  std::vector<Mesh::Halfedge_index> border;
  for (auto h : m.halfedges())
    if (m.is_border(h)) border.push_back(h);
  for (auto h : border) {
    if (seen[h.idx()]) continue;
    ++v.boundary_loops;
    auto g = h;
    do { seen[g.idx()] = 1; g = m.next(g); } while (g != h);
  }
  v.euler_characteristic = static_cast<long>(m.number_of_vertices()) - static_cast<long>(m.number_of_edges()) +
                           static_cast<long>(m.number_of_faces());

  // Hanging nodes: a border vertex strictly inside a border edge it is not an end of. Border
  // edges are bucketed on a grid so that the exact tests stay near linear.
  if (!border.empty()) {
    double minx = 1e300, miny = 1e300, maxx = -1e300, maxy = -1e300, len = 0;
    for (auto h : border) {
      const auto p = m.point(m.source(h)), q = m.point(m.target(h));
      minx = std::min({minx, p.x(), q.x()}); maxx = std::max({maxx, p.x(), q.x()});
      miny = std::min({miny, p.y(), q.y()}); maxy = std::max({maxy, p.y(), q.y()});
      len += std::hypot(p.x() - q.x(), p.y() - q.y());
    }
    const double cell = std::max(len / border.size(), 1e-12);
    auto key = [&](long i, long j) { return (i << 32) ^ (j & 0xffffffffL); };
    std::unordered_map<long, std::vector<Mesh::Halfedge_index>> grid;
    for (auto h : border) {
      const auto p = m.point(m.source(h)), q = m.point(m.target(h));
      const long i0 = static_cast<long>(std::floor((std::min(p.x(), q.x()) - minx) / cell));
      const long i1 = static_cast<long>(std::floor((std::max(p.x(), q.x()) - minx) / cell));
      const long j0 = static_cast<long>(std::floor((std::min(p.y(), q.y()) - miny) / cell));
      const long j1 = static_cast<long>(std::floor((std::max(p.y(), q.y()) - miny) / cell));
      for (long i = i0; i <= i1; ++i)
        for (long j = j0; j <= j1; ++j) grid[key(i, j)].push_back(h);
    }
    for (auto h : border) {
      const Vertex_index u = m.target(h);
      const auto p = m.point(u);
      const long i = static_cast<long>(std::floor((p.x() - minx) / cell));
      const long j = static_cast<long>(std::floor((p.y() - miny) / cell));
      const auto it = grid.find(key(i, j));
      if (it == grid.end()) continue;
      for (auto e : it->second) {
        if (m.source(e) == u || m.target(e) == u) continue;
        const detail::Segment_2 s(p2(m.point(m.source(e))), p2(m.point(m.target(e))));
        if (s.has_on(p2(p))) { ++v.hanging_nodes; break; }
      }
    }
    halfedges_checked();
    if (v.hanging_nodes) { v.conformal = false; problem(std::to_string(v.hanging_nodes) + " hanging nodes"); }
  }
  halfedges_checked();
  return v;
}

} // namespace

double mesh_area(const Mesh& m) {
  double a = 0;
  for (Face_index f : m.faces()) {
    auto h = m.halfedge(f), g = h;
    do {
      const auto p = m.point(m.source(g)), q = m.point(m.target(g));
      a += p.x() * q.y() - q.x() * p.y();
      g = m.next(g);
    } while (g != h);
  }
  return 0.5 * a;
}

double boundary_polygon_area(const Mesh& m) {
  // Border halfedges run against the faces' orientation: clockwise around the outer loop.
  double a = 0;
  for (auto h : m.halfedges())
    if (m.is_border(h)) {
      const auto p = m.point(m.source(h)), q = m.point(m.target(h));
      a += p.x() * q.y() - q.x() * p.y();
    }
  return -0.5 * a;
}

double min_scaled_jacobian(const Mesh& m) {
  double best = 1e300;
  for (Face_index f : m.faces()) {
    std::array<Vec2, 4> q;
    int k = 0;
    for (Vertex_index u : CGAL::vertices_around_face(m.halfedge(f), m)) if (k < 4) q[k++] = v2(m.point(u));
    for (int c = 0; c < 4; ++c) {
      const Vec2 a = q[(c + 1) % 4] - q[c], b = q[(c + 3) % 4] - q[c];
      best = std::min(best, cross(a, b) / (norm(a) * norm(b)));
    }
  }
  return best;
}

Quad_shape quad_shape(const std::array<Vec2, 4>& q) {
  double sj = 1e300, shortest = 1e300, longest = 0;
  // Corner c's second edge b is the previous corner's first edge reversed: the same length
  // (squares of exact negatives), so each edge's root is taken once.
  double len[4];
  for (int c = 0; c < 4; ++c) len[c] = norm(q[(c + 1) % 4] - q[c]);
  for (int c = 0; c < 4; ++c) {
    const Vec2 a = q[(c + 1) % 4] - q[c], b = q[(c + 3) % 4] - q[c];
    sj = std::min(sj, cross(a, b) / (len[c] * len[(c + 3) % 4]));
    shortest = std::min(shortest, len[c]);
    longest = std::max(longest, len[c]);
  }
  if (!(sj >= 0)) sj = 0; // zero-length edges: no angle
  return {sj, longest > 0 ? shortest / longest : 0.0};
}

namespace {

// Face f's corners when it is a quad (its cycle read straight from the halfedges, in the order of
// vertices_around_face); false for any other degree (m.degree decides those).
bool quad_cycle_points(const Mesh& m, Face_index f, std::array<Vec2, 4>& q) {
  const Halfedge_index h0 = m.halfedge(f);
  if (h0 != Mesh::null_halfedge()) {
    const Halfedge_index h1 = m.next(h0), h2 = m.next(h1), h3 = m.next(h2);
    if (h1 != h0 && h2 != h0 && h3 != h0 && m.next(h3) == h0) {
      q = {v2(m.point(m.target(h0))), v2(m.point(m.target(h1))), v2(m.point(m.target(h2))), v2(m.point(m.target(h3)))};
      return true;
    }
  }
  if (m.degree(f) != 4) return false;
  q = quad_points(m, f);
  return true;
}

} // namespace

Shape_floor check_shape_floor(const Mesh& m, double min_sj, double min_ratio) {
  Shape_floor r;
  double worst_badness = 0; // how far below a floor, as a fraction of it
  for (Face_index f : m.faces()) {
    std::array<Vec2, 4> q;
    if (!quad_cycle_points(m, f, q)) continue; // check_mesh reports those
    const auto [sj, ratio] = quad_shape(q);
    r.scaled_jacobian = std::min(r.scaled_jacobian, sj);
    r.edge_ratio = std::min(r.edge_ratio, ratio);
    if (sj >= min_sj && ratio >= min_ratio) continue;
    ++r.below;
    const double badness = std::max(sj < min_sj ? 1 - sj / min_sj : 0.0, ratio < min_ratio ? 1 - ratio / min_ratio : 0.0);
    if (r.below == 1 || badness > worst_badness) {
      worst_badness = badness;
      r.worst = f;
      r.centre = (q[0] + q[1] + q[2] + q[3]) * 0.25;
    }
  }
  if (r.below == 0) return r;
  char where[160];
  std::snprintf(where, sizeof where, " near (%.6g, %.6g)", r.centre.x, r.centre.y);
  std::string at = where;
  if (const auto maps = find_gear_maps(m)) {
    const int p = maps->patch[r.worst];
    if (p >= 0 && p < 8) at = std::string(" in patch ") + "ABCDEFGH"[p] + " of tooth " + std::to_string(maps->tooth[r.worst]) + at;
  }
  char nums[200];
  std::snprintf(nums, sizeof nums, "smallest scaled Jacobian %.3g (floor %.3g), smallest edge ratio %.3g (floor %.3g)",
                r.scaled_jacobian, min_sj, r.edge_ratio, min_ratio);
  r.problem = std::to_string(r.below) + " element" + (r.below == 1 ? " is" : "s are") + " below the shape floor, the worst" +
              at + ": " + nums;
  return r;
}

} // namespace gearquad
