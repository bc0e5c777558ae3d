// Where to refine: exact tests of a face's straight-edged quad against circles and polygons,
// and the level fields built on them (refinement.h).
#include "gearquad/refinement.h"
#include "gearquad/error.h"
#include "detail/exact.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>

namespace gearquad {
namespace {

// Sign of (squared distance from c to segment [p, s]) - r^2, exactly: interval arithmetic
// decides almost every case, exact rationals (Epeck) the rest.
CGAL::Comparison_result compare_distance_to_segment(const Vec2& c, const Vec2& p, const Vec2& s, double r) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    using I = CGAL::Interval_nt<false>;
    try {
      const I px(p.x), py(p.y), sx(s.x), sy(s.y), cx(c.x), cy(c.y), rr = I(r) * I(r);
      const I vx = sx - px, vy = sy - py, wx = cx - px, wy = cy - py;
      if (CGAL::make_certain(vx * wx + vy * wy <= 0)) return CGAL::make_certain(CGAL::compare(wx * wx + wy * wy, rr));
      const I ux = cx - sx, uy = cy - sy;
      if (CGAL::make_certain(ux * vx + uy * vy >= 0)) return CGAL::make_certain(CGAL::compare(ux * ux + uy * uy, rr));
      const I cr = vx * wy - vy * wx;
      return CGAL::make_certain(CGAL::compare(cr * cr, rr * (vx * vx + vy * vy)));
    } catch (CGAL::Uncertain_conversion_exception&) {
    }
  }
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  const EK::Segment_2 seg(EK::Point_2(p.x, p.y), EK::Point_2(s.x, s.y));
  return CGAL::compare(CGAL::squared_distance(EK::Point_2(c.x, c.y), seg), EK::FT(r) * EK::FT(r));
}

} // namespace

bool quad_meets_area(const std::array<Vec2, 4>& q, const Refinement_area& a) {
  using detail::to_cgal;
  using P2 = detail::Point_2;
  const std::array<P2, 4> Q{to_cgal(q[0]), to_cgal(q[1]), to_cgal(q[2]), to_cgal(q[3])};
  if (a.kind == Refinement_area::Kind::circle) {
    // Meets the disk iff the centre is inside the quad or some edge comes within r of it.
    const P2 c = to_cgal(a.centre);
    if (CGAL::bounded_side_2(Q.begin(), Q.end(), c, detail::K()) != CGAL::ON_UNBOUNDED_SIDE) return true;
    for (int k = 0; k < 4; ++k) {
      // Cheap rejection first: the segment's bounding box farther than r from the centre.
      const Vec2 &p = q[k], &s = q[(k + 1) % 4];
      const double dx = std::max({std::min(p.x, s.x) - a.centre.x, a.centre.x - std::max(p.x, s.x), 0.0});
      const double dy = std::max({std::min(p.y, s.y) - a.centre.y, a.centre.y - std::max(p.y, s.y), 0.0});
      if (dx > a.radius * (1 + 1e-9) || dy > a.radius * (1 + 1e-9)) continue;
      if (compare_distance_to_segment(a.centre, p, s, a.radius) != CGAL::LARGER) return true;
    }
    return false;
  }
  // Polygon: some edges cross, or one contains a vertex of the other.
  std::vector<P2> poly;
  for (const auto& p : a.polygon) poly.push_back(to_cgal(p));
  for (int k = 0; k < 4; ++k) {
    const detail::Segment_2 s(Q[k], Q[(k + 1) % 4]);
    for (std::size_t j = 0; j < poly.size(); ++j)
      if (CGAL::do_intersect(s, detail::Segment_2(poly[j], poly[(j + 1) % poly.size()]))) return true;
  }
  if (CGAL::bounded_side_2(poly.begin(), poly.end(), Q[0], detail::K()) != CGAL::ON_UNBOUNDED_SIDE) return true;
  return CGAL::bounded_side_2(Q.begin(), Q.end(), poly[0], detail::K()) != CGAL::ON_UNBOUNDED_SIDE;
}

Refinement_area circle_area(const Point_2& centre, double radius, int level, std::string name) {
  Refinement_area a;
  a.kind = Refinement_area::Kind::circle;
  a.centre = to_vec2(centre);
  a.radius = radius;
  a.level = level;
  a.name = std::move(name);
  return a;
}

Refinement_area circle_area(const Kernel::Circle_2& circle, int level, std::string name) {
  return circle_area(circle.center(), std::sqrt(CGAL::to_double(circle.squared_radius())), level, std::move(name));
}

Refinement_area polygon_area(const CGAL::Polygon_2<Kernel>& polygon, int level, std::string name) {
  Refinement_area a;
  a.kind = Refinement_area::Kind::polygon;
  for (auto it = polygon.vertices_begin(); it != polygon.vertices_end(); ++it) a.polygon.push_back(to_vec2(*it));
  a.level = level;
  a.name = std::move(name);
  return a;
}

Level_field level_field(const Refinement_area& area) {
  return [area](const std::array<Vec2, 4>& q) { return quad_meets_area(q, area) ? area.level : 0; };
}

Level_field max_of(std::vector<Level_field> fields) {
  return [fields = std::move(fields)](const std::array<Vec2, 4>& q) {
    int level = 0;
    for (const auto& f : fields) level = std::max(level, f(q));
    return level;
  };
}

} // namespace gearquad
