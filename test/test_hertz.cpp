// Hertz line contact with signed curvatures, and the signed curvature of tooth flanks.
#include "test_common.h"

#include "gearquad/contact.h"
#include "gearquad/error.h"
#include "gearquad/hertz.h"

using namespace gearquad;
using gq_test::pi;
using Catch::Matchers::Contains;

namespace {

const Elastic_material steel{210000.0, 0.3};

// Closed form written out independently: F' = 2 pi b^2 E* / (8 R*) ... i.e. b = sqrt(8 F' R* (1-nu^2) / (pi E))
// for two equal materials, p = 2 F' / (pi b).
double b_equal_steel(double F, double R) { return std::sqrt(8.0 * F * R * (1 - 0.09) / (pi * 210000.0)); }

} // namespace

TEST_CASE("contact modulus in plane strain for equal and different materials", "[hertz]") {
  CHECK(contact_modulus(steel, steel) == Approx(210000.0 / (2 * 0.91)).epsilon(1e-14));
  const Elastic_material bronze{110000.0, 0.34};
  CHECK(contact_modulus(steel, bronze) == Approx(1.0 / (0.91 / 210000.0 + (1 - 0.34 * 0.34) / 110000.0)).epsilon(1e-14));
  CHECK_THROWS_WITH(contact_modulus(steel, Elastic_material{0.0, 0.3}), Contains("youngs_modulus = 0"));
  CHECK_THROWS_WITH(contact_modulus(Elastic_material{1e5, 0.5}, steel), Contains("poisson_ratio = 0.5"));
}

TEST_CASE("Hertz line contact: convex-convex against the closed form", "[hertz]") {
  const double F = 212.835, R1 = 10.2606, R2 = 10.2606;
  const auto h = hertz_line_contact(F, 1 / R1, 1 / R2, contact_modulus(steel, steel));
  CHECK(h.effective_radius == Approx(R1 / 2).epsilon(1e-13));
  CHECK(h.half_width == Approx(b_equal_steel(F, R1 / 2)).epsilon(1e-12));
  CHECK(h.p_max == Approx(2 * F / (pi * h.half_width)).epsilon(1e-12));
  // The README's Hertz figures for the paper's pair: 1234.4 MPa and a contact width 2b of 0.2195 mm.
  CHECK(h.p_max == Approx(1234.4).epsilon(1e-4));
  CHECK(2 * h.half_width == Approx(0.2195).epsilon(5e-4));
  // Unequal radii: R* = R1 R2 / (R1 + R2).
  const auto u = hertz_line_contact(100.0, 1 / 5.0, 1 / 20.0, contact_modulus(steel, steel));
  CHECK(u.effective_radius == Approx(4.0).epsilon(1e-13));
  CHECK(u.p_max == Approx(std::sqrt(100.0 * 115384.615384615 / (pi * 4.0))).epsilon(1e-9));
}

TEST_CASE("Hertz line contact: convex-concave and flat use the signed sum", "[hertz]") {
  const double Es = contact_modulus(steel, steel), F = 200.0;
  // Convex 5 mm in a concave 20 mm: R* = 1 / (1/5 - 1/20) = 20/3 mm, not 4 mm.
  const auto cc = hertz_line_contact(F, 1 / 5.0, -1 / 20.0, Es);
  CHECK(cc.effective_radius == Approx(20.0 / 3.0).epsilon(1e-13));
  CHECK(cc.half_width == Approx(b_equal_steel(F, 20.0 / 3.0)).epsilon(1e-12));
  const auto cx = hertz_line_contact(F, 1 / 5.0, 1 / 20.0, Es);
  // The magnitude-only formula overstates p_max by sqrt(R*_cc / R*_cx) = sqrt(5/3).
  CHECK(cx.p_max / cc.p_max == Approx(std::sqrt((20.0 / 3.0) / 4.0)).epsilon(1e-12));
  // A cylinder on a flat: R* = R.
  const auto fl = hertz_line_contact(F, 1 / 5.0, 0.0, Es);
  CHECK(fl.effective_radius == Approx(5.0).epsilon(1e-13));
  CHECK(fl.p_max == Approx(std::sqrt(F * Es / (pi * 5.0))).epsilon(1e-12));
  // Conforming: concave as tight as the convex one, or tighter, or two flats.
  CHECK_THROWS_WITH(hertz_line_contact(F, 1 / 5.0, -1 / 5.0, Es), Contains("conform"));
  CHECK_THROWS_WITH(hertz_line_contact(F, 1 / 5.0, -1 / 4.0, Es), Contains("sum to -0.05"));
  CHECK_THROWS_WITH(hertz_line_contact(F, 0.0, 0.0, Es), Contains("conform"));
  CHECK_THROWS_WITH(hertz_line_contact(-1.0, 0.2, 0.1, Es), Contains("load per unit length -1"));
}

