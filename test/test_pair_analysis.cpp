// Pair analysis: contact ratio from the flanks, backlash, zero-backlash centre distance, the
// range of centre distances, and the pair checks (interference, no contact, unreachable
// centre distances, contact ratio below 1), on the paper's pair and the data/pairs spread,
// each figure checked against the involute closed forms written out here independently.
#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/job.h"
#include "gearquad/pair_analysis.h"

#include <filesystem>

using namespace gearquad;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gq_test::pi;

namespace {

double inv(double a) { return std::tan(a) - a; }

// Arc thickness of a rack-generated tooth on the circle of radius R: each flank's half angle
// is s/(2 r) + inv(alpha_f) - inv(alpha_f(R)), cos alpha_f(R) = rb_f / R (asymmetric alike).
double thickness_at(const Tooth& t, double R) {
  double half = 0.0;
  for (int f = 0; f < 2; ++f) {
    const double alpha = std::acos(t.base_radius[f] / t.pitch_radius);
    half += inv(alpha) - inv(std::acos(t.base_radius[f] / R));
  }
  return R * (t.pitch_thickness / t.pitch_radius + half);
}

// Circumferential backlash on the operating pitch circles: p_w - s_w1 - s_w2.
double involute_backlash_t(const Tooth& g1, const Tooth& g2, double a) {
  const double rw1 = a * g1.teeth / (g1.teeth + g2.teeth), rw2 = a * g2.teeth / (g1.teeth + g2.teeth);
  return 2 * pi * rw1 / g1.teeth - thickness_at(g1, rw1) - thickness_at(g2, rw2);
}

// Increasing f: x with f(x) = 0 by bisection.
template <class F> double bisect(F f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Path of contact on the line of action over the base pitch, limited by the tip and the form
// circles of both gears (the active involutes), flank f.
double involute_ratio_active(const Tooth& g1, const Tooth& g2, double a, int f) {
  const double rb1 = g1.base_radius[f], rb2 = g2.base_radius[f];
  const double aw = std::acos((rb1 + rb2) / a), T = a * std::sin(aw);
  auto leg = [](double r, double rb) { return std::sqrt(r * r - rb * rb); };
  const double rf1 = std::max(g1.form_radius[f], rb1), rf2 = std::max(g2.form_radius[f], rb2);
  const double s = std::max(leg(rf1, rb1), T - leg(g2.tip_radius, rb2));
  const double e = std::min(leg(g1.tip_radius, rb1), T - leg(rf2, rb2));
  return (e - s) / (2 * pi * rb1 / g1.teeth);
}

struct Pair { std::string name; Tooth g1, g2; double a; };

Pair job_pair(const std::string& path) {
  const Job j = read_job(path);
  return {std::filesystem::path(path).stem().string(), make_tooth(j, 1), make_tooth(j, 2), j.centre_distance};
}

Pair paper() {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  return {"paper", t, t, 60.0};
}

} // namespace

TEST_CASE("pair analysis of the paper's pair at 60 mm", "[pair]") {
  const Pair p = paper();
  const Pair_analysis r = analyse_pair(p.g1, p.g2, p.a);
  CHECK_THAT(r.side[drive_side].operating_pressure_angle_deg, WithinAbs(20.0, 1e-12));
  CHECK_THAT(r.side[coast_side].operating_pressure_angle_deg, WithinAbs(20.0, 1e-12));
  // (2 sqrt(32^2 - rb^2) - 60 sin 20) / (pi 2 cos 20) = 1.65351
  const double rb = 30 * std::cos(20 * pi / 180);
  const double eps = (2 * std::sqrt(32.0 * 32.0 - rb * rb) - 60 * std::sin(20 * pi / 180)) / (2 * pi * std::cos(20 * pi / 180));
  CHECK_THAT(eps, WithinAbs(1.65351, 1e-5));
  for (int s : {0, 1}) {
    CHECK_THAT(r.side[s].contact_ratio, WithinAbs(eps, 1e-7));
    CHECK_THAT(r.side[s].contact_ratio_unloaded, WithinAbs(eps, 1e-7));
    CHECK_THAT(r.side[s].contact_ratio_tip_circles, WithinAbs(eps, 1e-12));
    CHECK_THAT(r.side[s].contact_ratio_active, WithinAbs(eps, 1e-12));
  }
  CHECK_FALSE(r.contact_ratio_below_one);
  CHECK(r.warnings.empty());
  // Standard gears at the reference centre distance: no backlash, and 60 mm is the zero-backlash one.
  CHECK_THAT(r.backlash_normal, WithinAbs(0.0, 1e-9));
  CHECK_THAT(r.zero_backlash_centre_distance, WithinAbs(60.0, 1e-7));
  // One pair at the pitch point, on the line of action: levers rb, pressure angle alpha_w.
  REQUIRE(r.contacts.size() == 1);
  const Pair_contact& c = r.contacts.front();
  CHECK(c.on_profiles);
  CHECK_THAT(c.point.radius1, WithinAbs(30.0, 1e-7));
  CHECK_THAT(c.lever1, WithinAbs(rb, 1e-7));
  CHECK_THAT(c.lever2, WithinAbs(rb, 1e-7));
  CHECK_THAT(c.pressure_angle_deg, WithinAbs(20.0, 1e-5));
  CHECK_THAT(1 / c.curvature1, WithinAbs(30 * std::sin(20 * pi / 180), 1e-4));
  CHECK_THAT(1 / c.curvature2, WithinAbs(30 * std::sin(20 * pi / 180), 1e-4));
  // The contact interval of tooth 0 holds the pitch point and spans eps pitches.
  CHECK(r.side[drive_side].contact_start_rotation1 < r.rotation1);
  CHECK(r.side[drive_side].contact_end_rotation1 > r.rotation1);
}

TEST_CASE("pair analysis: backlash at larger centre distances and from thinning against the involute forms", "[pair]") {
  const Pair p = paper();
  for (double a : {60.2, 60.5, 61.0}) {
    const Pair_analysis r = analyse_pair(p.g1, p.g2, a);
    const double aw = std::acos(2 * p.g1.base_radius[1] / a);
    CHECK_THAT(r.side[drive_side].operating_pressure_angle_deg, WithinAbs(aw * 180 / pi, 1e-12));
    const double jt = involute_backlash_t(p.g1, p.g2, a);
    CHECK(jt > 0.0);
    CHECK_THAT(r.backlash_circumferential, WithinAbs(jt, 1e-8));
    CHECK_THAT(r.backlash_normal, WithinAbs(jt * std::cos(aw), 1e-8));
    CHECK_THAT(r.side[drive_side].contact_ratio, WithinAbs(involute_ratio_active(p.g1, p.g2, a, 1), 1e-7));
  }
  auto q = gq_test::paper_gear();
  q.thinning = 0.1;
  const Tooth t = make_rack_tooth(q);
  const Pair_analysis r = analyse_pair(t, t, 60.0);
  CHECK_THAT(r.backlash_circumferential, WithinAbs(0.2, 1e-8)); // 0.1 mm from each gear on the pitch circle
  CHECK_THAT(r.backlash_normal, WithinAbs(0.2 * std::cos(20 * pi / 180), 1e-8));
  // Zero backlash: inv(alpha_w) = inv(alpha) - thinning sum / (2 r) ... solved on the closed form.
  const double a0 = bisect([&](double a) { return involute_backlash_t(t, t, a); }, 59.0, 61.0);
  CHECK(a0 < 60.0);
  CHECK_THAT(r.zero_backlash_centre_distance, WithinAbs(a0, 1e-7));
}

TEST_CASE("pair analysis: interference is an error with the smallest centre distance unless allowed", "[pair]") {
  const Pair p = paper();
  const double jn = involute_backlash_t(p.g1, p.g2, 59.8) * 2 * p.g1.base_radius[1] / 59.8;
  CHECK_THAT(jn, WithinAbs(-0.13507, 1e-5));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 59.8),
                    Contains("centre_distance = 59.8 mm") && Contains("coast (left) flanks interfere by 0.135066") &&
                        Contains("at least 60 mm (zero backlash)") && Contains("thinning"));
  Pair_analysis_options o;
  o.allowed_interference = 0.2;
  const Pair_analysis r = analyse_pair(p.g1, p.g2, 59.8, o);
  CHECK_THAT(r.backlash_normal, WithinAbs(jn, 1e-8));
  o.allowed_interference = 0.1;
  // With 0.1 mm allowed, the smallest centre distance is where the interference is 0.1 mm.
  const double amin = bisect([&](double a) { return involute_backlash_t(p.g1, p.g2, a) * 2 * p.g1.base_radius[1] / a + 0.1; }, 59.6, 60.0);
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 59.8, o), Contains("at least " + std::to_string(amin).substr(0, 7)) && Contains("0.1 mm interference allowed"));
  o.allowed_interference = -1;
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 60.0, o), Contains("allowed interference = -1 mm"));
}

