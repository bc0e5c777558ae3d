#include "test_common.h"

#include "gearquad/decomposition.h"
#include "gearquad/error.h"
#include "gearquad/seeds.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <random>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {

// CSV of a rack tooth's five upper curves, `n` points per curve, with `decimals` decimals
// (17 significant digits when negative).
std::string tooth_csv(const Tooth& t, int n, int decimals = -1) {
  std::string s = "# sampled from a rack-generated tooth\ncurve,x,y\n";
  const Boundary_curve cs[] = {Boundary_curve::top_land, Boundary_curve::left_profile, Boundary_curve::left_fillet,
                               Boundary_curve::right_profile, Boundary_curve::right_fillet};
  char b[128];
  for (auto c : cs)
    for (int i = 0; i <= n; ++i) {
      const Vec2 p = t.curve(c).point(static_cast<double>(i) / n);
      if (decimals < 0) std::snprintf(b, sizeof b, "%s,%.17g,%.17g\n", to_string(c), p.x, p.y);
      else std::snprintf(b, sizeof b, "%s,%.*f,%.*f\n", to_string(c), decimals, p.x, decimals, p.y);
      s += b;
    }
  return s;
}

std::string write(const std::string& dir, const std::string& name, const std::string& content) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << content;
  return path;
}

} // namespace

TEST_CASE("profile: a tooth read from points reproduces the sampled tooth", "[profile]") {
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  const std::string dir = gq_test::temp_dir("profile_ok");
  const auto pp = read_profile_csv(write(dir, "tooth.csv", tooth_csv(ref, 60)));
  const Tooth t = make_profile_tooth(pp, {30, 0.0});
  CHECK(t.from_points);
  for (int i = 1; i <= 8; ++i) CHECK(norm(t.P[i] - ref.P[i]) < 1e-9);
  for (int c = 0; c < 5; ++c)
    for (int i = 0; i <= 37; ++i) {
      const double u = i / 37.0;
      CHECK(norm(t.curves[c].point(u) - ref.curves[c].point(u)) < 2e-4);
    }
  CHECK(check_tooth_simple(t, 200).empty());
  CHECK_THAT(t.rim_radius, WithinAbs(27.5 - 4.5, 1e-6));
}

TEST_CASE("profile: bad files name the first bad line", "[profile]") {
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  const std::string dir = gq_test::temp_dir("profile_bad");
  const std::string good = tooth_csv(ref, 20);
  CHECK_THROWS_WITH(read_profile_csv(dir + "/missing.csv"), Catch::Contains("cannot open profile file"));
  CHECK_THROWS_WITH(read_profile_csv(write(dir, "h.csv", "name,x,y\n")), Catch::Contains("h.csv:1") && Catch::Contains("header"));
  std::string bad = good;
  bad.replace(bad.find("top_land,") + 9, 1, "q");
  CHECK_THROWS_WITH(read_profile_csv(write(dir, "n.csv", bad)), Catch::Contains("n.csv:3") && Catch::Contains("numbers"));
  CHECK_THROWS_WITH(read_profile_csv(write(dir, "u.csv", good + "tip,1,2\n")), Catch::Contains("unknown curve 'tip'"));
  CHECK_THROWS_WITH(read_profile_csv(write(dir, "f.csv", good + "top_land,1\n")), Catch::Contains("3 fields"));
  // A point moved across the tooth makes the outline cross itself: the error names its line.
  std::vector<std::string> lines;
  {
    std::stringstream ss(good);
    std::string l;
    while (std::getline(ss, l)) lines.push_back(l);
  }
  const int k = 2 + 21 + 10; // the 11th point of left_profile (line k+1 of the file)
  REQUIRE(lines[k].rfind("left_profile,", 0) == 0);
  lines[k] = "left_profile,1.5,30.0";
  std::string crossed;
  for (const auto& l : lines) crossed += l + "\n";
  const auto pp = read_profile_csv(write(dir, "x.csv", crossed));
  CHECK_THROWS_WITH(make_profile_tooth(pp, {30, 0.0}), Catch::Contains("x.csv:"));
  // Fillets must end on the rim sides of a z = 30 gear.
  const auto pp2 = read_profile_csv(write(dir, "z.csv", good));
  CHECK_THROWS_WITH(make_profile_tooth(pp2, {24, 0.0}), Catch::Contains("rim side"));
  // A profile not starting where the top land ends.
  std::vector<std::string> l2 = lines;
  l2 = {};
  {
    std::stringstream ss(good);
    std::string l;
    while (std::getline(ss, l)) l2.push_back(l);
  }
  l2[2 + 21] = "left_profile,-0.8,31.9";
  std::string gap;
  for (const auto& l : l2) gap += l + "\n";
  CHECK_THROWS_WITH(make_profile_tooth(read_profile_csv(write(dir, "g.csv", gap)), {30, 0.0}),
                    Catch::Contains("g.csv:24") && Catch::Contains("must start where top_land starts"));
}

