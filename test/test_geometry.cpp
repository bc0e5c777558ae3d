#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/section.h"
#include "../src/detail/pair_geometry.h" // the pair analysis' flank views (internal)

#include <algorithm>
#include <cstring>
#include <random>

using namespace gearquad;
using Catch::Matchers::WithinAbs;
using gq_test::pi;

namespace {

// Arc tooth thickness on the circle of radius r, measured on the built flank curves.
double thickness_at(const Tooth& t, double r) {
  const Curve& L = t.curve(Boundary_curve::left_profile);
  const Curve& R = t.curve(Boundary_curve::right_profile);
  const Vec2 pl = L.point(gq_test::t_at_radius(L, r)), pr = R.point(gq_test::t_at_radius(R, r));
  return r * (polar_y(pr) - polar_y(pl));
}

// Centre of the rack's tip circle in the gear frame when the gear has turned by phi.
Vec2 cutter_centre(const Generating_circle& g, double phi) {
  const Vec2 c{g.cx - g.pitch_radius * phi, g.cy};
  return rotate(c, -phi);
}

// Smallest distance from p to the path of the rack's tip-circle centre.
double distance_to_centre_path(const Generating_circle& g, const Vec2& p) {
  double best = 1e300, best_phi = 0;
  for (int i = -40000; i <= 40000; ++i) {
    const double phi = i * 2e-5;
    const double d = norm(p - cutter_centre(g, phi));
    if (d < best) { best = d; best_phi = phi; }
  }
  double lo = best_phi - 4e-5, hi = best_phi + 4e-5;
  for (int it = 0; it < 200; ++it) { // golden-section search
    const double a = lo + 0.382 * (hi - lo), b = lo + 0.618 * (hi - lo);
    if (norm(p - cutter_centre(g, a)) < norm(p - cutter_centre(g, b))) hi = b; else lo = a;
  }
  return norm(p - cutter_centre(g, 0.5 * (lo + hi)));
}

} // namespace

TEST_CASE("geometry: pitch-circle tooth thickness m(pi/2 + 2 x tan alpha)", "[geometry]") {
  for (double x : {-0.3, 0.0, 0.25, 0.6}) {
    auto p = gq_test::paper_gear();
    p.profile_shift = x;
    p.teeth = 40;
    const Tooth t = make_rack_tooth(p);
    const double expected = p.module * (pi / 2 + 2 * x * std::tan(20 * pi / 180));
    CHECK_THAT(thickness_at(t, t.pitch_radius), WithinAbs(expected, 1e-9));
    CHECK_THAT(t.pitch_thickness, WithinAbs(expected, 1e-12));
  }
  SECTION("asymmetric: m pi/2 + x m (tan aL + tan aR), thinning subtracted") {
    auto p = gq_test::asymmetric_gear();
    p.profile_shift = 0.2;
    p.thinning = 0.05;
    const Tooth t = make_rack_tooth(p);
    const double expected = p.module * pi / 2 + 0.2 * p.module * (std::tan(20 * pi / 180) + std::tan(30 * pi / 180)) - 0.05;
    CHECK_THAT(thickness_at(t, t.pitch_radius), WithinAbs(expected, 1e-9));
  }
}

TEST_CASE("geometry: base, tip, root and rim radii as designed", "[geometry]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  CHECK_THAT(t.pitch_radius, WithinAbs(30.0, 1e-12));
  CHECK_THAT(t.tip_radius, WithinAbs(32.0, 1e-12));
  CHECK_THAT(t.root_radius, WithinAbs(27.5, 1e-12));
  CHECK_THAT(t.base_radius[1], WithinAbs(30.0 * std::cos(20 * pi / 180), 1e-12));
  CHECK_THAT(t.rim_radius, WithinAbs(27.5 - 4.5, 1e-12)); // default: a rim as deep as the tooth
  CHECK_THAT(norm(t.P[1]), WithinAbs(32.0, 1e-12));
  CHECK_THAT(norm(t.P[2]), WithinAbs(32.0, 1e-12));
  CHECK_THAT(norm(t.P[5]), WithinAbs(27.5, 1e-12));
  CHECK_THAT(norm(t.P[8]), WithinAbs(23.0, 1e-12));
  // The fillet's lowest point is on the root circle and none is below it.
  double rmin = 1e300;
  for (const Vec2& p : t.curve(Boundary_curve::right_fillet).polyline(2000)) rmin = std::min(rmin, norm(p));
  CHECK(rmin >= 27.5 - 1e-12);
  CHECK_THAT(rmin, WithinAbs(27.5, 1e-9));
  CHECK_FALSE(t.undercut[0]);
  CHECK_FALSE(t.undercut[1]);
}

