#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/base_mesh.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"
#include "gearquad/seeds.h"

#include <cmath>
#include <limits>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {
std::array<int, 24> counts(const Seeds& s) {
  std::array<int, 24> n{};
  for (int c = 1; c <= 23; ++c) n[c] = s.n(c);
  return n;
}
} // namespace

TEST_CASE("seeds: requirement messages name the requirement and the numbers", "[seeds]") {
  std::array<int, 24> n{};
  n.fill(6);
  CHECK(check_requirements(n, false).empty());
  n[20] = 5;
  CHECK(check_requirements(n, false) == "R4 needs n4 = n18 = n20 = n9, got 6, 6, 5, 6");
  n.fill(6);
  n[10] = 4; n[5] = 4; n[19] = 4; n[21] = 4;
  CHECK(check_requirements(n, false).empty());
  CHECK(check_requirements(n, true).rfind("R8 needs n9 = n10, got 6, 4", 0) == 0);
  n.fill(2);
  n[3] = 3;
  CHECK(check_requirements(n, false).rfind("R6", 0) == 0);
}

TEST_CASE("seeds: explicit divisions are validated and distributed", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  o.explicit_divisions = true;
  for (int c = 1; c <= 23; ++c) o.divisions[c] = {4, Distribution::uniform, 1.0};
  o.divisions[3] = o.divisions[15] = o.divisions[6] = {8, Distribution::geometric, 3.0};
  const Seeds s = seed_curves(d, o, true);
  CHECK(s.n(3) == 8);
  const auto& t = s.t[3];
  CHECK_THAT((t[8] - t[7]) / (t[1] - t[0]), WithinAbs(3.0, 1e-12));
  o.divisions[22].n = 5;
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("R2 needs n1 = n22 = n13, got 4, 5, 4"));
}

TEST_CASE("seeds: the automatic scheme takes given counts and keeps its progressions", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  o.nseg = 2;
  const Seeds own = seed_curves(d, o, true);
  // The scheme's own counts (II from c18, c20 and c9, IV balanced between profile and axis;
  // 2 and 13 with c18's and the profile's progressions alone).
  CHECK(own.n(18) == 3);
  CHECK(own.n(3) == 9);
  o.counts_per_nseg = {2, 2, 6, 1};
  const Seeds paper = seed_curves(d, o, true);
  CHECK(paper.n(18) == 4);
  CHECK(paper.n(17) == 2);
  o.nseg = 3;
  o.counts_per_nseg = {2, 2, 6, 1};
  const Seeds s = seed_curves(d, o, true);
  for (int c : {4, 18, 20, 9, 5, 19, 21, 10}) CHECK(s.n(c) == 6);
  for (int c : {3, 15, 6}) CHECK(s.n(c) == 18);
  for (int c : {11, 17, 12}) CHECK(s.n(c) == 3);
  for (int c : {1, 2, 7, 8, 13, 14, 16, 22, 23}) CHECK(s.n(c) == 3);
  // c18 still grows from the c2 segment towards the c16 segment.
  const auto& t = s.t[18];
  CHECK(t[6] - t[5] > t[1] - t[0]);
  CHECK(s.t[9] == s.t[10]); // R8
  o.counts_per_nseg.III = 3;
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("II = 2 and III = 3 differ"));
  CHECK_NOTHROW(seed_curves(d, o, false));
}

TEST_CASE("seeds: the automatic scheme satisfies R1-R8 over a sweep of gears", "[seeds]") {
  int seeded = 0;
  for (int z : {10, 20, 30, 60, 150})
    for (double aL : {14.5, 20.0, 25.0})
      for (double aR : {14.5, 22.0})
        for (double x : {-0.5, 0.0, 1.0})
          for (double rho : {0.1, 0.3})
            for (int nseg : {1, 2, 5, 8})
              for (bool shared : {false, true}) {
                auto p = gq_test::paper_gear();
                p.teeth = z;
                p.flank[0] = {aL, rho};
                p.flank[1] = {aR, rho};
                p.profile_shift = x;
                Tooth t;
                Decomposition d;
                try {
                  t = make_rack_tooth(p);
                  d = decompose_tooth(t);
                } catch (const Error&) {
                  continue;
                }
                Seeding_options o;
                o.nseg = nseg;
                const Seeds s = seed_curves(d, o, shared);
                CHECK(check_requirements(counts(s), shared).empty());
                if (shared) {
                  CHECK(s.t[9] == s.t[10]);
                  CHECK(s.t[11] == s.t[12]);
                }
                for (int c = 1; c <= 23; ++c) {
                  REQUIRE(s.n(c) >= 1);
                  CHECK(s.t[c].front() == 0.0);
                  CHECK(s.t[c].back() == 1.0);
                  for (int i = 0; i < s.n(c); ++i) CHECK(s.t[c][i + 1] > s.t[c][i]);
                }
                for (int c : {1, 2, 7, 8, 13, 14, 16, 22, 23}) CHECK(s.n(c) == nseg);
                ++seeded;
              }
  CHECK(seeded > 500);
}