namespace {
// Profile points built in code, as a library user would: no CSV, no line numbers.
Profile_points points_of(const Tooth& t, int n) {
  Profile_points pp;
  const Boundary_curve cs[] = {Boundary_curve::left_fillet, Boundary_curve::left_profile, Boundary_curve::top_land,
                               Boundary_curve::right_profile, Boundary_curve::right_fillet};
  for (int s = 0; s < 5; ++s)
    for (int i = 0; i <= n; ++i) pp.curves[s].points.push_back(t.curve(cs[s]).point(static_cast<double>(i) / n));
  return pp;
}
} // namespace

TEST_CASE("profile: points built in code (no CSV lines) make a tooth or errors naming the point", "[profile]") {
  // Regression: make_profile_tooth read the CSV line numbers that only read_profile_csv fills
  // and crashed on points built in code.
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  const Profile_points good = points_of(ref, 20);
  const Tooth t = make_profile_tooth(good, {30, 0.0});
  CHECK(t.from_points);
  for (int i = 1; i <= 8; ++i) CHECK(norm(t.P[i] - ref.P[i]) < 1e-9);
  CHECK(check_tooth_simple(t, 200).empty());

  Profile_points crossed = good;
  crossed.curves[1].points[10] = {2.5, 30.0}; // left_profile across the tooth and its right flank
  CHECK_THROWS_WITH(make_profile_tooth(crossed, {30, 0.0}),
                    Catch::Contains("profile points: the profile crosses itself") && Catch::Contains("left_profile point 10"));
  crossed.source = "my tooth";
  CHECK_THROWS_WITH(make_profile_tooth(crossed, {30, 0.0}), Catch::Contains("my tooth: the profile crosses") && Catch::Contains("left_profile point 10"));

  Profile_points gap = good;
  gap.curves[1].points[0] = {-0.8, 31.9};
  CHECK_THROWS_WITH(make_profile_tooth(gap, {30, 0.0}),
                    Catch::Contains("left_profile point 0") && Catch::Contains("must start where top_land starts"));
  CHECK_THROWS_WITH(make_profile_tooth(good, {24, 0.0}), Catch::Contains("right_fillet") || Catch::Contains("left_fillet"));
  CHECK_THROWS_WITH(make_profile_tooth(good, {24, 0.0}), Catch::Contains("point 20") && Catch::Contains("rim side"));

  Profile_points few = good;
  few.curves[3].points.resize(1);
  CHECK_THROWS_WITH(make_profile_tooth(few, {30, 0.0}), Catch::Contains("right_profile needs at least two points"));
  Profile_points none;
  CHECK_THROWS_WITH(make_profile_tooth(none, {30, 0.0}), Catch::Contains("left_fillet needs at least two points"));
  Profile_points nan = good;
  nan.curves[2].points[3].y = std::nan("");
  CHECK_THROWS_WITH(make_profile_tooth(nan, {30, 0.0}), Catch::Contains("top_land point 3") && Catch::Contains("finite"));
  // A repeated point is dropped, not refused (measured and rounded data repeat points).
  Profile_points twice = good;
  twice.curves[4].points[5] = twice.curves[4].points[4];
  CHECK_NOTHROW(make_profile_tooth(twice, {30, 0.0}));
  CHECK_THROWS_WITH(make_profile_tooth(good, {30, std::nan("")}), Catch::Contains("rim_inner_radius"));
  CHECK_THROWS_WITH(make_profile_tooth(good, {30, -1.0}), Catch::Contains("rim_inner_radius"));

  // Points read from a CSV and then changed in code: the changed curve is named by index.
  const std::string dir = gq_test::temp_dir("profile_mixed");
  Profile_points mixed = read_profile_csv(write(dir, "m.csv", tooth_csv(ref, 20)));
  mixed.curves[1].points.insert(mixed.curves[1].points.begin() + 10, Vec2{2.5, 30.0});
  CHECK_THROWS_WITH(make_profile_tooth(mixed, {30, 0.0}), Catch::Contains("m.csv: the profile crosses") && Catch::Contains("left_profile point 10"));
}