TEST_CASE("signed curvature of arcs and lines and flanks relative to the outward normal", "[hertz]") {
  const double R = 10.0, w = 0.3;
  const Curve arc = Curve::arc_y({0, 0}, R, -w, w); // clockwise about the centre
  // Body inside the circle (on the right of a clockwise arc): convex.
  CHECK(signed_curvature(arc, 0.37, false) == Approx(1 / R).epsilon(1e-7));
  // Body outside (on the left): concave.
  CHECK(signed_curvature(arc, 0.37, true) == Approx(-1 / R).epsilon(1e-7));
  CHECK(signed_curvature(arc.reversed(), 0.0, true) == Approx(1 / R).epsilon(1e-7)); // end of the curve: one-sided
  CHECK(signed_curvature(Curve::line({0, 0}, {1, 2}), 0.5, true) == Approx(0.0).margin(1e-12));
  CHECK(std::isinf(signed_curvature_radius(0.0)));
  CHECK(signed_curvature_radius(-0.25) == -4.0);

  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const double rb = t.base_radius[right_flank];
  for (double r : {28.6, 29.0, 30.0, 31.5}) {
    // Involute: radius of curvature sqrt(r^2 - rb^2), convex on both flanks.
    const double tr = gq_test::t_at_radius(t.curve(Boundary_curve::right_profile), r);
    const double tl = gq_test::t_at_radius(t.curve(Boundary_curve::left_profile), r);
    const double rho = std::sqrt(r * r - rb * rb);
    CHECK(1 / flank_signed_curvature(t, Boundary_curve::right_profile, tr) == Approx(rho).epsilon(1e-6));
    CHECK(1 / flank_signed_curvature(t, Boundary_curve::left_profile, tl) == Approx(rho).epsilon(1e-6));
  }
  // The trochoidal fillet is concave; the root arc (an external gear's root circle) convex.
  CHECK(flank_signed_curvature(t, Boundary_curve::right_fillet, 0.2) < 0.0);
  CHECK(flank_signed_curvature(t, Boundary_curve::left_fillet, 0.2) < 0.0);
  CHECK(flank_signed_curvature(t, Boundary_curve::right_fillet, 0.999) == Approx(1 / t.root_radius).epsilon(1e-6));
  CHECK(flank_signed_curvature(t, Boundary_curve::top_land, 0.5) == Approx(1 / t.tip_radius).epsilon(1e-6));
}

TEST_CASE("Hertz for the paper's pair at the pitch point matches README Table 4", "[hertz]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const double a = 60.0;
  const Contact_result c = tooth_contact_analysis(t, t, a, rotation_at_pitch_point(t, t, a));
  REQUIRE(c.contacts.size() == 1);
  const Contact_point& cp = c.contacts.front();
  const double k1 = flank_signed_curvature(t, Boundary_curve::right_profile, cp.t1);
  const double k2 = flank_signed_curvature(t, Boundary_curve::right_profile, cp.t2);
  CHECK(1 / k1 == Approx(10.2606).epsilon(2e-5)); // r sin(alpha) = 30 sin 20 deg
  CHECK(1 / k2 == Approx(10.2606).epsilon(2e-5));
  const double normal_load = 120000.0 / t.base_radius[right_flank]; // torque / base radius
  CHECK(normal_load == Approx(4256.7).epsilon(1e-4));
  const auto h = hertz_line_contact(normal_load / 20.0, k1, k2, contact_modulus(steel, steel));
  CHECK(h.p_max == Approx(1234.4).epsilon(1e-4));
  CHECK(2 * h.half_width == Approx(0.2195).epsilon(5e-4)); // the contact width (README: 0.2195 mm)
}
