#include "test_common.h"

#include "gearquad/error.h"

#include <fstream>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {

// CSV of a rack tooth's five upper curves, `n` points per curve.
std::string tooth_csv(const Tooth& t, int n) {
  std::string s = "# sampled from a rack-generated tooth\ncurve,x,y\n";
  const Boundary_curve cs[] = {Boundary_curve::top_land, Boundary_curve::left_profile, Boundary_curve::left_fillet,
                               Boundary_curve::right_profile, Boundary_curve::right_fillet};
  char b[128];
  for (auto c : cs)
    for (int i = 0; i <= n; ++i) {
      const Vec2 p = t.curve(c).point(static_cast<double>(i) / n);
      std::snprintf(b, sizeof b, "%s,%.17g,%.17g\n", to_string(c), p.x, p.y);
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
  Profile_points twice = good;
  twice.curves[4].points[5] = twice.curves[4].points[4];
  CHECK_THROWS_WITH(make_profile_tooth(twice, {30, 0.0}), Catch::Contains("right_fillet point 5") && Catch::Contains("repeats"));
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
