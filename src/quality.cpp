#include "gearquad/quality.h"
#include "gearquad/mesh_checks.h"
#include "detail/side_work.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>

namespace gearquad {


namespace {

// quad_quality, and whether its corner determinants already show every corner turning left
// (then quad_is_positive(q) is true). Corner k's cross(a, b) is the orientation determinant of
// (q[k-1], q[k], q[k+1]) up to a cyclic shift of its points, which keeps its exact value; in
// doubles it is far past its rounding beyond 1e-12 of its terms' sum (a few units of 1e-16 of
// that sum, with or without a fused multiply-add), as in quad_is_positive's own filter. Below
// that, or near underflow or overflow, `left` is false and the exact predicate decides.
Quad_quality measure_quad(const std::array<Vec2, 4>& q, bool& left) {
  Quad_quality r;
  r.oddy = 0.0;
  r.scaled_jacobian = std::numeric_limits<double>::infinity();
  r.min_angle = 360.0;
  r.max_angle = 0.0;
  double lmin = std::numeric_limits<double>::infinity(), lmax = 0.0;
  double cr[4], dt[4];
  bool all_left = true, certain = true;
  // Corner k's second edge is corner k-1's first reversed: the same length (the squares of exact
  // negatives), so each edge's root is taken once.
  double len[4];
  for (int k = 0; k < 4; ++k) len[k] = norm(q[(k + 1) % 4] - q[k]);
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = q[(k + 1) % 4] - q[k], b = q[(k + 3) % 4] - q[k];
    r.oddy = std::max(r.oddy, oddy_corner(a, b));
    const double la = len[k], lb = len[(k + 3) % 4];
    r.scaled_jacobian = std::min(r.scaled_jacobian, cross(a, b) / (la * lb));
    cr[k] = cross(a, b);
    dt[k] = dot(a, b);
    const double terms = std::abs(a.x * b.y) + std::abs(a.y * b.x);
    certain = certain && terms > 1e-280 && terms < 1e280 && cr[k] > 1e-12 * terms;
    all_left = all_left && cr[k] > 0.0;
    lmin = std::min(lmin, la);
    lmax = std::max(lmax, la);
  }
  r.aspect_ratio = lmin > 0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  // Interior angle at a corner, in (0, 360) for a possibly non-convex quad.
  auto angle = [&](int k) {
    double ang = std::atan2(cr[k], dt[k]) * 180.0 / pi;
    if (ang < 0) ang += 360.0;
    return ang;
  };
  // Only the smallest and largest angles are kept, so atan2 runs only for the corners that can
  // be either. With every corner turning left the angles lie in (0, 180), and corner i's is
  // certainly below corner j's when sin(theta_j - theta_i) = (d_i c_j - c_i d_j) / (r_i r_j)
  // exceeds 1e-12: far above the rounding of that expression and of atan2 (a few ulps), so
  // atan2 keeps the order (and the monotone scaling to degrees at worst makes them equal). A
  // corner certainly above another is not the minimum, nor, through the chain below it, can
  // its value be the minimum's: the minimum over the rest is the same number.
  bool not_min[4] = {false, false, false, false}, not_max[4] = {false, false, false, false};
  if (all_left) {
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double v = dt[i] * cr[j] - cr[i] * dt[j];
        const double bound = 1e-12 * (std::abs(dt[i]) + cr[i]) * (std::abs(dt[j]) + cr[j]);
        if (v > bound) { not_min[j] = true; not_max[i] = true; }       // theta_i < theta_j
        else if (v < -bound) { not_min[i] = true; not_max[j] = true; } // theta_j < theta_i
      }
  }
  for (int k = 0; k < 4; ++k) {
    if (not_min[k] && not_max[k]) continue;
    const double ang = angle(k);
    if (!not_min[k]) r.min_angle = std::min(r.min_angle, ang);
    if (!not_max[k]) r.max_angle = std::max(r.max_angle, ang);
  }
  left = certain;
  return r;
}

} // namespace

Quad_quality quad_quality(const std::array<Vec2, 4>& q) {
  bool left;
  return measure_quad(q, left);
}

std::vector<std::array<Vec2, 4>> mesh_quads(const Mesh& m) {
  std::vector<std::array<Vec2, 4>> out;
  out.reserve(m.number_of_faces());
  for (Face_index f : m.faces()) {
    std::array<Vec2, 4> q;
    int k = 0;
    for (Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) if (k < 4) q[k++] = {m.point(v).x(), m.point(v).y()};
    out.push_back(q);
  }
  return out;
}

namespace {

// The summary accumulated element by element, in face order (so that every sum is the same
// whether the metrics come from a list of quads or straight from the mesh).
struct Summary_acc {
  Quality_summary s;
  std::vector<double> oddy;
  double sum = 0, sj_sum = 0;