TEST_CASE("seeds: progression helpers", "[seeds]") {
  const auto t = geometric_parameters(5, 16.0);
  CHECK_THAT((t[5] - t[4]) / (t[1] - t[0]), WithinAbs(16.0, 1e-12));
  CHECK_THAT((t[2] - t[1]) / (t[1] - t[0]), WithinAbs(2.0, 1e-12));
  CHECK(geometric_parameters(3, 1.0) == std::vector<double>{0.0, 1.0 / 3, 2.0 / 3, 1.0});
}

TEST_CASE("seeds: sizes that cannot fit in memory are refused before allocating, with the estimate", "[seeds]") {
  const Decomposition d = decompose_tooth(make_rack_tooth(gq_test::paper_gear()));
  Seeding_options o;
  // nseg 2^31 - 1: `n + 1` overflowed int (UBSan) before; now the estimate refuses it.
  o.nseg = std::numeric_limits<int>::max();
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("nseg = 2147483647") && Catch::Contains("at least 1.29e+10") &&
                                                 Catch::Contains("base elements per tooth") && Catch::Contains("1e+07"));
  // given.II * nseg overflowed int with huge counts.
  o.nseg = 1000;
  o.counts_per_nseg = {std::numeric_limits<int>::max(), 2, 6, 1};
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("counts_per_nseg") && Catch::Contains("base elements per tooth"));
  o.counts_per_nseg = {-1, 0, 0, 0};
  o.nseg = 2;
  CHECK_THROWS_WITH(seed_curves(d, o, false), Catch::Contains("counts_per_nseg II = -1"));
  // The paper's counts: 34 nseg^2 per tooth, exact when all counts are given.
  o.counts_per_nseg = {2, 2, 6, 1};
  o.nseg = 600; // 1.224e7
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("give 1.22e+07 base elements per tooth"));
  o.nseg = 2;
  o.max_elements = 135;
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("136 base elements per tooth") && Catch::Contains("limit of 135"));
  o.max_elements = 136;
  const Seeds s = seed_curves(d, o, true);
  CHECK(base_elements_per_tooth(s) == 136);
  CHECK_NOTHROW(check_base_mesh_size(s, 1, o));
  CHECK_THROWS_WITH(check_base_mesh_size(s, 2, o), Catch::Contains("136 base elements per tooth x 2 teeth = 272"));
  o.max_elements = 1e7;
  CHECK_THROWS_WITH(check_base_mesh_size(s, 100000, o), Catch::Contains("x 100000 teeth = 1.36e+07"));
  o.max_elements = std::nan("");
  CHECK_THROWS_WITH(seed_curves(d, o, true), Catch::Contains("max_elements"));
  // Explicit divisions: the counts' products, before the seeds are allocated.
  Seeding_options e;
  e.explicit_divisions = true;
  for (int c = 1; c <= 23; ++c) e.divisions[c] = {100000, Distribution::uniform, 1.0};
  CHECK_THROWS_WITH(seed_curves(d, e, true), Catch::Contains("the divisions give 8e+10 base elements per tooth"));
  for (int c = 1; c <= 23; ++c) e.divisions[c] = {4, Distribution::uniform, 1.0};
  e.divisions[3].distribution = Distribution::geometric;
  e.divisions[3].ratio = std::nan("");
  CHECK_THROWS_WITH(seed_curves(d, e, false), Catch::Contains("n3 ratio = nan"));
  CHECK_THROWS_WITH(geometric_parameters(std::numeric_limits<int>::max(), 2.0), Catch::Contains("limit of 100000000"));
  CHECK_THROWS_WITH(geometric_parameters(4, std::numeric_limits<double>::infinity()), Catch::Contains("ratio = inf"));
}

namespace {
Rack_gear_params rack(double m, int z, double al, double ar, double rho_l, double rho_r, double ha, double hf, double x,
                      double thinning) {
  Rack_gear_params p;
  p.module = m;
  p.teeth = z;
  p.flank[0] = {al, rho_l};
  p.flank[1] = {ar, rho_r};
  p.addendum_coef = ha;
  p.dedendum_coef = hf;
  p.profile_shift = x;
  p.thinning = thinning;
  return p;
}
// Size of curve c's segment at its start (end = false) or end.
double segment(const Gear_model& g, int c, bool end) {
  const auto& t = g.seeds.t[c];
  return (end ? t.back() - t[t.size() - 2] : t[1] - t[0]) * g.decomposition.curves[c].length();
}
} // namespace