TEST_CASE("geometry: involute points satisfy the involute equation", "[geometry]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear(), gq_test::undercut_gear()}) {
    const Tooth t = make_rack_tooth(p);
    for (int side = 0; side < 2; ++side) {
      const Curve& c = t.curve(side ? Boundary_curve::right_profile : Boundary_curve::left_profile);
      const double rb = t.base_radius[side];
      const double alpha = p.flank[side].pressure_angle_deg * pi / 180;
      const double s_half = pi * p.module / 4 + p.profile_shift * p.module * std::tan(alpha) - p.thinning / 2;
      const double beta0 = s_half / t.pitch_radius + std::tan(alpha) - alpha; // start on the base circle
      for (int i = 0; i <= 50; ++i) {
        const Curve_sample cs = c.sample(i / 50.0);
        Vec2 q = cs.point;
        Vec2 n = perp_left(cs.tangent);
        if (side == 0) { q.x = -q.x; n.x = -n.x; } // mirror the left flank onto the right
        // The normal of an involute is tangent to its base circle ...
        CHECK_THAT(std::abs(cross(q, n)), WithinAbs(rb, 1e-9));
        // ... and the unwound string equals the base-circle arc from the involute's start.
        const Vec2 foot = q - n * dot(q, n);
        const double unwound = norm(q - foot);
        const double arc = rb * std::abs(beta0 - polar_y(foot));
        CHECK_THAT(unwound, WithinAbs(arc, 1e-9));
      }
    }
  }
}

TEST_CASE("geometry: fillet points satisfy the envelope condition of the generating motion", "[geometry]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::undercut_gear()}) {
    const Tooth t = make_rack_tooth(p);
    const Generating_circle& g = t.generating[1];
    const Curve& f = t.curve(Boundary_curve::right_fillet);
    const double t_end = f.junctions().empty() ? 1.0 : f.junctions().front(); // trochoid part
    for (int i = 0; i <= 40; ++i) {
      const Vec2 q = f.point(t_end * i / 40.0);
      // On the envelope of the tip circle: at distance rho from the path of its centre.
      CHECK_THAT(distance_to_centre_path(g, q), WithinAbs(g.radius, 1e-9));
    }
  }
}

TEST_CASE("geometry: the fillet meets the involute and the root circle tangentially", "[geometry]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::asymmetric_gear()}) {
    const Tooth t = make_rack_tooth(p);
    for (int side = 0; side < 2; ++side) {
      const Curve& prof = t.curve(side ? Boundary_curve::right_profile : Boundary_curve::left_profile);
      const Curve& fil = t.curve(side ? Boundary_curve::right_fillet : Boundary_curve::left_fillet);
      CHECK(norm(prof.end() - fil.start()) < 1e-12);
      CHECK(gq_test::angle_between(prof.tangent(1.0), fil.tangent(0.0)) < 1e-6);
      // The trochoid reaches the root circle with its tangent perpendicular to the radius.
      REQUIRE(fil.junctions().size() == 1);
      const double tj = fil.junctions()[0];
      const Vec2 q = fil.point(tj);
      CHECK_THAT(norm(q), WithinAbs(t.root_radius, 1e-9));
      CHECK(std::abs(dot(normalized(q), fil.tangent(tj - 1e-12))) < 1e-6);
    }
  }
  SECTION("a full-round rack tip reaches the root in the middle of the space") {
    auto p = gq_test::paper_gear();
    const double a = 20 * pi / 180;
    const double rho_max = (pi * p.module / 4 - 1.25 * p.module * std::tan(a)) / ((1 - std::sin(a)) / std::cos(a));
    p.flank[0].fillet_radius_coef = p.flank[1].fillet_radius_coef = rho_max / p.module * (1 - 1e-14);
    const Tooth t = make_rack_tooth(p);
    const Curve& fil = t.curve(Boundary_curve::right_fillet);
    CHECK(fil.junctions().empty());
    CHECK_THAT(polar_y(fil.end()), WithinAbs(pi / p.teeth, 1e-9));
    CHECK(std::abs(dot(normalized(fil.end()), fil.tangent(1.0))) < 1e-6);
    p.flank[1].fillet_radius_coef = rho_max / p.module * 1.01;
    CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("fillet_radius_coef (right flank)"));
  }
}

