#include "gearquad/writers.h"
#include "detail/format.h"

#include <cstdio>
#include <string>

namespace gearquad {
namespace {
using detail::g17; // shortest round-trip form (std::to_chars)
} // namespace

std::string boundary_csv(const Section& s, int samples) {
  std::string out = "tooth,curve,t,x,y\n";
  out.reserve(static_cast<std::size_t>(s.size()) * 8 * (samples + 1) * 64);
  for (int k : s.indices)
    for (int c = 0; c < boundary_curve_count; ++c) {
      const auto bc = static_cast<Boundary_curve>(c);
      const Curve cv = s.curve(k, bc);
      for (int i = 0; i <= samples; ++i) {
        const double t = static_cast<double>(i) / samples;
        const Vec2 p = cv.point(t);
        out += std::to_string(k) + ',' + to_string(bc) + ',' + g17(t) + ',' + g17(p.x) + ',' + g17(p.y) + '\n';
      }
    }
  return out;
}

std::string points_csv(const Section& s) {
  std::string out = "tooth,name,x,y\n";
  for (int k : s.indices)
    for (int i = 1; i <= 8; ++i) {
      const Vec2 p = s.point(k, i);
      out += std::to_string(k) + ",P" + std::to_string(i) + ',' + g17(p.x) + ',' + g17(p.y) + '\n';
    }
  return out;
}

} // namespace gearquad