// Gears found by scripts/robustness_sweep.py (seed 1, designs 1112, 1121, 26): with the paper's
// counts a curve seeded from its smallest neighbour (IIb) could be too short for its count, and
// the progression then shrank to slivers of 1e-6 of the curve at its far end (f_O 2e10, or
// "patch C folds").
TEST_CASE("seeds: IIb progressions never shrink away from their smallest neighbour (no slivers)", "[seeds]") {
  struct Case { Rack_gear_params p; int nseg; };
  const Case cases[] = {{rack(2.989, 22, 19.23, 19.23, 0.196, 0.196, 1.287, 1.438, -0.423, 0), 1},
                        {rack(3.036, 15, 13.91, 13.91, 0.241, 0.241, 1.073, 1.426, -0.551, 0), 2},
                        {rack(0.798, 20, 13.39, 13.39, 0.233, 0.233, 0.83, 1.317, -0.233, 0.0154), 4},
                        {gq_test::paper_gear(), 2}};
  for (const Case& k : cases) {
    Seeding_options o;
    o.nseg = k.nseg;
    o.counts_per_nseg = {2, 2, 6, 1};
    const Base_mesh b = make_base_mesh(make_section(make_rack_tooth(k.p), 1), o);
    // c9, c20 start at their smallest neighbour (P5, Q11), c21 and c10 at Q12 / P6 (their ends
    // and start): the segment there is the smallest of the curve.
    for (auto [c, at_end] : {std::pair<int, bool>{9, false}, {20, false}, {21, true}, {10, false}}) {
      const double small = segment(b, c, at_end), other = segment(b, c, !at_end);
      CHECK(other >= small * (1 - 1e-12));
    }
    const Shape_floor f = check_shape_floor(b.mesh);
    CHECK(f.below == 0);
    CHECK(f.edge_ratio > 0.05);
  }
}

// Gears found by the sweep (seed 1, designs 1279, 1364): a narrow top land gave its first
// segments a thousandth of a millimetre, and the profile's progression from there to the
// fillet's segment took 328 segments at nseg 4 (7292 elements per tooth).
TEST_CASE("seeds: the automatic counts are bounded by the element size across their patches", "[seeds]") {
  const Rack_gear_params narrow_land = rack(2.184, 21, 15.69, 27.66, 0.359, 0.139, 1.034, 1.408, 0.995, 0.0347);
  const Rack_gear_params small_fillets = rack(1.049, 32, 24.72, 24.72, 0.062, 0.075, 1.207, 1.579, 0.464, 0.0088);
  for (const Rack_gear_params& p : {narrow_land, small_fillets, gq_test::paper_gear(), gq_test::undercut_gear()})
    for (int nseg : {1, 4, 6}) {
      Seeding_options o;
      o.nseg = nseg;
      const Gear_model g = make_gear_model(make_section(make_rack_tooth(p), 1), o);
      auto L = [&](int c) { return g.decomposition.curves[c].length(); };
      // The cap of IV: 4 x the profile's length over the mean segment across patch A or B.
      const double hA = (L(18) + L(4)) / (2 * g.seeds.n(18)), hB = (L(19) + L(5)) / (2 * g.seeds.n(19));
      const double cap = std::max(std::ceil(o.max_aspect * L(3) / hA), std::ceil(o.max_aspect * L(6) / hB));
      CHECK(g.seeds.n(3) <= cap);
      const double hC = (L(2) + L(16)) / (2 * nseg);
      CHECK(g.seeds.n(18) <= std::ceil(o.max_aspect * L(18) / hC));
    }
  // The paper's tooth is far below the caps: its counts are the scheme's own (README).
  Seeding_options o;
  o.nseg = 2;
  const Gear_model paper = make_gear_model(make_section(make_rack_tooth(gq_test::paper_gear()), 1), o);
  CHECK(paper.seeds.n(3) == 9);
  CHECK(paper.seeds.n(18) == 3);
  o.max_aspect = 0.5;
  CHECK_THROWS_WITH(make_gear_model(make_section(make_rack_tooth(gq_test::paper_gear()), 1), o), Catch::Contains("max_aspect"));
}