TEST_CASE("geometry: undercut puts P3/P4 on the crossing and keeps the section simple", "[geometry]") {
  const auto p = gq_test::undercut_gear();
  const Tooth t = make_rack_tooth(p);
  CHECK(t.undercut[0]);
  CHECK(t.undercut[1]);
  CHECK(check_tooth_simple(t, 256).empty());
  const Curve& prof = t.curve(Boundary_curve::right_profile);
  const Curve& fil = t.curve(Boundary_curve::right_fillet);
  CHECK(norm(prof.end() - fil.start()) < 1e-12);
  // P4 lies on the involute (its polar angle obeys the involute equation) ...
  const double rb = t.base_radius[1], r = norm(t.P[4]);
  const double beta0 = (pi * p.module / 4) / t.pitch_radius + std::tan(20 * pi / 180) - 20 * pi / 180;
  const double eps = std::sqrt(r * r - rb * rb) / rb;
  CHECK_THAT(polar_y(t.P[4]), WithinAbs(beta0 - (eps - std::atan(eps)), 1e-9));
  // ... and the curves cross there instead of touching.
  CHECK(gq_test::angle_between(prof.tangent(1.0), fil.tangent(0.0)) > 1e-2);
  CHECK(t.form_radius[1] > rb);
}

TEST_CASE("geometry: a symmetric tooth is mirror symmetric about Y_L", "[geometry]") {
  for (const auto& p : {gq_test::paper_gear(), gq_test::undercut_gear()}) {
    const Tooth t = make_rack_tooth(p);
    const std::pair<Boundary_curve, Boundary_curve> pairs[] = {
        {Boundary_curve::left_fillet, Boundary_curve::right_fillet},
        {Boundary_curve::left_profile, Boundary_curve::right_profile},
        {Boundary_curve::left_rim_side, Boundary_curve::right_rim_side}};
    for (int i = 0; i <= 100; ++i) {
      const double u = i / 100.0;
      for (const auto& pr : pairs) {
        const Vec2 a = t.curve(pr.first).point(u), b = t.curve(pr.second).point(u);
        CHECK(std::abs(a.x + b.x) < 1e-9);
        CHECK(std::abs(a.y - b.y) < 1e-9);
      }
      const Vec2 a = t.curve(Boundary_curve::top_land).point(u), b = t.curve(Boundary_curve::top_land).point(1 - u);
      CHECK(std::abs(a.x + b.x) < 1e-9);
      CHECK(std::abs(a.y - b.y) < 1e-9);
    }
  }
}

TEST_CASE("geometry: an N-tooth section is N rotated copies sharing rim sides", "[geometry]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const Section s = make_section(t, 3);
  REQUIRE(s.indices == std::vector<int>{-1, 0, 1});
  CHECK_FALSE(s.full_gear);
  for (int k : s.indices)
    for (int c = 0; c < boundary_curve_count; ++c)
      for (double u : {0.0, 0.3, 1.0}) {
        const auto bc = static_cast<Boundary_curve>(c);
        CHECK(norm(s.curve(k, bc).point(u) - rotate(t.curve(bc).point(u), -k * 2 * pi / 30)) < 1e-12);
      }
  for (int k = -1; k < 1; ++k)
    for (double u : {0.0, 0.5, 1.0})
      CHECK(norm(s.curve(k, Boundary_curve::right_rim_side).point(u) -
                 s.curve(k + 1, Boundary_curve::left_rim_side).point(u)) < 1e-12);
  const Section whole = make_section(t, 30);
  CHECK(whole.full_gear);
  CHECK(whole.size() == 30);
  CHECK(norm(whole.curve(29, Boundary_curve::right_rim_side).point(0.5) -
             whole.curve(0, Boundary_curve::left_rim_side).point(0.5)) < 1e-12);
  CHECK_THROWS_WITH(make_section(t, 31), Catch::Contains("section teeth = 31"));
  CHECK_THROWS_WITH(make_section(t, 0), Catch::Contains("section teeth = 0"));
}