TEST_CASE("pair analysis: centre distances that cannot work give the range that can", "[pair]") {
  const Pair p = paper();
  // Contact ratio 1 on the closed form: the upper end of the working range.
  const double a1 = bisect([&](double a) { return 1.0 - involute_ratio_active(p.g1, p.g2, a, 1); }, 60.0, 63.9);
  CHECK_THAT(a1, WithinAbs(61.4268, 1e-4));
  const Centre_distance_range cr = centre_distance_range(p.g1, p.g2);
  CHECK_THAT(cr.min, WithinAbs(60.0, 1e-7));
  CHECK_THAT(cr.zero_backlash, WithinAbs(60.0, 1e-7));
  CHECK_THAT(cr.max_contact_ratio_one, WithinAbs(a1, 1e-6));
  CHECK_THAT(cr.max_tips, WithinAbs(64.0, 1e-12));
  CHECK_THAT(cr.tip_root_limit, WithinAbs(59.5, 1e-12));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 64.5), Contains("centre_distance = 64.5 mm") && Contains("tip circles") &&
                                                        Contains("do not reach each other") &&
                                                        Contains("from 60 mm to 61.42679 mm mesh with a contact ratio of at least 1"));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 59.0), Contains("the tip of gear 1 (radius 32 mm) reaches below the root circle of gear 2") &&
                                                        Contains("from 60 mm to 61.42679 mm"));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, -1.0), Contains("centre_distance = -1 mm: must be positive"));
  // Between the contact-ratio limit and the tip circles the pair meshes, with a warning.
  const Pair_analysis r = analyse_pair(p.g1, p.g2, 62.0);
  CHECK(r.contact_ratio_below_one);
  CHECK(r.side[drive_side].contact_ratio < 1.0);
  CHECK_THAT(r.side[drive_side].contact_ratio, WithinAbs(involute_ratio_active(p.g1, p.g2, 62.0, 1), 1e-7));
}

