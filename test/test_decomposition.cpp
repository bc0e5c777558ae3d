#include "test_common.h"

#include "gearquad/base_mesh.h"
#include "gearquad/decomposition.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/quality.h"
#include "gearquad/error.h"

using namespace gearquad;
using Catch::Matchers::WithinAbs;

TEST_CASE("decomposition: auxiliary points by steps i-vii on the paper's tooth", "[decomposition]") {
  const Tooth t = make_rack_tooth(gq_test::paper_gear());
  const Decomposition d = decompose_tooth(t);
  const auto& X = d.points;
  CHECK(std::abs(X[9].x) < 1e-12);
  CHECK_THAT(X[9].y, WithinAbs(32.0, 1e-12)); // middle of the top land
  // Symmetric tooth: P3' = P4', Q11' = Q12', all on Y_L.
  CHECK(norm(d.P3p - d.P4p) < 1e-9);
  CHECK(norm(d.Q11p - d.Q12p) < 1e-9);
  CHECK(X[10].x == 0.0);
  CHECK(X[13].x == 0.0);
  // P3' lies on the normal of the profile at P3.
  const Vec2 u3 = t.curve(Boundary_curve::left_profile).left_normal(1.0);
  CHECK(std::abs(cross(d.P3p - X[3], u3)) < 1e-9);
  CHECK_THAT(d.d_A, WithinAbs(norm(X[3] - X[10]), 1e-12));
  CHECK_THAT(norm(X[14] - X[5]), WithinAbs(d.d_A, 1e-12));
  CHECK_THAT(norm(X[15] - X[6]), WithinAbs(d.d_A, 1e-12));
  CHECK_THAT(X[16].y, WithinAbs(t.rim_radius, 1e-12));
  CHECK(norm(X[11] - t.curve(Boundary_curve::left_fillet).point(0.5)) < 1e-15);
  // Curve ends meet their points.
  for (int c = 1; c <= 23; ++c) {
    CHECK(norm(d.curves[c].start() - X[d.ends[c][0]]) < 1e-9);
    CHECK(norm(d.curves[c].end() - X[d.ends[c][1]]) < 1e-9);
  }
}

TEST_CASE("decomposition: patches have four sides that close, as in Table 1", "[decomposition]") {
  const Tooth t = make_rack_tooth(gq_test::asymmetric_gear());
  const Decomposition d = decompose_tooth(t);
  CHECK(norm(d.P3p - d.P4p) > 1e-3); // asymmetric: P3' != P4'
  CHECK(norm(d.Q11p - d.Q12p) > 1e-3);
  for (const Patch& p : patches()) {
    // The sides run corner to corner in computational order.
    auto start = [&](int s) { const auto& ps = p.sides[s]; return d.ends[ps.curve][ps.reversed ? 1 : 0]; };
    auto end = [&](int s) { const auto& ps = p.sides[s]; return d.ends[ps.curve][ps.reversed ? 0 : 1]; };
    CHECK(start(side_bottom) == p.corners[0]);
    CHECK(end(side_bottom) == p.corners[1]);
    CHECK(start(side_right) == p.corners[1]);
    CHECK(end(side_right) == p.corners[2]);
    CHECK(start(side_top) == p.corners[3]);
    CHECK(end(side_top) == p.corners[2]);
    CHECK(start(side_left) == p.corners[0]);
    CHECK(end(side_left) == p.corners[3]);
  }
  // Every curve is used by one (boundary c1..c14) or two patches (inner c15..c23).
  std::array<int, 24> uses{};
  for (const Patch& p : patches()) for (const auto& s : p.sides) ++uses[s.curve];
  for (int c = 1; c <= 23; ++c) CHECK(uses[c] == (c <= 14 ? 1 : 2));
}

TEST_CASE("decomposition: holds on asymmetric, undercut and extreme teeth", "[decomposition]") {
  int ok = 0;
  for (int z : {10, 17, 30, 80, 150})
    for (double aL : {14.5, 20.0, 25.0})
      for (double aR : {14.5, 20.0, 28.0})
        for (double x : {-0.5, 0.0, 0.5, 1.0}) {
          auto p = gq_test::paper_gear();
          p.teeth = z;
          p.flank[0] = {aL, 0.2};
          p.flank[1] = {aR, 0.15};
          p.profile_shift = x;
          try {
            const Tooth t = make_rack_tooth(p);
            const Decomposition d = decompose_tooth(t);
            CHECK(d.d_A > 0);
            ++ok;
          } catch (const Error& e) {
            CHECK(std::string(e.what()).size() > 20);
            UNSCOPED_INFO(e.what());
          }
        }
  CHECK(ok > 150);
}

TEST_CASE("decomposition: a rim too thin for d_A is an error naming the rim", "[decomposition]") {
  auto p = gq_test::paper_gear();
  p.rim_inner_radius = 26.4; // rim side of 1.1 mm < d_A
  const Tooth t = make_rack_tooth(p);
  CHECK_THROWS_WITH(decompose_tooth(t), Catch::Contains("rim_inner_radius"));
}