TEST_CASE("geometry: bad parameters give errors that name the parameter", "[geometry]") {
  auto p = gq_test::paper_gear();
  p.teeth = 3;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("teeth = 3"));
  p = gq_test::paper_gear();
  p.addendum_coef = 1.8;
  p.profile_shift = 1.0;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("pointed tooth"));
  p = gq_test::paper_gear();
  p.rim_inner_radius = 27.3;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("rim_inner_radius"));
  p.rim_inner_radius = -1;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("rim_inner_radius"));
  p = gq_test::paper_gear();
  p.flank[1].pressure_angle_deg = 50;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("pressure_angle (right flank)"));
  p = gq_test::paper_gear();
  p.module = -2;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("module"));
  p = gq_test::paper_gear();
  p.teeth = 5;
  p.profile_shift = -2.0;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("root radius"));
}

TEST_CASE("geometry: every gear of a parameter sweep is valid or a clear error", "[geometry]") {
  int valid = 0, rejected = 0;
  for (int z : {5, 8, 10, 14, 17, 25, 40, 80, 150})
    for (double aL : {14.5, 20.0, 25.0, 35.0})
      for (double aR : {14.5, 20.0, 30.0})
        for (double x : {-0.5, 0.0, 0.5, 1.0})
          for (double rho : {0.1, 0.25, 0.45}) {
            auto p = gq_test::paper_gear();
            p.teeth = z;
            p.flank[0] = {aL, rho};
            p.flank[1] = {aR, rho};
            p.profile_shift = x;
            try {
              const Tooth t = make_rack_tooth(p);
              CHECK(check_tooth_simple(t, 96).empty());
              CHECK(t.tip_radius > t.form_radius[0]);
              ++valid;
            } catch (const Error& e) {
              CHECK(std::string(e.what()).size() > 20);
              ++rejected;
            }
          }
  CHECK(valid > 300);
  CHECK(rejected > 0);
}