TEST_CASE("pair analysis: an undercut pinion with contact ratio below 1 is a warning and a position without contact an error", "[pair]") {
  const Pair p = job_pair(std::string(GEARQUAD_DATA_DIR) + "/pairs/undercut_pinion.toml");
  REQUIRE(p.g1.undercut[right_flank]);
  const Pair_analysis r = analyse_pair(p.g1, p.g2, p.a);
  // The undercut shortens the involute: 0.976 on the flanks against 1.53 from the tip circles.
  const double active = involute_ratio_active(p.g1, p.g2, p.a, 1);
  CHECK_THAT(active, WithinAbs(0.9756, 1e-4));
  CHECK_THAT(r.side[drive_side].contact_ratio, WithinAbs(active, 1e-7));
  CHECK(r.side[drive_side].contact_ratio_tip_circles > 1.5);
  CHECK(r.contact_ratio_below_one);
  REQUIRE_FALSE(r.warnings.empty());
  CHECK_THAT(r.warnings.front(), Contains("contact ratio of the right (drive) flanks is 0.9756 < 1"));
  // Between the end of one pair's contact and the start of the next, only a tip edge touches.
  const Side_analysis& S = r.side[drive_side];
  const double pitch = 2 * pi / p.g1.teeth;
  Pair_analysis_options o;
  o.at_pitch_point = false;
  o.rotation1 = S.contact_end_rotation1 + 0.5 * (pitch - (S.contact_end_rotation1 - S.contact_start_rotation1));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, p.a, o), Contains("no tooth pair touches on its profiles there") &&
                                                          Contains("only an edge touches") && Contains("tooth pairs mesh for gear-1 rotations from"));
  o.rotation1 = S.contact_start_rotation1 + 0.3 * (S.contact_end_rotation1 - S.contact_start_rotation1);
  const Pair_analysis in = analyse_pair(p.g1, p.g2, p.a, o);
  REQUIRE(in.contacts.size() == 1);
  CHECK(in.contacts.front().on_profiles);
  // Farther apart the pitch point leaves the path of contact (the undercut pinion's involute
  // ends above it): an error with the rotations that do mesh.
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 80.0), Contains("at the pitch point (rotation of gear 1 = ") &&
                                                        Contains("no tooth pair touches on its profiles there") &&
                                                        Contains("contact ratio 0.15") && Contains("[refinement] rotation"));
  // Farther still, the active profiles never meet though the tip circles overlap (up to 81 mm).
  const Centre_distance_range cr = centre_distance_range(p.g1, p.g2);
  CHECK(std::isnan(cr.max_contact_ratio_one));
  CHECK_THAT(cr.contact_ratio_at_min, WithinAbs(involute_ratio_active(p.g1, p.g2, cr.min, 1), 1e-6));
  const double a_meet = bisect([&](double a) { return -involute_ratio_active(p.g1, p.g2, a, 1); }, 76.0, 80.99);
  CHECK_THAT(cr.max_meshing, WithinAbs(a_meet, 1e-5));
  CHECK_THROWS_WITH(analyse_pair(p.g1, p.g2, 80.9), Contains("centre_distance = 80.9 mm: the active profiles of the right flanks never meet") &&
                                                        Contains("no centre distance gives a contact ratio of at least 1 (it is 0.9") &&
                                                        Contains("the active profiles meet at all"));
}