// Strongly undercut small pinions (the robustness sweep's seed 2, designs 583 and 1340: z 8 and
// 6, x about -0.5) whose fillets come within a tenth of the module of each other below the tooth:
// refused as pinched with the neck's width, not as a crossing of auxiliary curves. The neck here
// agrees with scripts/robustness_sweep.py's own trochoid (0.1234 and 0.0761 mm).
TEST_CASE("decomposition: a pinched undercut tooth is refused naming its neck", "[decomposition]") {
  struct Case { double m; int z; double alpha, rho, ha, hf, x; const char* neck; };
  for (const Case& c : {Case{1.265, 8, 14.6, 0.385, 0.9, 1.545, -0.57, "neck of 0.1234 mm"},
                        Case{1.157, 6, 14.0, 0.222, 1.037, 1.291, -0.476, "neck of 0.07614 mm"}}) {
    Rack_gear_params p;
    p.module = c.m;
    p.teeth = c.z;
    p.flank = {Flank_params{c.alpha, c.rho}, Flank_params{c.alpha, c.rho}};
    p.addendum_coef = c.ha;
    p.dedendum_coef = c.hf;
    p.profile_shift = c.x;
    const Tooth t = make_rack_tooth(p);
    INFO(c.z);
    CHECK_THROWS_WITH(decompose_tooth(t), Catch::Contains("the tooth is pinched") && Catch::Contains(c.neck) &&
                                              Catch::Contains("raise the profile shift"));
  }
}

// The robustness sweep's seed 3, design 327 (z 7, x -0.588): its fillets cross no auxiliary
// curve, so the old check let it through and patch E folded in the base mesh; its neck (0.1186 m
// by scripts/robustness_sweep.py's own trochoid: 2 x 0.576 mm) is below 0.15 m, so the
// decomposition refuses it before placing any point. A neck just above the limit is not refused.
TEST_CASE("decomposition: a pinched tooth is refused even where no fillet crosses an auxiliary curve", "[decomposition]") {
  Rack_gear_params p;
  p.module = 9.716;
  p.teeth = 7;
  p.flank = {Flank_params{23.33, 0.188}, Flank_params{23.33, 0.188}};
  p.addendum_coef = 0.922;
  p.dedendum_coef = 1.522;
  p.profile_shift = -0.588;
  p.thinning = 0.1126;
  const Tooth t = make_rack_tooth(p);
  CHECK_THROWS_WITH(decompose_tooth(t), Catch::Contains("the tooth is pinched") && Catch::Contains("neck of 1.152 mm") &&
                                            Catch::Contains("0.576 + 0.576 mm") && Catch::Contains("1.457 mm (0.15 module)"));
  // The same pinion with a larger shift: the neck grows past 0.15 m and the decomposition holds.
  p.profile_shift = -0.45;
  CHECK_NOTHROW(decompose_tooth(make_rack_tooth(p)));
}

// Issue 11: on the shifted pinion (m 4.5, z 16, x +0.5; data/quality/shifted_pinion.toml) the
// fillets' normals put Q13 below the rim-side points and the guard clamped it a tenth above
// them, leaving patches C-F tall (base mesh, automatic counts, nseg 2: f_O max 4.00, average
// 1.41). For the automatic counts Q13 now goes where the patch maps are best: 2.60 / 0.98. The
// paper's counts keep the clamp, and unguarded teeth (the paper's) are not touched.
TEST_CASE("decomposition: a guarded Q13 goes where the patch maps are best with the automatic counts", "[decomposition]") {
  Rack_gear_params p = gq_test::paper_gear();
  p.module = 4.5;
  p.teeth = 16;
  p.profile_shift = 0.5;
  const Tooth t = make_rack_tooth(p);
  const Decomposition plain = decompose_tooth(t), best = decompose_tooth_automatic(t);
  REQUIRE(plain.q13_guarded);
  REQUIRE(best.q13_guarded);
  // The clamp: a tenth of the band (rim-side points .. Q10) from its nearer end.
  const double y_rim = std::max(plain.points[14].y, plain.points[15].y), span = plain.points[10].y - y_rim;
  CHECK(std::min(std::abs(plain.points[13].y - (y_rim + 0.1 * span)), std::abs(plain.points[13].y - (plain.points[10].y - 0.1 * span))) < 1e-12);
  CHECK(best.points[13].y > plain.points[13].y + 0.1 * span);
  CHECK(patch_map_quality(best, 12) > patch_map_quality(plain, 12) + 0.03); // 0.738 -> 0.777
  Seeding_options o;
  o.nseg = 2;
  const Quality_summary qa = summarize_quality(mesh_quads(make_base_mesh(make_section(t, 1), o).mesh));
  CHECK(qa.oddy_max < 3.0);
  CHECK(qa.oddy_avg < 1.1);
  o.counts_per_nseg = {2, 2, 6, 1};
  CHECK(make_gear_model(make_section(t, 1), o).decomposition.points[13].y == plain.points[13].y);
  // The paper's tooth is not guarded: the same points either way.
  const Tooth paper = make_rack_tooth(gq_test::paper_gear());
  const Decomposition a = decompose_tooth(paper), b = decompose_tooth_automatic(paper);
  CHECK_FALSE(a.q13_guarded);
  for (int i = 1; i <= 16; ++i) CHECK(a.points[i] == b.points[i]);
}