TEST_CASE("profile: a crossing in a profile of many points is found quickly, at the right point", "[profile]") {
  // The crossing search scanned all pairs of edges: hours for 10^5 points. 5 x 20001 points.
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  Profile_points pp = points_of(ref, 20000);
  CHECK_NOTHROW(make_profile_tooth(pp, {30, 0.0}));
  pp.curves[1].points[10000] = {2.5, 30.0};
  CHECK_THROWS_WITH(make_profile_tooth(pp, {30, 0.0}), Catch::Contains("left_profile point 10000"));
  // A directory is not read as an empty file.
  CHECK_THROWS_WITH(read_profile_csv(gq_test::temp_dir("profile_dir")), Catch::Contains("is a directory"));
}

TEST_CASE("profile: points rounded to 4 or 5 decimals are snapped within the stated tolerance", "[profile]") {
  const std::string dir = gq_test::temp_dir("profile_rounded");
  for (double module : {0.5, 2.0, 10.0}) {
    auto g = gq_test::paper_gear();
    g.module = module;
    const Tooth ref = make_rack_tooth(g);
    for (int decimals : {4, 5}) {
      INFO("module " << module << ", " << decimals << " decimals");
      const auto pp = read_profile_csv(write(dir, "r.csv", tooth_csv(ref, 40, decimals)));
      const Tooth t = make_profile_tooth(pp, {30, 0.0});
      // Fillet ends exactly on the rim sides, curves within the rounding of the given ones.
      CHECK(std::abs(t.P[5].x * std::cos(-pi / 30) - t.P[5].y * std::sin(-pi / 30)) < 1e-12 * module);
      for (int c = 0; c < 5; ++c)
        for (int i = 0; i <= 20; ++i)
          CHECK(norm(t.curves[c].point(i / 20.0) - ref.curves[c].point(i / 20.0)) < 2e-4 * module + 2e-4);
    }
  }
  // Beyond the tolerance the gap is still an error, and the message states the tolerance.
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  Profile_points pp = read_profile_csv(write(dir, "g.csv", tooth_csv(ref, 40)));
  pp.curves[1].points.front().x += 0.01; // 10 um off the top land's start (tooth height 4.5 mm: tolerance 0.9 um)
  CHECK_THROWS_WITH(make_profile_tooth(pp, {30, 0.0}), Catch::Contains("must start where top_land starts") && Catch::Contains("tolerance 0.0009"));
  Profile_tooth_params loose{30, 0.0};
  loose.snap_tolerance = 0.02;
  const Tooth t = make_profile_tooth(pp, loose);
  CHECK(t.P[1] == t.curves[1].point(0.0));
}

TEST_CASE("profile: noisy measured points are fitted within the stated noise", "[profile]") {
  // 300 points per curve with 2 um of noise in x and in y (so 2 um RMS normal to the curves;
  // shared end points share their noise, as one measured point split between two curves);
  // profile_fit = 0.002 recovers the clean tooth much closer than the noise.
  const Tooth ref = make_rack_tooth(gq_test::paper_gear());
  const std::string dir = gq_test::temp_dir("profile_noisy");
  const Profile_points clean = read_profile_csv(write(dir, "c.csv", tooth_csv(ref, 300)));
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.002);
    Profile_points noisy = clean;
    for (auto& c : noisy.curves)
      for (auto& p : c.points) p = p + Vec2{noise(rng), noise(rng)};
    noisy.curves[1].points.front() = noisy.curves[2].points.front();
    noisy.curves[3].points.front() = noisy.curves[2].points.back();
    noisy.curves[0].points.front() = noisy.curves[1].points.back();
    noisy.curves[4].points.front() = noisy.curves[3].points.back();
    Profile_tooth_params fit{30, 0.0};
    fit.fit_tolerance = 0.002;
    const Tooth t = make_profile_tooth(noisy, fit);
    CHECK(t.description.find("fitted") != std::string::npos);
    double worst = 0, rms = 0;
    int n = 0;
    for (int c = 0; c < 5; ++c)
      for (int i = 0; i <= 200; ++i) {
        // Distance to the clean curve: to the nearest chord of 2000 (the parameters differ).
        const Vec2 q = t.curves[c].point(i / 200.0);
        double d = 1e9;
        for (int k = 0; k < 2000; ++k) {
          const Vec2 a = ref.curves[c].point(k / 2000.0), b = ref.curves[c].point((k + 1) / 2000.0);
          const double u = std::clamp(dot(q - a, b - a) / dot(b - a, b - a), 0.0, 1.0);
          d = std::min(d, norm(q - (a + u * (b - a))));
        }
        worst = std::max(worst, d);
        rms += d * d;
        ++n;
      }
    rms = std::sqrt(rms / n);
    INFO("seed " << seed << ": RMS " << rms << " mm, max " << worst << " mm");
    CHECK(rms < 0.001);   // half the noise
    CHECK(worst < 0.006); // three noise RMS, at the curves' ends that stay where measured
  }
}