TEST_CASE("pair analysis of the spread in data/pairs against the involute closed forms", "[pair]") {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(GEARQUAD_DATA_DIR) + "/pairs"))
    if (e.path().extension() == ".toml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 9);
  for (const std::string& f : files) {
    const Pair p = job_pair(f);
    INFO(p.name);
    if (p.g1.from_points || p.g2.from_points) continue; // profile CSVs (cycloidal.toml): no involute closed forms
    const Pair_analysis r = analyse_pair(p.g1, p.g2, p.a);
    for (int s : {0, 1}) {
      const int fl = s == drive_side ? right_flank : left_flank;
      const double aw = std::acos((p.g1.base_radius[fl] + p.g2.base_radius[fl]) / p.a);
      CHECK_THAT(r.side[s].operating_pressure_angle_deg, WithinAbs(aw * 180 / pi, 1e-10));
      CHECK_THAT(r.side[s].contact_ratio, WithinAbs(involute_ratio_active(p.g1, p.g2, p.a, fl), 2e-7));
      CHECK_THAT(r.side[s].contact_ratio_unloaded, WithinAbs(r.side[s].contact_ratio, 2e-7));
      // Without undercut the form circles do not limit the path here: the tip-circle formula holds.
      if (!p.g1.undercut[fl] && !p.g2.undercut[fl])
        CHECK_THAT(r.side[s].contact_ratio, WithinAbs(r.side[s].contact_ratio_tip_circles, 2e-7));
    }
    const double jt = involute_backlash_t(p.g1, p.g2, p.a);
    CHECK(jt > 0.0); // every job of the spread has backlash
    CHECK_THAT(r.backlash_circumferential, WithinAbs(jt, 1e-7));
    const double awc = std::acos((p.g1.base_radius[0] + p.g2.base_radius[0]) / p.a);
    CHECK_THAT(r.backlash_normal, WithinAbs(jt * p.g2.base_radius[0] / (p.a * p.g2.teeth / (p.g1.teeth + p.g2.teeth)), 1e-7));
    (void)awc;
    const double a0 = bisect([&](double a) { return involute_backlash_t(p.g1, p.g2, a); }, p.a - 2 * p.g1.module, p.a);
    CHECK_THAT(r.zero_backlash_centre_distance, WithinAbs(a0, 1e-6));
    // Pairs in contact at the pitch point: floor or ceil of the contact ratio, all on the line of action.
    const double eps = r.side[drive_side].contact_ratio;
    CHECK((r.contacts.size() == std::size_t(std::floor(eps)) || r.contacts.size() == std::size_t(std::ceil(eps))));
    for (const Pair_contact& c : r.contacts) {
      CHECK(c.on_profiles);
      CHECK_THAT(c.lever1, WithinAbs(p.g1.base_radius[right_flank], 1e-6));
      CHECK_THAT(c.lever2, WithinAbs(p.g2.base_radius[right_flank], 1e-6));
    }
    if (p.name == "high_contact_ratio") CHECK(eps > 2.0);
  }
}

