// Internal: exact-predicate helpers on CGAL's Epick kernel.
#pragma once
#include "gearquad/curve.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <vector>

namespace gearquad::detail {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_2 = K::Point_2;
using Segment_2 = K::Segment_2;

inline Point_2 to_cgal(const Vec2& p) { return {p.x, p.y}; }

/// First pair (i, j) with segment i of `a` intersecting segment j of `b` (exact test),
/// scanning `a` in order; {-1, -1} when none.
std::pair<int, int> first_crossing(const std::vector<Vec2>& a, const std::vector<Vec2>& b);

/// First pair (i, j), i < j, of crossing edges of the closed polygon in scan order (edge i runs
/// from p[i] to p[i + 1]; (i, i) for a zero-length edge; adjacent edges count when they fold
/// back onto each other), exact predicates; {-1, -1} when the polygon is simple.
std::pair<int, int> first_self_crossing(const std::vector<Vec2>& closed_polygon);

} // namespace gearquad::detail