  explicit Summary_acc(std::size_t n) {
    s.oddy_bins = {0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 100.0};
    s.oddy_counts.assign(s.oddy_bins.size(), 0);
    oddy.reserve(n);
  }
  void add(const std::array<Vec2, 4>& q, const Quad_quality& r) { add(quad_is_positive(q), r); }
  void add(bool positive, const Quad_quality& r) {
    add_extremes(positive, r);
    add_sums(r.oddy, r.scaled_jacobian);
  }
  // add() in two parts, for faces measured elsewhere: the order-free part (counts, extremes: a
  // NaN never replaces the running extreme, so the halves' extremes merge to the same value) per
  // range of faces, then the sums, which must follow the face order, one face after another.
  void add_extremes(bool positive, const Quad_quality& r) {
    if (!positive) ++s.inverted;
    s.oddy_max = std::max(s.oddy_max, r.oddy);
    s.scaled_jacobian_min = std::min(s.scaled_jacobian_min, r.scaled_jacobian);
    s.min_angle_min = std::min(s.min_angle_min, r.min_angle);
    s.max_angle_max = std::max(s.max_angle_max, r.max_angle);
    s.aspect_ratio_max = std::max(s.aspect_ratio_max, r.aspect_ratio);
    std::size_t b = 0;
    while (b + 1 < s.oddy_bins.size() && r.oddy >= s.oddy_bins[b + 1]) ++b;
    ++s.oddy_counts[b];
  }
  void merge_extremes(const Summary_acc& o) {
    s.inverted += o.s.inverted;
    s.oddy_max = std::max(s.oddy_max, o.s.oddy_max);
    s.scaled_jacobian_min = std::min(s.scaled_jacobian_min, o.s.scaled_jacobian_min);
    s.min_angle_min = std::min(s.min_angle_min, o.s.min_angle_min);
    s.max_angle_max = std::max(s.max_angle_max, o.s.max_angle_max);
    s.aspect_ratio_max = std::max(s.aspect_ratio_max, o.s.aspect_ratio_max);
    for (std::size_t b = 0; b < s.oddy_counts.size(); ++b) s.oddy_counts[b] += o.s.oddy_counts[b];
  }
  void add_sums(double oddy_value, double scaled_jacobian) {
    oddy.push_back(oddy_value);
    sum += oddy_value;
    sj_sum += scaled_jacobian;
  }
  Quality_summary finish(std::size_t tri, std::size_t other) {
    s.elements = oddy.size();
    s.triangles = tri;
    s.other = other;
    if (!oddy.empty()) {
      s.oddy_avg = sum / oddy.size();
      s.scaled_jacobian_avg = sj_sum / oddy.size();
      std::nth_element(oddy.begin(), oddy.begin() + oddy.size() / 2, oddy.end());
      s.oddy_median = oddy[oddy.size() / 2];
    }
    return s;
  }
};

} // namespace

Quality_summary summarize_quality(const std::vector<std::array<Vec2, 4>>& quads, std::size_t tri, std::size_t other) {
  Summary_acc acc(quads.size());
  for (const auto& q : quads) acc.add(q, quad_quality(q));
  return acc.finish(tri, other);
}

Quality_summary compute_quality(Mesh& m) {
  const Gear_maps M = add_gear_maps(m);
  auto sj = m.add_property_map<Face_index, double>("f:gq_scaled_jacobian", 0.0).first;
  auto amin = m.add_property_map<Face_index, double>("f:gq_min_angle", 0.0).first;
  auto amax = m.add_property_map<Face_index, double>("f:gq_max_angle", 0.0).first;
  auto ar = m.add_property_map<Face_index, double>("f:gq_aspect_ratio", 0.0).first;
  // Each face's metrics once, straight from the mesh, stored (faces in two halves on two threads
  // for large meshes: each face's numbers do not depend on the others), then summarized in face
  // order from what was stored (mesh_quads and summarize_quality give the same numbers).
  std::vector<Face_index> faces(m.faces().begin(), m.faces().end());
  // Each range's counts and extremes beside its measures (ranges from 0 and from the middle).
  std::array<Summary_acc, 2> part{Summary_acc(0), Summary_acc(0)};
  auto measure = [&](std::size_t from, std::size_t to) {
    Summary_acc& acc = part[from == 0 ? 0 : 1];
    for (std::size_t i = from; i < to; ++i) {
      const Face_index f = faces[i];
      std::array<Vec2, 4> q;
      const Halfedge_index h0 = m.halfedge(f);
      Halfedge_index h = h0;
      int k = 0;
      do {
        if (k < 4) { const Point_3& p = m.point(m.target(h)); q[k] = {p.x(), p.y()}; }
        ++k;
        h = m.next(h);
      } while (h != h0);
      bool left;
      const Quad_quality r = measure_quad(q, left);
      M.quality[f] = r.oddy;
      sj[f] = r.scaled_jacobian;
      amin[f] = r.min_angle;
      amax[f] = r.max_angle;
      ar[f] = r.aspect_ratio;
      acc.add_extremes(left || quad_is_positive(q), r); // = quad_is_positive(q): see measure_quad
    }
  };
  // Half each: the sums afterwards are all that is left of the summary (a few instructions a face).
  const std::size_t n = faces.size();
  detail::split_in_two(0, n / 2, n, 50000, measure);
  Summary_acc acc(n);
  acc.merge_extremes(part[0]);
  acc.merge_extremes(part[1]);
  for (std::size_t i = 0; i < n; ++i) acc.add_sums(M.quality[faces[i]], sj[faces[i]]);
  return acc.finish(0, 0);
}

} // namespace gearquad
