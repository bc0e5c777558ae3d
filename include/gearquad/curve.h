// gearquad: parametrized plane curves with a normalized arc-length parameter.
//
// Every boundary curve of a tooth (involute, trochoidal fillet, arcs, lines, splines through
// user points) is a Curve: point, unit tangent and left normal at any t in [0, 1], where t is
// the normalized arc length. Points of analytic pieces are evaluated from their equations, so
// they lie on the true curve to rounding; only the t <-> arc-length map is tabulated where no
// closed form exists. Curves are cheap to copy (shared immutable data) and can be windowed
// (sub), reversed and rotated without copying their pieces.
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace gearquad {

/// The one definition of pi in the library.
inline constexpr double pi = 3.14159265358979323846;

struct Vec2 {
  double x = 0.0, y = 0.0;
  Vec2() = default;
  Vec2(double x_, double y_) : x(x_), y(y_) {}
  Vec2 operator+(const Vec2& o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(const Vec2& o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  Vec2 operator/(double s) const { return {x / s, y / s}; }
  Vec2 operator-() const { return {-x, -y}; }
  Vec2& operator+=(const Vec2& o) { x += o.x; y += o.y; return *this; }
  bool operator==(const Vec2& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Vec2& o) const { return !(*this == o); }
};
inline Vec2 operator*(double s, const Vec2& v) { return v * s; }
inline double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
inline double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
// Lengths here are millimetres: no overflow to guard against, so a plain sqrt (hypot is slow).
inline double norm(const Vec2& a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline Vec2 normalized(const Vec2& a) { return a / norm(a); }
inline Vec2 perp_left(const Vec2& a) { return {-a.y, a.x}; }
/// Rotation by `angle` radians counter-clockwise about the origin.
inline Vec2 rotate(const Vec2& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}
/// Point at polar angle `beta` measured from +y towards +x (the gear-tooth convention).
inline Vec2 from_polar_y(double r, double beta) { return {r * std::sin(beta), r * std::cos(beta)}; }
/// Polar angle measured from +y towards +x.
inline double polar_y(const Vec2& p) { return std::atan2(p.x, p.y); }

namespace detail { struct Curve_data; struct Piece; }

/// Point and unit tangent of a curve at one parameter value.
struct Curve_sample {
  Vec2 point;
  Vec2 tangent;
};

class Curve {
public:
  Curve() = default;

  /// Point at normalized arc length t in [0, 1] (clamped).
  Vec2 point(double t) const { return sample(t).point; }
  /// Unit tangent in the direction of increasing t.
  Vec2 tangent(double t) const { return sample(t).tangent; }
  /// Unit normal to the left of the direction of travel.
  Vec2 left_normal(double t) const { return perp_left(tangent(t)); }
  Curve_sample sample(double t) const;
  Vec2 start() const { return point(0.0); }
  Vec2 end() const { return point(1.0); }
  double length() const;
  bool empty() const { return !data_; }

  /// The part between t0 and t1 of this curve, re-parametrized to [0, 1] (t0 > t1 reverses).
  Curve sub(double t0, double t1) const;
  Curve reversed() const { return sub(1.0, 0.0); }
  /// This curve rotated by `angle` radians counter-clockwise about the origin.
  Curve rotated(double angle) const;
  /// Points at n+1 equally spaced t (n >= 1).
  std::vector<Vec2> polyline(int n) const;
  /// Parameters t of the piece junctions strictly inside (0, 1), in increasing order.
  std::vector<double> junctions() const;
  /// Number of analytic pieces.
  int piece_count() const;

  // Factories.
  static Curve line(Vec2 a, Vec2 b);
  /// Arc of radius r about `centre` from polar angle beta0 to beta1 (angles from +y towards +x).
  static Curve arc_y(Vec2 centre, double r, double beta0, double beta1);
  /// Right-flank involute of base radius rb, polar angle beta(r) = beta0 - inv(acos(rb/r)),
  /// running from radius r_from to r_to (either direction), both >= rb.
  static Curve involute_y(double rb, double beta0, double r_from, double r_to, bool mirror);
  /// A general smooth piece u -> (point, derivative) on [u0, u1]; its arc length is
  /// tabulated once with Gauss-Legendre quadrature.
  using Evaluator = std::function<void(double u, Vec2& p, Vec2& dp)>;
  static Curve numeric(Evaluator f, double u0, double u1, int table_size = 512);
  /// C1 cubic (Catmull-Rom, chord-length) spline through the points, in order.
  static Curve spline(const std::vector<Vec2>& points);
  /// Pieces of several curves joined end to end (each curve's end should be the next's start).
  static Curve join(const std::vector<Curve>& parts);

private:
  std::shared_ptr<const detail::Curve_data> data_;
  double a_ = 0.0, b_ = 1.0;  // window on the data's own normalized parameter
  double cos_ = 1.0, sin_ = 0.0; // rotation applied to the data's points
  Vec2 rot(const Vec2& p) const { return {cos_ * p.x - sin_ * p.y, sin_ * p.x + cos_ * p.y}; }
  friend struct detail::Curve_data;
};

} // namespace gearquad
