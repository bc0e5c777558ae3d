#include "test_common.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

TEST_CASE("curve: line and arc are parametrized by normalized arc length", "[curve]") {
  const Curve l = Curve::line({0, 0}, {3, 4});
  CHECK_THAT(l.length(), WithinAbs(5.0, 1e-15));
  CHECK_THAT(l.point(0.2).x, WithinAbs(0.6, 1e-15));
  const Curve a = Curve::arc_y({0, 0}, 2.0, 0.0, gq_test::pi);
  CHECK_THAT(a.length(), WithinAbs(2.0 * gq_test::pi, 1e-12));
  CHECK_THAT(a.point(0.5).x, WithinAbs(2.0, 1e-12)); // polar angle pi/2 from +y is +x
  CHECK_THAT(norm(a.point(0.37)), WithinAbs(2.0, 1e-14));
}

TEST_CASE("curve: sub, reversed and rotated windows", "[curve]") {
  const Curve a = Curve::arc_y({1, 1}, 3.0, -0.5, 0.7);
  const Curve s = a.sub(0.25, 0.75);
  CHECK_THAT(s.length(), WithinAbs(0.5 * a.length(), 1e-13));
  CHECK(norm(s.point(0.5) - a.point(0.5)) < 1e-14);
  const Curve r = a.reversed();
  CHECK(norm(r.point(0.3) - a.point(0.7)) < 1e-14);
  CHECK(norm(r.tangent(0.3) + a.tangent(0.7)) < 1e-14);
  const Curve ro = a.rotated(0.4);
  CHECK(norm(ro.point(0.6) - rotate(a.point(0.6), 0.4)) < 1e-14);
}

TEST_CASE("curve: numeric pieces keep points on the curve and t close to arc length", "[curve]") {
  // A parabola y = u^2 with a non-arc-length parameter.
  const Curve c = Curve::numeric([](double u, Vec2& p, Vec2& dp) { p = {u, u * u}; dp = {1, 2 * u}; }, 0.0, 2.0);
  const double exact = 0.25 * (2 * 2 * std::sqrt(1 + 16.0) + std::asinh(4.0));
  CHECK_THAT(c.length(), WithinAbs(exact, 1e-10));
  for (double t : {0.0, 0.1, 0.33, 0.5, 0.9, 1.0}) {
    const Vec2 p = c.point(t);
    CHECK_THAT(p.y, WithinAbs(p.x * p.x, 1e-12)); // on the curve
    // Arc length from 0 to p.x in closed form.
    const double s = 0.25 * (2 * p.x * std::sqrt(1 + 4 * p.x * p.x) + std::asinh(2 * p.x));
    CHECK_THAT(s / exact, WithinAbs(t, 1e-9));
  }
}

TEST_CASE("curve: join keeps the parts in order", "[curve]") {
  const Curve j = Curve::join({Curve::line({0, 0}, {1, 0}), Curve::line({1, 0}, {1, 3})});
  CHECK_THAT(j.length(), WithinAbs(4.0, 1e-15));
  CHECK(norm(j.point(0.25) - Vec2{1, 0}) < 1e-15);
  CHECK(norm(j.point(0.5) - Vec2{1, 1}) < 1e-15);
  REQUIRE(j.junctions().size() == 1);
  CHECK_THAT(j.junctions()[0], WithinAbs(0.25, 1e-15));
}

TEST_CASE("curve: spline passes through its points", "[curve]") {
  const std::vector<Vec2> pts{{0, 0}, {1, 0.5}, {2, 0.3}, {3, 1.0}};
  const Curve s = Curve::spline(pts);
  CHECK(norm(s.start() - pts.front()) < 1e-14);
  CHECK(norm(s.end() - pts.back()) < 1e-14);
  // Every point is on the curve: the nearest of 20001 samples (spacing ~2e-4 of a length of
  // about 3.4) is within half a spacing of it.
  for (const auto& p : pts) {
    double nearest = 1e300;
    for (int i = 0; i <= 20000; ++i) nearest = std::min(nearest, norm(s.point(i / 20000.0) - p));
    INFO("point " << p.x << ", " << p.y);
    CHECK(nearest < 2e-4);
  }
}