TEST_CASE("profile: a crossing is named by the curves that cross, not by the loop's closing vertex", "[profile]") {
  // Regression: the self-crossing search tested the closing pair of edges (last, first) at the
  // wrong shared vertex, so any crossing that did not involve the first edge was reported as
  // "top_land meets right_profile".
  Tooth t = make_rack_tooth(gq_test::paper_gear());
  t.curves[int(Boundary_curve::left_fillet)] = Curve::line(t.P[3], t.P[6]); // across the tooth to the right rim side
  const std::string bad = check_tooth_simple(t, 64);
  INFO(bad);
  CHECK(bad.find("left_fillet") != std::string::npos);
  CHECK(bad.find("top_land") == std::string::npos);
  CHECK(check_tooth_simple(make_rack_tooth(gq_test::paper_gear()), 64).empty());
}

// Issue 11: a measured profile with up to 2 um of noise (m 2-3), or rounded to 4 decimals, gives
// a base mesh whose element count is within a few percent of the clean profile's. The normals at
// P3/P4 (Q10) and at Q11/Q12 (Q13) came from the spline's last point spacing: 2 um of noise moved
// Q10 by up to 74 um and the counts by up to 77 % (cycloidal, nseg 2); the decomposition now fits
// them over a fifth of the curve (decomposition.cpp, construction_normal).
TEST_CASE("profile: 2 um of noise or 4 decimals leave the base mesh counts within 5 percent", "[profile]") {
  const struct { const char* name; int z; } teeth[] = {{"cycloidal", 24}, {"chamfered", 30}, {"tip_relief", 20}, {"asymmetric", 30}};
  for (const auto& tc : teeth) {
    const Profile_points clean = read_profile_csv(std::string(GEARQUAD_DATA_DIR) + "/profiles/" + tc.name + ".csv");
    Profile_tooth_params prm{tc.z, 0.0};
    const Decomposition d0 = decompose_tooth(make_profile_tooth(clean, prm));
    for (int variant = 0; variant < 7; ++variant) {
      // Variants 1-6: each distinct point moved up to 2 um (uniform in a disc; repeated end points
      // share their noise), tolerance 5 um; variant 0: rounded to 4 decimals, default tolerance.
      std::mt19937 rng(100 + variant);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::map<std::pair<double, double>, Vec2> moved;
      Profile_points pp = clean;
      for (auto& c : pp.curves)
        for (auto& p : c.points) {
          auto [it, fresh] = moved.try_emplace({p.x, p.y}, p);
          if (fresh && variant > 0) {
            const double r = 0.002 * std::sqrt(u(rng)), a = 2 * pi * u(rng);
            it->second = p + Vec2{r * std::cos(a), r * std::sin(a)};
          } else if (fresh) {
            it->second = {std::round(p.x * 1e4) / 1e4, std::round(p.y * 1e4) / 1e4};
          }
          p = it->second;
        }
      Profile_tooth_params noisy = prm;
      if (variant > 0) noisy.snap_tolerance = 0.005;
      const Decomposition d = decompose_tooth(make_profile_tooth(pp, noisy));
      for (int nseg : {2, 3, 4}) {
        Seeding_options o;
        o.nseg = nseg;
        const Seeds s0 = seed_curves(d0, o, true), s = seed_curves(d, o, true);
        const double e0 = base_elements_per_tooth(s0), e = base_elements_per_tooth(s);
        INFO(tc.name << ", variant " << variant << ", nseg " << nseg << ": " << e << " elements per tooth against " << e0
                     << " (n3 " << s.n(3) << " against " << s0.n(3) << ", n18 " << s.n(18) << " against " << s0.n(18)
                     << "); Q10 moved " << norm(d.points[10] - d0.points[10]) * 1e3 << " um");
        // A count rounded from a progression flips where its continuous value is at a half: the
        // chamfered tooth's IV count at nseg 2 is one (n3 9 or 8, 7 % of its 86 elements; main
        // flipped it with 4 decimals). Beyond 5 % only one step of IV, with II, III and V unchanged.
        const bool one_iv_step = std::abs(s.n(3) - s0.n(3)) == 1 && s.n(18) == s0.n(18) && s.n(19) == s0.n(19) &&
                                 s.n(17) == s0.n(17);
        CHECK((std::abs(e - e0) <= 0.05 * e0 || one_iv_step));
        CHECK(norm(d.points[10] - d0.points[10]) < 0.02); // 20 um (up to 74 um before the fit)
      }
    }
  }
}