TEST_CASE("geometry: an asymmetric rack is rejected only when its tip land is truly empty", "[geometry]") {
  // [35, 20] deg with a 1.25 m dedendum: the rack's tip land is pi/2 - 1.25 (tan 35 + tan 20)
  // = 0.2405 m wide without fillets, off the middle of the tooth space.
  auto p = gq_test::paper_gear();
  const double m = p.module, aL = 35 * pi / 180, aR = 20 * pi / 180;
  const double sharp = pi * m / 2 - 1.25 * m * (std::tan(aL) + std::tan(aR));
  CHECK_THAT(sharp / m, WithinAbs(0.2405, 5e-4));
  const double kL = (1 - std::sin(aL)) / std::cos(aL), kR = (1 - std::sin(aR)) / std::cos(aR);
  SECTION("a wide land with tip fillets: a valid tooth whose fillets end on the root circle") {
    p.flank[0] = {35.0, 0.15};
    p.flank[1] = {20.0, 0.15};
    const Tooth t = make_rack_tooth(p);
    CHECK(check_tooth_simple(t, 256).empty());
    // Land with fillets 0.057 m; its far end lies left of the middle of the space, so the rim
    // side moves there: the left (35 deg) fillet is the trochoid alone, ending on the root circle
    // with its tangent perpendicular to the radius, and the right one runs over the whole land.
    const double land = sharp - 0.15 * m * (kL + kR);
    CHECK_THAT(land / m, WithinAbs(0.0574, 5e-4));
    const Curve& lf = t.curve(Boundary_curve::left_fillet);
    const Curve& rf = t.curve(Boundary_curve::right_fillet);
    CHECK(lf.junctions().empty());
    REQUIRE(rf.junctions().size() == 1);
    CHECK_THAT(norm(t.P[5]), WithinAbs(t.root_radius, 1e-9));
    CHECK_THAT(norm(t.P[6]), WithinAbs(t.root_radius, 1e-9));
    CHECK(norm(lf.end() - t.P[5]) < 1e-9);
    CHECK(norm(rf.end() - t.P[6]) < 1e-9);
    CHECK(std::abs(dot(normalized(lf.end()), lf.tangent(1.0))) < 1e-6);
    CHECK(std::abs(dot(normalized(rf.end()), rf.tangent(1.0))) < 1e-6);
    // The root arc is the land: its length on the root circle r_f, land / r_p radians.
    const double arc = rf.length() * (1 - rf.junctions()[0]);
    CHECK_THAT(arc / t.root_radius, WithinAbs(land / t.pitch_radius, 1e-7));
    // The rim sides are one pitch apart and the left one moved beyond -pi/z.
    const double bl = polar_y(t.P[5]), br = polar_y(t.P[6]);
    CHECK_THAT(br - bl, WithinAbs(2 * pi / p.teeth, 1e-12));
    CHECK(bl < -pi / p.teeth);
    CHECK_THAT(polar_y(t.P[7]), WithinAbs(bl, 1e-12));
    CHECK_THAT(polar_y(t.P[8]), WithinAbs(br, 1e-12));
    // Neighbouring teeth share their rim sides, and the whole gear closes.
    const Section s = make_section(t, 3);
    for (int k = -1; k < 1; ++k)
      for (double u : {0.0, 0.5, 1.0})
        CHECK(norm(s.curve(k, Boundary_curve::right_rim_side).point(u) - s.curve(k + 1, Boundary_curve::left_rim_side).point(u)) < 1e-12);
    const Section whole = make_section(t, p.teeth);
    CHECK(norm(whole.curve(p.teeth - 1, Boundary_curve::right_rim_side).point(0.5) -
               whole.curve(0, Boundary_curve::left_rim_side).point(0.5)) < 1e-12);
    // The mirrored rack [20, 35] gives the mirrored tooth.
    auto q = p;
    std::swap(q.flank[0], q.flank[1]);
    const Tooth tm = make_rack_tooth(q);
    for (double u : {0.0, 0.4, 1.0}) {
      const Vec2 a = t.curve(Boundary_curve::left_fillet).point(u), b = tm.curve(Boundary_curve::right_fillet).point(u);
      CHECK(norm(Vec2{-a.x, a.y} - b) < 1e-9);
    }
  }
  SECTION("the same land without fillets is valid; a symmetric rack keeps its rim sides at -/+ pi/z") {
    p.flank[0] = {35.0, 0.0};
    p.flank[1] = {20.0, 0.0};
    CHECK(check_tooth_simple(make_rack_tooth(p), 256).empty());
    const Tooth s = make_rack_tooth(gq_test::paper_gear());
    CHECK_THAT(polar_y(s.P[6]), WithinAbs(pi / 30, 1e-15));
    CHECK_THAT(polar_y(s.P[5]), WithinAbs(-pi / 30, 1e-15));
  }
  SECTION("fillets that overlap on the land: the error names the flank and the largest radius") {
    p.flank[0] = {35.0, 0.25};
    p.flank[1] = {20.0, 0.25};
    CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("fillet_radius_coef (right flank) = 0.25 is too large") &&
                                              Catch::Contains("tip fillets") && Catch::Contains("use at most"));
    // The radius the message proposes for the right flank is the limit.
    const double right_max = (sharp - 0.25 * m * kL) / kR / m;
    p.flank[1].fillet_radius_coef = right_max * (1 - 1e-9);
    CHECK_NOTHROW(make_rack_tooth(p));
    p.flank[1].fillet_radius_coef = right_max * (1 + 1e-6);
    CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains(std::to_string(right_max).substr(0, 6)) && Catch::Contains("on the right flank"));
  }
  SECTION("a truly pointed rack: its flanks meet before the dedendum line") {
    p.flank[0] = {40.0, 0.0};
    p.flank[1] = {40.0, 0.0};
    CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("the rack tooth is pointed") && Catch::Contains("dedendum_coef 1.25") &&
                                              Catch::Contains("reduce dedendum_coef below 0.936"));
    p.dedendum_coef = 0.93;
    p.addendum_coef = 0.7;
    CHECK_NOTHROW(make_rack_tooth(p));
  }
}

