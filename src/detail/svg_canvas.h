// Internal: maps model coordinates (mm, y up) to SVG pixels (y down).
#pragma once
#include "gearquad/curve.h"

#include <string>
#include <vector>

namespace gearquad::detail {

struct Svg_canvas {
  double minx = 0, maxy = 0, scale = 1, width = 800, height = 800;
  /// Fits the points' bounding box, with a margin of `margin` times its larger side.
  void fit(const std::vector<Vec2>& pts, double width_px, double margin = 0.06);
  double X(double x) const { return (x - minx) * scale; }
  double Y(double y) const { return (maxy - y) * scale; }
  std::string header() const;
  std::string polyline(const std::vector<Vec2>& pts, const std::string& style) const;
  std::string text(Vec2 p, const std::string& t, const std::string& style) const;
  std::string dot(Vec2 p, double r, const std::string& fill) const;
  static std::string num(double v);
};

} // namespace gearquad::detail
