#include "gearquad/hertz.h"
#include "gearquad/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace gearquad {
namespace {


std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

} // namespace

double contact_modulus(const Elastic_material& a, const Elastic_material& b) {
  for (const Elastic_material* m : {&a, &b}) {
    if (!(m->youngs_modulus > 0.0))
      throw Error("youngs_modulus = " + fmt(m->youngs_modulus) + " MPa: must be positive for Hertz's contact");
    if (!(m->poisson_ratio > -1.0 && m->poisson_ratio < 0.5))
      throw Error("poisson_ratio = " + fmt(m->poisson_ratio) + ": must lie in (-1, 0.5) for Hertz's contact");
  }
  const double c = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                   (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  return 1.0 / c;
}

Hertz_line hertz_line_contact(double F, double k1, double k2, double e_star) {
  if (!(F >= 0.0)) throw Error("Hertz line contact: the load per unit length " + fmt(F) + " N/mm must be zero or positive");
  if (!(e_star > 0.0)) throw Error("Hertz line contact: the contact modulus E* = " + fmt(e_star) + " MPa must be positive");
  const double k = k1 + k2;
  // Conforming (or both flat): relative to the sum, a sum within rounding of zero is zero.
  if (!(k > 1e-12 * std::max({1e-300, std::abs(k1), std::abs(k2)})))
    throw Error("Hertz line contact does not apply: the signed curvatures " + fmt(k1) + " and " + fmt(k2) +
                " 1/mm (radii " + fmt(signed_curvature_radius(k1)) + " and " + fmt(signed_curvature_radius(k2)) +
                " mm, convex positive) sum to " + fmt(k) +
                " <= 0, so the surfaces conform beyond a line contact; a concave flank must be flatter than the convex one");
  Hertz_line h;
  h.kappa1 = k1;
  h.kappa2 = k2;
  h.effective_radius = 1.0 / k;
  h.load_per_length = F;
  h.e_star = e_star;
  h.half_width = std::sqrt(4.0 * F * h.effective_radius / (pi * e_star));
  h.p_max = std::sqrt(F * e_star / (pi * h.effective_radius));
  return h;
}

double signed_curvature(const Curve& c, double t, bool body_on_left) {
  if (c.empty()) throw Error("signed_curvature: empty curve");
  t = std::clamp(t, 0.0, 1.0);
  // The analytic piece holding t: [lo, hi] between junctions.
  double lo = 0.0, hi = 1.0;
  for (double j : c.junctions()) {
    if (j <= t) lo = j;
    else { hi = j; break; }
  }
  if (t == lo && lo > 0.0 && hi - lo < 1e-12) lo = t; // degenerate piece: keep the window
  const double L = c.length();
  // Step: 1e-4 of the piece or 1e-4 mm, whichever is smaller; one-sided at the piece ends.
  const double h = std::min(1e-4 * (hi - lo), 1e-4 / L);
  double a = t - h, b = t + h;
  if (a < lo) { a = lo; b = std::min(hi, lo + 2 * h); }
  if (b > hi) { b = hi; a = std::max(lo, hi - 2 * h); }
  const Vec2 ta = c.tangent(a), tb = c.tangent(b);
  // Turning of the tangent (counter-clockwise positive) per unit arc length.
  const double k_left = std::atan2(cross(ta, tb), dot(ta, tb)) / ((b - a) * L);
  // Counter-clockwise turning bends towards the left normal: convex when the body is on the left.
  return body_on_left ? k_left : -k_left;
}

double flank_signed_curvature(const Tooth& tooth, Boundary_curve curve, double t) {
  return signed_curvature(tooth.curve(curve), t, domain_on_left(curve));
}

double signed_curvature_radius(double kappa) {
  if (std::abs(kappa) < 1e-12) return std::numeric_limits<double>::infinity();
  return 1.0 / kappa;
}

} // namespace gearquad
