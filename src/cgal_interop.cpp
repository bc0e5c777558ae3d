#include "gearquad/cgal_interop.h"
#include "gearquad/error.h"

namespace gearquad {

Profile_points profile_points(const std::array<std::vector<CGAL::Epick::Point_2>, 5>& curves, const std::string& source) {
  Profile_points out;
  out.source = source;
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (const auto& p : curves[c]) out.curves[c].points.push_back({p.x(), p.y()});
  return out;
}

std::vector<CGAL::Epick::Point_2> curve_polyline(const Curve& curve, int samples) {
  if (samples < 1 || samples > 10000000) throw Error("curve_polyline: samples = " + std::to_string(samples) + ": use 1..1e7");
  std::vector<CGAL::Epick::Point_2> out;
  out.reserve(samples + 1);
  for (int i = 0; i <= samples; ++i) {
    const Vec2 p = curve.point(static_cast<double>(i) / samples);
    out.emplace_back(p.x, p.y);
  }
  return out;
}

} // namespace gearquad