TEST_CASE("pair analysis of teeth from points: numeric contact ratio and no closed forms", "[pair]") {
  Profile_tooth_params pp;
  pp.teeth = 30;
  const Tooth u = make_profile_tooth(read_profile_csv(std::string(GEARQUAD_DATA_DIR) + "/unusual_profile.csv"), pp);
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const Pair_analysis r = analyse_pair(u, t, 60.0);
  CHECK(std::isnan(r.side[drive_side].operating_pressure_angle_deg));
  CHECK(std::isnan(r.side[drive_side].contact_ratio_tip_circles));
  // The tooth with a 20 um tip relief: on its own a pair still touches on both profiles over
  // about the involute's range, but unloaded the relieved tip carries nothing: about 1.1.
  CHECK(r.side[drive_side].contact_ratio > 1.6);
  CHECK(r.side[drive_side].contact_ratio < 1.75);
  CHECK(r.side[drive_side].contact_ratio_unloaded > 1.0);
  CHECK(r.side[drive_side].contact_ratio_unloaded < 1.3);
  REQUIRE(r.contacts.size() == 1);
  CHECK_THAT(r.contacts.front().pressure_angle_deg, WithinAbs(20.0, 1e-2));
  CHECK(std::abs(r.backlash_normal) < 1e-4);
}

namespace {

// ISO 6336-3:2006 section 6 closed forms for a symmetric rack-generated spur tooth (no
// protuberance), written out independently of the geometry: s_Fn, rho_F, and h_F, alpha_F,
// Y_F, Y_S for the load at diameter d_e (method B: the outer point of single pair contact;
// method C: the tip).
struct Iso_ref { double sFn, rhoF, hF, aF, YF, YS; };
Iso_ref iso_closed_form(double m, int z, double x, double alpha_deg, double hfP, double rhofP, double de) {
  const double an = alpha_deg * pi / 180, zn = z;
  const double E = pi / 4 * m - hfP * m * std::tan(an) - (1 - std::sin(an)) * rhofP * m / std::cos(an);
  const double G = rhofP - hfP + x;
  const double H = 2 / zn * (pi / 2 - E / m) - pi / 3;
  double th = pi / 6;
  for (int i = 0; i < 200; ++i) th = 2 * G / zn * std::tan(th) - H;
  Iso_ref r;
  r.sFn = m * (zn * std::sin(pi / 3 - th) + std::sqrt(3.0) * (G / std::cos(th) - rhofP));
  r.rhoF = m * (rhofP + 2 * G * G / (std::cos(th) * (zn * std::cos(th) * std::cos(th) - 2 * G)));
  const double d = m * z, db = d * std::cos(an), ae = std::acos(db / de);
  const double ge = 1 / zn * (pi / 2 + 2 * x * std::tan(an)) + inv(an) - inv(ae);
  const double aF = ae - ge;
  r.hF = m * 0.5 * ((std::cos(ge) - std::sin(ge) * std::tan(aF)) * de / m - zn * std::cos(pi / 3 - th) - G / std::cos(th) + rhofP);
  r.aF = aF * 180 / pi;
  r.YF = 6 * r.hF / m * std::cos(aF) / (std::pow(r.sFn / m, 2) * std::cos(an));
  const double L = r.sFn / r.hF, qs = r.sFn / (2 * r.rhoF);
  r.YS = (1.2 + 0.13 * L) * std::pow(qs, 1 / (1.21 + 2.3 / L));
  return r;
}

} // namespace

