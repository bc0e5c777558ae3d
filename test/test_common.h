// Helpers shared by the tests.
#pragma once
#include "gearquad/curve.h"
#include "gearquad/geometry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace gq_test {

using gearquad::pi;

/// The paper's gear (Table 2).
inline gearquad::Rack_gear_params paper_gear() {
  gearquad::Rack_gear_params p;
  p.module = 2.0;
  p.teeth = 30;
  p.flank[0] = p.flank[1] = {20.0, 0.25};
  p.addendum_coef = 1.0;
  p.dedendum_coef = 1.25;
  return p;
}

inline gearquad::Rack_gear_params asymmetric_gear() {
  auto p = paper_gear();
  p.flank[0] = {20.0, 0.25};
  p.flank[1] = {30.0, 0.1};
  return p;
}

inline gearquad::Rack_gear_params undercut_gear() {
  auto p = paper_gear();
  p.teeth = 10;
  return p;
}

/// t on curve c where |c(t)| = r (the curve's radius is monotone on [lo, hi]).
inline double t_at_radius(const gearquad::Curve& c, double r, double lo = 0.0, double hi = 1.0) {
  const bool increasing = gearquad::norm(c.point(hi)) > gearquad::norm(c.point(lo));
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const bool above = gearquad::norm(c.point(mid)) > r;
    if (above == increasing) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

inline std::string temp_dir(const std::string& name) {
  // Per process, so that test runs of two checkouts at once do not share scratch files.
  const auto d = std::filesystem::temp_directory_path() / ("gearquad_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

inline double angle_between(const gearquad::Vec2& a, const gearquad::Vec2& b) {
  return std::abs(std::atan2(gearquad::cross(a, b), gearquad::dot(a, b)));
}

// The whole file as bytes ("" when it cannot be read).
inline std::string file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace gq_test
