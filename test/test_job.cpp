#include "test_common.h"

#include "gearquad/error.h"
#include "gearquad/job.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <functional>
#include <limits>

using namespace gearquad;
using Catch::Matchers::WithinAbs;

namespace {
std::string write_job(const std::string& name, const std::string& text) {
  const std::string dir = gq_test::temp_dir("job_" + name);
  const std::string path = dir + "/job.toml";
  std::ofstream(path) << text;
  return path;
}
} // namespace

TEST_CASE("job: the example jobs read and build their teeth", "[job]") {
  const Job pair = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  REQUIRE(pair.gears.size() == 2);
  CHECK(pair.section_teeth == 3);
  CHECK_THAT(pair.centre_distance, WithinAbs(60.0, 0));
  CHECK_THAT(pair.torque, WithinAbs(120.0, 0));
  CHECK_THAT(pair.youngs_modulus, WithinAbs(210000.0, 0));
  CHECK(pair.gears[0].rack.teeth == 30);
  CHECK_THAT(pair.gears[0].rack.flank[1].fillet_radius_coef, WithinAbs(0.25, 0));
  CHECK_THAT(make_tooth(pair, 2).tip_radius, WithinAbs(32.0, 1e-12));
  const Job asym = read_job(GEARQUAD_DATA_DIR "/asymmetric.toml");
  CHECK_THAT(asym.gears[0].rack.flank[0].pressure_angle_deg, WithinAbs(20.0, 0));
  CHECK_THAT(asym.gears[0].rack.flank[1].pressure_angle_deg, WithinAbs(30.0, 0));
  CHECK_NOTHROW(make_tooth(asym, 1));
  const Job under = read_job(GEARQUAD_DATA_DIR "/undercut.toml");
  CHECK(make_tooth(under, 1).undercut[0]);
  CHECK_THROWS_WITH(make_tooth(under, 2), Catch::Contains("gear 2 is not in the job"));
}

TEST_CASE("job: unknown keys and wrong types name the key", "[job]") {
  CHECK_THROWS_WITH(read_job(write_job("unknown", "[gear1]\nmodul = 2\n")), Catch::Contains("gear1.modul"));
  CHECK_THROWS_WITH(read_job(write_job("top", "[gear1]\n[gearz]\n")), Catch::Contains("'gearz'"));
  CHECK_THROWS_WITH(read_job(write_job("type", "[gear1]\nteeth = 'thirty'\n")),
                    Catch::Contains("gear1.teeth") && Catch::Contains("integer"));
  CHECK_THROWS_WITH(read_job(write_job("num", "[gear1]\nmodule = true\n")), Catch::Contains("gear1.module"));
  CHECK_THROWS_WITH(read_job(write_job("flank", "[gear1]\npressure_angle = [20]\n")), Catch::Contains("[left, right]"));
  CHECK_THROWS_WITH(read_job(write_job("nogear", "[section]\nteeth = 1\n")), Catch::Contains("[gear1]"));
  CHECK_THROWS_WITH(read_job(write_job("syntax", "[gear1\n")), Catch::Contains("not valid TOML"));
  CHECK_THROWS_WITH(read_job("/nonexistent/job.toml"), Catch::Contains("does not exist"));
  CHECK_THROWS_WITH(read_job(write_job("div", "[gear1]\n[mesh]\ndivisions = { n1 = 2 }\n")),
                    Catch::Contains("mesh.divisions.n2"));
  CHECK_THROWS_WITH(read_job(write_job("cpn0", "[gear1]\n[mesh]\ncounts_per_nseg = { II = 0 }\n")),
                    Catch::Contains("mesh.counts_per_nseg.II"));
  CHECK_THROWS_WITH(read_job(write_job("cpnk", "[gear1]\n[mesh]\ncounts_per_nseg = { VI = 1 }\n")),
                    Catch::Contains("mesh.counts_per_nseg.VI"));
  CHECK_THROWS_WITH(read_job(write_job("cpnt", "[gear1]\n[mesh]\ncounts_per_nseg = 2\n")),
                    Catch::Contains("must be a table"));
  const Job cpn = read_job(write_job("cpn", "[gear1]\n[mesh]\nnseg = 3\ncounts_per_nseg = { II = 2, IV = 6 }\n"));
  CHECK(cpn.seeding.counts_per_nseg.II == 2);
  CHECK(cpn.seeding.counts_per_nseg.III == 0);
  CHECK(cpn.seeding.counts_per_nseg.IV == 6);
  // Integers are accepted where numbers are expected.
  const Job j = read_job(write_job("int", "[gear1]\nmodule = 3\nteeth = 25\n"));
  CHECK_THAT(j.gears[0].rack.module, WithinAbs(3.0, 0));
}