TEST_CASE("ISO 6336-3 root stress: the tooth's own geometry reproduces ISO's closed forms", "[pair][iso]") {
  int checked = 0;
  for (int z : {12, 17, 30, 60, 150})
    for (double x : {-0.3, 0.0, 0.5})
      for (double rho : {0.25, 0.38}) {
        auto p = gq_test::paper_gear();
        p.teeth = z;
        p.profile_shift = x;
        p.flank[0] = p.flank[1] = {20.0, rho};
        Tooth t;
        try {
          t = make_rack_tooth(p);
        } catch (const Error& e) { // strong undercut with the larger fillet: no valid tooth to check
          CHECK_THAT(e.what(), Contains("undercut"));
          continue;
        }
        ++checked;
        INFO("z = " << z << ", x = " << x << ", rho = " << rho);
        // Method C: load at the tip (t = 0 on the profile).
        const Iso_ref c = iso_closed_form(2.0, z, x, 20.0, 1.25, rho, 2 * t.tip_radius);
        const Iso6336_root_stress s = iso6336_root_stress(t, right_flank, 0.0, 1000.0, 20.0);
        CHECK_THAT(s.s_Fn, WithinAbs(c.sFn, 1e-7));
        CHECK_THAT(s.rho_F, WithinAbs(c.rhoF, 1e-5));
        CHECK_THAT(s.h_F, WithinAbs(c.hF, 1e-7));
        CHECK_THAT(s.alpha_Fen_deg, WithinAbs(c.aF, 1e-6));
        CHECK_THAT(s.Y_F, WithinAbs(c.YF, 1e-6));
        CHECK_THAT(s.Y_S, WithinAbs(c.YS, 1e-5));
        // The left flank of a symmetric tooth gives the same.
        const Iso6336_root_stress l = iso6336_root_stress(t, left_flank, 0.0, 1000.0, 20.0);
        CHECK_THAT(l.Y_F, WithinAbs(s.Y_F, 1e-6));
        CHECK_THAT(l.Y_S, WithinAbs(s.Y_S, 1e-5));
        // sigma_F0 = F_t / (b m) Y_F Y_S with F_t = F_n cos(alpha_n).
        CHECK_THAT(s.sigma_F0, WithinAbs(s.tangential_force / (20.0 * 2.0) * s.Y_F * s.Y_S, 1e-9));
      }
  CHECK(checked >= 26);
  // The ISO 53 profile A rack (rho_fP = 0.38): the familiar tabulated Y_Fa = 2.52, Y_Sa = 1.63 at z = 30, x = 0.
  auto p = gq_test::paper_gear();
  p.flank[0] = p.flank[1] = {20.0, 0.38};
  const Iso6336_root_stress a = iso6336_root_stress(make_rack_tooth(p), right_flank, 0.0, 1000.0, 20.0);
  CHECK_THAT(a.Y_F, WithinAbs(2.52, 0.02));
  CHECK_THAT(a.Y_S, WithinAbs(1.63, 0.02));
}

