// gearquad: Hertz's line contact of two elastic cylinders with signed curvatures.
//
// Per unit length of the line, plane strain (frictionless):
//   1/R* = kappa1 + kappa2          (signed: convex > 0, concave < 0, flat = 0)
//   1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
//   p_max = sqrt(F' E* / (pi R*)),  b = sqrt(4 F' R* / (pi E*)),  p_max = 2 F' / (pi b)
// b is the half-width of the contact strip. A convex flank against a concave one has a larger
// R* than against a flat one; when 1/R* <= 0 the surfaces conform (a concave flank at least as
// tightly curved as the convex one) and Hertz's line contact does not apply: an Error says so.
#pragma once
#include "gearquad/geometry.h"

namespace gearquad {

struct Elastic_material {
  double youngs_modulus = 210000.0; ///< MPa
  double poisson_ratio = 0.3;
};

/// Plane-strain contact modulus E* of two materials (MPa).
double contact_modulus(const Elastic_material& a, const Elastic_material& b);

struct Hertz_line {
  double kappa1 = 0, kappa2 = 0;   ///< signed curvatures used, 1/mm
  double effective_radius = 0;     ///< R* = 1 / (kappa1 + kappa2), mm
  double load_per_length = 0;      ///< F', N/mm
  double e_star = 0;               ///< MPa
  double p_max = 0;                ///< MPa
  double half_width = 0;           ///< b, mm
};

/// Hertz line contact for a load per unit length F' (N/mm) between surfaces of signed
/// curvatures kappa1, kappa2 (1/mm, convex positive) and contact modulus e_star (MPa).
/// Throws Error when F' < 0, e_star <= 0, or kappa1 + kappa2 <= 0 (conforming surfaces).
Hertz_line hertz_line_contact(double load_per_length, double kappa1, double kappa2, double e_star);

/// Signed curvature (1/mm) of curve c at t relative to the outward normal of the body it
/// bounds: positive where the boundary is convex (bulges outwards), negative where concave,
/// zero where flat. `body_on_left` says on which side of the direction of travel the body lies.
/// Evaluated by central differences of the unit tangent inside the analytic piece holding t
/// (never across a junction).
double signed_curvature(const Curve& c, double t, bool body_on_left);

/// Signed curvature of a tooth's boundary curve at t (outward normal of the tooth).
double flank_signed_curvature(const Tooth& tooth, Boundary_curve curve, double t);

/// Signed radius of curvature 1/kappa (mm): positive convex, negative concave, infinite when
/// flat (|kappa| below 1e-12 / mm).
double signed_curvature_radius(double kappa);

} // namespace gearquad