TEST_CASE("mesh checks: the shape floor finds slivers and flat corners and names where", "[seeds]") {
  auto mesh_of = [](const std::vector<std::array<Vec2, 4>>& quads) {
    Mesh m;
    for (const auto& q : quads) {
      std::vector<Vertex_index> v;
      for (const Vec2& p : q) v.push_back(m.add_vertex(Point_3(p.x, p.y, 0)));
      m.add_face(v);
    }
    return m;
  };
  const Mesh square = mesh_of({{Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}}});
  const Shape_floor ok = check_shape_floor(square);
  CHECK(ok.below == 0);
  CHECK(ok.problem.empty());
  CHECK_THAT(ok.scaled_jacobian, WithinAbs(1.0, 1e-12));
  // A sliver: right angles, edges 1 and 1e-5.
  const Mesh sliver = mesh_of({{Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1e-5}, Vec2{0, 1e-5}}, {Vec2{2, 0}, Vec2{3, 0}, Vec2{3, 1}, Vec2{2, 1}}});
  const Shape_floor s = check_shape_floor(sliver);
  CHECK(s.below == 1);
  CHECK_THAT(s.edge_ratio, WithinAbs(1e-5, 1e-12));
  CHECK(s.problem.find("1 element is below the shape floor") != std::string::npos);
  CHECK(s.problem.find("near (0.5, 5e-06)") != std::string::npos);
  // A parallelogram with a 2 degree corner: scaled Jacobian sin 2 deg = 0.035 < 0.05.
  const double a = 2 * pi / 180;
  const Mesh flat = mesh_of({{Vec2{0, 0}, Vec2{1, 0}, Vec2{1 + std::cos(a), std::sin(a)}, Vec2{std::cos(a), std::sin(a)}}});
  const Shape_floor fl = check_shape_floor(flat);
  CHECK(fl.below == 1);
  CHECK_THAT(fl.scaled_jacobian, WithinAbs(std::sin(a), 1e-12));
  CHECK(check_shape_floor(flat, 0.03).below == 0);
}

// Issue 11: the automatic counts (IV balanced between the profile's and the axis's
// progressions, II/III from c18, c20 and c9, c20/c21 graded to Q13's segments, V graded) keep the base elements near square on teeth unlike
// the paper's, so that the refined and smoothed mesh is too. Before (IV from the profile alone,
// II from c18 alone; README "Mesh quality"): f_O max / avg 29.0 / 2.67, 18.9 / 2.57, 17.4 / 2.48,
// 17.4 / 2.72; base f_O max 16.8, 12.9, 10.0, 16.1.
TEST_CASE("seeds: the automatic counts keep asymmetric, shifted, high-addendum and CSV teeth near square", "[seeds]") {
  struct Case { const char* job; double base_max, max, avg; };
  // Measured (base f_O max; refined f_O max, avg): 7.17; 6.63, 0.89 | 4.00; 6.31, 0.78 |
  // 2.09; 3.22, 0.54 | 2.96; 5.42, 0.70.
  const Case cases[] = {{"/asymmetric.toml", 7.5, 7.5, 0.95},
                        {"/quality/shifted_pinion.toml", 4.5, 7.0, 0.85},
                        {"/quality/high_addendum.toml", 2.5, 3.5, 0.6},
                        {"/profiles/tip_relief.toml", 3.5, 6.0, 0.75}};
  for (const Case& k : cases) {
    INFO(k.job);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + k.job);
    const Mesh_run run = run_mesh(job, Run_options{});
    const Quality_summary base = summarize_quality(mesh_quads(run.base.mesh));
    CHECK(base.oddy_max < k.base_max);
    REQUIRE(run.refined);
    CHECK(run.quality.inverted == 0);
    CHECK(run.quality.triangles == 0);
    CHECK(run.quality.oddy_max < k.max);
    CHECK(run.quality.oddy_avg < k.avg);
    CHECK(run.quality.scaled_jacobian_min > 0.45);
  }
}

// A small pinion (random sample seed 1, design 203, gear 1: z 9): its rim patches G and H taper
// from c22/c23 (1.36 mm segments) to c13/c14 (0.27 mm) at the rim. V-U's uniform rows left the
// rim's elements long and thin (base f_O max 7.20, average 1.74); the scheme's own V grades them.
TEST_CASE("seeds: the rim patches of a small pinion are graded towards the rim", "[seeds]") {
  const Rack_gear_params p = rack(1.844, 9, 17.76, 17.76, 0.199, 0.163, 1.111, 1.393, 0.205, 0.0);
  Seeding_options o;
  o.nseg = 2;
  const Base_mesh b = make_base_mesh(make_section(make_rack_tooth(p), 2), o);
  // c11 runs Q14 -> P7 (down to the rim), c17 Q13 -> Q16.
  for (int c : {11, 17}) CHECK(segment(b, c, true) < 0.5 * segment(b, c, false));
  CHECK(b.seeds.t[11] == b.seeds.t[12]); // R8
  const Quality_summary q = summarize_quality(mesh_quads(b.mesh));
  CHECK(q.oddy_max < 6.5);
  CHECK(q.oddy_avg < 1.3);
  // With the paper's counts V stays uniform (§3.3's V-U).
  o.counts_per_nseg = {2, 2, 6, 1};
  const Base_mesh u = make_base_mesh(make_section(make_rack_tooth(p), 2), o);
  CHECK_THAT(segment(u, 11, true) / segment(u, 11, false), WithinAbs(1.0, 1e-9));
}