TEST_CASE("ISO 6336-3 method B on the paper's pair: load at the outer point of single pair contact", "[pair][iso]") {
  const Pair p = paper();
  const Pair_analysis r = analyse_pair(p.g1, p.g2, p.a);
  const double eps = r.side[drive_side].contact_ratio;
  const double ra = p.g1.tip_radius, rb = p.g1.base_radius[right_flank];
  // ISO: d_en = 2 sqrt((sqrt(ra^2 - rb^2) - pi d cos(alpha) / z (eps - 1))^2 + rb^2).
  const double de = 2 * std::sqrt(std::pow(std::sqrt(ra * ra - rb * rb) - pi * 60 * std::cos(20 * pi / 180) / 30 * (eps - 1), 2) + rb * rb);
  const Iso_ref b = iso_closed_form(2.0, 30, 0.0, 20.0, 1.25, 0.25, de);
  const double te = gq_test::t_at_radius(p.g1.curve(Boundary_curve::right_profile), de / 2);
  const double Fn = 120000.0 / rb; // torque / base radius, N
  const Iso6336_root_stress s = iso6336_root_stress(p.g1, right_flank, te, Fn, 20.0);
  CHECK_THAT(s.Y_F, WithinAbs(b.YF, 1e-6));
  CHECK_THAT(s.Y_S, WithinAbs(b.YS, 1e-5));
  CHECK(s.q_s_in_range);
  // F_t = 2 T / d = 4000 N: sigma_F0 = 4000 / (20 * 2) Y_F Y_S.
  CHECK_THAT(s.tangential_force, WithinAbs(4000.0, 1e-6));
  CHECK_THAT(s.sigma_F0, WithinAbs(100.0 * b.YF * b.YS, 1e-4));
  // At the pitch point (the position the FE model uses) the moment arm is shorter.
  const Pair_contact& c = r.contacts.front();
  const Iso6336_root_stress q = iso6336_root_stress(p.g1, right_flank, c.point.t1, Fn, 20.0);
  CHECK(q.h_F < s.h_F);
  CHECK(q.sigma_F0 < s.sigma_F0);
}

TEST_CASE("ISO 6336-3 root stress generalised to asymmetric teeth and checked for errors", "[pair][iso]") {
  auto p = gq_test::paper_gear();
  p.flank[0] = {35.0, 0.15};
  p.flank[1] = {20.0, 0.15};
  const Tooth t = make_rack_tooth(p);
  const Iso6336_root_stress r = iso6336_root_stress(t, right_flank, 0.3, 1000.0, 20.0);
  const Iso6336_root_stress l = iso6336_root_stress(t, left_flank, 0.3, 1000.0, 20.0);
  // The section is the chord of the two different 30-degree points, the same for both loads.
  CHECK_THAT(r.s_Fn, WithinAbs(l.s_Fn, 1e-12));
  CHECK(norm(r.tension_point - l.compression_point) < 1e-12);
  // Moment and stress from the construction: 6 F_n cos(alpha_Fen) h_F Y_S / (b s_Fn^2).
  for (const auto* s : {&r, &l}) {
    CHECK_THAT(s->bending_moment, WithinAbs(1000.0 * std::cos(s->alpha_Fen_deg * pi / 180) * s->h_F, 1e-9));
    CHECK_THAT(s->sigma_F0, WithinAbs(6 * s->bending_moment * s->Y_S / (20.0 * s->s_Fn * s->s_Fn), 1e-9));
    // The load line passes through the point h_F above the chord's middle on its mid-normal.
    const Vec2 e = normalized(s->tension_point - s->compression_point);
    const Vec2 M = (s->tension_point + s->compression_point) * 0.5, X = M + perp_left(e) * s->h_F * (e.x > 0 ? 1.0 : -1.0);
    CHECK(std::abs(cross(s->load_direction, X - s->load_point)) < 1e-9);
  }
  CHECK_THROWS_WITH(iso6336_root_stress(t, right_flank, 0.3, -1.0, 20.0), Contains("normal force -1 N"));
  CHECK_THROWS_WITH(iso6336_root_stress(t, right_flank, 0.3, 1.0, 0.0), Contains("facewidth = 0 mm"));
}