TEST_CASE("job: a profile from points, relative to the job file", "[job]") {
  const std::string path = write_job("profile", "[gear1]\nprofile_csv = 'tooth.csv'\nteeth = 30\n");
  const Job j = read_job(path);
  REQUIRE(j.gears[0].from_points);
  CHECK(j.gears[0].profile_csv.find("job_profile/tooth.csv") != std::string::npos);
  CHECK_THROWS_WITH(make_tooth(j, 1), Catch::Contains("cannot open profile file"));
  CHECK_THROWS_WITH(read_job(write_job("profile2", "[gear1]\nprofile_csv = 'a.csv'\nmodule = 2\nteeth = 3\n")),
                    Catch::Contains("gear1.module"));
}

namespace {
// The error read_job gives for `text` (empty when it reads).
std::string job_error(const std::string& name, const std::string& text) {
  try {
    read_job(write_job(name, text));
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}
} // namespace

TEST_CASE("job: every number is finite and in range, errors name the key", "[job]") {
  const std::string g = "[gear1]\nmodule = 2\nteeth = 30\n";
  struct Case { std::string where, key, value, expect; };
  const std::vector<Case> cases = {
      {"gear1", "module", "inf", "gear1.module' = inf"},
      {"gear1", "module", "1e300", "gear1.module' = 1e+300"},
      {"gear1", "facewidth", "nan", "gear1.facewidth' = nan"},
      {"gear1", "facewidth", "-20", "gear1.facewidth' = -20"},
      {"gear1", "pressure_angle", "[20, inf]", "gear1.pressure_angle[1]' = inf"},
      {"gear1", "fillet_radius_coef", "-inf", "gear1.fillet_radius_coef' = -inf"},
      {"gear1", "profile_shift", "nan", "gear1.profile_shift' = nan"},
      {"gear1", "rim_inner_radius", "-4", "gear1.rim_inner_radius' = -4"},
      {"pair", "torque", "inf", "pair.torque' = inf"},
      {"pair", "centre_distance", "nan", "pair.centre_distance' = nan"},
      {"material", "youngs_modulus", "inf", "material.youngs_modulus' = inf"},
      {"material", "youngs_modulus", "0", "material.youngs_modulus' = 0"},
      {"material", "poisson_ratio", "0.5", "material.poisson_ratio' = 0.5"},
      {"model", "penalty", "inf", "model.penalty' = inf"},
      {"model", "penalty", "0", "model.penalty' = 0"},
      {"model", "overlap", "inf", "model.overlap' = inf"},
      {"model", "friction", "inf", "model.friction' = inf"},
      {"model", "friction", "-0.1", "model.friction' = -0.1"},
      {"model", "contact_radius", "nan", "model.contact_radius' = nan"},
      {"model", "contact_level", "11", "model.contact_level' = 11"},
      {"smoothing", "sweeps", "100000", "smoothing.sweeps' = 100000"},
      {"smoothing", "sweeps", "2147483647", "smoothing.sweeps' = 2147483647"},
      {"smoothing", "tolerance", "nan", "smoothing.tolerance' = nan"},
      {"smoothing", "global_steps", "100000", "smoothing.global_steps' = 100000"},
      {"smoothing", "global_tolerance", "nan", "smoothing.global_tolerance' = nan"},
      {"smoothing", "relaxation", "2.5", "smoothing.relaxation' = 2.5"},
      {"smoothing", "relaxation", "0.5", "smoothing.relaxation' = 0.5"},
      {"refinement", "rotation", "inf", "refinement.rotation' = inf"},
      {"refinement", "max_level", "20", "refinement.max_level' = 20"},
      {"mesh", "nseg", "0", "mesh.nseg' = 0"},
      {"mesh", "nseg", "4294967298", "mesh.nseg' = 4294967298"},
      {"section", "teeth", "-1", "section.teeth' = -1"},
  };
  for (const auto& c : cases) {
    const std::string text = c.where == "gear1" ? std::string("[gear1]\n") + (c.key == "module" ? "" : "module = 2\n") +
                                                      "teeth = 30\n" + c.key + " = " + c.value + "\n"
                                                : g + "[" + c.where + "]\n" + c.key + " = " + c.value + "\n";
    INFO(text);
    CHECK_THAT(job_error("range", text), Catch::Contains("job key '" + c.expect));
  }
  // 64-bit integers that do not fit are refused, not truncated (2^32 + 30 was read as 30).
  CHECK_THAT(job_error("big", "[gear1]\nmodule = 2\nteeth = 4294967326\n"),
             Catch::Contains("gear1.teeth' = 4294967326") && Catch::Contains("from 1 to 100000"));
  CHECK_THAT(job_error("sweeps", g + "[smoothing]\nsweeps = 10001\n"), Catch::Contains("from 0 to 10000"));
  CHECK(job_error("sweeps_ok", g + "[smoothing]\nsweeps = 10000\n").empty());
  const std::string area = g + "[[refinement.area]]\nbase = 'point'\nradius = 0.5\nlevel = 3\n";
  CHECK(job_error("area_ok", area + "centre = [0, 30]\n").empty());
  // A NaN centre crashed GMP (SIGFPE in the exact distance test) in the refinement.
  CHECK_THAT(job_error("nan_centre", area + "centre = [nan, 30]\n"), Catch::Contains("refinement.area[0].centre[0]' = nan"));
  CHECK_THAT(job_error("inf_poly", g + "[[refinement.area]]\nbase = 'polygon'\nlevel = 2\npolygon = [[0, 0], [1, 0], [0, inf]]\n"),
             Catch::Contains("refinement.area[0].polygon[2][1]' = inf"));
  CHECK_THAT(job_error("level", g + "[[refinement.area]]\nradius = 0.5\nlevel = 16\n"),
             Catch::Contains("refinement.area[0].level' = 16") && Catch::Contains("raise mesh.nseg"));
  CHECK_THAT(job_error("radius", g + "[[refinement.area]]\nradius = inf\nlevel = 2\n"), Catch::Contains("refinement.area[0].radius' = inf"));
  CHECK_THAT(job_error("offset", g + "[[refinement.area]]\nradius = 1\nlevel = 2\noffset = nan\n"),
             Catch::Contains("refinement.area[0].offset' = nan"));
  CHECK_THAT(job_error("t", g + "[[refinement.area]]\nbase = 'curve'\ncurve = 'left_fillet'\nt = 2\nradius = 1\nlevel = 2\n"),
             Catch::Contains("refinement.area[0].t' = 2"));
  CHECK_THAT(job_error("tooth", g + "[[refinement.area]]\nbase = 'curve'\ncurve = 'left_fillet'\ntooth = 4294967296\nradius = 1\nlevel = 2\n"),
             Catch::Contains("refinement.area[0].tooth' = 4294967296"));
  CHECK_THAT(job_error("cpn", g + "[mesh]\ncounts_per_nseg = { II = 4294967298 }\n"), Catch::Contains("mesh.counts_per_nseg.II' = 4294967298"));
  std::string div = g + "[mesh]\ndivisions = { ";
  for (int i = 1; i <= 23; ++i) div += "n" + std::to_string(i) + (i == 3 ? " = { n = 4, ratio = inf }" : " = 4") + (i < 23 ? ", " : " }\n");
  CHECK_THAT(job_error("ratio", div), Catch::Contains("mesh.divisions.n3.ratio' = inf"));
  std::string div2 = g + "[mesh]\ndivisions = { ";
  for (int i = 1; i <= 23; ++i) div2 += "n" + std::to_string(i) + (i == 5 ? " = 4294967300" : " = 4") + (i < 23 ? ", " : " }\n");
  CHECK_THAT(job_error("div_big", div2), Catch::Contains("mesh.divisions.n5' = 4294967300"));
  CHECK_THAT(job_error("profile_inf", "[gear1]\nprofile_csv = 'a.csv'\nteeth = 30\nfacewidth = inf\n"), Catch::Contains("gear1.facewidth' = inf"));
}

TEST_CASE("job: deep nesting, directories and huge files are refused before parsing", "[job]") {
  // toml11's recursive parser overflowed the stack (SIGSEGV) on deeply nested arrays.
  const std::string deep = "[gear1]\nmodule = 2\nteeth = 30\nx = " + std::string(100000, '[') + std::string(100000, ']') + "\n";
  CHECK_THAT(job_error("deep", deep), Catch::Contains("job.toml':4:") && Catch::Contains("nest deeper than 64"));
  CHECK_THAT(job_error("deep_tables", "[gear1]\nx = " + std::string(65, '{') + "\n"), Catch::Contains(":2:"));
  // Brackets in strings and comments do not count.
  const std::string many(200, '[');
  CHECK_THAT(job_error("strings", "# " + many + "\n[gear1]\nmodule = 2\nteeth = 30\n[[refinement.area]]\nname = \"" + many +
                                      "\"\nradius = 1\nlevel = 2 # " + many + "\n[[refinement.area]]\nname = '''\n" + many +
                                      "\n'''\nradius = 1\nlevel = 2\n[[refinement.area]]\nname = \"\"\"\\\"\"\"" + many +
                                      "\"\"\"\nradius = 1\nlevel = 2\n"),
             !Catch::Contains("nest"));
  CHECK(job_error("strings_ok", "# " + many + "\n[gear1]\nmodule = 2\nteeth = 30\n[[refinement.area]]\nname = \"" + many +
                                    "\"\nradius = 1\nlevel = 2 # " + many + "\n").empty());
  CHECK(job_error("nest_ok", "[gear1]\nmodule = 2\nteeth = 30\n[[refinement.area]]\nbase = 'polygon'\nlevel = 2\n"
                             "polygon = [[0, 0], [1, 0], [0, 1]]\n").empty());
  // Dotted keys: toml11 recursed per part (SIGSEGV at 10^5 parts) or took minutes (headers).
  std::string dots;
  for (int i = 0; i < 100000; ++i) dots += "a.";
  CHECK_THAT(job_error("dotted", "[gear1]\nmodule = 2\n" + dots + "b = 1\n"),
             Catch::Contains("job.toml':3: the parts of a dotted key nest deeper than 64"));
  CHECK_THAT(job_error("dotted_header", "[gear1]\nmodule = 2\n[" + dots + "b]\nx = 1\n"), Catch::Contains("dotted key"));
  CHECK_THAT(job_error("dotted_inline", "[gear1]\nmodule = 2\nx = { y = 1, " + dots + "b = 1 }\n"), Catch::Contains("dotted key"));
  CHECK_THAT(job_error("dotted_ok", "gear1.module = 2\ngear1.teeth = 30\nsection.teeth = 3\n"), !Catch::Contains("dotted"));
  CHECK(read_job(write_job("dotted_ok2", "gear1.module = 2\ngear1.teeth = 30\nsection.teeth = 3\n")).section_teeth == 3);
  // Many numbers with decimal points in values (one line and across lines) are not keys.
  std::string poly = "[gear1]\nmodule = 2\nteeth = 30\n[[refinement.area]]\nbase = 'polygon'\nlevel = 1\npolygon = [";
  for (int i = 0; i < 200; ++i) poly += "[" + std::to_string(0.001 * i) + ", 29.5],\n";
  poly += "[0.5, 30.5]]\n";
  CHECK_THAT(job_error("many_floats", poly), !Catch::Contains("nest"));
  // Arrays and inline tables of 10^5 elements took minutes to parse (quadratic in toml11) and a
  // polygon of 2 10^5 points hung the refinement: at most 4096 elements, 4096 polygon points.
  std::string bigpoly = "[gear1]\nmodule = 2\nteeth = 30\n[[refinement.area]]\nbase = 'polygon'\nlevel = 1\npolygon = [";
  for (int i = 0; i < 4096; ++i) bigpoly += "[0, 1], ";
  CHECK_THAT(job_error("big_polygon", bigpoly + "[0, 1]]\n"),
             Catch::Contains("job.toml':7: the elements of one array or inline table are more than 4096"));
  std::string inl = "[gear1]\nmodule = 2\nteeth = 30\nx = { ";
  for (int i = 0; i < 5000; ++i) inl += "k" + std::to_string(i) + " = 1, ";
  CHECK_THAT(job_error("big_inline", inl + "z = 1 }\n"), Catch::Contains("job.toml':4: the elements of one array"));
  const std::string dir = gq_test::temp_dir("job_dir");
  CHECK_THROWS_WITH(read_job(dir), Catch::Contains("is a directory"));
  const std::string big = write_job("huge", "[gear1]\nmodule = 2\nteeth = 30\n# " + std::string(17 << 20, 'x') + "\n");
  CHECK_THROWS_WITH(read_job(big), Catch::Contains("larger than 16 MiB"));
}

TEST_CASE("job: a Job built in code gets the reader's checks in make_tooth", "[job]") {
  Job j;
  j.gears.resize(1);
  CHECK_NOTHROW(make_tooth(j, 1));
  CHECK_NOTHROW(check_job(read_job(GEARQUAD_DATA_DIR "/paper_pair.toml")));
  auto fails = [](const std::function<void(Job&)>& change, const std::string& key) {
    Job b;
    b.gears.resize(1);
    change(b);
    INFO(key);
    CHECK_THROWS_WITH(make_tooth(b, 1), Catch::Contains("job key '" + key + "'"));
  };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  fails([&](Job& b) { b.gears[0].rack.module = inf; }, "gear1.module");
  fails([&](Job& b) { b.gears[0].facewidth = nan; }, "gear1.facewidth");
  fails([&](Job& b) { b.gears[0].rack.flank[1].pressure_angle_deg = nan; }, "gear1.pressure_angle[1]");
  fails([&](Job& b) { b.gears[0].from_points = true; b.gears[0].profile.teeth = 30; b.gears[0].profile.rim_inner_radius = -inf; }, "gear1.rim_inner_radius");
  fails([&](Job& b) { b.torque = inf; }, "pair.torque");
  fails([&](Job& b) { b.youngs_modulus = inf; }, "material.youngs_modulus");
  fails([&](Job& b) { b.model.overlap = inf; }, "model.overlap");
  fails([&](Job& b) { b.model.friction = inf; }, "model.friction");
  fails([&](Job& b) { b.model.penalty = 0; }, "model.penalty");
  fails([&](Job& b) { b.smoothing.sweeps = 2147483647; }, "smoothing.sweeps");
  fails([&](Job& b) { b.seeding.nseg = 0; }, "mesh.nseg");
  fails([&](Job& b) { b.seeding.counts_per_nseg.IV = -3; }, "mesh.counts_per_nseg.IV");
  fails([&](Job& b) { b.refinement.max_level = 25; }, "refinement.max_level");
  fails([&](Job& b) {
    Area_spec a;
    a.base = Area_spec::Base::point;
    a.centre = {nan, 30};
    a.radius = 0.5;
    b.refinement.areas.push_back(a);
  }, "refinement.area[0].centre[0]");
  fails([&](Job& b) {
    Area_spec a;
    a.radius = 0.5;
    a.level = 16;
    b.refinement.areas.push_back(a);
  }, "refinement.area[0].level");
  Job p = read_job(GEARQUAD_DATA_DIR "/paper_pair.toml");
  p.model.friction = inf;
  CHECK_THROWS_WITH(make_tooth(p, 2), Catch::Contains("paper_pair.toml: job key 'model.friction' = inf"));
}

TEST_CASE("job: errors building a tooth name its gear", "[job]") {
  // Meshing gear 2 of a pair builds gear 1's tooth too (the contact analysis): its error said
  // nothing about which gear it was.
  const Job j = read_job(write_job("gears", "[gear1]\nmodule = 2\nteeth = 30\naddendum_coef = 1.8\nprofile_shift = 1.0\n"
                                            "[gear2]\nmodule = 2\nteeth = 30\n"));
  CHECK_THROWS_WITH(make_tooth(j, 1), Catch::StartsWith("gear 1: ") && Catch::Contains("pointed"));
  CHECK_NOTHROW(make_tooth(j, 2));
  const Job p = read_job(write_job("gears_csv", "[gear1]\nmodule = 2\nteeth = 30\n[gear2]\nprofile_csv = 'none.csv'\nteeth = 30\n"));
  CHECK_THROWS_WITH(make_tooth(p, 2), Catch::StartsWith("gear 2: cannot open profile file"));
}

TEST_CASE("job: model.contact_elements is read and range-checked", "[job]") {
  const std::string dir = gq_test::temp_dir("job_contact_elements");
  const std::string base = std::string(GEARQUAD_DATA_DIR) + "/paper_pair.toml";
  std::ifstream in(base);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find("[model]");
  REQUIRE(at != std::string::npos);
  auto with = [&](const std::string& line) {
    std::string t = text;
    t.insert(t.find('\n', at) + 1, line + "\n");
    const std::string p = dir + "/job.toml";
    std::ofstream(p) << t;
    return p;
  };
  CHECK(read_job(with("contact_elements = 20")).model.contact_elements == 20);
  CHECK(read_job(base).model.contact_elements == 12);
  CHECK_THROWS_WITH(read_job(with("contact_elements = 1000")), Catch::Contains("model.contact_elements"));
}

TEST_CASE("job: the smoothing's global phase and relaxation are read from the job", "[job]") {
  const std::string g = "[gear1]\nmodule = 2\nteeth = 30\n";
  const Job j = read_job(write_job("smoothing_keys", g + "[smoothing]\nglobal_steps = 0\nglobal_tolerance = 1e-3\nrelaxation = 1.2\n"));
  CHECK(j.smoothing.global_steps == 0);
  CHECK(j.smoothing.global_tolerance == 1e-3);
  CHECK(j.smoothing.relaxation == 1.2);
  const Job d = read_job(write_job("smoothing_defaults", g + "[smoothing]\nsweeps = 10\n"));
  CHECK(d.smoothing.global_steps == Smoothing_options{}.global_steps);
  CHECK(d.smoothing.relaxation == 0.0);
}

TEST_CASE("job: a job without a smoothing table gets the default smoothing", "[job]") {
  // Unsmoothed template-1 pieces made most of the random designs' worst meshes (README, "Mesh
  // quality"): smoothing is on unless the job asks for none (sweeps = 0).
  const std::string g = "[gear1]\nmodule = 2\nteeth = 30\n";
  const Job d = read_job(write_job("smoothing_absent", g));
  CHECK(d.smoothing_enabled);
  const Smoothing_options defaults;
  CHECK(d.smoothing.sweeps == defaults.sweeps);
  CHECK(d.smoothing.power == defaults.power);
  CHECK(d.smoothing.boundary == Boundary_motion::slide);
  CHECK(d.smoothing.global_steps == defaults.global_steps);
  const Job off = read_job(write_job("smoothing_off", g + "[smoothing]\nsweeps = 0\n"));
  CHECK(off.smoothing_enabled);
  CHECK(off.smoothing.sweeps == 0);
}