// The robustness sweep (issue 15): 110 runs failed because the default rim radius (root radius
// minus tooth height) came out <= 0 on small pinions, with a message to lower rim_inner_radius.
TEST_CASE("geometry: the default rim of a small pinion, and the messages when no rim fits", "[geometry]") {
  auto p = gq_test::paper_gear();
  p.teeth = 6;
  p.profile_shift = 0.2; // root radius 3.9 mm, below the tooth height 4.5 mm
  const Tooth t = make_rack_tooth(p);
  CHECK_THAT(t.root_radius, WithinAbs(3.9, 1e-12));
  CHECK_THAT(t.rim_radius, WithinAbs(0.25 * 3.9, 1e-12)); // a quarter of the root radius
  // Where the tooth-height rim is deeper than a quarter, it stays as it was.
  CHECK_THAT(make_rack_tooth(gq_test::paper_gear()).rim_radius, WithinAbs(23.0, 1e-12));
  // A root circle too small for any rim: raise the shift or the teeth, not "lower rim_inner_radius".
  p.teeth = 5;
  p.profile_shift = -0.6; // root radius 1.3 mm, three quarters of it 0.975 < 1 mm = 0.5 m
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("the default rim is 0.975 mm thick") &&
                                            Catch::Contains("root circle is too small for a rim") &&
                                            !Catch::Contains("lower rim_inner_radius"));
  // An explicit rim that is too deep: the message says how far to lower it.
  p = gq_test::paper_gear();
  p.rim_inner_radius = 27.3;
  CHECK_THROWS_WITH(make_rack_tooth(p), Catch::Contains("lower rim_inner_radius to at most 26.5 mm"));
}

// The robustness sweep (seed 2, design 61): a slightly undercut flank (the rack's straight flank
// just below the interference point) crosses the involute within a micrometre of the base circle,
// between the polylines' first samples; it was refused with "the fillet does not meet the involute".
TEST_CASE("geometry: a slightly undercut flank meets its involute just above the base circle", "[geometry]") {
  Rack_gear_params p;
  p.module = 6.592;
  p.teeth = 29;
  p.flank[0] = p.flank[1] = {17.77, 0.088};
  p.addendum_coef = 1.179;
  p.dedendum_coef = 1.365;
  p.profile_shift = -0.059;
  const Tooth t = make_rack_tooth(p);
  for (int f = 0; f < 2; ++f) {
    CHECK(t.undercut[f]);
    CHECK(t.form_radius[f] >= t.base_radius[f]);
    CHECK(t.form_radius[f] - t.base_radius[f] < 1e-2);
  }
  CHECK(norm(t.curve(Boundary_curve::right_profile).end() - t.curve(Boundary_curve::right_fillet).start()) < 1e-9);
  CHECK(check_tooth_simple(t).empty());
}

TEST_CASE("geometry: the pair analysis' flank views give the curve's own samples through their memo", "[geometry]") {
  // Flank_view memoizes c->sample(t) by t's bits in a direct-mapped table of 512 slots: 20,000
  // parameters in random order, each asked several times, collide in every slot. Each answer
  // must be the curve's own sample, mirrored for the coast side (with the slot's key unchecked,
  // most were another parameter's).
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  for (const bool mirror : {false, true}) {
    const Curve& c = t.curve(mirror ? Boundary_curve::left_profile : Boundary_curve::right_profile);
    const detail::Flank_view view(c, mirror, 48);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> ts(20000);
    for (double& x : ts) x = u(rng);
    std::size_t differ = 0;
    for (int round = 0; round < 3; ++round) {
      std::shuffle(ts.begin(), ts.end(), rng);
      for (double x : ts) {
        Curve_sample want = c.sample(x);
        if (mirror) { want.point.x = -want.point.x; want.tangent.x = -want.tangent.x; }
        const Curve_sample got = view.sample(x);
        differ += std::memcmp(&got, &want, sizeof got) != 0;
      }
    }
    CHECK(differ == 0);
  }
}
