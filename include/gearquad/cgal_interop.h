// gearquad: CGAL points in and out, beside the library's own Vec2: profiles from Point_2
// polylines, curves sampled as Point_2 polylines. (Refinement areas from Circle_2 and Polygon_2
// are in refinement.h; mesh points are the mesh's own Point_3, z = 0.)
#pragma once
#include "gearquad/geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <string>
#include <vector>

namespace gearquad {

/// One polyline per user curve, in the order of Profile_points (left_fillet, left_profile,
/// top_land, right_profile, right_fillet), each ordered as make_profile_tooth expects.
/// Errors in make_profile_tooth then name the curve and the point index.
Profile_points profile_points(const std::array<std::vector<CGAL::Epick::Point_2>, 5>& curves,
                              const std::string& source = "Point_2 polylines");

/// `samples` + 1 points of the curve at equal parameter steps, as CGAL points.
std::vector<CGAL::Epick::Point_2> curve_polyline(const Curve& curve, int samples);

} // namespace gearquad
