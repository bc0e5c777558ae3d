#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/mesh_checks.h"
#include "gearquad/mesh_readers.h"
#include "gearquad/pipeline.h"
#include "gearquad/quality.h"

#include <fstream>
#include <random>

using namespace gearquad;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("quality: Oddy's metric, known values and invariances", "[quality]") {
  CHECK(quad_quality({Vec2{0, 0}, {1, 0}, {1, 1}, {0, 1}}).oddy == 0.0);
  CHECK_THAT(quad_quality({Vec2{0, 0}, {2, 0}, {2, 1}, {0, 1}}).oddy, WithinAbs(1.125, 1e-15)); // ((4-1)^2)/(2*4)
  // A rhombus with 60 degree angles: g11 = g22, g12 = 1/2, J = sqrt(3)/2 -> 4/4 / (2*3/4) = 2/3.
  const double s3 = std::sqrt(3.0);
  CHECK_THAT(quad_quality({Vec2{0, 0}, {1, 0}, {1.5, s3 / 2}, {0.5, s3 / 2}}).oddy, WithinAbs(2.0 / 3.0, 1e-12));
  const Quad_quality sq = quad_quality({Vec2{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  CHECK(sq.scaled_jacobian == 1.0);
  CHECK_THAT(sq.min_angle, WithinAbs(90, 1e-12));
  CHECK(sq.aspect_ratio == 1.0);
  CHECK(std::isinf(quad_quality({Vec2{0, 0}, {1, 0}, {0, 1}, {1, 1}}).oddy)); // bow tie
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    // Random convex quads: perturbed squares.
    std::array<Vec2, 4> q{Vec2{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (auto& p : q) p += Vec2{0.2 * U(rng), 0.2 * U(rng)};
    const double f = quad_quality(q).oddy;
    const double ang = 3 * U(rng), sc = std::exp(2 * U(rng));
    const Vec2 tr{10 * U(rng), 10 * U(rng)};
    std::array<Vec2, 4> r;
    for (int k = 0; k < 4; ++k) r[k] = rotate(q[k], ang) * sc + tr;
    CHECK_THAT(quad_quality(r).oddy, WithinRel(f, 1e-9));
    // Starting the corner list elsewhere changes nothing.
    CHECK_THAT(quad_quality({q[1], q[2], q[3], q[0]}).oddy, WithinRel(f, 1e-12));
  }
}

TEST_CASE("quality: readers for .msh 2.2 / 4.1, .inp and .vtu", "[quality]") {
  const std::string dir = gq_test::temp_dir("readers");
  // Two unit squares, one 2x1 rectangle and a triangle.
  {
    std::ofstream(dir + "/m22.msh") << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n"
        "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 2 0 0\n6 2 1 0\n7 4 0 0\n8 4 1 0\n$EndNodes\n$Elements\n5\n"
        "1 1 2 0 1 1 2\n2 3 2 0 1 1 2 3 4\n3 3 2 0 1 2 5 6 3\n4 3 2 0 1 5 7 8 6\n5 2 2 0 1 1 2 3\n$EndElements\n";
    const Read_mesh r = read_mesh_file(dir + "/m22.msh");
    CHECK(r.format == "msh2");
    CHECK(r.quads.size() == 3);
    CHECK(r.triangles == 1);
  }
  {
    std::ofstream(dir + "/m41.msh") << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n"
        "0 0 0\n2 0 0\n2 1 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 3 1\n1 1 2 3 4\n$EndElements\n";
    const Read_mesh r = read_mesh_file(dir + "/m41.msh");
    REQUIRE(r.quads.size() == 1);
    std::vector<std::array<Vec2, 4>> q{{r.nodes[0], r.nodes[1], r.nodes[2], r.nodes[3]}};
    CHECK_THAT(summarize_quality(q).oddy_max, WithinAbs(1.125, 1e-15));
  }
  {
    // Clockwise quads (seen from -z) are turned over, not reported inverted.
    std::ofstream(dir + "/m.inp") << "*HEADING\nx\n*NODE, NSET=ALL\n1, 0., 0.\n2, 0., 1.\n3, 1., 1.\n4, 1., 0.\n5, 0.5, 2.\n"
        "*ELEMENT, TYPE=CPE4, ELSET=E\n1, 1, 2, 3, 4\n*ELEMENT, TYPE=CPE3, ELSET=T\n2, 2, 5, 3\n*STEP\n*END STEP\n";
    const Read_mesh r = read_mesh_file(dir + "/m.inp");
    REQUIRE(r.quads.size() == 1);
    CHECK(r.triangles == 1);
    std::vector<std::array<Vec2, 4>> q;
    for (const auto& c : r.quads) q.push_back({r.nodes[c[0]], r.nodes[c[1]], r.nodes[c[2]], r.nodes[c[3]]});
    const Quality_summary s = summarize_quality(q, r.triangles);
    CHECK(s.inverted == 0);
    CHECK(s.oddy_max == 0.0);
  }
  std::ofstream(dir + "/bad.inp") << "*NODE\n1, 0., 0.\n*ELEMENT, TYPE=CPE4\n1, 1, 2, 3, 4\n";
  CHECK_THROWS_WITH(read_mesh_file(dir + "/bad.inp"), Catch::Contains("bad.inp:4") && Catch::Contains("node 2"));
  CHECK_THROWS_WITH(read_mesh_file(dir + "/none.msh"), Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(read_mesh_file(dir + "/x.stl"), Catch::Contains("unknown mesh format"));
}

// The tooth families of bench/quality.py (rack-generated and CSV teeth), as shipped: each meshes
// validly with the default smoothing, all quads, and no worse than measured when the defaults
// were chosen (README, "Mesh quality"; bounds about 1.3x the measured f_O max, so that a
// regression shows and rounding does not).
TEST_CASE("quality: the benchmark's tooth families mesh validly within their measured quality", "[quality]") {
  struct Case { const char* job; double max_oddy, min_sj; };
  const Case cases[] = {{"quality/asym_20_35.toml", 47, 0.3},   {"quality/undercut_z8.toml", 5, 0.5},
                        {"quality/shifted_pinion.toml", 25, 0.35}, {"quality/high_addendum.toml", 23, 0.4},
                        {"profiles/cycloidal.toml", 13, 0.4},    {"profiles/tip_relief.toml", 23, 0.4},
                        {"profiles/chamfered.toml", 16, 0.4},    {"profiles/asymmetric.toml", 19, 0.35}};
  for (const Case& c : cases) {
    INFO(c.job);
    const Job job = read_job(std::string(GEARQUAD_DATA_DIR) + "/" + c.job);
    const Mesh_run run = run_mesh(job, Run_options{});
    REQUIRE(run.smoothing);
    const Validity v = check_mesh(run.mesh());
    CHECK(v.inverted == 0);
    CHECK(v.conformal);
    CHECK(run.quality.triangles == 0);
    CHECK(run.quality.oddy_max < c.max_oddy);
    CHECK(run.quality.scaled_jacobian_min > c.min_sj);
  }
}

TEST_CASE("quality: a random design's job without a smoothing table is smoothed by default", "[quality]") {
  // Design 203 of scripts/robustness_sweep.py --seed 1, gear 2 (z 16, nseg 2, Table 3's circles
  // scaled): without smoothing its template-1 pieces kept the patch map's centres, f_O max 28.2
  // and smallest scaled Jacobian 0.26 (the worst of the sample's 80 automatic-count runs); with
  // the default smoothing 2.16 and 0.736 (README, "Mesh quality").
  const std::string gear = "module = 1.844\npressure_angle = 17.76\ndedendum_coef = 1.393\n"
                           "fillet_radius_coef = [0.199, 0.163]\nfacewidth = 20.0\n";
  std::string text = "[gear1]\n" + gear + "teeth = 9\naddendum_coef = 1.111\nprofile_shift = 0.205\n" +
                     "[gear2]\n" + gear + "teeth = 16\naddendum_coef = 1.301\nprofile_shift = -0.041\nthinning = 0.0208\n" +
                     "[section]\nteeth = 2\n[pair]\ncentre_distance = 23.3359609913\ntorque = 68.007\n" +
                     "[mesh]\nnseg = 2\n[refinement]\ncontact = \"pitch_point\"\n";
  const char* areas[][4] = {{"RA1", "Q", "0.0", "0.461"}, {"RA2", "Q", "0.0", "0.8298"}, {"RA3", "T", "0.1844", "0.461"},
                            {"RA4", "T", "0.1844", "0.922"}, {"RA5", "C", "0.1844", "0.461"}, {"RA6", "C", "0.1844", "0.922"}};
  for (int k = 0; k < 6; ++k)
    text += std::string("[[refinement.area]]\nname = \"") + areas[k][0] + "\"\nbase = \"" + areas[k][1] + "\"\noffset = " +
            areas[k][2] + "\nradius = " + areas[k][3] + "\nlevel = " + (k % 2 ? "2" : "3") + "\n";
  const std::string path = gq_test::temp_dir("random_203") + "/job.toml";
  std::ofstream(path) << text;
  const Job job = read_job(path);
  Run_options o;
  o.gear = 2;
  const Mesh_run run = run_mesh(job, o);
  REQUIRE(run.smoothing);
  CHECK(run.mesh().number_of_faces() == 685);
  CHECK(run.quality.oddy_max < 2.5);
  CHECK(run.quality.scaled_jacobian_min > 0.7);
}
