// gearquad, stage 8: element quality (paper §4-5).
//
// Oddy's distortion metric as Oddy et al. (1988) and VTK/Verdict compute it for quads: at each
// corner, with the edge vectors a, b leaving it, g11 = a.a, g22 = b.b, g12 = a.b, J = a x b,
// the corner value ((g11 - g22)^2 + 4 g12^2) / (2 J^2); an element's f_O is the largest of its
// four corners (0 for a square, unbounded as it degenerates; +inf when a corner is inverted or
// degenerate). Also per element: the smallest scaled Jacobian (corner J / (|a| |b|)), the
// smallest and largest interior angle (degrees), and the aspect ratio (longest / shortest edge).
#pragma once
#include "gearquad/base_mesh.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

namespace gearquad {

/// Oddy's value at one corner with edges a, b (+inf when the corner does not turn left).
inline double oddy_corner(const Vec2& a, const Vec2& b) {
  const double g11 = dot(a, a), g22 = dot(b, b), g12 = dot(a, b), J = cross(a, b);
  if (!(J > 0.0)) return std::numeric_limits<double>::infinity();
  const double d = g11 - g22;
  return (d * d + 4.0 * g12 * g12) / (2.0 * J * J);
}

/// f_O of the quad with corners q[0..3] (the largest corner value).
inline double quad_oddy(const std::array<Vec2, 4>& q) {
  double m = 0.0;
  for (int k = 0; k < 4; ++k) m = std::max(m, oddy_corner(q[(k + 1) % 4] - q[k], q[(k + 3) % 4] - q[k]));
  return m;
}

struct Quad_quality {
  double oddy = 0.0, scaled_jacobian = 1.0, min_angle = 90.0, max_angle = 90.0, aspect_ratio = 1.0;
};
/// Metrics of the quad with corners q[0..3] in order.
Quad_quality quad_quality(const std::array<Vec2, 4>& q);

struct Quality_summary {
  std::size_t elements = 0, triangles = 0, other = 0;
  std::size_t inverted = 0;           ///< elements with a corner that does not turn left (exact)
  double oddy_avg = 0, oddy_max = 0, oddy_median = 0;
  double scaled_jacobian_min = 1, scaled_jacobian_avg = 0;
  double min_angle_min = 180, max_angle_max = 0, aspect_ratio_max = 1;
  std::vector<double> oddy_bins;      ///< histogram edges
  std::vector<std::size_t> oddy_counts; ///< counts per bin (last bin open-ended)
};

/// Summary of a list of quads (and a count of triangles or other cells met by readers).
Quality_summary summarize_quality(const std::vector<std::array<Vec2, 4>>& quads, std::size_t triangles = 0,
                                  std::size_t other = 0);

/// Computes the metrics of every face, stores f_O in f:gq_quality and each metric in
/// f:gq_scaled_jacobian, f:gq_min_angle, f:gq_max_angle, f:gq_aspect_ratio (mesh.h),
/// and returns the summary.
Quality_summary compute_quality(Mesh& mesh);

/// Quads of a mesh in face order.
std::vector<std::array<Vec2, 4>> mesh_quads(const Mesh& mesh);

} // namespace gearquad
